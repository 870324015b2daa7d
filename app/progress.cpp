// SPDX-License-Identifier: MIT
#include "app/progress.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>

#include <unistd.h>

#include "anim/xfile/info.h"
#include "app/animation_files.h"
#include "app/error_report.h"

namespace xanim::app {
namespace {

std::string clock(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

}  // namespace

Progress::Progress(bool quiet) : quiet_(quiet), terminal_(::isatty(STDOUT_FILENO) == 1) {}

Progress::~Progress() {
  stop_ticker();
}

void Progress::on_warning(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  detail_locked(message, {});
}

void Progress::on_loaded(const anim::xfile::Model& model) {
  std::lock_guard<std::mutex> lock(mutex_);
  end_bar_locked();
  print_animation_files(model);
  for (const anim::xfile::Warning& w : model.warnings) {
    if (anim::xfile::is_important(w.kind)) print_warning("", w.message);
  }
  for (const anim::xfile::Warning& w : model.warnings) {
    if (!anim::xfile::is_important(w.kind)) {
      detail_locked(w.message, std::string(anim::xfile::to_string(w.kind)));
    }
  }
}

void Progress::on_plan(const scenes::pipeline::JobPlan& plan) {
  std::lock_guard<std::mutex> lock(mutex_);
  start_ = Clock::now();
  count_ = plan.frame_count();
  // Advice about a possibly wrong picture, so on stderr even with --quiet, as warnings are.
  if (!plan.up_axis_note.empty()) print_note("", plan.up_axis_note);
  if (quiet_) return;
  const std::string turntable = plan.turntable_text();
  std::printf("rendering frames %s (%ld frames), %zu meshes (%zu skinned)%s%s%s%s\n",
              plan.frames_text().c_str(), plan.frame_count(), plan.meshes, plan.skinned_meshes,
              plan.animated ? ", set " : ", no animation",
              plan.animated ? (plan.set_name.empty() ? "(unnamed)" : plan.set_name.c_str()) : "",
              turntable.empty() ? "" : "; ", turntable.c_str());
  std::fflush(stdout);
}

void Progress::on_frame_start(long /*frame*/, const render::RenderProgress& progress) {
  if (quiet_ || !terminal_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  current_ = &progress;
  if (!ticker_.joinable()) ticker_ = std::thread([this] { tick(); });
}

void Progress::on_frame(const scenes::pipeline::FrameReport& r) {
  std::lock_guard<std::mutex> lock(mutex_);
  current_ = nullptr;
  rays_ += r.rays;
  render_s_ += r.render_s;
  done_ = r.index + 1;
  count_ = r.count;
  if (quiet_) return;
  // A file under the frame's name that --skip-existing did not trust.
  const std::string again =
      r.rendered_again.empty() ? "" : " (rendered again: " + r.rendered_again + ")";
  if (terminal_) {
    if (!again.empty()) {
      end_bar_locked();
      std::printf("frame %ld: %s%s\n", r.frame, r.path.c_str(), again.c_str());
    }
    draw_locked(static_cast<double>(done_));
    if (done_ == r.count) end_bar_locked();
  } else if (r.skipped) {
    std::printf("frame %ld (%ld/%ld) t=%.4fs: exists, skipped %s\n", r.frame, done_, r.count,
                r.time_s, r.path.c_str());
  } else {
    const double frame_mrays = r.render_s > 0 ? static_cast<double>(r.rays) / r.render_s * 1e-6 : 0;
    std::printf("frame %ld (%ld/%ld) t=%.4fs: render %.3fs, %.1f Mrays/s -> %s%s\n", r.frame, done_,
                r.count, r.time_s, r.render_s, frame_mrays, r.path.c_str(), again.c_str());
  }
  if (!terminal_) std::fflush(stdout);
}

void Progress::finish() {
  stop_ticker();
  std::lock_guard<std::mutex> lock(mutex_);
  end_bar_locked();
  if (hidden_ == 0) return;
  std::string kinds;
  for (const auto& [kind, count] : hidden_kinds_) {
    kinds += (kinds.empty() ? "" : ", ") + std::to_string(count) + " " + kind;
  }
  print_warning("", "... and " + std::to_string(hidden_) + " more warnings (" + kinds +
                        "); `xanim info` lists every loader warning");
}

// A warning that may be cut from a long list; `kind` groups the hidden ones ("" = the
// renderer's own).
void Progress::detail_locked(const std::string& message, const std::string& kind) {
  if (shown_details_ < kMaxWarnings) {
    ++shown_details_;
    end_bar_locked();
    print_warning("", message);
    return;
  }
  ++hidden_;
  ++hidden_kinds_[kind.empty() ? std::string("from the renderer") : kind];
}

void Progress::tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    wakeup_.wait_for(lock, kTick, [this] { return stopping_; });
    if (stopping_ || !current_) continue;
    const int64_t total = current_->tiles_total.load(std::memory_order_relaxed);
    const int64_t tiles = current_->tiles_done.load(std::memory_order_relaxed);
    if (total <= 0) continue;
    draw_locked(static_cast<double>(done_) +
                static_cast<double>(std::min(tiles, total)) / static_cast<double>(total));
  }
}

void Progress::stop_ticker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wakeup_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

// `frames` done so far, the current frame's part included.
void Progress::draw_locked(double frames) {
  if (count_ <= 0) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double mrays = render_s_ > 0 ? static_cast<double>(rays_) / render_s_ * 1e-6 : 0.0;
  const double eta = frames > 0 ? elapsed / frames * (static_cast<double>(count_) - frames) : 0;
  constexpr int kWidth = 30;
  const int filled =
      std::clamp(static_cast<int>(kWidth * frames / static_cast<double>(count_)), 0, kWidth);
  std::printf("\r[%.*s%.*s] %ld/%ld frames  elapsed %s  ETA %s  %.1f Mrays/s ", filled,
              "##############################", kWidth - filled, "..............................",
              done_, count_, clock(elapsed).c_str(), frames > 0 ? clock(eta).c_str() : "-:--",
              mrays);
  std::fflush(stdout);
  bar_open_ = true;
}

void Progress::end_bar_locked() {
  if (bar_open_) std::printf("\n");
  bar_open_ = false;
  std::fflush(stdout);
}

}  // namespace xanim::app
