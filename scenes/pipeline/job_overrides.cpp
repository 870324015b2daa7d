// SPDX-License-Identifier: MIT
#include "scenes/pipeline/job_overrides.h"

namespace xanim::scenes::pipeline {
namespace {

template <typename T, typename U>
void set_if(const std::optional<T>& value, U& target) {
  if (value) target = static_cast<U>(*value);
}

}  // namespace

void apply(const JobOverrides& o, RenderJob& job) {
  if (o.set) job.set = o.set;
  if (!o.compress.empty()) job.compress = file::merge_compress_requests(job.compress, o.compress);
  if (o.ticks_per_second) job.ticks_per_second = o.ticks_per_second;
  set_if(o.fps, job.timeline.fps);
  set_if(o.start_s, job.timeline.start_s);
  if (o.reset_time_at_s) job.timeline.reset_time_at_s = o.reset_time_at_s;
  // A range and a duration exclude each other: the later source wins, whichever it gives.
  if (o.frames) {
    job.frames = o.frames;
    job.frame_list = o.frame_list.value_or(std::vector<long>{});
    job.duration_s.reset();
  }
  if (o.duration_s) {
    job.duration_s = o.duration_s;
    job.frames.reset();
    job.frame_list.clear();
  }
  if (o.framing) job.framing = o.framing;
  if (o.shot) job.shot = o.shot;

  CameraOptions& c = job.camera;
  if (o.camera_from) c.from = o.camera_from;
  if (o.camera_to) c.to = o.camera_to;
  set_if(o.up, c.up);
  set_if(o.fov_deg, c.fov_deg);
  if (o.turntable_deg) c.turntable_deg = o.turntable_deg;
  set_if(o.azimuth_deg, c.azimuth_deg);
  if (o.elevation_deg) c.elevation_deg = o.elevation_deg;
  set_if(o.margin, c.margin);
  set_if(o.up_axis, job.up_axis);

  render::RenderSettings& s = job.settings;
  set_if(o.width, s.width);
  set_if(o.height, s.height);
  set_if(o.spp, s.spp);
  set_if(o.threads, s.threads);
  set_if(o.seed, s.seed);
  set_if(o.sampler, s.sampler);
  if (o.aovs) {
    s.aov_depth = s.aov_normal = s.aov_cryptomatte = s.aov_spp = *o.aovs;
    if (!*o.aovs) s.aov_id = false;
  }
  set_if(o.ground, s.ground.mode);
  set_if(o.key_direction, s.lighting.key.direction_to_light);
  set_if(o.key_radiance, s.lighting.key.radiance);
  set_if(o.key_angular_diameter_deg, s.lighting.key.angular_diameter_deg);
  set_if(o.fill_radiance, s.lighting.fill.radiance);
  set_if(o.rim_radiance, s.lighting.rim.radiance);
  set_if(o.sky, s.lighting.sky);
  set_if(o.ao_samples, s.lighting.ao_samples);
  set_if(o.background, s.background);
  set_if(o.alpha_blend, job.alpha_blend);
  set_if(o.shutter, job.shutter.fraction);
  set_if(o.shutter_position, job.shutter.position);
  set_if(o.motion_steps, job.shutter.motion_steps);
  set_if(o.camera_blur, job.shutter.camera_blur);
  set_if(o.noise_threshold, s.noise_threshold);
  set_if(o.overlays, job.overlays);

  OutputOptions& out = job.output;
  set_if(o.out, out.pattern);
  set_if(o.previews, out.previews);
  set_if(o.png, out.png);
  set_if(o.compression, out.compression);
  set_if(o.skip_existing, out.skip_existing);
  set_if(o.burn_in, out.burn_in);
  set_if(o.allow_empty, job.allow_empty);
}

JobOverrides scene_overrides(const file::SceneSpec& spec) {
  JobOverrides o;
  o.fps = spec.timeline.fps;
  o.start_s = spec.timeline.start_s;
  o.reset_time_at_s = spec.reset_time_at_s;
  o.compress = file::scene_compress_requests(spec);
  if (spec.timeline.first_frame && spec.timeline.last_frame) {
    o.frames = playback::FrameRange{*spec.timeline.first_frame, *spec.timeline.last_frame};
    o.shot = o.frames;
  }
  o.up_axis = spec.up_axis;
  const file::CameraSpec& c = spec.camera;
  if (c.turntable_deg) o.turntable_deg = static_cast<float>(*c.turntable_deg);
  if (c.azimuth_deg) o.azimuth_deg = static_cast<float>(*c.azimuth_deg);
  if (c.elevation_deg) o.elevation_deg = static_cast<float>(*c.elevation_deg);
  if (c.fov_deg) o.fov_deg = static_cast<float>(*c.fov_deg);
  if (c.from) o.camera_from = glm::vec3(*c.from);
  if (c.to) o.camera_to = glm::vec3(*c.to);
  if (c.up) o.up = glm::vec3(*c.up);
  const file::RenderSpec& r = spec.render;
  o.width = r.width;
  o.height = r.height;
  o.spp = r.spp;
  // The scene file checked the name (scene_file.cpp), so it parses.
  if (r.sampler) o.sampler = render::sampling::parse_sampler(*r.sampler);
  o.threads = r.threads;
  o.out = r.out;
  o.aovs = r.aovs;
  o.png = r.png;
  o.previews = r.previews;
  o.alpha_blend = r.alpha_blend;
  o.shutter = r.shutter;
  o.shutter_position = r.shutter_position;
  o.motion_steps = r.motion_steps;
  o.camera_blur = r.camera_blur;
  o.noise_threshold = r.noise_threshold;
  o.overlays = r.overlays;
  o.burn_in = r.burn_in;
  if (r.ground) {
    o.ground = *r.ground ? render::GroundMode::shadow_catcher : render::GroundMode::none;
  }
  return o;
}

}  // namespace xanim::scenes::pipeline
