// SPDX-License-Identifier: MIT
// Scene files (SCENE-AND-TIMELINE.md "Scene file"): every field, and unknown or bad fields as
// errors naming the file, line, column and field.
#include "scenes/file/scene_file.h"

#include <gtest/gtest.h>

namespace xanim::scenes::file {
namespace {

std::string error_of(std::string_view text) {
  auto r = parse_scene(text, "s.json", "/scenes");
  return r ? std::string("(parsed)") : to_string(r.error());
}

// --- Invalid input first ----------------------------------------------------------------------

TEST(ParseScene, RejectsBadFilesWithFileLineColumnAndField) {
  EXPECT_EQ(error_of("[]"), "s.json:1:1: expected an object, found an array");
  EXPECT_EQ(error_of("{}"),
            "s.json:1:1: model: missing: the .X file to play (relative to the scene file)");
  EXPECT_EQ(error_of("{\"model\": 3}"), "s.json:1:11: model: expected a string, found a number");
  EXPECT_EQ(error_of("{\"model\": \"a.x\",\n \"modle\": 1}"),
            "s.json:2:2: modle: unknown field (expected one of: model, ticks_per_second, "
            "animation_files, controller, sets, callbacks, tracks, events, compress, reset_time_at, "
            "up_axis, timeline, camera, render)");
  EXPECT_EQ(error_of(R"({"model": "a.x", "ticks_per_second": 0})"),
            "s.json:1:38: ticks_per_second: expected a number > 0, found 0");
  EXPECT_EQ(error_of(R"({"model": "a.x", "controller": {"max_tracks": 2.5}})"),
            "s.json:1:47: controller.max_tracks: expected a whole number from 1 to 1000000000, "
            "found 2.5");
  EXPECT_EQ(error_of(R"({"model": "a.x", "controller": {"priority_blend": 2}})"),
            "s.json:1:51: controller.priority_blend: expected a number ≥ 0 and ≤ 1, found 2");
  EXPECT_EQ(error_of(R"({"model": "a.x", "sets": {"Walk": {"playback": "bounce"}}})"),
            "s.json:1:48: sets.Walk.playback: \"bounce\" is not one of: loop, once, pingpong");
  EXPECT_EQ(error_of(R"({"model": "a.x", "sets": {"Run": {"from": "A", "start_s": 1}}})"),
            "s.json:1:34: sets.Run: a split (\"from\") needs \"start_s\" and \"end_s\"");
  EXPECT_EQ(
      error_of(R"({"model": "a.x", "sets": {"Run": {"from": "A", "start_s": 2, "end_s": 1}}})"),
      "s.json:1:71: sets.Run.end_s: must be greater than start_s");
  EXPECT_EQ(error_of(R"({"model": "a.x", "callbacks": {"W": [{"time_s": 1, "ticks": 3}]}})"),
            "s.json:1:38: callbacks.W[0]: give exactly one of \"time_s\" and \"ticks\"");
  EXPECT_EQ(error_of(R"({"model": "a.x", "tracks": [{"set": "W"}]})"),
            "s.json:1:29: tracks[0]: missing \"track\" (the track index)");
  EXPECT_EQ(error_of(R"({"model": "a.x", "tracks": [{"track": 0}, {"track": 0}]})"),
            "s.json:1:53: tracks[1].track: track 0 is already set up by tracks[0]");
  EXPECT_EQ(error_of(R"({"model": "a.x", "tracks": [{"track": 0, "priority": "mid"}]})"),
            "s.json:1:54: tracks[0].priority: \"mid\" is not one of: low, high");
  EXPECT_EQ(error_of(R"({"model": "a.x", "events": [{"type": "jump"}]})"),
            "s.json:1:38: events[0].type: \"jump\" is not one of: enable, position, speed, "
            "weight, priority_blend");
  EXPECT_EQ(error_of(R"({"model": "a.x", "events": [{"type": "enable", "track": 0, "start": 1}]})"),
            "s.json:1:29: events[0]: missing \"enable\"");
  EXPECT_EQ(
      error_of(
          R"({"model": "a.x", "events": [{"type": "enable", "track": 0, "enable": true, "start": 1, "duration": 2}]})"),
      "s.json:1:88: events[0].duration: unknown field (expected one of: type, track, enable, "
      "start)");
  EXPECT_EQ(
      error_of(
          R"({"model": "a.x", "events": [{"type": "speed", "track": 0, "speed": 2, "start": 1, "duration": -1}]})"),
      "s.json:1:95: events[0].duration: expected a number ≥ 0, found -1");
  EXPECT_EQ(
      error_of(
          R"({"model": "a.x", "events": [{"type": "weight", "track": 0, "weight": 0, "start": 1, "transition": "cubic"}]})"),
      "s.json:1:99: events[0].transition: \"cubic\" is not one of: linear, ease");
  EXPECT_EQ(
      error_of(
          R"({"model": "a.x", "events": [{"type": "priority_blend", "blend": 1.5, "start": 0}]})"),
      "s.json:1:65: events[0].blend: expected a number ≥ 0 and ≤ 1, found 1.5");
  EXPECT_EQ(error_of(R"({"model": "a.x", "timeline": {"frames": "10-2"}})"),
            "s.json:1:41: timeline.frames: the last frame comes before the first");
  EXPECT_EQ(error_of(R"({"model": "a.x", "timeline": {"frames": "a-b"}})"),
            "s.json:1:41: timeline.frames: expected \"A-B\" (first and last frame, inclusive) or "
            "a count");
  EXPECT_EQ(error_of(R"({"model": "a.x", "timeline": {"fps": 0}})"),
            "s.json:1:38: timeline.fps: expected a number > 0 and ≤ 10000, found 0");
  EXPECT_EQ(error_of(R"({"model": "a.x", "camera": {"from": [0, 1]}})"),
            "s.json:1:37: camera.from: expected an array of 3 numbers");
  EXPECT_EQ(error_of(R"({"model": "a.x", "camera": {"from": [0, 1, 2]}})"),
            "s.json:1:28: camera: \"from\" and \"to\" go together");
  // "azimuth" (issue 29): the automatic camera's start, one turn either way.
  EXPECT_EQ(error_of(R"({"model": "a.x", "camera": {"azimuth": 400}})"),
            "s.json:1:40: camera.azimuth: expected a number ≥ -360 and ≤ 360, found 400");
  EXPECT_EQ(error_of(R"({"model": "a.x", "camera": {"azimuth": "back"}})"),
            "s.json:1:40: camera.azimuth: expected a number, found a string");
  // The automatic camera's fields would be ignored by an explicit camera (0 changes nothing).
  EXPECT_EQ(
      error_of(
          R"({"model": "a.x", "camera": {"from": [0, 1, 2], "to": [0, 0, 0], "azimuth": 180}})"),
      "s.json:1:65: camera.azimuth: applies to the automatic camera, not to an explicit one "
      "(\"from\"/\"to\"): drop one of them");
  EXPECT_EQ(
      error_of(
          R"({"model": "a.x", "camera": {"turntable": 90, "from": [0, 1, 2], "to": [0, 0, 0]}})"),
      "s.json:1:29: camera.turntable: applies to the automatic camera, not to an explicit one "
      "(\"from\"/\"to\"): drop one of them");
  EXPECT_EQ(
      error_of(
          R"({"model": "a.x", "camera": {"elevation": 0, "from": [0, 1, 2], "to": [0, 0, 0]}})"),
      "(parsed)");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"size": "640by360"}})"),
            "s.json:1:37: render.size: expected \"WxH\", e.g. \"640x360\"");
  // The renderer's own limits (base/limits.h), refused here with the field's place: a scene file
  // once took spp up to 65536, and the renderer then refused it without naming the file.
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"spp": 0}})"),
            "s.json:1:36: render.spp: expected a whole number from 1 to 4096, found 0");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"spp": 4097}})"),
            "s.json:1:36: render.spp: expected a whole number from 1 to 4096, found 4097");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"spp": 4096}})"), "(parsed)");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"size": [16385, 9]}})"),
            "s.json:1:38: render.size[0]: expected a whole number from 1 to 16384, found 16385");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"size": "16x16385"}})"),
            "s.json:1:37: render.size: width and height must be 1 to 16384");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"size": [16384, 16384]}})"), "(parsed)");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"preview": []}})"),
            "s.json:1:40: render.preview: empty list");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"preview": ["a.mp4", 3]}})"),
            "s.json:1:50: render.preview[1]: expected a string, found a number");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"preview": ""}})"),
            "s.json:1:40: render.preview: empty path");
}

