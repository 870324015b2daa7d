// SPDX-License-Identifier: MIT
//
// The behaviour page's range editor (issue 27, Lab 10.2 as people use it; `xanim page MODEL.x
// --split`): mark clip ranges on the frames, watch each loop, and get the `xanim split` command
// and the ranges.json that `xanim split --ranges` takes (scenes/file/SPLIT-JSON.md). The editor
// itself is assets/split.js (and split.css); this is what it needs to know of the set, written
// into data.js as "split" (null on a page without the editor).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace xanim::scenes::page {

struct SplitEditor {
  std::string model;      // the model as the command's MODEL (the page's command line, as typed)
  std::string set;        // the set played on track 0, the one split cuts ("" for an unnamed set)
  bool set_flag = false;  // the model has several sets: the command names this one with --set
  double ticks_per_second = 0;  // the set's, as played (> 0)
  // The page's --ticks-per-second, which the command repeats (split loads the file likewise).
  std::optional<double> ticks_per_second_flag;
  std::vector<std::string> texture_paths;  // the page's --texture-path folders, repeated too
  double period_ticks = 0;                 // the set's period
  // Every key time of the set (scale, rotation and translation keys of every animation), in
  // ticks, sorted and unique: what "snap to keys" snaps to.
  std::vector<double> key_ticks;
  // The sets the written file keeps besides the new ones (the model's others); the source joins
  // them when the editor's "keep the source set" (--keep-source) is on.
  std::vector<std::string> kept_names;
  std::string out;  // the command's default -o: MODEL's name with "_split" before ".x"
};

// The JSON object data.js holds as "split" (valid UTF-8 strings; page_data_js makes it
// script-safe with the rest).
std::string split_editor_json(const SplitEditor& editor);

}  // namespace xanim::scenes::page
