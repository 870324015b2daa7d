// SPDX-License-Identifier: MIT
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "scenes/pipeline/render_job.h"

namespace xanim::app {

// `xanim render MODEL.x ...`: renders a frame range of a model's animation to an EXR sequence
// (scenes/render_job.h does the work). Vector-valued flags are kept as text until run time;
// their validators have checked them by then.
// `xanim render MODEL.x|SCENE.json …`: a model played with its own controller, or a scene file
// (SCENE-AND-TIMELINE.md) whose fields set up the job; flags given on the command line override
// the scene's. Every frame's EXR carries the controller's state as `xanim:timeline` (one frame
// of the timeline JSON), and a `timeline.json` of the rendered frames is written beside them.
struct RenderOptions {
  scenes::RenderJob job;
  std::string model;            // the .X file or the scene file (.json)
  CLI::App* command = nullptr;  // set by setup_render: which flags were given
  std::string frames, framing, size = "640x360";
  std::string camera_from, camera_to, up;
  std::string ground = "none";
  std::string key_dir, key_radiance, fill_radiance, sky, background;
  std::string pixel;
  bool quiet = false;
  // A labelled grid PNG of up to 24 frames spread evenly over the range (frame, time, callbacks).
  std::string contact_sheet;
};

void setup_render(CLI::App& app, RenderOptions& options);
// Returns an exit code (app/exit_codes.h).
int run_render(RenderOptions& options);

}  // namespace xanim::app
