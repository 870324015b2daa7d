// SPDX-License-Identifier: MIT
//
// Is a rendered frame there, whole, and this job's? The farm's view of one frame file, by the
// rule every reader of frames on disk shares (render/exr_check.h): a file under a final name
// that is damaged (cut short, corrupt) or another job's frame (another size, spp, set, model...)
// is not done, because a task's `--skip-existing` renders it again, and an assembly must not
// read it.
#pragma once

#include <string>

#include "render/exr_check.h"

namespace xanim::scenes::farm {

enum class FrameState {
  complete,    // opens as OpenEXR, every pixel of every channel reads back, and it is this job's
  missing,     // no file under the final name
  incomplete,  // a file that is not a complete EXR (truncated, corrupt, not an EXR, a folder)
  other_job,   // a whole EXR of another job (its size or an xanim: attribute differs)
};

// full: every scan line of every channel; structure: header, offset table and the last scan
// line (render::ExrCheckDepth).
using ExrCheck = render::ExrCheckDepth;

struct FrameCheck {
  long frame = 0;
  std::string path;
  FrameState state = FrameState::missing;
  std::string problem;  // for incomplete: OpenEXR's reason; for other_job: the difference
};

// Checks the file at `path` (the EXR of `frame`). With `job` (what every frame of the job
// carries, FarmRequest::frame_identity), the file must also carry xanim:frame = `frame` and
// match it. Never throws.
FrameCheck check_frame(long frame, const std::string& path, ExrCheck mode = ExrCheck::full,
                       const render::ExrIdentity* job = nullptr);

// "complete", "missing", "incomplete", "another job's".
const char* to_string(FrameState state);

}  // namespace xanim::scenes::farm
