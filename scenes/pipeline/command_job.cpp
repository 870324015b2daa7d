// SPDX-License-Identifier: MIT
#include "scenes/pipeline/command_job.h"

#include <algorithm>
#include <deque>
#include <utility>

#include "anim/names.h"
#include "anim/xfile/info.h"
#include "anim/xfile/loader.h"
#include "scenes/file/scene_file.h"
#include "scenes/file/timeline.h"

namespace xanim::scenes::pipeline {
namespace {

namespace fs = std::filesystem;

// The error with another kind, its message and place kept.
Error as_kind(Error error, ErrorKind kind) {
  error.kind = kind;
  return error;
}

// The page's set-up of what `command.job` plays, the path `xanim timeline --json` takes: the
// scene file (as SceneRender has it), or the bare model with its own controller, and --set that
// set alone on track 0 after the set-up (apply_scene, as the render job plays it). Made before
// the render, so that --outputs is checked against it before the first frame; the frame loop
// and range are the job's, set once the render knows them (write_page_of).
Expected<std::unique_ptr<file::PreparedScene>> prepare_page_scene(const CommandJob& command) {
  const CommandRequest& request = command.request;
  const RenderJob& job = command.job;
  file::SceneOverrides overrides;
  overrides.ticks_per_second = request.flags.ticks_per_second;
  overrides.animation_files = request.animation_files;
  overrides.allow_unbound = request.allow_unbound;
  overrides.fps = job.timeline.fps;
  overrides.start_s = job.timeline.start_s;
  overrides.set = job.set;  // as the job plays it (scene_render.h)
  overrides.compress = job.compress;  // the scene's entries with the flags merged in
  auto prepared = command.scene ? file::prepare_scene(command.scene->spec(), overrides)
                                : file::prepare_model(job.model, overrides);
  // Whatever it says: the job's own checks have passed, so it is the model that does not fit.
  if (!prepared) return unexpected(as_kind(std::move(prepared).error(), ErrorKind::input));
  for (const std::string& name : request.page_outputs) {
    const std::deque<file::OutputSrt>& held = prepared->outputs;
    if (std::none_of(held.begin(), held.end(),
                     [&](const file::OutputSrt& output) { return output.name == name; })) {
      std::string names;
      for (const file::OutputSrt& output : held) names += (names.empty() ? "" : ", ") + output.name;
      return unexpected(Error(
          "--outputs " + name + ": " + prepared->model.source_name +
              " has no output of that name (" +
              (names.empty() ? std::string("it has none: no named frame") : "it has: " + names) +
              ")",
          ErrorKind::usage));
    }
  }
  return std::make_unique<file::PreparedScene>(std::move(*prepared));
}

// What the range editor (`--split`) knows of the set the page plays on track 0: refused, with
// what to do, where `xanim split` could not cut what the page shows.
Expected<page::SplitEditor> split_editor_for(const CommandJob& command) {
  const CommandRequest& request = command.request;
  const file::PreparedScene& prepared = *command.page_scene;
  const anim::xfile::Model& model = prepared.model;
  auto refuse = [](const std::string& why) {
    return unexpected(Error("--split: " + why, ErrorKind::usage));
  };
  if (command.scene) {
    return refuse("the range editor cuts a model's set: give the model (.x), not a scene file");
  }
  const std::vector<std::shared_ptr<anim::KeyframedAnimationSet>>& sets = model.animation_sets;
  if (sets.empty() || !model.controller) return refuse(request.input + " has no animation set");
  if (sets.size() > 1 && !command.job.set) {
    return refuse(request.input + " has " + std::to_string(sets.size()) + " animation sets (" +
                  anim::set_name_list(sets) + "): choose the one to split with --set");
  }
  const std::shared_ptr<anim::AnimationSet> playing = model.controller->track_animation_set(0);
  std::size_t index = sets.size();
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (sets[i] == playing) index = i;
  }
  if (index == sets.size()) return refuse("track 0 plays no set of " + request.input);
  const anim::KeyframedAnimationSet& set = *sets[index];
  const std::string name(set.name());
  if (index < model.animation_set_sources.size() &&
      !model.animation_set_sources[index].file.empty()) {
    return refuse("set '" + name + "' comes from the animation file " +
                  model.animation_set_sources[index].file +
                  ", not from the model: make the page of that file's set to split it");
  }
  if (name.empty() && sets.size() > 1) {
    return refuse("split names the set to cut with --set, and this one has no name");
  }
  page::SplitEditor editor;
  editor.model = request.input;
  editor.set = name;
  editor.set_flag = sets.size() > 1;
  editor.ticks_per_second = set.ticks_per_second();
  editor.ticks_per_second_flag = request.flags.ticks_per_second;
  for (const fs::path& dir : request.texture_paths) editor.texture_paths.push_back(dir.string());
  editor.period_ticks = set.period_ticks();
  std::vector<double> keys;
  for (std::size_t a = 0; a < set.animation_count(); ++a) {
    for (const anim::VectorKey& k : set.scale_keys(a)) keys.push_back(k.time_ticks);
    for (const anim::QuaternionKey& k : set.rotation_keys(a)) keys.push_back(k.time_ticks);
    for (const anim::VectorKey& k : set.translation_keys(a)) keys.push_back(k.time_ticks);
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  editor.key_ticks = std::move(keys);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (i != index) editor.kept_names.emplace_back(sets[i]->name());
  }
  fs::path out(request.input);
  const std::string stem = out.stem().string();
  editor.out = out.replace_filename(stem + "_split.x").string();
  return editor;
}

// The behaviour page of a finished render, recorded on the page's own set-up (still fresh).
Expected<page::PageSummary> write_page_of(CommandJob& command, const JobSummary& summary,
                                          const playback::OutputPattern& pattern) {
  const CommandRequest& request = command.request;
  const RenderJob& job = command.job;
  file::PreparedScene& prepared = *command.page_scene;
  prepared.loop = job.timeline;
  prepared.first_frame = summary.plan.frames.first;
  prepared.last_frame = summary.plan.frames.last;
  auto timeline = file::record_timeline(prepared, !request.page_outputs.empty());
  if (!timeline) {
    return unexpected(as_kind(std::move(timeline).error().with_context("page"), ErrorKind::input));
  }
  // The model's tables: the file as loaded, with the same animation files, rates and texture
  // folders as the render's (so its loader warnings are the render's, and `xanim info`'s).
  file::SceneOverrides clips;
  clips.ticks_per_second = request.flags.ticks_per_second;
  clips.animation_files = request.animation_files;
  clips.allow_unbound = request.allow_unbound;
  anim::xfile::LoadOptions load = file::scene_load_options(prepared.spec, clips);
  load.texture_paths.assign(job.texture_paths.begin(), job.texture_paths.end());
  auto file_model = anim::xfile::load_file(prepared.spec.model, load);
  if (file_model) {
    if (auto added = anim::xfile::add_animation_files(
            *file_model, file::scene_animation_files(prepared.spec, clips), load);
        !added) {
      file_model = unexpected(std::move(added).error());
    }
  }
  if (!file_model) {
    return unexpected(
        as_kind(std::move(file_model).error().with_context("page"), ErrorKind::input));
  }
  const anim::xfile::InfoReport info = anim::xfile::make_info(*file_model);
  page::PageInput input = page::page_input_for(prepared, *timeline, &info);
  for (long k = summary.plan.frames.first; k <= summary.plan.frames.last; ++k) {
    const fs::path png = pattern.png_path(k);
    if (fs::is_regular_file(png)) input.images.push_back({k, png});
  }
  // The page shows one movie: the MP4 when there is one (it is the smaller and sharper).
  for (const std::string& movie : job.output.previews) {
    if (!fs::is_regular_file(movie)) continue;
    if (!input.movie || fs::path(movie).extension() == ".mp4") input.movie = movie;
  }
  input.outputs = request.page_outputs;
  input.split = command.split_editor;
  auto written = page::write_page(input, request.page);
  if (!written) {
    // The page writer names the file or folder it could not write, as the error's place.
    Error e = std::move(written).error();
    e = e.where.empty() ? std::move(e).with_context("page: " + request.page)
                        : std::move(e).with_context("page");
    return unexpected(as_kind(std::move(e), ErrorKind::output));
  }
  return written;
}

}  // namespace

