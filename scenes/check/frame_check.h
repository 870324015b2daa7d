// SPDX-License-Identifier: MIT
//
// One frame of an image check: the fresh image file against the reference file, channel by
// channel with OIIO's compare semantics (render/image_compare.h), together with the frame's
// controller-state differences (state_compare.h). Produces the frame's report row (with its
// PNGs for anything but a pass) and its JUnit case. Never throws, never stops at a bad file:
// every problem becomes that frame's outcome, with a message naming the file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "render/image_compare.h"
#include "scenes/check/junit.h"
#include "scenes/check/report.h"

namespace xanim::scenes::check {

struct FrameFiles {
  long frame = 0;
  double time_s = 0.0;
  std::string fresh;  // the image made now
  std::string ref;    // the reference
};

struct FrameCheckSettings {
  std::vector<std::string> channels{"R", "G", "B", "A"};
  render::CompareThresholds thresholds;
  std::filesystem::path report_dir;  // the report's folder: PNGs go to its `png/`
  std::string case_name;             // the scene's or model's name, in the report and JUnit
};

struct FrameCheck {
  ReportRow row;
  JunitCase junit;
};

// "fail 0.004, fail-percent 0.02 %, hard-fail 0.012, warn 0.004, …" (only what is not the
// neutral value).
std::string describe(const render::CompareThresholds& thresholds);

// `state_differences`: the frame's entries of StateComparison::frames (none: the state agrees
// or was not compared). A pass gets a thumbnail of its reference (ReportRow::thumb_png).
FrameCheck check_frame(const FrameFiles& files, const FrameCheckSettings& settings,
                       const std::vector<std::string>& state_differences);

// The report row of a frame an update has just written: UPDATED with a thumbnail of the new
// reference `files.ref`, or a note when it cannot be read with the settings' channels (the next
// check would find the same).
ReportRow updated_frame(const FrameFiles& files, const FrameCheckSettings& settings);

// Thumbnails are at most this wide (a box filter shrinks wider images by a whole factor).
inline constexpr int kThumbnailWidth = 160;

}  // namespace xanim::scenes::check
