// SPDX-License-Identifier: MIT
//
// What a scene file and then the command line change in a render job: one struct of optional
// fields, one merge. An unset field leaves the job's value alone, so the order of application
// is the order of precedence: defaults, then the scene file (scene_overrides), then the flags.
// Values are taken as given; validate(job) checks them after the merge.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "render/renderer.h"
#include "scenes/file/scene_compress.h"
#include "scenes/file/scene_file.h"
#include "scenes/pipeline/render_job.h"
#include "scenes/playback/frame_loop.h"
#include "scenes/playback/overlays.h"
#include "scenes/playback/shutter.h"

namespace xanim::scenes::pipeline {

struct JobOverrides {
  // What is played.
  std::optional<std::string> set;  // RenderJob::set
  // RenderJob::compress: merged into the job's by set (a later source's request for a set
  // replaces the earlier one's; file::merge_compress_requests).
  std::vector<file::CompressRequest> compress;
  std::optional<double> ticks_per_second;
  std::optional<double> fps, start_s;  // the timeline
  std::optional<double> reset_time_at_s;
  // Setting one of `frames` and `duration_s` clears the other in the job.
  std::optional<playback::FrameRange> frames;
  // With `frames` (their covering range): only these frames of it (a list such as 1,5,9-12 or
  // 0-100x5, sorted, unique). Unset or empty with `frames`: all of them.
  std::optional<std::vector<long>> frame_list;
  std::optional<double> duration_s;
  std::optional<playback::FrameRange> framing;
  // The camera (CameraOptions).
  std::optional<glm::vec3> camera_from, camera_to, up;
  std::optional<float> fov_deg, turntable_deg, azimuth_deg, elevation_deg, margin;
  std::optional<playback::UpAxis> up_axis;  // RenderJob::up_axis
  // Render settings (render::RenderSettings).
  std::optional<int> width, height, spp, threads;
  std::optional<uint32_t> seed;
  std::optional<render::sampling::Sampler> sampler;  // --sampler / "sampler"
  // --aovs / "aovs": Z (view-axis depth), N, the CryptoObject Cryptomatte layer and, with a
  // noise threshold, spp (the samples each pixel took; RenderJob::settings). Not the
  // integer id, which only the API asks for (RenderSettings::aov_id; README); false turns off
  // every AOV, the id included.
  std::optional<bool> aovs;
  std::optional<render::GroundMode> ground;
  std::optional<glm::vec3> key_direction, key_radiance, fill_radiance, rim_radiance, sky;
  std::optional<int> ao_samples;
  std::optional<float> key_angular_diameter_deg;
  std::optional<glm::vec4> background;  // premultiplied
  // --alpha-blend / "alpha_blend": material alpha as transparency (RenderJob::alpha_blend).
  std::optional<bool> alpha_blend;
  // Motion blur (RenderJob::shutter, scenes/playback/shutter.h): --shutter / "shutter",
  // --shutter-position, --motion-steps, --camera-blur and their scene fields.
  std::optional<double> shutter;
  std::optional<playback::ShutterPosition> shutter_position;
  std::optional<int> motion_steps;
  std::optional<bool> camera_blur;
  // Adaptive sampling (RenderSettings::noise_threshold): --noise-threshold / "noise_threshold".
  std::optional<float> noise_threshold;
  // --overlay / "overlay": replaces the scene's overlays as a whole (RenderJob::overlays).
  std::optional<playback::Overlays> overlays;
  // Outputs (OutputOptions).
  std::optional<std::string> out;
  std::optional<render::ExrCompression> compression;
  std::optional<playback::FrameRange> shot;  // a scene file's timeline frames
  std::optional<std::vector<std::string>> previews;
  std::optional<bool> png, skip_existing;
  std::optional<bool> burn_in;      // --burn-in / "burn_in" (OutputOptions::burn_in)
  std::optional<bool> allow_empty;  // RenderJob::allow_empty (--allow-empty)
};

// Writes every set field of `overrides` into `job`. The command line's flags go through
// apply_flags (scene_render.h), which checks them against a scene file first.
void apply(const JobOverrides& overrides, RenderJob& job);

// A scene file's "up_axis", "timeline", "reset_time_at", "compress", "camera" and "render"
// blocks as overrides (its sets, tracks and events are the job's configure step, not overrides).
JobOverrides scene_overrides(const file::SceneSpec& spec);

}  // namespace xanim::scenes::pipeline