Expected<CommandJob> resolve_command_job(CommandRequest request) {
  CommandJob out;
  out.request = std::move(request);
  const CommandRequest& r = out.request;
  RenderJob& job = out.job;
  bool out_given = r.flags.out.has_value();
  if (file::is_scene_file_name(r.input)) {
    auto spec = file::load_scene_file(r.input);
    if (!spec) return unexpected(as_kind(std::move(spec).error(), ErrorKind::input));
    // The flags meet the scene there (scene_render.h: a flag wins, or is refused naming the
    // scene's field).
    auto created =
        SceneRender::create(std::move(*spec), r.flags, r.animation_files, r.allow_unbound);
    if (!created) return unexpected(std::move(created).error());
    out.scene = std::move(*created);
    job = out.scene->job();
    out_given = out_given || out.scene->from_scene().out.has_value();
  } else {
    job.model = r.input;
    job.animation_files = r.animation_files;
    if (auto applied = apply_flags(r.flags, job); !applied) {
      return unexpected(std::move(applied).error());
    }
  }
  job.texture_paths.insert(job.texture_paths.end(), r.texture_paths.begin(), r.texture_paths.end());
  if (!out_given) {
    // Neither the scene nor a flag names the output: out/<name>.####.exr.
    const std::string name = default_output_name(r.input) + ".####.exr";
    job.output.pattern =
        r.frames_in_page ? (fs::path(r.page) / "frames" / name).string() : "out/" + name;
  }
  if (!r.page.empty()) {
    if (r.trace_pixel) {
      return unexpected(
          Error("--pixel writes nothing, so it cannot make a page", ErrorKind::usage));
    }
    job.output.png = true;
  }
  if (!out.scene) {
    out.model_hook =
        std::make_unique<TimelineHook>(nullptr, job.timeline.fps, job.timeline.start_s);
    job.hook = out.model_hook.get();
  }
  out.hook = out.scene ? &out.scene->timeline_hook() : out.model_hook.get();
  if (r.assemble_only) {
    // Only whole frames of this job are assembled (the rule of --skip-existing).
    job.output.existing_only = true;
    job.output.existing_must_match = true;
  }
  // Written after the frames by finish_command_job, checked by the job before the first frame.
  job.output.contact_sheet = r.contact_sheet;
  job.output.page_dir = r.page;
  if (auto valid = validate(job); !valid) {
    return unexpected(as_kind(std::move(valid).error(), ErrorKind::usage));
  }
  if (!r.page.empty()) {
    auto page_scene = prepare_page_scene(out);
    if (!page_scene) return unexpected(std::move(page_scene).error());
    out.page_scene = std::move(*page_scene);
    if (r.split) {
      auto editor = split_editor_for(out);
      if (!editor) return unexpected(std::move(editor).error());
      out.split_editor = std::move(*editor);
    }
  } else if (r.split) {
    return unexpected(Error("--split needs a page (-o DIR)", ErrorKind::usage));
  }
  return out;
}

