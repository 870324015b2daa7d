// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace xanim::app {

// `xanim info FILE [--json]`: what an .X file holds (anim/xfile/info.h). Text by default; with
// --json the stable schema of anim/xfile/INFO-JSON.md.
struct InfoOptions {
  std::string file;
  bool json = false;
  std::optional<double> ticks_per_second;
};

void setup_info(CLI::App& app, InfoOptions& options);
int run_info(const InfoOptions& options);  // an exit code (app/exit_codes.h)

}  // namespace xanim::app
