// SPDX-License-Identifier: MIT
// Where the command line's flags meet a scene file (scenes/pipeline/scene_render.h): for every
// JobOverrides field a scene file can also set, the scene's value reaches the job, a flag's
// value wins over it, or the flag is refused naming the scene's field; for the fields that
// change the timeline, what is played and recorded follows the flag too. Issue 29, wrong
// result 1: --set used to be dropped without a word when the scene's set-up ran after it.
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline_test_util.h"
#include "scenes/file/scene_file.h"
#include "scenes/pipeline/scene_render.h"

namespace xanim::scenes::pipeline {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::XFile;
using test::XFrame;

// A box under a root; Walk slides it over 30 ticks (1 s at 30/s), Run over 60 (2 s). Run is
// the file's last set: the file's controller plays it on track 0 (SEMANTICS 5.2).
XFile two_sets() { return test::sliding_box({{"Walk", 30.0}, {"Run", 60.0}}); }

// `fields` are the scene file's, after "model" (which is m.x beside it).
file::SceneSpec scene(const TempDir& dir, const std::string& fields) {
  const std::string text = "{\"model\": \"m.x\"" + (fields.empty() ? "" : ",\n" + fields) + "}";
  auto spec = file::parse_scene(text, dir / "s.json", dir.path());
  EXPECT_TRUE(spec) << to_string(spec.error());
  return spec ? *spec : file::SceneSpec{};
}

std::string message_without(const Error& e, const TempDir& dir) {
  std::string m = to_string(e);
  const std::string prefix = dir / "s.json";
  if (m.rfind(prefix, 0) == 0) m = "s.json" + m.substr(prefix.size());
  return m;
}

// One row per JobOverrides field a scene file can set: the scene's fields, the check of the
// scene's value in the job, a flag, and the check of the job after the flag (or the message
// that refuses it).
struct Row {
  std::string name;  // the JobOverrides field
  std::string fields;
  std::function<void(const RenderJob&)> scene_value;
  std::function<void(JobOverrides&)> flag;
  std::function<void(const RenderJob&)> flag_value;  // null when refused
  std::string refused = "";                          // the usage error, "s.json:…"
};

std::vector<Row> rows() {
  const std::string explicit_camera = R"("camera": {"from": [0, 0, -5], "to": [0, 0, 0]})";
  return {
      {"set (no tracks)", R"("sets": {"Run": {"playback": "once"}})",
       [](const RenderJob& j) { EXPECT_FALSE(j.set); }, [](JobOverrides& f) { f.set = "Walk"; },
       [](const RenderJob& j) { EXPECT_EQ(j.set, "Walk"); }},
      {"set (tracks)", R"("tracks": [{"track": 0, "set": "Run"}])",
       [](const RenderJob& j) { EXPECT_FALSE(j.set); }, [](JobOverrides& f) { f.set = "Walk"; },
       nullptr,
       "s.json:2:1: tracks: --set Walk conflicts with the scene's tracks (track 0 plays \"Run\"); "
       "drop --set or edit the tracks"},
      // --compress wins over the scene's entry for its set, at that entry's place; the scene's
      // other entries stay (issue 28).
      {"compress",
       R"("compress": [{"set": "Walk", "lossiness": 0.4}, {"set": "Run", "error": 0.1}])",
       [](const RenderJob& j) {
         ASSERT_EQ(j.compress.size(), 2u);
         EXPECT_EQ(j.compress[0].set, "Walk");
         EXPECT_EQ(j.compress[0].target.kind, anim::CompressTarget::Kind::lossiness);
         EXPECT_EQ(j.compress[0].target.value, 0.4);
         EXPECT_EQ(j.compress[0].field, "compress[0]");
         EXPECT_EQ(j.compress[0].where.line, 2);
         EXPECT_EQ(j.compress[1].target.kind, anim::CompressTarget::Kind::model_units);
         EXPECT_EQ(j.compress[1].target.value, 0.1);
       },
       [](JobOverrides& f) { f.compress = {*file::parse_compress_flag("Walk=0.8")}; },
       [](const RenderJob& j) {
         ASSERT_EQ(j.compress.size(), 2u);
         EXPECT_EQ(j.compress[0].set, "Walk");
         EXPECT_EQ(j.compress[0].target.value, 0.8);
         EXPECT_EQ(j.compress[0].field, "--compress Walk=0.8");
         EXPECT_EQ(j.compress[1].set, "Run");
         EXPECT_EQ(j.compress[1].target.value, 0.1);
       }},
      {"ticks_per_second", R"("ticks_per_second": 10,
         "animation_files": [{"file": "m.x", "ticks_per_second": 15}])",
       [](const RenderJob& j) {
         EXPECT_EQ(j.default_ticks_per_second, 10.0);
         EXPECT_FALSE(j.ticks_per_second);
         ASSERT_EQ(j.animation_files.size(), 1u);
         EXPECT_EQ(j.animation_files[0].ticks_per_second, 15.0);
       },
       [](JobOverrides& f) { f.ticks_per_second = 60.0; },
       [](const RenderJob& j) {
         EXPECT_EQ(j.ticks_per_second, 60.0);
         ASSERT_EQ(j.animation_files.size(), 1u);
         EXPECT_FALSE(j.animation_files[0].ticks_per_second);  // the flag's 60 for it too
       }},
      {"fps", R"("timeline": {"fps": 24})",
       [](const RenderJob& j) { EXPECT_EQ(j.timeline.fps, 24.0); },
       [](JobOverrides& f) { f.fps = 50.0; },
       [](const RenderJob& j) { EXPECT_EQ(j.timeline.fps, 50.0); }},
      {"start_s", R"("timeline": {"start": 1.0})",
       [](const RenderJob& j) { EXPECT_EQ(j.timeline.start_s, 1.0); },
       [](JobOverrides& f) { f.start_s = 0.25; },
       [](const RenderJob& j) { EXPECT_EQ(j.timeline.start_s, 0.25); }},
      {"frames", R"("timeline": {"frames": "0-9"})",
       [](const RenderJob& j) {
         EXPECT_EQ(j.frames, (playback::FrameRange{0, 9}));
         EXPECT_EQ(j.shot, (playback::FrameRange{0, 9}));
       },
       [](JobOverrides& f) {
         f.frames = playback::FrameRange{2, 3};
       },
       [](const RenderJob& j) {
         EXPECT_EQ(j.frames, (playback::FrameRange{2, 3}));
         EXPECT_EQ(j.shot, (playback::FrameRange{0, 9}));  // the shot, and so the framing, stays
       }},
      {"duration_s", R"("timeline": {"frames": "0-9"})",
       [](const RenderJob& j) { EXPECT_FALSE(j.duration_s); },
       [](JobOverrides& f) { f.duration_s = 1.0; },
       [](const RenderJob& j) {
         EXPECT_FALSE(j.frames);
         EXPECT_EQ(j.duration_s, 1.0);
       }},
      {"up_axis", R"("up_axis": "+Z")",
       [](const RenderJob& j) { EXPECT_EQ(j.up_axis, playback::UpAxis::pos_z); },
       [](JobOverrides& f) { f.up_axis = playback::UpAxis::neg_x; },
       [](const RenderJob& j) { EXPECT_EQ(j.up_axis, playback::UpAxis::neg_x); }},
      {"turntable_deg", R"("camera": {"turntable": 90})",
       [](const RenderJob& j) { EXPECT_EQ(j.camera.turntable_deg, 90.0f); },
       [](JobOverrides& f) { f.turntable_deg = 45.0f; },
       [](const RenderJob& j) { EXPECT_EQ(j.camera.turntable_deg, 45.0f); }},
      {"azimuth_deg", R"("camera": {"azimuth": 180})",
       [](const RenderJob& j) { EXPECT_EQ(j.camera.azimuth_deg, 180.0f); },
       [](JobOverrides& f) { f.azimuth_deg = 30.0f; },
       [](const RenderJob& j) { EXPECT_EQ(j.camera.azimuth_deg, 30.0f); }},
      {"elevation_deg", R"("camera": {"elevation": 10})",
       [](const RenderJob& j) { EXPECT_EQ(j.camera.elevation_deg, 10.0f); },
       [](JobOverrides& f) { f.elevation_deg = 30.0f; },
       [](const RenderJob& j) { EXPECT_EQ(j.camera.elevation_deg, 30.0f); }},
      {"fov_deg", R"("camera": {"fov": 30})",
       [](const RenderJob& j) { EXPECT_EQ(j.camera.fov_deg, 30.0f); },
       [](JobOverrides& f) { f.fov_deg = 50.0f; },
       [](const RenderJob& j) { EXPECT_EQ(j.camera.fov_deg, 50.0f); }},
      {"camera_from (automatic scene camera)",
       R"("camera": {"turntable": 90, "azimuth": 30, "elevation": 10})",
       [](const RenderJob& j) { EXPECT_FALSE(j.camera.from); },
       [](JobOverrides& f) { f.camera_from = glm::vec3(1, 2, 3); },
       [](const RenderJob& j) {
         EXPECT_EQ(j.camera.from, glm::vec3(1, 2, 3));
         // The scene's automatic camera is replaced, not contradicted.
         EXPECT_FALSE(j.camera.turntable_deg);
         EXPECT_FALSE(j.camera.elevation_deg);
         EXPECT_EQ(j.camera.azimuth_deg, 0.0f);
         EXPECT_TRUE(validate(j));
       }},
      {"camera_from (explicit scene camera)", explicit_camera,
       [](const RenderJob& j) { EXPECT_EQ(j.camera.from, glm::vec3(0, 0, -5)); },
       [](JobOverrides& f) { f.camera_from = glm::vec3(1, 2, 3); },
       [](const RenderJob& j) {
         EXPECT_EQ(j.camera.from, glm::vec3(1, 2, 3));
         EXPECT_EQ(j.camera.to, glm::vec3(0, 0, 0));  // not named by a flag: the scene's
       }},
      {"camera_to", explicit_camera,
       [](const RenderJob& j) { EXPECT_EQ(j.camera.to, glm::vec3(0, 0, 0)); },
       [](JobOverrides& f) { f.camera_to = glm::vec3(0, 1, 0); },
       [](const RenderJob& j) { EXPECT_EQ(j.camera.to, glm::vec3(0, 1, 0)); }},
      {"up", R"("camera": {"from": [0, 0, -5], "to": [0, 0, 0], "up": [0, 0, 1]})",
       [](const RenderJob& j) { EXPECT_EQ(j.camera.up, glm::vec3(0, 0, 1)); },
       [](JobOverrides& f) { f.up = glm::vec3(1, 0, 0); },
       [](const RenderJob& j) { EXPECT_EQ(j.camera.up, glm::vec3(1, 0, 0)); }},
      {"turntable_deg (explicit scene camera)", explicit_camera,
       [](const RenderJob& j) { EXPECT_FALSE(j.camera.turntable_deg); },
       [](JobOverrides& f) { f.turntable_deg = 90.0f; }, nullptr,
       "s.json:2:12: camera.from: --turntable applies to the automatic camera, but the scene "
       "sets an explicit one; drop --turntable or remove the scene's camera.from and camera.to"},
      {"azimuth_deg (explicit scene camera)", explicit_camera, nullptr,
       [](JobOverrides& f) { f.azimuth_deg = 90.0f; }, nullptr,
       "s.json:2:12: camera.from: --azimuth applies to the automatic camera, but the scene sets "
       "an explicit one; drop --azimuth or remove the scene's camera.from and camera.to"},
      {"elevation_deg (explicit scene camera)", explicit_camera, nullptr,
       [](JobOverrides& f) { f.elevation_deg = 10.0f; }, nullptr,
       "s.json:2:12: camera.from: --elevation applies to the automatic camera, but the scene "
       "sets an explicit one; drop --elevation or remove the scene's camera.from and camera.to"},
      {"margin (explicit scene camera)", explicit_camera, nullptr,
       [](JobOverrides& f) { f.margin = 0.5f; }, nullptr,
       "s.json:2:12: camera.from: --margin applies to the automatic camera, but the scene sets "
       "an explicit one; drop --margin or remove the scene's camera.from and camera.to"},
      {"camera_to (no explicit camera)", R"("camera": {"turntable": 90})", nullptr,
       [](JobOverrides& f) { f.camera_to = glm::vec3(0, 1, 0); }, nullptr,
       "--camera-to applies to an explicit camera: give --camera-from (or a scene file's "
       "camera.from)"},
      {"width, height", R"("render": {"size": "320x180"})",
       [](const RenderJob& j) {
         EXPECT_EQ(j.settings.width, 320);
         EXPECT_EQ(j.settings.height, 180);
       },
       [](JobOverrides& f) {
         f.width = 64;
         f.height = 36;
       },
       [](const RenderJob& j) {
         EXPECT_EQ(j.settings.width, 64);
         EXPECT_EQ(j.settings.height, 36);
       }},
      {"spp", R"("render": {"spp": 4})", [](const RenderJob& j) { EXPECT_EQ(j.settings.spp, 4); },
       [](JobOverrides& f) { f.spp = 2; },
       [](const RenderJob& j) { EXPECT_EQ(j.settings.spp, 2); }},
      {"threads", R"("render": {"threads": 2})",
       [](const RenderJob& j) { EXPECT_EQ(j.settings.threads, 2); },
       [](JobOverrides& f) { f.threads = 1; },
       [](const RenderJob& j) { EXPECT_EQ(j.settings.threads, 1); }},
      {"out", R"("render": {"out": "o/f.####.exr"})",
       [](const RenderJob& j) { EXPECT_TRUE(j.output.pattern.ends_with("/o/f.####.exr")); },
       [](JobOverrides& f) { f.out = "x/y.####.exr"; },
       [](const RenderJob& j) { EXPECT_EQ(j.output.pattern, "x/y.####.exr"); }},
      {"aovs", R"("render": {"aovs": true})",
       [](const RenderJob& j) { EXPECT_TRUE(j.settings.aov_cryptomatte); },
       [](JobOverrides& f) { f.aovs = false; },
       [](const RenderJob& j) { EXPECT_FALSE(j.settings.aov_cryptomatte); }},
      {"png", R"("render": {"png": true})", [](const RenderJob& j) { EXPECT_TRUE(j.output.png); },
       [](JobOverrides& f) { f.png = false; },
       [](const RenderJob& j) { EXPECT_FALSE(j.output.png); }},
      {"previews", R"("render": {"preview": ["p.gif", "p.mp4"]})",
       [](const RenderJob& j) { EXPECT_EQ(j.output.previews.size(), 2u); },
       [](JobOverrides& f) { f.previews = std::vector<std::string>{"q.mp4"}; },
       [](const RenderJob& j) { EXPECT_EQ(j.output.previews, std::vector<std::string>{"q.mp4"}); }},
      {"alpha_blend", R"("render": {"alpha_blend": true})",
       [](const RenderJob& j) { EXPECT_TRUE(j.alpha_blend); },
       [](JobOverrides& f) { f.alpha_blend = false; },
       [](const RenderJob& j) { EXPECT_FALSE(j.alpha_blend); }},
      {"shutter", R"("render": {"shutter": 0.5})",
       [](const RenderJob& j) { EXPECT_EQ(j.shutter.fraction, 0.5); },
       [](JobOverrides& f) { f.shutter = 0.0; },
       [](const RenderJob& j) { EXPECT_FALSE(j.shutter.open()); }},
      {"shutter_position", R"("render": {"shutter_position": "end"})",
       [](const RenderJob& j) { EXPECT_EQ(j.shutter.position, playback::ShutterPosition::end); },
       [](JobOverrides& f) { f.shutter_position = playback::ShutterPosition::start; },
       [](const RenderJob& j) { EXPECT_EQ(j.shutter.position, playback::ShutterPosition::start); }},
      {"motion_steps", R"("render": {"motion_steps": 7})",
       [](const RenderJob& j) { EXPECT_EQ(j.shutter.motion_steps, 7); },
       [](JobOverrides& f) { f.motion_steps = 2; },
       [](const RenderJob& j) { EXPECT_EQ(j.shutter.motion_steps, 2); }},
      {"camera_blur", R"("render": {"camera_blur": true})",
       [](const RenderJob& j) { EXPECT_TRUE(j.shutter.camera_blur); },
       [](JobOverrides& f) { f.camera_blur = false; },
       [](const RenderJob& j) { EXPECT_FALSE(j.shutter.camera_blur); }},
      {"overlays", R"("render": {"overlay": ["skeleton", "wireframe"]})",
       [](const RenderJob& j) { EXPECT_TRUE(j.overlays.skeleton && j.overlays.wireframe); },
       [](JobOverrides& f) { f.overlays = *playback::parse_overlays("skeleton-xray"); },
       // The flag's list replaces the scene's, not added to it.
       [](const RenderJob& j) { EXPECT_EQ(playback::overlays_text(j.overlays), "skeleton-xray"); }},
      {"overlays (none)", R"("render": {"overlay": "wireframe"})",
       [](const RenderJob& j) { EXPECT_TRUE(j.overlays.wireframe); },
       [](JobOverrides& f) { f.overlays = playback::Overlays{}; },
       [](const RenderJob& j) { EXPECT_FALSE(j.overlays.any()); }},
      {"burn_in", R"("render": {"burn_in": true})",
       [](const RenderJob& j) { EXPECT_TRUE(j.output.burn_in); },
       [](JobOverrides& f) { f.burn_in = false; },
       [](const RenderJob& j) { EXPECT_FALSE(j.output.burn_in); }},
      {"ground", R"("render": {"ground": false})",
       [](const RenderJob& j) { EXPECT_EQ(j.settings.ground.mode, render::GroundMode::none); },
       [](JobOverrides& f) { f.ground = render::GroundMode::visible; },
       [](const RenderJob& j) { EXPECT_EQ(j.settings.ground.mode, render::GroundMode::visible); }},
  };
}

