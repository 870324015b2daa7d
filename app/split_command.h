// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace xanim::app {

// `xanim split FILE --range NAME=START:END [--range ...] [--set SOURCE] -o OUT.x`: splits one
// animation set into named sets by time range (seconds of the source set's local time) and saves
// the model as a text .X (anim/xfile/split.h), texture paths rewritten for OUT's folder; what
// OUT cannot carry is a warning. `--ranges ranges.json` instead: the ranges the behaviour page's
// range editor downloads (scenes/file/SPLIT-JSON.md), whose "set" picks the set when --set is
// not given. Either way the ranges pass check_split_ranges first.
struct SplitOptions {
  std::string file;
  std::vector<std::string> ranges;
  std::string ranges_file;  // --ranges
  std::optional<std::string> set;
  std::string out;
  bool keep_source = false;
  std::optional<double> ticks_per_second;
  std::vector<std::string> texture_paths;  // --texture-path, in order
};

void setup_split(CLI::App& app, SplitOptions& options);
int run_split(const SplitOptions& options);  // an exit code (app/exit_codes.h)

}  // namespace xanim::app
