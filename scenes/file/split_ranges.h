// SPDX-License-Identifier: MIT
//
// ranges.json (schema `xanim-split/1`, SPLIT-JSON.md beside this file): the clip ranges the
// behaviour page's range editor downloads, which `xanim split MODEL --ranges ranges.json` cuts.
// Read with the scene files' JSON reader (json.h), so every error names ranges.json's line and
// column; the rules of the ranges themselves are anim/xfile/split.h's check_split_ranges, the
// one validator the page's JS mirrors.
#pragma once

#include "anim/keyframed_set.h"
#include "anim/xfile/split.h"
#include "base/expected.h"
#include "scenes/file/json.h"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace xanim::scenes::file {

// One range as the file gives it: ticks are the truth (whole numbers, what an .X file stores);
// the seconds must be the same times (ticks / ticks_per_second, to 1e-9 s).
struct SplitRangeEntry {
  anim::xfile::SplitTicks ticks;
  SourcePos name_pos, start_pos, end_pos;
};

struct SplitRangesFile {
  std::string file;  // as named to read_split_ranges / parse_split_ranges
  std::string set;   // the source set's name ("" for a set without one)
  SourcePos set_pos;
  double ticks_per_second = 0;  // > 0
  SourcePos ticks_per_second_pos;
  std::optional<double> period_ticks;  // the source set's period when the file states it
  SourcePos period_ticks_pos;
  std::vector<SplitRangeEntry> ranges;  // in file order (the sets' order in the written file)
  SourcePos ranges_pos;
};

// The schema and the types (schema "xanim-split/1"; required set, ticks_per_second, ranges with
// name, start_ticks, end_ticks, start_s, end_s; optional model, fps, period_ticks, first_frame,
// last_frame; no other field), ticks whole, seconds agreeing with them. Errors name `name`, the
// line, the column and the field ("ranges[1].end_s: …").
Expected<SplitRangesFile> parse_split_ranges(std::string_view text, std::string_view name);
// parse_split_ranges of the file's bytes (a missing or unreadable file is an error naming it).
Expected<SplitRangesFile> read_split_ranges(const std::filesystem::path& file);

// The ranges against the set they are cut from (`set`, named `set_label` in messages, e.g.
// "boxes.x's set 'Loop'"): the same name, ticks per second and (when stated) period; then
// check_split_ranges with `kept_names` (the sets the written file keeps). Every problem is an
// error line "FILE:LINE:COLUMN: message" at the value it is about (the first one's place is
// the Error's, the others follow it in the message, one per line). On success, the ranges as
// split takes them: seconds = ticks / ticks per second, which split rounds back to exactly the
// ticks.
Expected<std::vector<anim::xfile::SplitRange>> ranges_for_set(
    const SplitRangesFile& file, const anim::KeyframedAnimationSet& set, std::string_view set_label,
    const std::vector<std::string>& kept_names);

}  // namespace xanim::scenes::file
