// SPDX-License-Identifier: MIT
// Timelines: JSON, CSV and SVG of the frame-by-frame controller state (SCENE-AND-TIMELINE.md
// "xanim timeline").
#include "scenes/file/timeline.h"

#include "tests/scenes/file/scene_file_test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace xanim::scenes::file {
namespace {

using testing::kTwoSetModel;
using testing::TempDir;

PreparedScene prepare(const TempDir& dir, const std::string& scene) {
  dir.write("model.x", kTwoSetModel);
  auto spec = load_scene_file(dir.write("scene.json", scene));
  EXPECT_TRUE(spec) << spec.error().message;
  auto prepared = prepare_scene(std::move(*spec));
  EXPECT_TRUE(prepared) << prepared.error().message;
  return std::move(*prepared);
}

// The schema of SCENE-AND-TIMELINE.md "xanim timeline", field by field.
TEST(TimelineJson, FollowsTheDocumentedSchema) {
  TempDir dir;
  PreparedScene scene = prepare(dir, R"({"model": "model.x",
    "callbacks": {"Back": [{"time_s": 0.5, "label": "left foot"}]},
    "events": [{"type": "weight", "track": 0, "weight": 0.0, "start": 5.0, "duration": 1.0, "transition": "ease"}],
    "timeline": {"fps": 2, "frames": "0-3"}})");
  auto tl = record_timeline(scene, true);
  ASSERT_TRUE(tl) << tl.error().message;
  const nlohmann::json j = nlohmann::json::parse(timeline_json(*tl, true));
  EXPECT_EQ(j["fps"], 2.0);
  EXPECT_EQ(j["start"], 0.0);
  ASSERT_EQ(j["frames"].size(), 4u);
  const auto& f1 = j["frames"][1];
  EXPECT_EQ(f1["frame"], 1);
  EXPECT_EQ(f1["time"], 0.5);
  EXPECT_EQ(f1["global_time"], 0.5);
  EXPECT_EQ(f1["priority_blend"], 0.5);
  ASSERT_EQ(f1["tracks"].size(), 2u);
  EXPECT_EQ(f1["tracks"][0]["track"], 0);
  EXPECT_EQ(f1["tracks"][0]["set"], "Back");
  EXPECT_EQ(f1["tracks"][0]["enable"], true);
  EXPECT_EQ(f1["tracks"][0]["weight"], 1.0);
  EXPECT_EQ(f1["tracks"][0]["speed"], 1.0);
  EXPECT_EQ(f1["tracks"][0]["priority"], "low");
  EXPECT_EQ(f1["tracks"][0]["position"], 0.5);
  EXPECT_EQ(f1["tracks"][0]["periodic_position"], 0.5);
  EXPECT_TRUE(f1["tracks"][1]["set"].is_null());
  EXPECT_TRUE(f1["tracks"][1]["periodic_position"].is_null());
  ASSERT_EQ(f1["callbacks"].size(), 1u);
  EXPECT_EQ(f1["callbacks"][0]["track"], 0);
  EXPECT_EQ(f1["callbacks"][0]["set"], "Back");
  EXPECT_EQ(f1["callbacks"][0]["label"], "left foot");
  EXPECT_EQ(f1["callbacks"][0]["global_time"], 0.5);
  EXPECT_EQ(f1["callbacks"][0]["position"], 0.5);
  ASSERT_EQ(f1["events"].size(), 1u);
  EXPECT_EQ(f1["events"][0]["type"], "weight");
  EXPECT_EQ(f1["events"][0]["track"], 0);
  EXPECT_EQ(f1["events"][0]["start"], 5.0);
  EXPECT_EQ(f1["events"][0]["duration"], 1.0);
  EXPECT_EQ(f1["events"][0]["state"], "pending");
  EXPECT_GE(f1["events"][0]["handle"].get<int>(), 1);
  // --outputs: each output's mixed SRT, rotation as x, y, z, w.
  const auto& box = f1["outputs"]["Box"];
  EXPECT_EQ(box["translation"][0], -5.0);  // Back: −100 over 10 s, at 0.5 s
  EXPECT_EQ(box["rotation"][3], 1.0);
  EXPECT_EQ(f1["outputs"]["Lid"]["scale"][0], 1.1);
  EXPECT_EQ(f1["outputs"]["Root"]["translation"][1], 0.0);  // never animated: its own matrix
  // Without --outputs there is no "outputs" member.
  const nlohmann::json plain = nlohmann::json::parse(timeline_json(*tl, false));
  EXPECT_FALSE(plain["frames"][0].contains("outputs"));
}

