// SPDX-License-Identifier: MIT
#include "scenes/pipeline/scene_render.h"

namespace xanim::scenes {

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
  job.ticks_per_second = overrides.ticks_per_second;
  job.timeline.fps = overrides.fps.value_or(s.timeline.fps);
  job.timeline.start_s = s.timeline.start_s;
  job.timeline.reset_time_at_s = s.reset_time_at_s;
  const auto first = overrides.first_frame ? overrides.first_frame : s.timeline.first_frame;
  const auto last = overrides.last_frame ? overrides.last_frame : s.timeline.last_frame;
  if (first && last) job.frames = FrameRange{*first, *last};

  const CameraSpec& c = s.camera;
  if (c.turntable_deg) job.camera.turntable_deg = static_cast<float>(*c.turntable_deg);
  if (c.elevation_deg) job.camera.elevation_deg = static_cast<float>(*c.elevation_deg);
  if (c.fov_deg) job.camera.fov_deg = static_cast<float>(*c.fov_deg);
  if (c.from) job.camera.from = glm::vec3(*c.from);
  if (c.to) job.camera.to = glm::vec3(*c.to);
  if (c.up) job.camera.up = glm::vec3(*c.up);

  const RenderSpec& rs = s.render;
  if (rs.width) job.render.width = *rs.width;
  if (rs.height) job.render.height = *rs.height;
  if (rs.spp) job.render.spp = *rs.spp;
  if (rs.threads) job.render.threads = *rs.threads;
  if (rs.out) job.render.out = *rs.out;
  if (rs.aovs) job.render.aovs = *rs.aovs;
  if (rs.png) job.render.png = *rs.png;
  if (rs.preview) job.render.preview_gif = *rs.preview;
  if (rs.ground) {
    job.render.ground = *rs.ground ? render::GroundMode::shadow_catcher : render::GroundMode::none;
  }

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