TEST(SceneRenderFlags, EveryFlagASceneCanAlsoSetWinsOrIsRefusedNamingTheField) {
  TempDir dir;
  test::write(dir / "m.x", two_sets());
  for (const Row& row : rows()) {
    SCOPED_TRACE(row.name);
    auto from_scene = SceneRender::create(scene(dir, row.fields));
    ASSERT_TRUE(from_scene) << to_string(from_scene.error());
    if (row.scene_value) row.scene_value((*from_scene)->job());
    JobOverrides flags;
    row.flag(flags);
    auto merged = SceneRender::create(scene(dir, row.fields), flags);
    if (row.flag_value) {
      ASSERT_TRUE(merged) << to_string(merged.error());
      row.flag_value((*merged)->job());
    } else {
      ASSERT_FALSE(merged);
      EXPECT_EQ(merged.error().kind, ErrorKind::usage);
      EXPECT_EQ(message_without(merged.error(), dir), row.refused);
    }
  }
}

// A tiny render (8x8, 1 sample, no ground) of frames 0-1 with the scene's fields and the flags.
struct Played {
  JobPlan plan;
  file::Timeline recorded;  // what timeline.json and the EXRs' xanim:timeline hold
};

Played play(const TempDir& dir, const std::string& fields, const JobOverrides& flags) {
  JobOverrides tiny = flags;
  tiny.width = tiny.height = 8;
  tiny.spp = 1;
  tiny.ground = render::GroundMode::none;
  tiny.out = dir / "o/f.####.exr";
  if (!tiny.frames && !tiny.duration_s) tiny.frames = playback::FrameRange{0, 1};
  auto created = SceneRender::create(scene(dir, fields), tiny);
  EXPECT_TRUE(created) << to_string(created.error());
  if (!created) return {};
  auto summary = run_render_job((*created)->job());
  EXPECT_TRUE(summary) << to_string(summary.error());
  if (!summary) return {};
  fs::remove_all(dir / "o");
  return {summary->plan, (*created)->timeline_hook().timeline()};
}

