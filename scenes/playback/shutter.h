// SPDX-License-Identifier: MIT
//
// Motion blur's shutter: when it is open for each frame, and the pose of the model at each of
// its time steps, taken from the animation controller itself (issue 22).
//
// The shutter is open for a fraction s of the frame interval Δ = 1 / fps around frame k's time
// t_k (SCENE-AND-TIMELINE.md's frame loop):
//   center  [t_k − s·Δ/2, t_k + s·Δ/2]   (as Cycles; the default)
//   start   [t_k, t_k + s·Δ]
//   end     [t_k − s·Δ, t_k]
// and sampled at M motion steps evenly over it, step i at open + (close − open) · i / (M − 1),
// each time computed from k and i directly. The renderer gives each ray a time in [0, 1] over
// the interval and interpolates between the steps (render/).
//
// The pose at a shutter time τ is what the controller would produce if it were advanced to τ
// on a clone (CloneAnimationController, SEMANTICS 5.3): the controller that the frame loop
// drives still advances only at frame times, so its callbacks fire, its sequencer events run
// and the timeline is exactly what it is without blur; sequencer ramps and events inside the
// interval act on the clone (a weight ramp blurs). Precisely, with S_j the loop's controller
// state at frame j (S_{−1} the fresh controller, at time t_{−1} = 0), a τ in (t_j, t_{j+1}] is
// reached from S_j exactly as the loop reaches t_{j+1}: ResetTime first if the global time is
// ≥ reset_time_at, then AdvanceTime(τ − t_j), without a callback handler. So τ < t_k is
// reached from S_{k−1} (the state the loop had just before frame k) and τ ≥ t_k from S_k
// (after frame k's callbacks, so a handler's changes show from t_k on, as in the loop); τ = t_k
// is frame k's own pose. A τ before 0 (frame 0 at start 0 with a centred shutter) shows the
// fresh controller's pose: the animation has no time before 0. s ≤ 1 keeps every τ within
// [t_{k−1}, t_{k+1}], so S_{k−1} and S_k suffice. docs/semantics-notes.md states the rule.
//
// Determinism: the steps of frame k depend only on S_{k−1}, S_k and (k, the specs), which the
// loop reaches the same way whether frame k is rendered alone, inside a range or in a farm
// chunk (FrameLoop advances through every earlier frame), so those renders are identical.
#pragma once

#include "anim/controller.h"
#include "anim/frame_hierarchy.h"
#include "anim/math.h"
#include "base/expected.h"
#include "scenes/playback/frame_loop.h"

#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace xanim::scenes::playback {

enum class ShutterPosition { start, center, end };

// "start", "center", "end" (the flag's and the scene field's values); nullopt otherwise.
std::optional<ShutterPosition> parse_shutter_position(std::string_view text);
std::string_view shutter_position_name(ShutterPosition position);
inline constexpr std::string_view kShutterPositionValues = "start, center, end";

inline constexpr int kDefaultMotionSteps = 3;

struct ShutterSpec {
  // The fraction of the frame interval the shutter is open, [0, 1]; 0 = off (frames are
  // instants, byte-identical to a render without blur). 0.5 is a 180° shutter. Above 1 the
  // interval of a frame would reach past its neighbours' times, where the loop's states are not
  // those the frame is played from.
  double fraction = 0.0;
  ShutterPosition position = ShutterPosition::center;
  int motion_steps = kDefaultMotionSteps;  // [2, kMaxMotionSteps] (base/limits.h)
  // The turntable camera moves over the shutter too (one camera per step); off: the camera of
  // the frame's own time, so a turntable preview shows the subject's motion only.
  bool camera_blur = false;

  bool open() const { return fraction > 0.0; }
  // The steps actually sampled: motion_steps when open, else 1 (the frame's instant).
  int steps() const { return open() ? motion_steps : 1; }
};

// Nothing, or an error naming the bad value ("shutter must be a number in [0, 1]", "motion
// steps must be a whole number in [2, 129]").
xanim::Expected<void> validate(const ShutterSpec& spec);

// Step `step` (0 ≤ step < spec.steps()) of frame `frame`'s shutter, seconds on the timeline's
// axis: t_k itself for a closed shutter.
double shutter_time_s(const FrameLoopSpec& timeline, const ShutterSpec& spec, long frame, int step);

// A FrameLoop together with the poses of each frame's shutter steps. Owns two clones of the
// loop's controller (its state before the frame, and the one played ahead to each step), made
// once at creation: per frame it copies states (AnimationController::copy_state_from) and
// poses, and never allocates.
class ShutterSampler {
 public:
  // Set-up: clones `controller` (the loop's, fresh) twice with its maxima, their output
  // targets cleared so they never write into `hierarchy`, whose matrices the controller's
  // outputs are (register_named_outputs). Both must outlive the sampler. Errors: the clone's.
  static xanim::Expected<std::unique_ptr<ShutterSampler>> create(
      anim::AnimationController& controller, const anim::FrameHierarchy& hierarchy,
      FrameLoopSpec timeline, ShutterSpec spec);

  // FrameLoop::next on the loop's controller, keeping its state before the advance (S_{k−1}).
  // Fails as FrameLoop::next does.
  xanim::Expected<void> next(anim::CallbackHandler* handler = nullptr);
  // FrameLoop::skip_to (no state kept: the frames skipped are not sampled).
  xanim::Expected<void> skip_to(long frame) { return loop_.skip_to(frame); }
  const FrameLoop& loop() const { return loop_; }

  // The pose (one parent_from_local per hierarchy frame) at step `step` of the current frame's
  // shutter, 0 ≤ step < spec.steps(), in any order: a function of the frame's states and the
  // step only. Call after next(). The span stays valid until the next call. For a closed shutter
  // step 0 is the hierarchy's own pose. Fails only on a broken contract (a controller that refuses
  // its clone, which has the same tables).
  xanim::Expected<std::span<const anim::Mat4>> pose(int step);

 private:
  ShutterSampler(anim::AnimationController& controller, const anim::FrameHierarchy& hierarchy,
                 FrameLoopSpec timeline, ShutterSpec spec,
                 std::unique_ptr<anim::AnimationController> previous,
                 std::unique_ptr<anim::AnimationController> ahead);

  anim::AnimationController& controller_;
  const anim::FrameHierarchy& hierarchy_;
  FrameLoop loop_;
  ShutterSpec spec_;
  std::unique_ptr<anim::AnimationController> previous_;  // S_{k−1}
  std::unique_ptr<anim::AnimationController> ahead_;     // played ahead to the steps
  anim::FramePose pose_;
  std::vector<anim::Mat4> previous_matrices_;  // the hierarchy's matrices at S_{k−1}
  double previous_time_s_ = 0.0;               // t_{k−1} (0 before frame 0)
};

}  // namespace xanim::scenes::playback
