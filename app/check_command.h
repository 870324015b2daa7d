// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/render_command.h"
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
// written only with --update.
struct CheckOptions {
  RenderOptions render;              // the model and the render flags
  std::string refs;                  // the references' folder
  std::string images;                // take the frames from here instead of rendering them
  bool update = false;               // write the fresh frames and timeline into `refs`
  std::string report_dir = "check";  // report.html, png/, and the rendered frames' frames/
  std::string junit;                 // JUnit XML path, "" = none
  std::vector<std::string> channels{"R", "G", "B", "A"};
  render::CompareThresholds thresholds;
  double state_tolerance = check::kDefaultStateTolerance;
};

void setup_check(CLI::App& app, CheckOptions& options);
int run_check(CheckOptions& options);

}  // namespace xanim::app