// SCENE-AND-TIMELINE.md "The frame loop": frames before the range are simulated: frames 5-7 of
// a run equal frames 5-7 of 0-7, across a ResetTime (before frame 6: global time 1.25 ≥ 1.2).
TEST(RecordTimeline, ChunksEqualTheSameFramesOfAFullRun) {
  TempDir dir;
  const std::string scene = R"({"model": "model.x", "reset_time_at": 1.2,
    "events": [{"type": "speed", "track": 0, "speed": 3, "start": 0.4, "duration": 0.5}],
    "timeline": {"fps": 4, "frames": "%"}})";
  auto with = [&](const std::string& frames) {
    std::string s = scene;
    s.replace(s.find('%'), 1, frames);
    PreparedScene p = prepare(dir, s);
    auto tl = record_timeline(p, true);
    EXPECT_TRUE(tl);
    return std::move(*tl);
  };
  const Timeline full = with("0-7");
  const Timeline chunk = with("5-7");
  ASSERT_EQ(chunk.frames.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(frame_json(chunk.frames[i], true), frame_json(full.frames[5 + i], true));
  }
  EXPECT_FALSE(full.frames[5].reset_before);
  EXPECT_TRUE(full.frames[6].reset_before);
  EXPECT_EQ(full.frames[6].global_time_s, 0.25);
}

TEST(TimelineCsv, OneRowPerFrameAndTrack) {
  TempDir dir;
  PreparedScene scene =
      prepare(dir, R"({"model": "model.x", "timeline": {"fps": 1, "frames": "0-2"}})");
  auto tl = record_timeline(scene, false);
  ASSERT_TRUE(tl);
  const std::string csv = timeline_csv(*tl);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "frame,time,global_time,priority_blend,track,set,enable,weight,speed,priority,position,"
            "periodic_position,callbacks");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * 2);
  EXPECT_NE(csv.find("\n2,2,2,0.5,0,Back,true,1,1,low,2,2,\n"), std::string::npos) << csv;
}

TEST(TimelineSvg, PlotsEveryTrackWithAxes) {
  TempDir dir;
  PreparedScene scene = prepare(dir, R"({"model": "model.x",
    "tracks": [{"track": 0, "set": "Back", "enable": true}, {"track": 1, "set": "Slide", "enable": true}],
    "callbacks": {"Back": [{"time_s": 1, "label": "tick"}]},
    "events": [{"type": "speed", "track": 1, "speed": 2, "start": 1, "duration": 1}],
    "timeline": {"fps": 10, "frames": "0-30"}})");
  auto tl = record_timeline(scene, false);
  ASSERT_TRUE(tl);
  const std::string svg = timeline_svg(*tl);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("time (s)"), std::string::npos);
  EXPECT_NE(svg.find("weight"), std::string::npos);
  EXPECT_NE(svg.find("periodic position"), std::string::npos);
  EXPECT_GE(std::count(svg.begin(), svg.end(), 'p'), 1);
  std::size_t polylines = 0;
  for (std::size_t p = svg.find("<polyline"); p != std::string::npos;
       p = svg.find("<polyline", p + 1)) {
    ++polylines;
  }
  EXPECT_EQ(polylines, 6u);  // 3 panels × 2 tracks (no wrap inside 3 s of a 10 s loop)
  EXPECT_NE(svg.find("tick at 1 s"), std::string::npos);
  EXPECT_NE(svg.find("speed event"), std::string::npos);
}

}  // namespace
}  // namespace xanim::scenes::file