Expected<JobPlan> plan_frame_range(const RenderJob& job) {
  if (!job.frame_list.empty()) {
    return unexpected(Error("chunks cover a range of frames: give --frames A-B, not a frame list",
                            ErrorKind::usage));
  }
  return plan_job(job);
}

Expected<CommandFiles> finish_command_job(CommandJob& command, const JobSummary& summary,
                                          bool timeline_file) {
  const CommandRequest& request = command.request;
  CommandFiles files;
  // validate() has parsed the pattern already.
  const playback::OutputPattern pattern =
      *playback::OutputPattern::parse(command.job.output.pattern);
  const file::Timeline& timeline = command.hook->timeline();
  if (timeline_file) {
    auto written = write_timeline_file(pattern, timeline);
    if (!written) return unexpected(std::move(written).error());
    files.timeline = *written;
  }
  if (!request.contact_sheet.empty()) {
    if (auto written =
            write_job_contact_sheet(request.contact_sheet, pattern, timeline, request.sheet);
        !written) {
      return unexpected(
          as_kind(std::move(written).error().with_context("contact sheet"), ErrorKind::output));
    }
    files.contact_sheet = request.contact_sheet;
  }
  if (command.page_scene) {
    auto page = write_page_of(command, summary, pattern);
    if (!page) return unexpected(std::move(page).error());
    files.page = std::move(*page);
  }
  return files;
}

}  // namespace xanim::scenes::pipeline
