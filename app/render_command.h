// SPDX-License-Identifier: MIT
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "scenes/render_job.h"

namespace xanim::app {

// `xanim render MODEL.x ...`: renders a frame range of a model's animation to an EXR sequence
// (scenes/render_job.h does the work). Vector-valued flags are kept as text until run time;
// their validators have checked them by then.
struct RenderOptions {
  scenes::RenderJob job;
  std::string model;
  std::string frames, framing, size = "640x360";
  std::string camera_from, camera_to, up;
  std::string ground = "none";
  std::string key_dir, key_radiance, fill_radiance, sky, background;
  std::string pixel;
  bool quiet = false;
};

void setup_render(CLI::App& app, RenderOptions& options);
// Returns an ExitCode (app/exit_codes.h).
int run_render(RenderOptions& options);

}  // namespace xanim::app
