// SPDX-License-Identifier: MIT
//
// The frame loop shared by `xanim render` and `xanim timeline` (SCENE-AND-TIMELINE.md): frame k
// is at t_k = start + k / fps. Starting from a fresh controller at global time 0, for each k: if
// a reset time is set and the controller's global time is ≥ it, ResetTime; then
// AdvanceTime(t_k − t_{k−1}) with t_{−1} = 0; then frame k is recorded or rendered. Frames before
// a requested range are advanced, not output, so any chunk of frames equals the same frames of a
// full run.
#pragma once

#include "anim/controller.h"
#include "base/expected.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace xanim::scenes::playback {

// An inclusive range of frame numbers, 0 <= first <= last.
struct FrameRange {
  long first = 0;
  long last = 0;
  long count() const { return last - first + 1; }
  friend bool operator==(const FrameRange&, const FrameRange&) = default;
};

// "A-B" (inclusive) or "A". An error message naming the text, or the range. Rejects negative,
// inverted (B < A) and malformed ranges.
xanim::Expected<FrameRange> parse_frame_range(std::string_view text);

// At most this many frames in a list (64 MiB of frame numbers): a typo such as 0-1e9x1 is an
// error, not an allocation.
inline constexpr long kMaxListedFrames = 8L << 20;

// A frame list as Blender, Nuke and oiiotool take them: comma-separated items, each "A", "A-B"
// (inclusive) or "A-BxN" (every N-th frame from A up to B: "0-100x5" is 0, 5, …, 100); spaces
// after commas are allowed. The frames sorted, each once. Errors name the text and the item:
// negative or inverted ranges, a step below 1, more than kMaxListedFrames frames, malformed text.
xanim::Expected<std::vector<long>> parse_frame_list(std::string_view text);

struct FrameLoopSpec {
  double fps = 30.0;                      // > 0, finite
  double start_s = 0.0;                   // ≥ 0, finite: the time of frame 0
  std::optional<double> reset_time_at_s;  // > 0, finite (the chapter's "if GetTime() ≥ T: Reset")
};

// Nothing, or an error naming the bad field.
xanim::Expected<void> validate(const FrameLoopSpec& spec);

// t_k, computed from k directly (never by summing steps).
double frame_time_s(const FrameLoopSpec& spec, long frame);

// Drives one controller through the frames in order. The controller must be fresh (global time
// 0, as loaded or built) when the loop starts; it is owned by the caller.
class FrameLoop {
 public:
  FrameLoop(anim::AnimationController& controller, FrameLoopSpec spec);

  // Advances to the next frame (0 on the first call). `handler` receives the callbacks of this
  // advance. Fails only when the controller refuses (invalid_call, only on a broken contract,
  // e.g. a handler calling advance_time): "the controller refused to advance to frame 7
  // (invalid-call)"; the loop then stays at the frame before.
  xanim::Expected<void> next(anim::CallbackHandler* handler = nullptr);

  // Advances without reporting callbacks until `frame` is the current frame (no-op if it is
  // already, a broken contract if it is in the past). Fails as next() does.
  xanim::Expected<void> skip_to(long frame);

  long frame() const { return frame_; }  // the current frame, −1 before the first next()
  double time_s() const { return frame_ < 0 ? 0.0 : frame_time_s(spec_, frame_); }
  bool reset_before_current() const { return reset_; }  // ResetTime ran before this frame
  const FrameLoopSpec& spec() const { return spec_; }

 private:
  anim::AnimationController& controller_;
  FrameLoopSpec spec_;
  long frame_ = -1;
  double previous_s_ = 0.0;
  bool reset_ = false;
};

}  // namespace xanim::scenes::playback
