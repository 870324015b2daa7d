// SPDX-License-Identifier: MIT
// What `xanim render` (and page, assemble) shows while a job runs: the loader's findings and the
// renderer's warnings on stderr, the plan line and per-frame progress on stdout. Presentation
// only; the job reports to it through scenes::pipeline::JobObserver (scenes/pipeline/render_job.h).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "scenes/pipeline/render_job.h"

namespace xanim::app {

// A redrawn bar on a terminal, one plain line per frame otherwise. On a terminal a ticker thread
// also redraws the bar while a frame renders (from its finished tiles), so a long frame shows
// movement; piped output stays one line per frame. Warnings: the important loader warnings all,
// the others and the renderer's up to kMaxWarnings, the rest counted by finish().
class Progress : public scenes::pipeline::JobObserver {
 public:
  explicit Progress(bool quiet);
  ~Progress() override;
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void on_warning(const std::string& message) override;
  // The loader's findings, most useful first: one line per animation file (how it binds), then
  // the warnings a render must not hide (anim::xfile::is_important: a texture not found, a
  // defaulted rate, a period one animation stretches, a file that binds nothing), then the rest,
  // of which at most kMaxWarnings are shown (with the renderer's own) and the others counted.
  void on_loaded(const anim::xfile::Model& model) override;
  void on_plan(const scenes::pipeline::JobPlan& plan) override;
  void on_frame_start(long frame, const render::RenderProgress& progress) override;
  void on_frame(const scenes::pipeline::FrameReport& report) override;

  // Ends the bar and reports the warnings that were not shown: how many, of which kinds.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kMaxWarnings = 20;
  static constexpr auto kTick = std::chrono::milliseconds(250);

  void detail_locked(const std::string& message, const std::string& kind);
  void tick();
  void stop_ticker();
  void draw_locked(double frames);
  void end_bar_locked();

  bool quiet_;
  bool terminal_;
  std::mutex mutex_;  // guards everything below; the ticker and the job's thread both draw
  std::condition_variable wakeup_;
  std::thread ticker_;
  bool stopping_ = false;
  const render::RenderProgress* current_ = nullptr;  // the frame rendering now, if any
  bool bar_open_ = false;
  std::size_t shown_details_ = 0, hidden_ = 0;
  std::map<std::string, std::size_t> hidden_kinds_;
  Clock::time_point start_ = Clock::now();
  uint64_t rays_ = 0;
  double render_s_ = 0;
  long done_ = 0;
  long count_ = 0;
};

}  // namespace xanim::app