// What is played and recorded follows the flags that change the timeline. Before the fix: the
// set played was the scene's (Run) whatever --set said, and the recorded start was the scene
// file's.
TEST(SceneRenderFlags, WhatIsPlayedAndRecordedFollowsTheFlags) {
  TempDir dir;
  test::write(dir / "m.x", two_sets());
  JobOverrides set;
  set.set = "Walk";
  Played p = play(dir, R"("sets": {"Walk": {"playback": "pingpong"}})", set);
  EXPECT_EQ(p.plan.set_name, "Walk");
  ASSERT_EQ(p.recorded.frames.size(), 2u);
  EXPECT_EQ(p.recorded.frames[1].tracks[0].set, "Walk");
  EXPECT_FALSE(p.recorded.frames[1].tracks[1].set);

  JobOverrides timing;
  timing.fps = 10.0;
  timing.start_s = 0.25;
  timing.frames = playback::FrameRange{3, 4};
  p = play(dir, R"("timeline": {"fps": 24, "start": 1.0, "frames": "0-9"})", timing);
  EXPECT_EQ(p.recorded.fps, 10.0);
  EXPECT_EQ(p.recorded.start_s, 0.25);
  ASSERT_EQ(p.recorded.frames.size(), 2u);
  EXPECT_EQ(p.recorded.frames[0].frame, 3);
  EXPECT_DOUBLE_EQ(p.recorded.frames[0].time_s, 0.55);  // 0.25 + 3 / 10
  EXPECT_DOUBLE_EQ(p.recorded.frames[0].global_time_s, 0.55);
  EXPECT_EQ(p.plan.shot, (playback::FrameRange{0, 9}));  // the scene's shot frames the camera

  // --ticks-per-second: Run's 60 ticks last 0.5 s at 120/s, so the default range is 15 frames
  // (at the file's own 30/s, 60 frames).
  JobOverrides ticks;
  ticks.ticks_per_second = 120.0;
  auto created = SceneRender::create(scene(dir, R"("ticks_per_second": 5)"), ticks);
  ASSERT_TRUE(created) << to_string(created.error());
  auto plan = plan_job((*created)->job());
  ASSERT_TRUE(plan) << to_string(plan.error());
  EXPECT_EQ(plan->frames, (playback::FrameRange{0, 14}));
}

