// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace xanim::app {

// `xanim merge MODEL.x CLIP.x[@TPS]… [--ticks-per-second FILE=T …] [--allow-unbound]
// [--texture-path DIR]… -o OUT.x`: the model and every clip's animation sets as one text .X
// (anim/xfile/animation_files.h, merge_and_save), the inverse of `xanim split`. FILE is the model
// or a clip as given on the command line; T (finite, > 0) replaces the ticks per second of every
// set of that file. Texture paths are rewritten for OUT's folder; what OUT cannot carry is a
// warning.
struct MergeOptions {
  std::string model;
  std::vector<std::string> clips;  // CLIP[@TPS] (anim::xfile::parse_animation_file_argument)
  std::vector<std::string> ticks;  // FILE=T
  std::string out;
  bool allow_unbound = false;              // --allow-unbound
  std::vector<std::string> texture_paths;  // --texture-path, in order
};

void setup_merge(CLI::App& app, MergeOptions& options);
int run_merge(const MergeOptions& options);  // an exit code (app/exit_codes.h)

}  // namespace xanim::app
