// SPDX-License-Identifier: MIT
#include "scenes/farm/frame_state.h"

#include <optional>

namespace xanim::scenes::farm {

FrameCheck check_frame(long frame, const std::string& path, ExrCheck mode,
                       const render::ExrIdentity* job) {
  std::optional<render::ExrIdentity> identity;
  if (job) {
    identity = *job;
    // An int attribute, as the renderer writes it.
    identity->attributes.insert(identity->attributes.begin(),
                                {"xanim:frame", static_cast<int>(frame)});
  }
  const render::ExrFileCheck c =
      render::check_exr_file(path, mode, identity ? &*identity : nullptr);
  FrameCheck check;
  check.frame = frame;
  check.path = path;
  check.problem = c.problem;
  switch (c.state) {
    case render::ExrFileState::complete:
      check.state = FrameState::complete;
      break;
    case render::ExrFileState::missing:
      check.state = FrameState::missing;
      break;
    case render::ExrFileState::damaged:
      check.state = FrameState::incomplete;
      break;
    case render::ExrFileState::other_job:
      check.state = FrameState::other_job;
      break;
  }
  return check;
}

const char* to_string(FrameState state) {
  switch (state) {
    case FrameState::complete:
      return "complete";
    case FrameState::missing:
      return "missing";
    case FrameState::incomplete:
      return "incomplete";
    case FrameState::other_job:
      return "another job's";
  }
  return "?";
}

}  // namespace xanim::scenes::farm