// "compress" (issue 28): the MultiAnimation sample's Compress calls, one entry per set; exactly
// one of lossiness in [0, 1] and error > 0 (model units). Unknown sets are prepare_scene's.
TEST(ParseScene, CompressErrorsNameTheField) {
  EXPECT_EQ(error_of(R"({"model": "a.x", "compress": {"set": "Walk"}})"),
            "s.json:1:30: compress: expected an array, found an object");
  EXPECT_EQ(error_of(R"({"model": "a.x", "compress": [{"lossiness": 0.4}]})"),
            "s.json:1:31: compress[0].set: missing: the set to compress");
  EXPECT_EQ(error_of(R"({"model": "a.x", "compress": [{"set": 3, "lossiness": 0.4}]})"),
            "s.json:1:39: compress[0].set: expected a string, found a number");
  EXPECT_EQ(error_of(R"({"model": "a.x", "compress": [{"set": "W"}]})"),
            "s.json:1:31: compress[0]: give exactly one of \"lossiness\" (0 to 1) and "
            "\"error\" (the bound in model units)");
  EXPECT_EQ(
      error_of(R"({"model": "a.x", "compress": [{"set": "W", "lossiness": 0.4, "error": 1}]})"),
      "s.json:1:31: compress[0]: give exactly one of \"lossiness\" (0 to 1) and \"error\" (the "
      "bound in model units)");
  EXPECT_EQ(error_of(R"({"model": "a.x", "compress": [{"set": "W", "lossiness": 1.5}]})"),
            "s.json:1:57: compress[0].lossiness: expected a number ≥ 0 and ≤ 1, found 1.5");
  EXPECT_EQ(error_of(R"({"model": "a.x", "compress": [{"set": "W", "lossiness": -0.1}]})"),
            "s.json:1:57: compress[0].lossiness: expected a number ≥ 0 and ≤ 1, found -0.1");
  EXPECT_EQ(error_of(R"({"model": "a.x", "compress": [{"set": "W", "error": 0}]})"),
            "s.json:1:53: compress[0].error: expected a number > 0, found 0");
  EXPECT_EQ(error_of(R"({"model": "a.x", "compress": [{"set": "W", "loss": 0.4}]})"),
            "s.json:1:44: compress[0].loss: unknown field (expected one of: set, lossiness, "
            "error)");
  EXPECT_EQ(error_of(R"({"model": "a.x", "compress": [{"set": "W", "lossiness": 0.4},
                                                    {"set": "W", "error": 2}]})"),
            "s.json:2:61: compress[1].set: set \"W\" is already compressed by compress[0]");
}

