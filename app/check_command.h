// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/render_flags.h"
#include "render/image_compare.h"
#include "scenes/check/state_compare.h"

namespace xanim::app {

// `xanim check SCENE|MODEL --refs DIR [render flags] [--images DIR] [--update] …`: renders the
// frames (or takes them from --images), compares each with the reference of the same file name
// in DIR (OIIO compare semantics and idiff's thresholds, render/image_compare.h) and the
// controller state with DIR/timeline.json, and writes an HTML report (and JUnit XML). Exit 0 when
// every frame passes (warnings allowed), 1 when one differs (image or state), 3 when some frame
// could not be compared (a missing, extra or unreadable file, a size or channel mismatch) and
// none differed, 2 for a bad command line, 4 when the report cannot be written. References are
// written only with --update, with the settings they were made with (DIR/check.json,
// scenes/check/CHECK-JSON.md): a check takes the flags it does not give from there, and a flag
// that contradicts one is a usage error.
struct CheckOptions {
  RenderOptions render;              // the model and the render flags
  std::string refs;                  // the references' folder
  std::string images;                // take the frames from here instead of rendering them
  bool update = false;               // write the fresh frames and timeline into `refs`
  std::string report_dir = "check";  // report.html, png/, and the rendered frames' frames/
  std::string junit;                 // JUnit XML path, "" = none
  std::vector<std::string> channels{"R", "G", "B", "A"};
  render::CompareThresholds thresholds;
  double state_tolerance = scenes::check::kDefaultStateTolerance;
  // The parsed subcommand: which flags were given and as what text (check.json keeps them so,
  // and the printed update command repeats them); check.json's flags are applied through it.
  CLI::App* command = nullptr;
  std::vector<const CLI::Option*> comparison;  // the comparison flags, recorded even when unset
};

void setup_check(CLI::App& app, CheckOptions& options);
int run_check(CheckOptions& options);

}  // namespace xanim::app
