// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace xanim::app {

// `xanim compress MODEL.x -o OUT.x (--lossiness L | --error E) [--set S]… [--texture-path DIR]…`:
// the model saved as a text .X whose animation sets (every set, or the --set ones) keep only the
// keys a world-space error bound needs (anim/xfile/reduce_keys.h, anim/key_reduction.h): the
// bound of `ID3DXKeyframedAnimationSet::Compress` at lossiness L (anim/compressed_set.h's
// mapping), or E model units. Everything else is written as merge and split write it (objects
// carried over, texture paths rewritten for OUT's folder, a warning for what OUT lacks). Prints
// the keys, key bytes and file bytes before and after and the largest world error per set.
struct CompressOptions {
  std::string file;
  std::string out;
  std::optional<double> lossiness;
  std::optional<double> error;
  std::vector<std::string> sets;
  std::optional<double> ticks_per_second;
  std::vector<std::string> texture_paths;  // --texture-path, in order
};

void setup_compress(CLI::App& app, CompressOptions& options);
int run_compress(const CompressOptions& options);  // an exit code (app/exit_codes.h)

}  // namespace xanim::app