TEST(ParseScene, CompressEntriesInOrder) {
  auto spec = parse_scene(R"({"model": "a.x", "compress": [
      {"set": "Loiter", "lossiness": 0.8}, {"set": "Walk", "error": 0.01}]})",
                          "s.json", "/scenes");
  ASSERT_TRUE(spec) << to_string(spec.error());
  ASSERT_EQ(spec->compress.size(), 2u);
  EXPECT_EQ(spec->compress[0].set, "Loiter");
  EXPECT_EQ(spec->compress[0].lossiness, 0.8);
  EXPECT_FALSE(spec->compress[0].error);
  EXPECT_EQ(spec->compress[0].field, "compress[0]");
  EXPECT_EQ(spec->compress[0].pos.line, 2u);
  EXPECT_EQ(spec->compress[1].set, "Walk");
  EXPECT_EQ(spec->compress[1].error, 0.01);
  EXPECT_FALSE(spec->compress[1].lossiness);
  EXPECT_TRUE(spec->pos_of("compress"));
}

// --- A complete scene -------------------------------------------------------------------------

// "up_axis" (SCENE-AND-TIMELINE.md): one of six axis names; anything else names the field, its
// place and the accepted values.
// "animation_files" (issue 13): an array of { "file", "ticks_per_second"? }.
TEST(ParseScene, AnimationFilesErrorsNameTheField) {
  EXPECT_EQ(error_of(R"({"model": "a.x", "animation_files": "walk.x"})"),
            "s.json:1:37: animation_files: expected an array, found a string");
  EXPECT_EQ(error_of(R"({"model": "a.x", "animation_files": ["walk.x"]})"),
            "s.json:1:38: animation_files[0]: expected an object, found a string");
  EXPECT_EQ(error_of(R"({"model": "a.x", "animation_files": [{"ticks_per_second": 30}]})"),
            "s.json:1:38: animation_files[0].file: missing: the .X file to add (relative to the "
            "scene file)");
  EXPECT_EQ(error_of(R"({"model": "a.x", "animation_files": [{"file": ""}]})"),
            "s.json:1:47: animation_files[0].file: empty path");
  EXPECT_EQ(
      error_of(R"({"model": "a.x", "animation_files": [{"file": "w.x", "ticks_per_second": 0}]})"),
      "s.json:1:74: animation_files[0].ticks_per_second: expected a number > 0, found 0");
  EXPECT_EQ(error_of(R"({"model": "a.x", "animation_files": [{"file": "w.x", "tps": 30}]})"),
            "s.json:1:54: animation_files[0].tps: unknown field (expected one of: file, "
            "ticks_per_second)");
}

