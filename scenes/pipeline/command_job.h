// SPDX-License-Identifier: MIT
//
// What a verb that renders asks for, turned into a render job, and what such a verb writes once
// the frames are done: the policy of `xanim render`, `page`, `check`, `chunks`, `farm slurm` and
// `assemble` that does not depend on how the command line was parsed.
//
//   resolve_command_job   the input (a scene file by its ".json", else a model) and the flags
//                         (scene_render.h's rule), the default output name, the page and
//                         --pixel rules, the job's values and output folders checked, and the
//                         page's own set-up of what the job plays (--set and --outputs checked)
//                         — all before the first frame renders
//   run_render_job        (render_job.h) the frames
//   finish_command_job    timeline.json beside the frames, the contact sheet, the behaviour page
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "anim/xfile/animation_files.h"
#include "base/expected.h"
#include "scenes/file/scene_setup.h"
#include "scenes/page/page_writer.h"
#include "scenes/pipeline/job_outputs.h"
#include "scenes/pipeline/job_overrides.h"
#include "scenes/pipeline/render_job.h"
#include "scenes/pipeline/scene_render.h"

namespace xanim::scenes::pipeline {

// A verb's request, as the command line gave it (every field optional but `input`).
struct CommandRequest {
  std::string input;   // the .X model, or a scene file (a name ending in ".json")
  JobOverrides flags;  // the render flags given (job_overrides.h)
  // --texture-path: folders searched after the model's own, in order (after a scene file's).
  std::vector<std::filesystem::path> texture_paths;
  // --anim: added after the model's animation files (after a scene file's own).
  std::vector<anim::xfile::AnimationFile> animation_files;
  bool allow_unbound = false;  // --allow-unbound, for the scene file's animation files too
  bool trace_pixel = false;    // --pixel: the job traces one pixel and writes nothing
  std::string contact_sheet;   // a PNG of frames over the range, written after them; "" none
  JobSheetOptions sheet;       // --tiles, --tile-size
  // The behaviour page's folder ("" none): PNGs are written beside the EXRs; --outputs names
  // the outputs whose S, R, T it plots (each must be one of the model's).
  std::string page;
  std::vector<std::string> page_outputs;
  // `xanim page`: without a pattern from a flag or the scene, the frames go to PAGE/frames/
  // rather than out/.
  bool frames_in_page = false;
  // `xanim page MODEL.x --split`: the page gets the range editor (scenes/page/split_editor.h)
  // for the set it plays on track 0. Needs a page and a model (not a scene file) whose played
  // set is the model's own and can be named to split (--set when the model has several).
  bool split = false;
  // `xanim assemble`: render nothing; every frame must exist whole and be this job's
  // (OutputOptions::existing_only and existing_must_match).
  bool assemble_only = false;
};

// The job a request describes, and what keeps its scene set-up and timeline alive. Movable; the
// pointers point into what it owns.
struct CommandJob {
  CommandRequest request;
  RenderJob job;
  std::unique_ptr<SceneRender> scene;        // a scene file's set-up, or null
  std::unique_ptr<TimelineHook> model_hook;  // a bare model's timeline, or null
  const TimelineHook* hook = nullptr;        // whichever of the two records
  // With a page: the page's own set-up of what the job plays (the scene file's, or the bare
  // model's controller, with --set that set alone on track 0), made before anything renders so
  // that --outputs and --set are checked first; the page's states are recorded on it afterwards.
  std::unique_ptr<file::PreparedScene> page_scene;
  // With `request.split`: what the page's range editor knows of the set (checked with the rest).
  std::optional<page::SplitEditor> split_editor;
};

// The job of `request`: a scene file is loaded and meets the flags (SceneRender::create: a flag
// wins, or is refused naming the scene's field); a model takes them as they are. Without an
// output pattern from a flag or the scene, the frames go to out/<name>.####.exr
// (default_output_name), or PAGE/frames/<name>.####.exr for `frames_in_page`. A page implies
// PNGs and cannot be made with `trace_pixel`. The job's values are validated (a usage error),
// and with a page its set-up is prepared (the model loaded; an unknown --set is an input error,
// an --outputs name the model lacks a usage error listing those it has; --split's conditions
// usage errors saying what to do). Errors carry their
// kind (base/expected.h) and, from a scene file, its place.
Expected<CommandJob> resolve_command_job(CommandRequest request);

// What `chunks` and `farm slurm` split: the job's frames (its --frames, else the shot) resolved
// by loading the model (plan_job). A frame list is a usage error: chunks cover a range.
Expected<JobPlan> plan_frame_range(const RenderJob& job);

// What the command wrote after its frames (each "" when not asked for).
struct CommandFiles {
  std::filesystem::path timeline;   // timeline.json beside the frames
  std::string contact_sheet;        // the request's
  std::optional<page::PageSummary> page;  // the behaviour page
};

// After run_render_job succeeded with `summary`: timeline.json of the rendered frames beside
// them (when `timeline_file`), the request's contact sheet and its behaviour page (the frame
// states recorded on command.page_scene with the job's frame loop and range, so the page shows
// exactly what `xanim timeline --json` prints for those frames; the model's tables from the file
// loaded as the render loaded it; the frames' PNGs; the MP4 preview if there is one, else the
// GIF). Output errors for files that cannot be written ("contact sheet: …", "page: …", with
// the file or folder as their place), input errors for a page whose model can no longer be read
// ("page: …").
Expected<CommandFiles> finish_command_job(CommandJob& command, const JobSummary& summary,
                                          bool timeline_file = true);

}  // namespace xanim::scenes::pipeline
