// SPDX-License-Identifier: MIT
//
// Output patterns: where a render job's frames go, one file name per frame number.
#pragma once

#include <optional>
#include <string>

#include "base/expected.h"

namespace xanim::scenes::playback {

// "out/name.####.exr": a run of '#' is the zero-padded frame number (width = the run's length);
// printf's "%04d" or "%d" is accepted instead. At most one placeholder; none is allowed only
// for single-frame renders (checked by the job). The placeholder must be in the file name (one
// folder holds the range). The pattern must end in ".exr".
class OutputPattern {
 public:
  static xanim::Expected<OutputPattern> parse(std::string pattern);
  std::string exr_path(long frame) const;
  std::string png_path(long frame) const;  // the EXR path with ".png" for ".exr"
  bool has_placeholder() const { return width_ > 0; }
  // The frame number of the file name `file_name` (no folder) when it is one of this pattern's
  // frames in the pattern's folder (the placeholder's digits, at least its width, as exr_path
  // writes them; `name.0007.exr` and `name.12345.exr` for `name.####.exr`), else nullopt.
  std::optional<long> frame_of(const std::string& file_name) const;
  const std::string& pattern() const { return pattern_; }

 private:
  std::string pattern_;
  std::string prefix_;
  std::string suffix_;  // without the ".exr"
  int width_ = 0;       // 0: no placeholder
};

}  // namespace xanim::scenes::playback