TEST(ParseScene, AnimationFilesResolveAgainstTheSceneFolderInOrder) {
  auto r = parse_scene(R"({"model": "a.x", "animation_files": [
    { "file": "clips/walk.x" }, { "file": "/abs/run.x", "ticks_per_second": 30 }]})",
                       "s.json", "/scenes");
  ASSERT_TRUE(r) << to_string(r.error());
  ASSERT_EQ(r->animation_files.size(), 2u);
  EXPECT_EQ(r->animation_files[0].file, "/scenes/clips/walk.x");
  EXPECT_FALSE(r->animation_files[0].ticks_per_second);
  EXPECT_EQ(r->animation_files[0].field, "animation_files[0]");
  EXPECT_EQ(r->animation_files[1].file, "/abs/run.x");
  EXPECT_EQ(r->animation_files[1].ticks_per_second, 30.0);
  EXPECT_EQ(r->animation_files[1].pos.line, 2);
}

TEST(ParseScene, UpAxis) {
  EXPECT_EQ(error_of(R"({"model": "a.x", "up_axis": "Z"})"),
            "s.json:1:29: up_axis: \"Z\" is not an axis: expected one of +Y, -Y, +Z, -Z, +X, -X");
  EXPECT_EQ(error_of(R"({"model": "a.x", "up_axis": 3})"),
            "s.json:1:29: up_axis: expected a string, found a number");
  auto s = parse_scene(R"({"model": "a.x", "up_axis": "+Z"})", "s.json", "/d");
  ASSERT_TRUE(s) << to_string(s.error());
  EXPECT_EQ(s->up_axis, playback::UpAxis::pos_z);
  s = parse_scene(R"({"model": "a.x"})", "s.json", "/d");
  ASSERT_TRUE(s) << to_string(s.error());
  EXPECT_FALSE(s->up_axis.has_value());
}

