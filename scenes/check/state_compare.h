// SPDX-License-Identifier: MIT
//
// The controller state of a check: a fresh timeline JSON (SCENE-AND-TIMELINE.md, schema
// xanim-timeline/1, as `xanim timeline --json` prints it and every render writes beside its
// frames as timeline.json) against a reference one, frame by frame. Strings, booleans, nulls,
// integers (frame and track numbers, counts) and the structure (keys, array lengths) must be
// equal; other numbers (times, weights, speeds, positions) within `tolerance` absolutely or
// relatively: |a − b| ≤ tolerance × max(1, |a|, |b|).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "base/expected.h"

namespace xanim::scenes::check {

inline constexpr double kDefaultStateTolerance = 1e-9;

struct StateComparison {
  // Per fresh frame number: the differences ("tracks[1].weight: 0.5 here, 0.25 in the
  // reference"), empty when the frame agrees; a frame the reference lacks has one entry saying so.
  std::map<long, std::vector<std::string>> frames;
  std::vector<std::string> global;  // differences of the header (fps, start, schema)
};

// Both texts are JSON timelines; fails when one is not valid JSON or not a timeline (no "frames"
// array of objects with a "frame" number), at `ref_name` (its line and column when not valid
// JSON) or naming "the fresh timeline".
Expected<StateComparison> compare_timelines(const std::string& fresh_json,
                                            const std::string& ref_json,
                                            const std::string& ref_name, double tolerance);

}  // namespace xanim::scenes::check
