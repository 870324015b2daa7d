// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

namespace xanim::app {

// `xanim demo`: plays a built-in animation set through the controller and prints a
// frame-by-frame table (no model file needed).
struct DemoOptions {
  double fps = 4.0;
  double duration_s = 12.0;
};

void setup_demo(CLI::App& app, DemoOptions& options);
int run_demo(const DemoOptions& options);

}  // namespace xanim::app