TEST(ParseScene, ReadsEveryField) {
  auto r = parse_scene(R"({
    "model": "ship.x",
    "ticks_per_second": 4800,
    "controller": {"max_tracks": 4, "max_events": 64, "max_sets": 8, "max_outputs": 256,
                   "priority_blend": 0.25},
    "sets": {"Walk": {"playback": "pingpong"},
             "Run": {"from": "Anim-1", "start_s": 2.0, "end_s": 4.0, "playback": "once"}},
    "callbacks": {"Walk": [{"time_s": 0.5, "label": "left foot"}, {"ticks": 3600, "label": "right foot"}]},
    "tracks": [{"track": 1, "set": "Walk", "enable": true, "weight": 0.5, "speed": 2,
                "position": 1.5, "priority": "high"}, {"track": 0, "set": null}],
    "events": [
      {"type": "enable", "track": 1, "enable": false, "start": 20.0},
      {"type": "position", "track": 1, "position": 0.0, "start": 20.0},
      {"type": "speed", "track": 0, "speed": 2.0, "start": 5.0, "duration": 1.0, "transition": "linear"},
      {"type": "weight", "track": 0, "weight": 0.0, "start": 5.0, "duration": 1.0, "transition": "ease"},
      {"type": "priority_blend", "blend": 0.25, "start": 3.0, "duration": 2.0}
    ],
    "reset_time_at": 200.0,
    "timeline": {"fps": 24, "start": 0.5, "frames": "0-239"},
    "camera": {"turntable": 360, "azimuth": 180, "elevation": 20, "fov": 35, "up": [0, 1, 0]},
    "render": {"size": "320x180", "spp": 4, "out": "out/f.####.exr", "aovs": true, "png": false, "preview": "p.gif"}
  })",
                       "dir/s.json", "dir");
  ASSERT_TRUE(r) << to_string(r.error());
  const SceneSpec& s = *r;
  EXPECT_EQ(s.model, std::filesystem::path("dir/ship.x"));
  EXPECT_EQ(*s.ticks_per_second, 4800.0);
  EXPECT_EQ(*s.controller.max_tracks, 4u);
  EXPECT_EQ(*s.controller.priority_blend, 0.25);
  ASSERT_EQ(s.sets.size(), 2u);
  EXPECT_EQ(s.sets[0].name, "Walk");
  EXPECT_EQ(*s.sets[0].playback, anim::Playback::pingpong);
  EXPECT_EQ(*s.sets[1].from, "Anim-1");
  EXPECT_EQ(s.sets[1].end_s, 4.0);
  ASSERT_EQ(s.callbacks.size(), 2u);
  EXPECT_FALSE(s.callbacks[0].in_ticks);
  EXPECT_TRUE(s.callbacks[1].in_ticks);
  EXPECT_EQ(s.callbacks[1].time, 3600.0);
  EXPECT_EQ(s.callbacks[1].label, "right foot");
  ASSERT_EQ(s.tracks->size(), 2u);
  EXPECT_EQ((*s.tracks)[0].track, 1u);
  EXPECT_EQ(*(*s.tracks)[0].priority, anim::Priority::high);
  EXPECT_TRUE((*s.tracks)[1].set_given);
  EXPECT_FALSE((*s.tracks)[1].set.has_value());
  ASSERT_EQ(s.events.size(), 5u);
  EXPECT_EQ(s.events[0].type, anim::EventType::track_enable);
  EXPECT_FALSE(s.events[0].enable);
  EXPECT_EQ(s.events[3].transition, anim::Transition::ease_in_ease_out);
  EXPECT_EQ(s.events[4].type, anim::EventType::priority_blend);
  EXPECT_EQ(s.events[4].value, 0.25);
  EXPECT_EQ(*s.reset_time_at_s, 200.0);
  EXPECT_EQ(s.timeline.fps, 24.0);
  EXPECT_EQ(*s.timeline.last_frame, 239);
  EXPECT_EQ(*s.camera.turntable_deg, 360.0);
  EXPECT_EQ(*s.camera.azimuth_deg, 180.0);
  EXPECT_EQ(*s.camera.elevation_deg, 20.0);
  EXPECT_EQ(*s.render.width, 320);
  EXPECT_EQ(*s.render.height, 180);
  EXPECT_EQ(*s.render.out, "dir/out/f.####.exr");
  EXPECT_EQ(*s.render.previews, std::vector<std::string>{"dir/p.gif"});
}

// "render.alpha_blend": a boolean (Direct3D 9's alpha blending for the model's materials), read
// and refused like the other render flags.
TEST(ParseScene, AlphaBlendIsARenderFlag) {
  auto r = parse_scene(R"({"model": "a.x", "render": {"alpha_blend": true}})", "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(r->render.alpha_blend, true);
  r = parse_scene(R"({"model": "a.x", "render": {"spp": 2}})", "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_FALSE(r->render.alpha_blend.has_value());
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"alpha_blend": 1}})"),
            "s.json:1:44: render.alpha_blend: expected a boolean, found a number");
  // A misspelling lists the field among the accepted ones.
  const std::string typo = error_of(R"({"model": "a.x", "render": {"alpha_blending": true}})");
  EXPECT_NE(typo.find("s.json:1:29: render.alpha_blending: unknown field"), std::string::npos)
      << typo;
  EXPECT_NE(typo.find(", alpha_blend, shutter, shutter_position, motion_steps, camera_blur, "
                      "overlay, burn_in)"),
            std::string::npos)
      << typo;
}

