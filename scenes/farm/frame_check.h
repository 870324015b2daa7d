// SPDX-License-Identifier: MIT
//
// Is a rendered frame there, and whole? The renderer writes each EXR under a hidden temporary
// name (".<stem>.tmp-<pid>-<n>.exr", render/image_io.h) and renames it into place, so a file
// under a final name is complete unless something damaged it afterwards (a full disk, a copy
// cut short, a bad node). A farm checks anyway, because a damaged frame that merely exists is
// skipped by `--skip-existing` and would never be rendered again.
#pragma once

#include <string>

namespace xanim::farm {

enum class FrameState {
  complete,    // opens as OpenEXR and every pixel of every channel reads back
  missing,     // no file under the final name
  incomplete,  // a file that is not a complete EXR (truncated, corrupt, not an EXR, a folder)
};

enum class ExrCheck {
  full,       // read every scan line of every channel (finds corrupt compressed data)
  structure,  // header, offset table and the last scan line (finds truncation; much faster)
};

struct FrameCheck {
  long frame = 0;
  std::string path;
  FrameState state = FrameState::missing;
  std::string problem;  // for incomplete: OpenEXR's reason
};

// Checks the file at `path` (the EXR of `frame`). Never throws.
FrameCheck check_frame(long frame, const std::string& path, ExrCheck mode = ExrCheck::full);

const char* to_string(FrameState state);

}  // namespace xanim::farm
