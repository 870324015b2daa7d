// SPDX-License-Identifier: MIT
// The render flags: what `render`, `page`, `check`, `chunks` and `farm slurm` take to describe a
// job (the model or scene file, frames, camera, lighting, outputs, ...), and the options struct
// they fill. Each flag writes straight into its optional field of scenes::pipeline::JobOverrides
// (scenes/pipeline/job_overrides.h), so a flag that was not given changes nothing; the verb turns
// the options into a scenes::pipeline::CommandRequest (scenes/pipeline/command_job.h) and the
// library does the rest.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scenes/pipeline/command_job.h"
#include "scenes/pipeline/job_outputs.h"
#include "scenes/pipeline/job_overrides.h"

namespace xanim::app {

// `xanim render MODEL.x|SCENE.json …`: a model played with its own controller, or a scene file
// (SCENE-AND-TIMELINE.md) whose fields set up the job; flags given on the command line override
// the scene's (scenes/pipeline/scene_render.h). Every frame's EXR carries the controller's state
// as `xanim:timeline` (one frame of the timeline JSON), and a `timeline.json` of the rendered
// frames is written beside them (scenes/pipeline/job_outputs.h).
struct RenderOptions {
  std::string model;           // the .X file or the scene file (.json)
  scenes::pipeline::JobOverrides flags;  // the flags given
  std::string pixel;           // "X,Y": trace one pixel
  bool quiet = false;
  std::vector<std::string> texture_paths;  // --texture-path, in order (existing folders)
  // --anim: animation files added after the model's (a scene file's after its own).
  std::vector<std::string> anim_files;
  bool allow_unbound = false;  // --allow-unbound (the scene file's animation files too)
  // A labelled grid PNG of frames spread evenly over the range (frame, time, callbacks).
  std::string contact_sheet;
  scenes::pipeline::JobSheetOptions sheet;  // --tiles, --tile-size
  // The behaviour page (scenes/page/page_writer.h): a folder with index.html documenting the
  // rendered frames; "" = none. PNGs are written beside the EXRs (--png is implied); the frame
  // states are those of `xanim timeline --json` for the rendered range.
  std::string page;
  std::vector<std::string> page_outputs;  // outputs whose S, R, T the page plots
  bool frames_in_page = false;  // `xanim page`: the default output pattern is DIR/frames/…
  bool split = false;           // `xanim page --split`: the range editor (CommandRequest::split)
  std::string verb = "render";  // names the command in messages
  // `xanim assemble`: every frame must exist; nothing is rendered (RenderJob's existing_only).
  bool assemble_only = false;
};

// Every render flag (model, frames, camera, lighting, outputs, ...) on `sub`. Not --page and
// --outputs, which only `render` and `page` take.
void add_render_flags(CLI::App* sub, RenderOptions& options);

// What `options` ask the library for (the --anim names as animation files, --pixel as a trace).
scenes::pipeline::CommandRequest command_request(const RenderOptions& options);

}  // namespace xanim::app