// "render": {"sampler": ...} takes --sampler's values (issue 25).
TEST(ParseScene, SamplerIsARenderFlag) {
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"sampler": "halton"}})"),
            "s.json:1:40: render.sampler: expected one of sobol, stratified, found \"halton\"");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"sampler": 2}})"),
            "s.json:1:40: render.sampler: expected a string, found a number");
  for (const char* name : {"sobol", "stratified"}) {
    auto r = parse_scene(std::string(R"({"model": "a.x", "render": {"sampler": ")") + name + "\"}}",
                         "s.json", "");
    ASSERT_TRUE(r) << to_string(r.error());
    EXPECT_EQ(r->render.sampler, name);
  }
  auto r = parse_scene(R"({"model": "a.x", "render": {"spp": 2}})", "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_FALSE(r->render.sampler.has_value());
}

// Motion blur's fields (scenes/playback/shutter.h): every bad value first, each naming the
// field with its line and column, then what the good ones read as.
TEST(ParseScene, ShutterFieldsAreRenderFlags) {
  struct Bad {
    const char* render;
    const char* says;
  };
  for (
      const Bad& b : {
          Bad{R"("shutter": -0.1)",
              "s.json:1:40: render.shutter: expected a number ≥ 0 and ≤ 1, found -0.1"},
          Bad{R"("shutter": 1.5)",
              "s.json:1:40: render.shutter: expected a number ≥ 0 and ≤ 1, found 1.5"},
          Bad{R"("shutter": "half")",
              "s.json:1:40: render.shutter: expected a number, found a string"},
          Bad{R"("shutter_position": "centre")",
              "s.json:1:49: render.shutter_position: expected one of start, center, end, found "
              "\"centre\""},
          Bad{R"("shutter_position": 1)",
              "s.json:1:49: render.shutter_position: expected a string, found a number"},
          Bad{R"("motion_steps": 1)",
              "s.json:1:45: render.motion_steps: expected a whole number from 2 to 129, found 1"},
          Bad{R"("motion_steps": 130)",
              "s.json:1:45: render.motion_steps: expected a whole number from 2 to 129, found 130"},
          Bad{R"("motion_steps": 2.5)",
              "s.json:1:45: render.motion_steps: expected a whole number from 2 to 129, found 2.5"},
          Bad{R"("camera_blur": "yes")",
              "s.json:1:44: render.camera_blur: expected a boolean, found a string"},
      }) {
    EXPECT_EQ(error_of(std::string(R"({"model": "a.x", "render": {)") + b.render + "}}"), b.says);
  }
  auto r = parse_scene(
      R"({"model": "a.x", "render": {"shutter": 0.5, "shutter_position": "end",
          "motion_steps": 5, "camera_blur": true}})",
      "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(r->render.shutter, 0.5);
  EXPECT_EQ(r->render.shutter_position, playback::ShutterPosition::end);
  EXPECT_EQ(r->render.motion_steps, 5);
  EXPECT_EQ(r->render.camera_blur, true);
  r = parse_scene(R"({"model": "a.x", "render": {"spp": 2}})", "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_FALSE(r->render.shutter || r->render.shutter_position || r->render.motion_steps ||
               r->render.camera_blur);
}

