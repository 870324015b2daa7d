// SPDX-License-Identifier: MIT
#include "scenes/pipeline/scene_render.h"

#include "scenes/pipeline/job_overrides.h"

namespace xanim::scenes::pipeline {

TimelineHook::TimelineHook(const file::SceneBindings* bindings, double fps, double start_s)
    : bindings_(bindings) {
  timeline_.fps = fps;
  timeline_.start_s = start_s;
}

anim::CallbackHandler* TimelineHook::callbacks_for(long /*frame*/) {
  collector_.emplace(bindings_ != nullptr ? *bindings_ : empty_);
  return &*collector_;
}

void TimelineHook::after_advance(long frame, double time_s, const anim::xfile::Model& model,
                                 render::Metadata& metadata) {
  file::FrameRecord r;
  if (model.controller) {
    r = file::capture_frame(*model.controller, bindings_ != nullptr ? *bindings_ : empty_, frame,
                            time_s,
                            collector_ ? collector_->take() : std::vector<file::CallbackRecord>{},
                            /*with_outputs=*/false);
  } else {
    r.frame = frame;
    r.time_s = time_s;
  }
  collector_.reset();
  metadata.emplace_back("xanim:timeline", file::frame_json(r, false));
  timeline_.frames.push_back(std::move(r));
}

namespace {

Error usage_error(std::string message) {
  return Error(std::move(message), ErrorKind::usage);
}

}  // namespace

xanim::Expected<void> apply_flags(const JobOverrides& flags, RenderJob& job,
                                  const file::SceneSpec* scene) {
  if (scene != nullptr) {
    file::SceneOverrides controller;
    controller.set = flags.set;
    if (auto checked = file::check_scene_overrides(*scene, controller); !checked) return checked;
    // The scene's explicit camera: the automatic camera's flags would be ignored by it.
    if (scene->camera.from && !flags.camera_from) {
      const std::pair<const std::optional<float>*, const char*> automatic[] = {
          {&flags.turntable_deg, "--turntable"},
          {&flags.azimuth_deg, "--azimuth"},
          {&flags.elevation_deg, "--elevation"},
          {&flags.margin, "--margin"}};
      for (const auto& [value, name] : automatic) {
        if (!value->has_value()) continue;
        const file::SourcePos pos = scene->pos_of("camera.from").value_or(file::SourcePos{});
        Error e = file::scene_error(
            *scene, pos, "camera.from",
            std::string(name) +
                " applies to the automatic camera, but the scene sets an explicit one; drop " +
                name + " or remove the scene's camera.from and camera.to");
        e.kind = ErrorKind::usage;
        return unexpected(std::move(e));
      }
    }
  }
  // A camera position from the command line replaces whatever camera the scene chose: the
  // automatic camera's settings would only contradict it.
  if (flags.camera_from) {
    job.camera.turntable_deg.reset();
    job.camera.elevation_deg.reset();
    job.camera.azimuth_deg = CameraOptions{}.azimuth_deg;
  }
  apply(flags, job);
  if (!job.camera.from) {
    for (const auto& [given, name] : {std::pair{flags.camera_to.has_value(), "--camera-to"},
                                      std::pair{flags.up.has_value(), "--up"}}) {
      if (given) {
        return unexpected(usage_error(std::string(name) +
                                      " applies to an explicit camera: give --camera-from (or a "
                                      "scene file's camera.from)"));
      }
    }
  }
  return ok();
}

std::string default_output_name(const std::filesystem::path& input) {
  if (input.filename() == "scene.json") {
    // The folder as the file system names it, so ./scene.json is named after the current one.
    std::error_code ec;
    std::filesystem::path absolute = std::filesystem::absolute(input, ec);
    if (ec) absolute = input;
    const std::string folder = absolute.lexically_normal().parent_path().filename().string();
    return folder.empty() || folder == "." || folder == ".." ? "scene" : folder;
  }
  return input.stem().string();
}

xanim::Expected<std::unique_ptr<SceneRender>> SceneRender::create(
    file::SceneSpec spec, const JobOverrides& flags,
    std::vector<anim::xfile::AnimationFile> animation_files, bool allow_unbound) {
  std::unique_ptr<SceneRender> r(new SceneRender());
  r->spec_ = std::move(spec);
  r->bindings_ = std::make_shared<file::SceneBindings>();
  const file::SceneSpec& s = r->spec_;
  RenderJob& job = r->job_;
  job.model = s.model;
  job.scene = s.file.string();
  job.default_ticks_per_second = s.ticks_per_second;
  r->from_scene_ = scene_overrides(s);
  apply(r->from_scene_, job);
  if (auto merged = apply_flags(flags, job, &s); !merged) return unexpected(merged.error());

  // The controller set-up (apply_scene) sees the merged timeline and the flags' ticks; the set
  // is the job's own step, after it (RenderJob::set).
  file::SceneOverrides& o = r->overrides_;
  o.fps = job.timeline.fps;
  o.start_s = job.timeline.start_s;
  o.ticks_per_second = flags.ticks_per_second;
  o.animation_files = std::move(animation_files);
  o.allow_unbound = allow_unbound;
  job.animation_files = file::scene_animation_files(s, o);
  // Recorded as played: timeline.json and the EXRs' xanim:timeline carry the merged fps and
  // start, not the scene file's.
  r->hook_ =
      std::make_unique<TimelineHook>(r->bindings_.get(), job.timeline.fps, job.timeline.start_s);
  job.hook = r->hook_.get();

  // The scene's controller set-up runs on the job's own model; its callback labels live in the
  // shared bindings, which the job (and so the controller) never outlives.
  job.configure = [spec = &r->spec_, over = &r->overrides_,
                   bindings = r->bindings_](anim::xfile::Model& model) -> xanim::Expected<void> {
    *bindings = file::SceneBindings{};
    return file::apply_scene(*spec, *over, model, *bindings);
  };
  return r;
}

}  // namespace xanim::scenes::pipeline
