// SPDX-License-Identifier: MIT
#include "scenes/playback/shutter.h"

#include "base/limits.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>
#include <utility>

namespace xanim::scenes::playback {

std::optional<ShutterPosition> parse_shutter_position(std::string_view text) {
  if (text == "start") return ShutterPosition::start;
  if (text == "center") return ShutterPosition::center;
  if (text == "end") return ShutterPosition::end;
  return std::nullopt;
}

std::string_view shutter_position_name(ShutterPosition position) {
  switch (position) {
    case ShutterPosition::start:
      return "start";
    case ShutterPosition::center:
      return "center";
    case ShutterPosition::end:
      return "end";
  }
  return "center";
}

xanim::Expected<void> validate(const ShutterSpec& spec) {
  if (!std::isfinite(spec.fraction) || spec.fraction < 0.0 || spec.fraction > 1.0) {
    return xanim::unexpected(
        "shutter must be a number in [0, 1] (a fraction of the frame interval; 0 = off)");
  }
  if (spec.motion_steps < 2 || spec.motion_steps > kMaxMotionSteps) {
    return xanim::unexpected("motion steps must be a whole number in [2, " +
                             std::to_string(kMaxMotionSteps) + "]");
  }
  return xanim::ok();
}

double shutter_time_s(const FrameLoopSpec& timeline, const ShutterSpec& spec, long frame,
                      int step) {
  const double t = frame_time_s(timeline, frame);
  if (!spec.open()) return t;
  assert(step >= 0 && step < spec.motion_steps);
  const double open_s = spec.fraction / timeline.fps;  // s·Δ
  const double lo = spec.position == ShutterPosition::start ? 0.0
                    : spec.position == ShutterPosition::end ? -open_s
                                                            : -0.5 * open_s;
  // The last step is the close exactly, the middle of a centred odd count t_k exactly.
  const int last = spec.motion_steps - 1;
  if (step == last) return t + lo + open_s;
  if (spec.position == ShutterPosition::center && 2 * step == last) return t;
  return t + lo + open_s * static_cast<double>(step) / static_cast<double>(last);
}

xanim::Expected<std::unique_ptr<ShutterSampler>> ShutterSampler::create(
    anim::AnimationController& controller, const anim::FrameHierarchy& hierarchy,
    FrameLoopSpec timeline, ShutterSpec spec) {
  assert(validate(spec) || !spec.open());
  auto previous = controller.clone(controller.maxima());
  if (!previous) return xanim::unexpected(std::move(previous).error());
  auto ahead = controller.clone(controller.maxima());
  if (!ahead) return xanim::unexpected(std::move(ahead).error());
  (*previous)->clear_output_targets();
  (*ahead)->clear_output_targets();
  return std::unique_ptr<ShutterSampler>(new ShutterSampler(
      controller, hierarchy, timeline, spec, std::move(*previous), std::move(*ahead)));
}

ShutterSampler::ShutterSampler(anim::AnimationController& controller,
                               const anim::FrameHierarchy& hierarchy, FrameLoopSpec timeline,
                               ShutterSpec spec,
                               std::unique_ptr<anim::AnimationController> previous,
                               std::unique_ptr<anim::AnimationController> ahead)
    : controller_(controller),
      hierarchy_(hierarchy),
      loop_(controller, timeline),
      spec_(spec),
      previous_(std::move(previous)),
      ahead_(std::move(ahead)),
      pose_(hierarchy, *ahead_),
      previous_matrices_(hierarchy.parent_from_local_all().begin(),
                         hierarchy.parent_from_local_all().end()) {}

xanim::Expected<void> ShutterSampler::next(anim::CallbackHandler* handler) {
  // Why copies and not one clone per frame: a clone allocates every table, while copying the
  // state into the clones made at set-up writes in place (copy_state_from never allocates);
  // and why the state is copied rather than the clone kept running beside the loop: a callback
  // handler may change the loop's controller at any frame, which a clone played on its own
  // would never see. The copy is small (tracks and events, not the sets).
  if (spec_.open()) {
    if (previous_->copy_state_from(controller_) != anim::D3dxStatus::ok) {
      return xanim::unexpected(
          "the controller's state cannot be kept for the shutter "
          "(invalid-call): its outputs or sets changed since set-up");
    }
    const auto matrices = hierarchy_.parent_from_local_all();
    std::copy(matrices.begin(), matrices.end(), previous_matrices_.begin());
  }
  previous_time_s_ = loop_.time_s();  // t_{k−1}, 0 before frame 0
  return loop_.next(handler);
}

xanim::Expected<std::span<const anim::Mat4>> ShutterSampler::pose(int step) {
  assert(loop_.frame() >= 0);
  if (!spec_.open()) return hierarchy_.parent_from_local_all();
  assert(step >= 0 && step < spec_.motion_steps);
  const double tau = shutter_time_s(loop_.spec(), spec_, loop_.frame(), step);
  const double frame_s = loop_.time_s();
  // τ < t_k from S_{k−1}, τ ≥ t_k from S_k (shutter.h).
  const bool from_previous = tau < frame_s;
  // Every step from its frame state in one advance, not on from the step before: a step's pose
  // is then a function of (S, τ) alone, whichever steps were asked before it. The copy costs a
  // few tracks and events; the advance costs what it would cost in steps.
  if (ahead_->copy_state_from(from_previous ? *previous_ : controller_) != anim::D3dxStatus::ok) {
    return xanim::unexpected(
        "the controller's state cannot be copied for the shutter "
        "(invalid-call): its outputs or sets changed since set-up");
  }
  if (auto restarted = pose_.restart(from_previous ? std::span<const anim::Mat4>(previous_matrices_)
                                                   : hierarchy_.parent_from_local_all());
      !restarted) {
    return xanim::unexpected(std::move(restarted).error());
  }
  // The loop's step from this state begins with its ResetTime check (FrameLoop::next).
  const FrameLoopSpec& timeline = loop_.spec();
  if (timeline.reset_time_at_s && ahead_->time_s() >= *timeline.reset_time_at_s &&
      ahead_->reset_time() != anim::D3dxStatus::ok) {
    return xanim::unexpected("the shutter's clone refused to reset (invalid-call)");
  }
  const double base_s = from_previous ? previous_time_s_ : frame_s;
  if (ahead_->advance_time(std::max(tau - base_s, 0.0), nullptr) != anim::D3dxStatus::ok) {
    return xanim::unexpected("the shutter's clone refused to advance (invalid-call)");
  }
  if (auto updated = pose_.update(*ahead_); !updated) {
    return xanim::unexpected(std::move(updated).error());
  }
  return pose_.parent_from_local();
}

}  // namespace xanim::scenes::playback
