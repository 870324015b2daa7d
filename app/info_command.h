// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace xanim::app {

// `xanim info FILE [--anim CLIP.x]… [--json]`: what an .X file holds (anim/xfile/info.h), with
// the sets of the animation files added after its own. Text by default; with --json the stable
// schema of anim/xfile/INFO-JSON.md.
struct InfoOptions {
  std::string file;
  bool json = false;
  std::optional<double> ticks_per_second;
  std::vector<std::string> anim_files;     // --anim, in order
  bool allow_unbound = false;              // --allow-unbound
  std::vector<std::string> texture_paths;  // --texture-path, in order
};

void setup_info(CLI::App& app, InfoOptions& options);
int run_info(const InfoOptions& options);  // an exit code (app/exit_codes.h)

}  // namespace xanim::app
