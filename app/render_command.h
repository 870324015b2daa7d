// SPDX-License-Identifier: MIT
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "scenes/pipeline/job_overrides.h"

namespace xanim::app {

// `xanim render MODEL.x|SCENE.json …`: a model played with its own controller, or a scene file
// (SCENE-AND-TIMELINE.md) whose fields set up the job; flags given on the command line override
// the scene's (scenes/pipeline/job_overrides.h: every flag writes straight into its optional
// field, so a flag that was not given changes nothing). Every frame's EXR carries the
// controller's state as `xanim:timeline` (one frame of the timeline JSON), and a
// `timeline.json` of the rendered frames is written beside them (scenes/pipeline/job_outputs.h).
struct RenderOptions {
  std::string model;           // the .X file or the scene file (.json)
  scenes::JobOverrides flags;  // the flags given
  std::string pixel;           // "X,Y": trace one pixel
  bool quiet = false;
  // A labelled grid PNG of up to 24 frames spread evenly over the range (frame, time, callbacks).
  std::string contact_sheet;
};

void setup_render(CLI::App& app, RenderOptions& options);
// Returns an exit code (app/exit_codes.h).
int run_render(RenderOptions& options);

}  // namespace xanim::app
