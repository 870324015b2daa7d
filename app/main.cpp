// SPDX-License-Identifier: MIT
// xanim: the command-line tool. Each subcommand has an options struct, a CLI11 setup function
// and a run function; main only dispatches and is the one place that exits.
#include "app/demo_command.h"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"xanim: render and document D3DX9-style animation sequences"};
  app.require_subcommand(1);
  xanim::app::DemoOptions demo;
  xanim::app::setup_demo(app, demo);
  CLI11_PARSE(app, argc, argv);
  if (app.got_subcommand("demo")) return xanim::app::run_demo(demo);
  return 2;
}
