// SPDX-License-Identifier: MIT
#include "scenes/pipeline/scene_render.h"

#include "scenes/pipeline/job_overrides.h"

namespace xanim::scenes {

// The scene parser checks "render.size" itself (to report the line and column) against its own
// copy of the renderer's limit; this keeps the two from drifting apart.
static_assert(kMaxSceneImageSide == render::kMaxImageSide);

TimelineHook::TimelineHook(const SceneBindings* bindings, double fps, double start_s)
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
  FrameRecord r;
  if (model.controller) {
    r = capture_frame(*model.controller, bindings_ != nullptr ? *bindings_ : empty_, frame, time_s,
                      collector_ ? collector_->take() : std::vector<CallbackRecord>{},
                      /*with_outputs=*/false);
  } else {
    r.frame = frame;
    r.time_s = time_s;
  }
  collector_.reset();
  metadata.emplace_back("xanim:timeline", frame_json(r, false));
  timeline_.frames.push_back(std::move(r));
}

xanim::Expected<std::unique_ptr<SceneRender>> SceneRender::create(SceneSpec spec,
                                                                  const SceneOverrides& overrides) {
  std::unique_ptr<SceneRender> r(new SceneRender());
  r->spec_ = std::move(spec);
  r->overrides_ = overrides;
  r->bindings_ = std::make_shared<SceneBindings>();
  const SceneSpec& s = r->spec_;
  RenderJob& job = r->job_;
  r->hook_ = std::make_unique<TimelineHook>(
      r->bindings_.get(), overrides.fps.value_or(s.timeline.fps), s.timeline.start_s);
  job.hook = r->hook_.get();
  job.model = s.model;
  job.scene = s.file.string();
  r->from_scene_ = scene_overrides(s);
  apply(r->from_scene_, job);
  // The command line's fps, ticks and range reach the controller set-up too (apply_scene), so
  // they are applied here as well as by the caller's flags.
  job.ticks_per_second = overrides.ticks_per_second;
  job.default_ticks_per_second = s.ticks_per_second;
  job.animation_files = scene_animation_files(s, overrides);
  if (overrides.fps) job.timeline.fps = *overrides.fps;
  const auto first = overrides.first_frame ? overrides.first_frame : s.timeline.first_frame;
  const auto last = overrides.last_frame ? overrides.last_frame : s.timeline.last_frame;
  if (first && last) job.frames = FrameRange{*first, *last};

  // The scene's controller set-up runs on the job's own model; its callback labels live in the
  // shared bindings, which the job (and so the controller) never outlives.
  job.configure = [spec = &r->spec_, over = &r->overrides_,
                   bindings = r->bindings_](anim::xfile::Model& model) -> xanim::Expected<void> {
    *bindings = SceneBindings{};
    return apply_scene(*spec, *over, model, *bindings);
  };
  return r;
}

}  // namespace xanim::scenes
