// SPDX-License-Identifier: MIT
// The one merge of a scene file's fields and the command line's flags into a render job
// (scenes/pipeline/job_overrides.h): a scene value, a flag value, a flag over a scene value,
// and nothing given. SCENE-AND-TIMELINE.md: flags given on the command line override the
// scene's fields.
#include <gtest/gtest.h>

#include "scenes/file/scene_file.h"
#include "scenes/pipeline/job_overrides.h"

namespace xanim::scenes::pipeline {
namespace {

file::SceneSpec scene(const char* text) {
  auto spec = file::parse_scene(text, "s.json", "/scenes/s");
  EXPECT_TRUE(spec.has_value()) << spec.error().message;
  return spec.has_value() ? *spec : file::SceneSpec{};
}

// Everything the job holds that an override can change, compared field by field.
void expect_same(const RenderJob& a, const RenderJob& b) {
  EXPECT_EQ(a.set, b.set);
  EXPECT_EQ(a.ticks_per_second, b.ticks_per_second);
  EXPECT_EQ(a.timeline.fps, b.timeline.fps);
  EXPECT_EQ(a.timeline.start_s, b.timeline.start_s);
  EXPECT_EQ(a.timeline.reset_time_at_s, b.timeline.reset_time_at_s);
  EXPECT_EQ(a.frames.has_value(), b.frames.has_value());
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.framing.has_value(), b.framing.has_value());
  EXPECT_EQ(a.camera.from, b.camera.from);
  EXPECT_EQ(a.camera.to, b.camera.to);
  EXPECT_EQ(a.camera.up, b.camera.up);
  EXPECT_EQ(a.camera.fov_deg, b.camera.fov_deg);
  EXPECT_EQ(a.camera.turntable_deg, b.camera.turntable_deg);
  EXPECT_EQ(a.camera.azimuth_deg, b.camera.azimuth_deg);
  EXPECT_EQ(a.camera.elevation_deg, b.camera.elevation_deg);
  EXPECT_EQ(a.camera.margin, b.camera.margin);
  const render::RenderSettings &s = a.settings, &t = b.settings;
  EXPECT_EQ(s.width, t.width);
  EXPECT_EQ(s.height, t.height);
  EXPECT_EQ(s.spp, t.spp);
  EXPECT_EQ(s.threads, t.threads);
  EXPECT_EQ(s.seed, t.seed);
  EXPECT_EQ(s.aov_depth, t.aov_depth);
  EXPECT_EQ(s.aov_normal, t.aov_normal);
  EXPECT_EQ(s.aov_id, t.aov_id);
  EXPECT_EQ(s.aov_cryptomatte, t.aov_cryptomatte);
  EXPECT_EQ(s.ground.mode, t.ground.mode);
  EXPECT_EQ(s.lighting.key.direction_to_light, t.lighting.key.direction_to_light);
  EXPECT_EQ(s.lighting.key.radiance, t.lighting.key.radiance);
  EXPECT_EQ(s.lighting.key.angular_diameter_deg, t.lighting.key.angular_diameter_deg);
  EXPECT_EQ(s.lighting.fill.radiance, t.lighting.fill.radiance);
  EXPECT_EQ(s.lighting.sky, t.lighting.sky);
  EXPECT_EQ(s.lighting.ao_samples, t.lighting.ao_samples);
  EXPECT_EQ(s.background, t.background);
  EXPECT_EQ(a.alpha_blend, b.alpha_blend);
  EXPECT_EQ(a.output.pattern, b.output.pattern);
  EXPECT_EQ(a.output.png, b.output.png);
  EXPECT_EQ(a.output.previews, b.output.previews);
  EXPECT_EQ(a.output.skip_existing, b.output.skip_existing);
}

TEST(JobOverrides, NothingGivenChangesNothing) {
  RenderJob job;
  apply(JobOverrides{}, job);
  expect_same(job, RenderJob{});
  // A scene file with no timeline, camera or render block leaves the defaults too.
  RenderJob from_scene;
  apply(scene_overrides(scene(R"({"model": "a.x"})")), from_scene);
  expect_same(from_scene, RenderJob{});
}

TEST(JobOverrides, SceneValuesReachTheJob) {
  RenderJob job;
  apply(scene_overrides(scene(R"({"model": "a.x", "timeline": {"fps": 24, "frames": "3-9"},
      "reset_time_at": 2.5, "up_axis": "-X",
      "camera": {"turntable": 90, "elevation": 20, "fov": 30},
      "render": {"size": "320x180", "spp": 4, "threads": 2, "out": "o/f.####.exr", "aovs": true,
                 "png": true, "preview": "p.gif", "ground": true}})")),
        job);
  EXPECT_EQ(job.timeline.fps, 24.0);
  ASSERT_TRUE(job.frames.has_value());
  EXPECT_EQ(job.frames->first, 3);
  EXPECT_EQ(job.frames->last, 9);
  EXPECT_EQ(job.timeline.reset_time_at_s, 2.5);
  EXPECT_EQ(job.up_axis, playback::UpAxis::neg_x);
  EXPECT_EQ(job.camera.turntable_deg, 90.0f);
  EXPECT_EQ(job.camera.elevation_deg, 20.0f);
  EXPECT_EQ(job.camera.fov_deg, 30.0f);
  EXPECT_EQ(job.settings.width, 320);
  EXPECT_EQ(job.settings.height, 180);
  EXPECT_EQ(job.settings.spp, 4);
  EXPECT_EQ(job.settings.threads, 2);
  // "aovs": Z, N and Cryptomatte; the integer id is the API's alone (README).
  EXPECT_TRUE(job.settings.aov_depth && job.settings.aov_normal && job.settings.aov_cryptomatte);
  EXPECT_FALSE(job.settings.aov_id);
  EXPECT_EQ(job.settings.ground.mode, render::GroundMode::shadow_catcher);
  // Paths resolve against the scene file's folder.
  EXPECT_EQ(job.output.pattern, "/scenes/s/o/f.####.exr");
  EXPECT_EQ(job.output.previews, std::vector<std::string>{"/scenes/s/p.gif"});
  EXPECT_TRUE(job.output.png);
}

TEST(JobOverrides, FlagValuesReachTheJob) {
  JobOverrides flags;
  flags.set = "Walk";
  flags.duration_s = 2.0;
  flags.camera_from = glm::vec3(1, 2, 3);
  flags.width = 64;
  flags.seed = 7;
  flags.key_radiance = glm::vec3(2.0f);
  flags.key_angular_diameter_deg = 0.0f;
  flags.background = glm::vec4(0, 0, 0, 1);
  flags.skip_existing = true;
  RenderJob job;
  apply(flags, job);
  EXPECT_EQ(job.set, "Walk");
  EXPECT_EQ(job.duration_s, 2.0);
  EXPECT_EQ(job.camera.from, glm::vec3(1, 2, 3));
  EXPECT_EQ(job.settings.width, 64);
  EXPECT_EQ(job.settings.height, RenderJob{}.settings.height);  // untouched
  EXPECT_EQ(job.settings.seed, 7u);
  EXPECT_EQ(job.settings.lighting.key.radiance, glm::vec3(2.0f));
  EXPECT_EQ(job.settings.lighting.key.angular_diameter_deg, 0.0f);
  EXPECT_EQ(job.settings.lighting.fill.radiance, RenderJob{}.settings.lighting.fill.radiance);
  EXPECT_EQ(job.settings.background, glm::vec4(0, 0, 0, 1));
  EXPECT_TRUE(job.output.skip_existing);
}

TEST(JobOverrides, FlagBeatsScene) {
  RenderJob job;
  apply(scene_overrides(scene(R"({"model": "a.x", "timeline": {"frames": "0-47"},
      "render": {"spp": 4, "out": "o/f.####.exr", "aovs": true}})")),
        job);
  JobOverrides flags;
  flags.spp = 64;
  flags.duration_s = 1.0;  // replaces the scene's range (the two exclude each other)
  flags.aovs = false;
  apply(flags, job);
  EXPECT_EQ(job.settings.spp, 64);
  EXPECT_FALSE(job.frames.has_value());
  EXPECT_EQ(job.duration_s, 1.0);
  EXPECT_FALSE(job.settings.aov_depth || job.settings.aov_normal || job.settings.aov_id ||
               job.settings.aov_cryptomatte);
  // What the flags did not name stays the scene's.
  EXPECT_EQ(job.output.pattern, "/scenes/s/o/f.####.exr");

  // And the other way round: a flag's range replaces a duration.
  JobOverrides range;
  range.frames = playback::FrameRange{5, 6};
  apply(range, job);
  EXPECT_FALSE(job.duration_s.has_value());
  ASSERT_TRUE(job.frames.has_value());
  EXPECT_EQ(job.frames->first, 5);
}

// --alpha-blend / "render": {"alpha_blend": ...}: off by default (Direct3D 9's default), set by
// either, the flag over the scene file.
TEST(JobOverrides, AlphaBlendFromTheSceneFileAndTheFlag) {
  EXPECT_FALSE(RenderJob{}.alpha_blend);
  RenderJob job;
  apply(scene_overrides(scene(R"({"model": "a.x", "render": {"alpha_blend": true}})")), job);
  EXPECT_TRUE(job.alpha_blend);
  JobOverrides flags;
  flags.alpha_blend = false;
  apply(flags, job);
  EXPECT_FALSE(job.alpha_blend);
  flags.alpha_blend = true;
  RenderJob plain;
  apply(flags, plain);
  EXPECT_TRUE(plain.alpha_blend);
}

// --sampler / "render": {"sampler": ...}: sobol by default, set by either, the flag over the
// scene file (issue 25).
TEST(JobOverrides, SamplerFromTheSceneFileAndTheFlag) {
  using render::sampling::Sampler;
  EXPECT_EQ(RenderJob{}.settings.sampler, Sampler::sobol);
  RenderJob job;
  apply(scene_overrides(scene(R"({"model": "a.x", "render": {"sampler": "stratified"}})")), job);
  EXPECT_EQ(job.settings.sampler, Sampler::stratified);
  JobOverrides flags;
  flags.sampler = Sampler::sobol;
  apply(flags, job);
  EXPECT_EQ(job.settings.sampler, Sampler::sobol);
  RenderJob untouched;
  untouched.settings.sampler = Sampler::stratified;
  apply(scene_overrides(scene(R"({"model": "a.x", "render": {"spp": 2}})")), untouched);
  EXPECT_EQ(untouched.settings.sampler, Sampler::stratified);
}

}  // namespace
}  // namespace xanim::scenes::pipeline
