// SPDX-License-Identifier: MIT
#include "scenes/scene_render.h"

namespace xanim::scenes {

anim::Expected<std::unique_ptr<SceneRender>, anim::Error> SceneRender::create(
    SceneSpec spec, const SceneOverrides& overrides) {
  std::unique_ptr<SceneRender> r(new SceneRender());
  r->spec_ = std::move(spec);
  r->overrides_ = overrides;
  r->bindings_ = std::make_shared<SceneBindings>();
  const SceneSpec& s = r->spec_;
  RenderJob& job = r->job_;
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
    job.render.ground = *rs.ground ? render::GroundMode::kShadowCatcher : render::GroundMode::kNone;
  }

  // The scene's controller set-up runs on the job's own model; its callback labels live in the
  // shared bindings, which the job (and so the controller) never outlives.
  job.configure = [spec = &r->spec_, over = &r->overrides_, bindings = r->bindings_](
                      anim::xfile::Model& model) -> std::optional<std::string> {
    *bindings = SceneBindings{};
    auto applied = apply_scene(*spec, *over, model, *bindings);
    if (!applied) return applied.error().message;
    return std::nullopt;
  };
  return r;
}

}  // namespace xanim::scenes