// Motion blur poses the shutter steps on clones (scenes/playback/shutter.h): the timeline
// recorded is the one without blur, callbacks and events inside the shutter intervals
// included, each in the frame it belongs to. At 10 fps with a full centred shutter, frame 1's
// interval [0.05, 0.15] holds Walk's callback key at 0.12 s (frame 2's advance (0.1, 0.2]) and a
// weight event at 0.13 s.
//   frames      0 ──── 1 ──── 2 ──── 3
//   shutter 1      [0.05 ──── 0.15]
//   key, event              0.12 0.13
TEST(SceneRenderShutter, TheTimelineIsTheOneWithoutBlur) {
  TempDir dir;
  test::write(dir / "m.x", two_sets());
  const std::string fields = R"("callbacks": {"Walk": [{"time_s": 0.12, "label": "step"}]},
    "tracks": [{"track": 0, "set": "Walk", "enable": true}],
    "events": [{"type": "weight", "track": 0, "weight": 0.5, "start": 0.13, "duration": 0.0}],
    "timeline": {"fps": 10, "frames": "0-3"})";
  JobOverrides blur;
  blur.shutter = 1.0;
  blur.motion_steps = 4;
  blur.frames = playback::FrameRange{0, 3};
  JobOverrides sharp;
  sharp.frames = playback::FrameRange{0, 3};
  const Played with_blur = play(dir, fields, blur);
  const Played without = play(dir, fields, sharp);
  ASSERT_EQ(with_blur.recorded.frames.size(), 4u);
  EXPECT_EQ(file::timeline_json(with_blur.recorded, true),
            file::timeline_json(without.recorded, true));
  ASSERT_EQ(with_blur.recorded.frames[2].callbacks.size(), 1u);
  EXPECT_EQ(with_blur.recorded.frames[2].callbacks[0].label, std::optional<std::string>("step"));
  EXPECT_TRUE(with_blur.recorded.frames[1].callbacks.empty());
  EXPECT_EQ(with_blur.recorded.frames[1].tracks[0].weight, 1.0);
  EXPECT_EQ(with_blur.recorded.frames[2].tracks[0].weight, 0.5);
}

