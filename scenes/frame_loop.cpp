// SPDX-License-Identifier: MIT
#include "scenes/frame_loop.h"

#include <cassert>
#include <cmath>

namespace xanim::scenes {

std::optional<std::string> validate(const FrameLoopSpec& spec) {
  if (!std::isfinite(spec.fps) || !(spec.fps > 0.0)) return "fps must be a number > 0";
  if (!std::isfinite(spec.start_s) || spec.start_s < 0.0) return "start must be a number >= 0";
  if (spec.reset_time_at_s &&
      (!std::isfinite(*spec.reset_time_at_s) || !(*spec.reset_time_at_s > 0.0))) {
    return "reset_time_at must be a number > 0";
  }
  return std::nullopt;
}

double frame_time_s(const FrameLoopSpec& spec, long frame) {
  return spec.start_s + static_cast<double>(frame) / spec.fps;
}

FrameLoop::FrameLoop(anim::AnimationController& controller, FrameLoopSpec spec)
    : controller_(controller), spec_(spec) {
  assert(!validate(spec_));
}

anim::Status FrameLoop::next(anim::CallbackHandler* handler) {
  reset_ = false;
  if (spec_.reset_time_at_s && controller_.time_s() >= *spec_.reset_time_at_s) {
    if (const anim::Status s = controller_.reset_time(); s != anim::Status::ok) return s;
    reset_ = true;
  }
  const double t = frame_time_s(spec_, frame_ + 1);
  // Steps come from t_k − t_{k−1} of directly computed times, so rounding never accumulates.
  const anim::Status s = controller_.advance_time(std::max(t - previous_s_, 0.0), handler);
  if (s != anim::Status::ok) return s;
  previous_s_ = t;
  ++frame_;
  return anim::Status::ok;
}

anim::Status FrameLoop::skip_to(long frame) {
  assert(frame >= frame_);
  while (frame_ < frame) {
    if (const anim::Status s = next(nullptr); s != anim::Status::ok) return s;
  }
  return anim::Status::ok;
}

}  // namespace xanim::scenes
