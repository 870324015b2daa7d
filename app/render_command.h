// SPDX-License-Identifier: MIT
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scenes/pipeline/job_outputs.h"
#include "scenes/pipeline/job_overrides.h"
#include "scenes/pipeline/scene_render.h"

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
  std::vector<std::string> texture_paths;  // --texture-path, in order (existing folders)
  // --anim: animation files added after the model's (a scene file's after its own).
  std::vector<std::string> anim_files;
  bool allow_unbound = false;  // --allow-unbound (the scene file's animation files too)
  // A labelled grid PNG of frames spread evenly over the range (frame, time, callbacks).
  std::string contact_sheet;
  scenes::JobSheetOptions sheet;  // --tiles, --tile-size
  // The behaviour page (scenes/page/page_writer.h): a folder with index.html documenting the
  // rendered frames; "" = none. PNGs are written beside the EXRs (--png is implied); the frame
  // states are those of `xanim timeline --json` for the rendered range.
  std::string page;
  std::vector<std::string> page_outputs;  // outputs whose S, R, T the page plots
  bool frames_in_page = false;  // `xanim page`: the default output pattern is DIR/frames/…
  std::string verb = "render";  // names the command in messages
  // `xanim assemble`: every frame must exist; nothing is rendered (RenderJob's existing_only).
  bool assemble_only = false;
};

// The job a RenderOptions describes, and what keeps its scene set-up and timeline alive.
struct CommandJob {
  scenes::RenderJob job;
  std::unique_ptr<scenes::SceneRender> scene;        // a scene file's set-up, or null
  std::unique_ptr<scenes::TimelineHook> model_hook;  // a bare model's timeline, or null
  const scenes::TimelineHook* hook = nullptr;        // whichever of the two records
  // With a page: the page's own set-up of what the job plays (the scene file's, or the bare
  // model's controller, with --set that set alone on track 0), made before anything renders so
  // that --outputs and --set are checked first; the page's states are recorded on it afterwards.
  std::unique_ptr<scenes::PreparedScene> page_scene;
};

// Every render flag (model, frames, camera, lighting, outputs, ...) on `sub`.
void add_render_flags(CLI::App* sub, RenderOptions& options);
// Builds and validates the job of `options` (loading a scene file; the model only for a page,
// whose --set and --outputs are checked here, before any frame renders). Returns kExitOk, or an
// exit code after printing the error.
int make_job(RenderOptions& options, CommandJob& out);

// `xanim render …`.
void setup_render(CLI::App& app, RenderOptions& options);
// `xanim page MODEL|SCENE -o DIR [render flags]`: `render --page DIR` whose frames go to
// DIR/frames/ unless --out says otherwise.
void setup_page(CLI::App& app, RenderOptions& options);
// Returns an exit code (app/exit_codes.h).
int run_render(RenderOptions& options);

}  // namespace xanim::app