// A render plays the compressed set in the keyframed one's place, after the scene's set-up and
// --set: Run compressed by the scene, Walk by the flag and chosen by --set (issue 28).
TEST(SceneRenderFlags, CompressedSetsPlayAfterTheSetUpAndSet) {
  TempDir dir;
  test::write(dir / "m.x", two_sets());
  JobOverrides flags;
  flags.set = "Walk";
  flags.compress = {*file::parse_compress_flag("Walk=0.5")};
  Played p = play(dir, R"("compress": [{"set": "Run", "lossiness": 0.5}])", flags);
  EXPECT_EQ(p.plan.set_name, "Walk");
  ASSERT_EQ(p.recorded.frames.size(), 2u);
  EXPECT_EQ(p.recorded.frames[1].tracks[0].set, "Walk");
  // An unknown set is an input error naming the scene's field and place.
  auto created = SceneRender::create(scene(dir, R"("compress": [{"set": "Jog", "lossiness": 0}])"));
  ASSERT_TRUE(created) << to_string(created.error());
  auto plan = plan_job((*created)->job());
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().kind, ErrorKind::input);
  EXPECT_EQ(message_without(plan.error(), dir),
            "s.json:2:22: compress[0].set: no animation set named \"Jog\" (the model has: "
            "\"Walk\", \"Run\")");
}

TEST(SceneRenderOutputs, DefaultNames) {
  EXPECT_EQ(default_output_name("shots/a.json"), "a");
  EXPECT_EQ(default_output_name("shots/b.json"), "b");
  EXPECT_EQ(default_output_name("scenes/bundled/spaceport/scene.json"), "spaceport");
  EXPECT_EQ(default_output_name("/scene.json"), "scene");
  EXPECT_EQ(default_output_name(fs::path("..") / "scene.json"),
            fs::current_path().parent_path().filename().string());
  EXPECT_EQ(default_output_name("models/walker.x"), "walker");
}

}  // namespace
}  // namespace xanim::scenes::pipeline
