// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace xanim::app {

// `xanim merge MODEL.x CLIP.x… [--ticks-per-second FILE=T …] -o OUT.x`: the model and every
// clip's animation sets as one text .X (anim/xfile/animation_files.h, merge_and_save), the
// inverse of `xanim split`. FILE is the model or a clip as given on the command line; T
// (finite, > 0) replaces the ticks per second of every set of that file.
struct MergeOptions {
  std::string model;
  std::vector<std::string> clips;
  std::vector<std::string> ticks;  // FILE=T
  std::string out;
};

void setup_merge(CLI::App& app, MergeOptions& options);
int run_merge(const MergeOptions& options);  // an exit code (app/exit_codes.h)

}  // namespace xanim::app
