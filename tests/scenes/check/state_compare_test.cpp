// SPDX-License-Identifier: MIT
//
// scenes/check/state_compare: the controller state of a check against the reference timeline
// (SCENE-AND-TIMELINE.md, xanim-timeline/1).
#include "scenes/check/state_compare.h"

#include <string>

#include <gtest/gtest.h>

namespace xanim::scenes::check {
namespace {

// Two frames of one track; `weight1` is frame 1's track weight, `set1` its set.
std::string timeline(double weight1, const std::string& set1 = "\"Walk\"", double fps = 30) {
  return R"({"schema": "xanim-timeline/1", "fps": )" + std::to_string(fps) +
         R"(, "start": 0, "frames": [
    {"frame": 0, "time": 0, "tracks": [{"track": 0, "set": "Walk", "enable": true, "weight": 1}]},
    {"frame": 1, "time": 0.03333333333333333,
     "tracks": [{"track": 0, "set": )" +
         set1 + R"(, "enable": true, "weight": )" + std::to_string(weight1) + "}]}]}";
}

// --- invalid input ---------------------------------------------------------------------------

TEST(CompareTimelines, RefusesWhatIsNotATimeline) {
  auto bad_json = compare_timelines(timeline(1), "{", "refs/timeline.json", 1e-9);
  ASSERT_FALSE(bad_json.has_value());
  // The reference's own place: where the text ends, line 1 column 2.
  EXPECT_EQ(to_string(bad_json.error()), "refs/timeline.json:1:2: not valid JSON");
  EXPECT_EQ(bad_json.error().where, (FileLocation{"refs/timeline.json", 1, 2}));
  auto bad_line = compare_timelines(timeline(1), "{\n  \"frames\": [,]\n}", "r.json", 1e-9);
  ASSERT_FALSE(bad_line.has_value());
  EXPECT_EQ(to_string(bad_line.error()), "r.json:2:14: not valid JSON");
  // The fresh timeline is no file: the message names it.
  auto bad_fresh = compare_timelines("[", timeline(1), "refs/timeline.json", 1e-9);
  ASSERT_FALSE(bad_fresh.has_value());
  EXPECT_EQ(to_string(bad_fresh.error()), "the fresh timeline: not valid JSON");
  auto no_frames = compare_timelines(timeline(1), R"({"fps": 30})", "refs/timeline.json", 1e-9);
  ASSERT_FALSE(no_frames.has_value());
  EXPECT_NE(no_frames.error().message.find("no \"frames\" array"), std::string::npos);
  EXPECT_EQ(no_frames.error().where.file, "refs/timeline.json");
  auto no_number =
      compare_timelines(timeline(1), R"({"frames": [{"time": 0}]})", "refs/timeline.json", 1e-9);
  ASSERT_FALSE(no_number.has_value());
  EXPECT_NE(no_number.error().message.find("without a \"frame\" number"), std::string::npos);
}

// --- differences -----------------------------------------------------------------------------

TEST(CompareTimelines, EqualTimelinesAgree) {
  auto r = compare_timelines(timeline(0.5), timeline(0.5), "ref", 1e-9);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->global.empty());
  ASSERT_EQ(r->frames.size(), 2u);
  EXPECT_TRUE(r->frames.at(0).empty());
  EXPECT_TRUE(r->frames.at(1).empty());
}

TEST(CompareTimelines, NumbersWithinTheToleranceNamesExactly) {
  // 0.5 against 0.5 + 4e-10: within 1e-9; against 0.5 + 1e-6: not.
  auto close = compare_timelines(timeline(0.5 + 4e-10), timeline(0.5), "ref", 1e-9);
  ASSERT_TRUE(close.has_value());
  EXPECT_TRUE(close->frames.at(1).empty());
  auto far = compare_timelines(timeline(0.75), timeline(0.5), "ref", 1e-9);
  ASSERT_TRUE(far.has_value());
  ASSERT_EQ(far->frames.at(1).size(), 1u);
  EXPECT_EQ(far->frames.at(1)[0], "tracks[0].weight: 0.75 here, 0.5 in the reference");
  EXPECT_TRUE(far->frames.at(0).empty());
  auto renamed = compare_timelines(timeline(0.5, "\"Run\""), timeline(0.5), "ref", 1.0);
  ASSERT_TRUE(renamed.has_value());
  ASSERT_EQ(renamed->frames.at(1).size(), 1u);
  EXPECT_EQ(renamed->frames.at(1)[0], R"(tracks[0].set: "Run" here, "Walk" in the reference)");
  auto unset = compare_timelines(timeline(0.5, "null"), timeline(0.5), "ref", 1.0);
  ASSERT_TRUE(unset.has_value());
  EXPECT_EQ(unset->frames.at(1).size(), 1u);
}

TEST(CompareTimelines, HeaderAndMissingFrames) {
  auto r =
      compare_timelines(timeline(0.5, "\"Walk\"", 25), timeline(0.5), "refs/timeline.json", 1e-9);
  ASSERT_TRUE(r.has_value());
  ASSERT_EQ(r->global.size(), 1u);
  EXPECT_EQ(r->global[0], "fps: 25.0 here, 30.0 in the reference");
  const std::string one_frame =
      R"({"frames": [{"frame": 0, "time": 0, "tracks": [{"track": 0, "set": "Walk",
          "enable": true, "weight": 1}]}]})";
  auto missing = compare_timelines(timeline(0.5), one_frame, "refs/timeline.json", 1e-9);
  ASSERT_TRUE(missing.has_value());
  ASSERT_EQ(missing->frames.at(1).size(), 1u);
  EXPECT_EQ(missing->frames.at(1)[0], "frame 1 is not in refs/timeline.json");
  EXPECT_EQ(missing->global.size(), 3u);  // schema, fps and start absent in the reference
}

}  // namespace
}  // namespace xanim::scenes::check