// "render.noise_threshold" (adaptive sampling, render::RenderSettings::noise_threshold): a number
// >= 0, as --noise-threshold takes it; bad values name the field with its place.
TEST(ParseScene, NoiseThresholdIsARenderFlag) {
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"noise_threshold": -0.5}})"),
            "s.json:1:48: render.noise_threshold: expected a number ≥ 0 and ≤ 1000, found -0.5");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"noise_threshold": "low"}})"),
            "s.json:1:48: render.noise_threshold: expected a number, found a string");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"noise_threshold": 1e4}})"),
            "s.json:1:48: render.noise_threshold: expected a number ≥ 0 and ≤ 1000, found 10000");
  auto r = parse_scene(R"({"model": "a.x", "render": {"noise_threshold": 0.05}})", "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(r->render.noise_threshold, 0.05f);
  r = parse_scene(R"({"model": "a.x", "render": {"noise_threshold": 0}})", "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(r->render.noise_threshold, 0.0f);
  r = parse_scene(R"({"model": "a.x", "render": {"spp": 2}})", "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_FALSE(r->render.noise_threshold.has_value());
}

// "render.overlay": one list of overlay names or an array of them, read as --overlay reads its
// values; "render.burn_in": a boolean.
TEST(ParseScene, OverlayAndBurnInAreRenderFlags) {
  auto r = parse_scene(R"({"model": "a.x", "render": {"overlay": "skeleton,wireframe",
                           "burn_in": true}})",
                       "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  ASSERT_TRUE(r->render.overlays);
  EXPECT_TRUE(r->render.overlays->skeleton);
  EXPECT_TRUE(r->render.overlays->wireframe);
  EXPECT_FALSE(r->render.overlays->skeleton_xray);
  EXPECT_EQ(r->render.burn_in, true);
  r = parse_scene(R"({"model": "a.x", "render": {"overlay": ["skeleton-xray", "wireframe"]}})",
                  "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_TRUE(r->render.overlays->skeleton_xray && r->render.overlays->wireframe);
  r = parse_scene(R"({"model": "a.x", "render": {"overlay": "none"}})", "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_FALSE(r->render.overlays->any());
  r = parse_scene(R"({"model": "a.x", "render": {"spp": 2}})", "s.json", "");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_FALSE(r->render.overlays.has_value());
  EXPECT_FALSE(r->render.burn_in.has_value());
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"overlay": "bones"}})"),
            "s.json:1:40: render.overlay: 'bones' is not an overlay: expected skeleton, "
            "skeleton-xray, wireframe or none");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"overlay": ["skeleton", 3]}})"),
            "s.json:1:53: render.overlay[1]: expected a string, found a number");
  EXPECT_EQ(error_of(R"({"model": "a.x", "render": {"burn_in": "yes"}})"),
            "s.json:1:40: render.burn_in: expected a boolean, found a string");
}

// "preview" also takes a list: one movie per format.
TEST(ParseScene, PreviewTakesAListOfMovies) {
  auto r = parse_scene(R"({"model": "a.x", "render": {"preview": ["m/p.mp4", "/abs/p.gif"]}})",
                       "dir/s.json", "dir");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(*r->render.previews, (std::vector<std::string>{"dir/m/p.mp4", "/abs/p.gif"}));
}

// An explicit camera, and where each given field starts (for messages about a field that is
// right in itself but conflicts with a flag: scenes/pipeline/scene_render.h).
TEST(ParseScene, ExplicitCameraAndFieldPositions) {
  auto r = parse_scene(R"({"model": "a.x",
  "tracks": [{"track": 0, "set": "W"}],
  "camera": {"from": [0, 1, -5], "to": [0, 0, 0]}})",
                       "dir/s.json", "dir");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(r->camera.from->z, -5.0);
  EXPECT_EQ(r->camera.to->y, 0.0);
  ASSERT_TRUE(r->pos_of("tracks"));
  EXPECT_EQ(r->pos_of("tracks")->line, 2u);
  EXPECT_EQ(r->pos_of("tracks")->column, 3u);
  ASSERT_TRUE(r->pos_of("camera.from"));
  EXPECT_EQ(r->pos_of("camera.from")->line, 3u);
  EXPECT_EQ(r->pos_of("camera.from")->column, 14u);
  ASSERT_TRUE(r->pos_of("tracks[0].set"));
  EXPECT_EQ(r->pos_of("tracks[0].set")->column, 27u);
  EXPECT_FALSE(r->pos_of("render"));
  EXPECT_FALSE(r->pos_of("camera.up"));
}

}  // namespace
}  // namespace xanim::scenes::file
