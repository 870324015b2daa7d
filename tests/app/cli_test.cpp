// SPDX-License-Identifier: MIT
// The `xanim` binary run as a user would: exit codes, messages, files. Fixtures are .X text the
// tests write (tests/scenes/pipeline/pipeline_test_util.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"
#include "tests/support/cli_run.h"

namespace {

namespace fs = std::filesystem;
using xanim::test::TempDir;
using xanim::test::XFile;
using xanim::test::XFrame;

using xanim::test_support::CliRun;

// The binary under test, run through tests/support/cli_run.h (spawn and wait only by the render
// tests, which a build without the renderer leaves out).
[[maybe_unused]] pid_t spawn(const std::vector<std::string>& args, const fs::path& out,
                             const fs::path& err) {
  return xanim::test_support::spawn_program(XANIM_BINARY, args, out, err);
}

[[maybe_unused]] int wait(pid_t pid) {
  return xanim::test_support::wait_for(pid);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// `env`: variables set (or replaced) on top of this process's environment.
CliRun xanim(const std::vector<std::string>& args,
             const xanim::test_support::Environment& env = {}) {
  return xanim::test_support::run_program(XANIM_BINARY, args, env);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// One box moving along +X for 2 s (60 ticks at 30/s), under a root.
XFile animated() {
  XFile f = xanim::test::box_under_root();
  xanim::test::XAnimationSet set{"Slide", 30.0, {}};
  set.animations.push_back({"Box", {}, {{0, {-1, 0, 0}}, {30, {1, 0, 0}}, {60, {-1, 0, 0}}}, {}});
  f.sets.push_back(set);
  return f;
}

// --- info ----------------------------------------------------------------------------------------

TEST(CliInfo, TextAndJsonDescribeTheFile) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  CliRun r = xanim({"info", dir / "a.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "frames: 2 (2 named, 0 unnamed)")) << r.out;
  EXPECT_TRUE(contains(r.out, "meshes: 1")) << r.out;
  EXPECT_TRUE(contains(r.out, "Slide: 2 s (60 ticks at 30/s)")) << r.out;
  EXPECT_TRUE(contains(r.out, "extent: x ")) << r.out;
  r = xanim({"info", dir / "a.x", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"]["total"], 2);
  EXPECT_EQ(j["meshes"]["triangles"], 12);
  ASSERT_EQ(j["bound"]["extent"].size(), 3u);
  ASSERT_EQ(j["animation_sets"].size(), 1u);
  EXPECT_EQ(j["animation_sets"][0]["name"], "Slide");
  EXPECT_DOUBLE_EQ(j["animation_sets"][0]["period_s"].get<double>(), 2.0);
  r = xanim({"info", dir / "a.x", "--json", "--ticks-per-second", "60"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["animation_sets"][0]["period_s"].get<double>(),
                   1.0);
}

TEST(CliInfo, BadPathsFailWithClearMessages) {
  TempDir dir;
  // A missing input is an input error (3), as the README says, naming the file.
  CliRun r = xanim({"info", dir / "nothing.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "nothing.x")) << r.err;
  xanim::test::write_text(dir / "empty.x", "");
  r = xanim({"info", dir / "empty.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "empty.x")) << r.err;
  xanim::test::write_text(dir / "bad.x",
                          "xof 0303txt 0032\nFrame A { FrameTransformMatrix { 1,2; } }");
  r = xanim({"info", dir / "bad.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "bad.x:")) << r.err;
  r = xanim({"info", dir / "bad.x", "--ticks-per-second", "-4"});
  EXPECT_EQ(r.code, 2);
}

TEST(CliInfo, RealFileWhenTheCorpusIsPresent) {
  const auto cube = xanim::test::corpus_file("assimp/test_cube_text.x");
  if (!cube) GTEST_SKIP() << "shared corpus (assimp/test_cube_text.x) not present";
  CliRun r = xanim({"info", cube->string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["meshes"]["skinned"], 1);
}

// --- split ---------------------------------------------------------------------------------------

TEST(CliSplit, SplitsIntoNamedSetsAndSaves) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  CliRun r = xanim(
      {"split", dir / "a.x", "--range", "Go=0:1", "--range", "Back=1:2", "-o", dir / "out.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "into 2 sets")) << r.out;
  r = xanim({"info", dir / "out.x", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["animation_sets"].size(), 2u);
  EXPECT_EQ(j["animation_sets"][0]["name"], "Go");
  EXPECT_EQ(j["animation_sets"][1]["name"], "Back");
  EXPECT_DOUBLE_EQ(j["animation_sets"][0]["period_s"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["animation_sets"][1]["period_s"].get<double>(), 1.0);
  // --keep-source keeps the original after the new ones; --set picks by name.
  r = xanim({"split", dir / "a.x", "--set", "Slide", "--range", "Half=0:1", "--keep-source", "-o",
             dir / "kept.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  r = xanim({"info", dir / "kept.x", "--json"});
  EXPECT_EQ(nlohmann::json::parse(r.out)["animation_sets"].size(), 2u);
}

TEST(CliSplit, BadInputFailsWithClearMessages) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  CliRun r = xanim({"split", dir / "a.x", "--range", "Go=1:0.5", "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "END is before START")) << r.err;
  r = xanim({"split", dir / "a.x", "--range", "nonsense", "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "NAME=START:END")) << r.err;
  r = xanim({"split", dir / "a.x", "--range", "Go=0:1"});
  EXPECT_EQ(r.code, 2);  // -o is required
  r = xanim({"split", dir / "a.x", "--set", "Walk", "--range", "Go=0:1", "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "no animation set named \"Walk\" (the model has: \"Slide\")"))
      << r.err;
  r = xanim({"split", dir / "a.x", "--range", "Go=0:5", "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 3);  // beyond the 2 s period
  EXPECT_TRUE(contains(r.err, "a.x")) << r.err;
  r = xanim({"split", dir / "missing.x", "--range", "Go=0:1", "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "missing.x")) << r.err;
  xanim::test::write_text(dir / "file", "x");
  r = xanim({"split", dir / "a.x", "--range", "Go=0:1", "-o", dir / "file/o.x"});
  EXPECT_EQ(r.code, 4);
  EXPECT_TRUE(contains(r.err, "o.x")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o.x"));
}

// ranges.json (scenes/file/SPLIT-JSON.md), as the behaviour page downloads it: the same file as
// the --range command, errors naming ranges.json:line:column (issue 27).
std::string ranges_json(const std::string& set, double tps, const std::string& ranges) {
  return "{\n  \"schema\": \"xanim-split/1\",\n  \"set\": \"" + set +
         "\",\n  \"ticks_per_second\": " + std::to_string(static_cast<int>(tps)) +
         ",\n  \"period_ticks\": 60,\n  \"ranges\": [\n" + ranges + "\n  ]\n}\n";
}

TEST(CliSplit, RangesFileSplitsLikeTheRangeFlags) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());  // Slide: 60 ticks at 30/s
  xanim::test::write_text(
      dir / "ranges.json",
      ranges_json("Slide", 30,
                  "    {\"name\": \"Go\", \"start_ticks\": 0, \"end_ticks\": 40, \"start_s\": 0, "
                  "\"end_s\": 1.3333333333333333},\n"
                  "    {\"name\": \"Back\", \"start_ticks\": 40, \"end_ticks\": 60, \"start_s\": "
                  "1.3333333333333333, \"end_s\": 2}"));
  CliRun r = xanim({"split", dir / "a.x", "--ranges", dir / "ranges.json", "-o", dir / "f.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  r = xanim({"split", dir / "a.x", "--range", "Go=0:1.3333333333333333", "--range",
             "Back=1.3333333333333333:2", "-o", dir / "r.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(xanim::test::read_bytes(dir / "f.x"),
            xanim::test::read_bytes(dir / "r.x"));
  r = xanim({"info", dir / "f.x", "--json"});
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["animation_sets"].size(), 2u);
  EXPECT_EQ(j["animation_sets"][0]["period_ticks"], 40);
  EXPECT_EQ(j["animation_sets"][1]["period_ticks"], 20);
}

TEST(CliSplit, RangesFileErrorsNameTheFileLineAndColumn) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const fs::path file = dir / "ranges.json";
  auto run = [&](const std::string& text, std::vector<std::string> extra = {}) {
    xanim::test::write_text(file, text);
    std::vector<std::string> args{"split",       dir / "a.x", "--ranges",
                                  file.string(), "-o",        dir / "o.x"};
    args.insert(args.end(), extra.begin(), extra.end());
    return xanim(args);
  };
  const std::string go =
      "    {\"name\": \"Go\", \"start_ticks\": 0, \"end_ticks\": 30, \"start_s\": 0, \"end_s\": 1}";
  // The rules (check_split_ranges) at the value they are about: line 7 is the first range.
  CliRun r = run(ranges_json("Slide", 30,
                             go + ",\n" +
                                 "    {\"name\": \"2nd\", \"start_ticks\": 20, "
                                 "\"end_ticks\": 60, \"start_s\": 0.6666666666666666, "
                                 "\"end_s\": 2}"));
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "ranges.json:8:14: range 2 '2nd': not an .X name")) << r.err;
  EXPECT_TRUE(contains(r.err, "ranges.json:8:36: range 1 'Go' and range 2 '2nd' overlap")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o.x"));
  // Seconds that are not the ticks.
  r = run(
      ranges_json("Slide", 30,
                  "    {\"name\": \"Go\", \"start_ticks\": 0, \"end_ticks\": 30, \"start_s\": 0, "
                  "\"end_s\": 1.1}"));
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "ranges.json:7:78: ranges[0].end_s: 1.1 s is not end_ticks 30"))
      << r.err;
  // Another set, another rate, another take, another schema, a typo, not JSON.
  r = run(ranges_json("Walk", 30, go));
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "ranges.json:3:10: set: the ranges were marked on set 'Walk'"))
      << r.err;
  const std::string go60 =
      "    {\"name\": \"Go\", \"start_ticks\": 0, \"end_ticks\": 30, \"start_s\": 0, \"end_s\": "
      "0.5}";
  r = run(ranges_json("Slide", 60, go60));
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "ranges.json:4:23: ticks_per_second: the ranges were marked at 60"))
      << r.err;
  r = run(ranges_json("Slide", 60, go60), {"--ticks-per-second", "60"});
  EXPECT_EQ(r.code, 0) << r.err;  // the page's --ticks-per-second, given to split too
  fs::remove(dir / "o.x");
  std::string text = ranges_json("Slide", 30, go);
  r = run(text.replace(text.find("\"period_ticks\": 60"), 18, "\"period_ticks\": 90"));
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(
      contains(r.err, "ranges.json:5:19: period_ticks: the ranges were marked on a set of 90"))
      << r.err;
  text = ranges_json("Slide", 30, go);
  r = run(text.replace(text.find("xanim-split/1"), 13, "xanim-split/2"));
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "ranges.json:2:13: schema: expected \"xanim-split/1\"")) << r.err;
  text = ranges_json("Slide", 30, go);
  r = run(text.replace(text.find("\"end_s\""), 7, "\"end_sec\""));
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "ranges.json:7:69: ranges[0].end_sec: unknown field")) << r.err;
  r = run("{\"schema\": ");
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "ranges.json:1:")) << r.err;
  r = xanim({"split", dir / "a.x", "--ranges", dir / "none.json", "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "none.json")) << r.err;
  // One way of giving the ranges.
  r = run(ranges_json("Slide", 30, go), {"--range", "A=0:1"});
  EXPECT_EQ(r.code, 2);
  r = xanim({"split", dir / "a.x", "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "give the ranges")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o.x"));
}

// --range goes through the same rules: overlaps and names D3DX cannot read are refused.
TEST(CliSplit, RangeFlagsPassTheSameRules) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  CliRun r = xanim(
      {"split", dir / "a.x", "--range", "Go=0:1.5", "--range", "Back=1:2", "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "range 1 'Go' and range 2 'Back' overlap: 30-45 ticks (1-1.5 s)"))
      << r.err;
  r = xanim({"split", dir / "a.x", "--range", "walk cycle=0:1", "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "'walk_cycle' is one")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o.x"));
}

// --- animation files (--anim) and merge (issue 13) ------------------------------------------

const fs::path kClipsDir = fs::path(XANIM_SOURCE_DIR) / "scenes" / "bundled" / "clips";

std::string clip(const char* name) {
  return (kClipsDir / name).string();
}

TEST(CliMerge, WritesOneFileThatPlaysAsTheModelWithItsClips) {
  TempDir dir;
  CliRun r = xanim({"merge", clip("clips.x"), clip("wave.x"), clip("reach.x"), "--ticks-per-second",
                    clip("reach.x") + "=30", "-o", dir / "arm.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "3 animation sets")) << r.out;
  EXPECT_TRUE(contains(r.out, "Reach: 3 s at 30 ticks/s")) << r.out;
  r = xanim({"info", dir / "arm.x", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["animation_sets"].size(), 3u);
  EXPECT_EQ(j["animation_sets"][2]["name"], "Reach");
  EXPECT_DOUBLE_EQ(j["animation_sets"][2]["period_s"].get<double>(), 3.0);
  EXPECT_TRUE(j["animation_sets"][2]["file"].is_null());  // one file now
  // The timeline of the merged file is the model's with --anim, byte for byte.
  const CliRun merged = xanim({"timeline", dir / "arm.x", "--json", "--outputs"});
  ASSERT_EQ(merged.code, 0) << merged.err;
  const CliRun separate = xanim({"timeline", clip("clips.x"), "--anim", clip("wave.x"), "--anim",
                                 clip("reach.x"), "--json", "--outputs"});
  ASSERT_EQ(separate.code, 0) << separate.err;
  // reach.x alone has no rate: its Reach lasts 90 / 4800 s, and the warning says so.
  EXPECT_TRUE(contains(separate.err, "warning: " + clip("reach.x") + ": no AnimTicksPerSecond"))
      << separate.err;
  EXPECT_NE(separate.out, merged.out);
  // The scene file gives reach.x its 30: the same controller as the merged file's.
  const fs::path scene = dir.write(
      "scene.json", R"({"model": ")" + clip("clips.x") + R"(", "animation_files": [{"file": ")" +
                        clip("wave.x") + R"("}, {"file": ")" + clip("reach.x") +
                        R"(", "ticks_per_second": 30}]})");
  const CliRun via_scene =
      xanim({"timeline", scene.string(), "--json", "--outputs", "--frames", "0-90"});
  ASSERT_EQ(via_scene.code, 0) << via_scene.err;
  // No warning: stderr holds only the one summary line per clip, as render prints it.
  EXPECT_EQ(via_scene.err,
            "animation file: " + clip("wave.x") + ": 2 of 2 animations bind to " +
                clip("clips.x") + "'s frames; 0 of 10 keys drive nothing\n" +
                "animation file: " + clip("reach.x") + ": 2 of 2 animations bind to " +
                clip("clips.x") + "'s frames; 0 of 8 keys drive nothing\n");
  const CliRun merged_frames =
      xanim({"timeline", dir / "arm.x", "--json", "--outputs", "--frames", "0-90"});
  EXPECT_EQ(via_scene.out, merged_frames.out);
}

TEST(CliMerge, BadInputFailsNamingTheFile) {
  TempDir dir;
  CliRun r = xanim({"merge", clip("clips.x"), dir / "gone.x", "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, dir / "gone.x")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o.x"));
  xanim::test::write_text(dir / "walk.fbx", "Kaydara FBX Binary  \x00\x1a\x00");
  r = xanim({"merge", clip("clips.x"), dir / "walk.fbx", "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, dir / "walk.fbx")) << r.err;
  // A set name the model has already.
  r = xanim({"merge", clip("clips.x"), clip("wave.x"), clip("wave.x"), "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(
      contains(r.err, clip("wave.x") + ": animation set 'Wave' is also in " + clip("wave.x")))
      << r.err;
  r = xanim({"merge", clip("clips.x"), clip("wave.x"), "--ticks-per-second", "other.x=30", "-o",
             dir / "o.x"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "other.x is neither the model nor one of the animation files"))
      << r.err;
  r = xanim({"merge", clip("clips.x"), clip("wave.x"), "--ticks-per-second", clip("wave.x") + "=-1",
             "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 2);
  r = xanim({"merge", clip("clips.x"), "-o", dir / "o.x"});
  EXPECT_EQ(r.code, 2);  // at least one animation file
  xanim::test::write_text(dir / "file", "x");
  r = xanim({"merge", clip("clips.x"), clip("wave.x"), "-o", dir / "file/o.x"});
  EXPECT_EQ(r.code, 4);
  EXPECT_TRUE(contains(r.err, "o.x")) << r.err;
}

TEST(CliInfo, AnimListsEachSetsFileAndItsUnboundAnimations) {
  TempDir dir;
  xanim::test::write_text(dir / "kick.x", R"(xof 0303txt 0032
AnimTicksPerSecond { 30; }
AnimationSet Kick {
  Animation { { Elbow } AnimationKey { 2; 1; 0;3; 30,0,0;;; } }
  Animation { { LeftLeg } AnimationKey { 2; 1; 0;3; 0,0,0;;; } }
}
)");
  CliRun r = xanim({"info", clip("clips.x"), "--anim", dir / "kick.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "animation sets: 2")) << r.out;
  EXPECT_TRUE(contains(r.out, "    from " + (dir / "kick.x"))) << r.out;
  EXPECT_TRUE(contains(r.out, "1 animations name no frame (they drive nothing): LeftLeg")) << r.out;
  EXPECT_TRUE(contains(r.out, "missing_animation_target: " + (dir / "kick.x") + ":")) << r.out;
  r = xanim({"info", clip("clips.x"), "--anim", dir / "kick.x", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["animation_sets"][0]["file"].is_null());
  EXPECT_EQ(j["animation_sets"][1]["file"], dir / "kick.x");
  EXPECT_EQ(j["animation_sets"][1]["missing_targets"], nlohmann::json::array({"LeftLeg"}));
  // Errors: the clip file is named, the exit code is the input's.
  r = xanim({"info", clip("clips.x"), "--anim", dir / "none.x"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, dir / "none.x")) << r.err;
}

#if XANIM_HAVE_RENDER
// --- render --------------------------------------------------------------------------------------

// Issue 29 wrong result 8: one list of loader warnings. A quad whose material names a texture
// that is nowhere and whose normals include a zero one: `info`, `info --json`, `render` and the
// behaviour page's data (data.js, the page's `info`) give the same warnings, and those two are
// among them.
XFile quad_with_file_problems() {
  XFile f;
  xanim::test::XMesh quad = xanim::test::quad(1.0);
  quad.name = "Wall";
  quad.normals = {{0, 0, -1}, {0, 0, 0}, {0, 0, -1}, {0, 0, -1}};
  xanim::test::XMaterial m;
  m.texture = "maps\\nowhere.png";
  quad.materials = {m};
  f.frames.push_back({"Root", glm::dmat4(1.0), {quad}, {}});
  return f;
}

// The messages after "warnings: N" in `xanim info`'s text ("  kind: message" lines).
std::multiset<std::string> info_text_warnings(const std::string& out) {
  std::multiset<std::string> found;
  std::istringstream in(out.substr(out.find("\nwarnings: ") + 1));
  std::string line;
  std::getline(in, line);  // "warnings: N"
  while (std::getline(in, line)) {
    if (!line.starts_with("  ")) break;
    const std::size_t colon = line.find(": ");
    found.insert(line.substr(colon + 2));
  }
  return found;
}

std::multiset<std::string> stderr_warnings(const std::string& err) {
  std::multiset<std::string> found;
  std::istringstream in(err);
  std::string line;
  while (std::getline(in, line)) {
    if (line.starts_with("warning: ")) found.insert(line.substr(9));
  }
  return found;
}

TEST(CliWarnings, InfoJsonRenderAndPageShowTheSameLoaderWarnings) {
  TempDir dir;
  xanim::test::write(dir / "wall.x", quad_with_file_problems());
  CliRun text = xanim({"info", dir / "wall.x"});
  ASSERT_EQ(text.code, 0) << text.err;
  const std::multiset<std::string> from_info = info_text_warnings(text.out);
  CliRun json = xanim({"info", dir / "wall.x", "--json"});
  ASSERT_EQ(json.code, 0) << json.err;
  std::multiset<std::string> from_json;
  const nlohmann::json parsed = nlohmann::json::parse(json.out);
  for (const auto& w : parsed["warnings"]) from_json.insert(w["message"]);
  CliRun render = xanim({"render", dir / "wall.x", "--frames", "0", "--size", "16x9", "--spp", "1",
                         "--out", dir / "f.exr", "--quiet"});
  ASSERT_EQ(render.code, 0) << render.err;
  const std::multiset<std::string> from_render = stderr_warnings(render.err);

  auto has = [](const std::multiset<std::string>& set, const std::string& a, const std::string& b) {
    return std::any_of(set.begin(), set.end(),
                       [&](const std::string& m) { return contains(m, a) && contains(m, b); });
  };
  EXPECT_TRUE(has(from_info, "nowhere.png", "not found")) << text.out;
  EXPECT_TRUE(has(from_info, "Wall'", "normals")) << text.out;
  EXPECT_EQ(from_json, from_info) << json.out;
  EXPECT_EQ(from_render, from_info) << render.err;

  CliRun page = xanim({"page", dir / "wall.x", "-o", dir / "page", "--frames", "0", "--size",
                       "16x9", "--spp", "1", "--quiet"});
  ASSERT_EQ(page.code, 0) << page.err;
  EXPECT_EQ(stderr_warnings(page.err), from_info) << page.err;
  const std::string data = xanim::test::read_bytes(dir.path() / "page" / "data.js");
  const std::size_t info = data.find("\"info\":");
  ASSERT_NE(info, std::string::npos);
  const std::size_t end = data.find("\"timeline\":", info);
  const nlohmann::json page_info =
      nlohmann::json::parse(data.substr(info + 7, data.rfind(',', end) - info - 7));
  std::multiset<std::string> from_page;
  for (const auto& w : page_info["warnings"]) from_page.insert(w["message"]);
  EXPECT_EQ(from_page, from_info);
}

TEST(CliRender, RendersFramesWithPlainProgressLines) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  CliRun r = xanim({"render", dir / "a.x", "--frames", "0-2", "--size", "32x24", "--spp", "1",
                    "--out", dir / "o/a.####.exr", "--png"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "frame 1 (2/3)")) << r.out;
  EXPECT_TRUE(contains(r.out, "rendered 3 frames")) << r.out;
  for (const char* f : {"a.0000.exr", "a.0001.exr", "a.0002.exr", "a.0002.png"}) {
    EXPECT_TRUE(fs::exists(dir.path() / "o" / f)) << f;
  }
  r = xanim({"render", dir / "a.x", "--frames", "0", "--size", "32x24", "--spp", "1", "--out",
             dir / "q.exr", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(fs::exists(dir / "q.exr"));
}

// render/internal/image_module.h: OpenImageIO (about 260 shared libraries, ~0.4 s per start)
// is loaded only by a process that reads an image or writes a PNG. An EXR render never loads
// it; --png does, through the module beside the build. The dynamic loader's own log says
// which files each run opened.
TEST(CliRender, OpenImageIOIsLoadedOnlyWhenAnImageNeedsIt) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  ASSERT_EQ(setenv("LD_DEBUG", "files", 1), 0);
  const CliRun exr = xanim({"render", dir / "a.x", "--frames", "0-1", "--size", "32x24", "--spp",
                            "1", "--out", dir / "e/a.####.exr", "--quiet"});
  const CliRun png = xanim({"render", dir / "a.x", "--frames", "0-1", "--size", "32x24", "--spp",
                            "1", "--out", dir / "p/a.####.exr", "--png", "--quiet"});
  unsetenv("LD_DEBUG");
  ASSERT_EQ(exr.code, 0) << exr.err;
  ASSERT_EQ(png.code, 0) << png.err;
  EXPECT_TRUE(contains(exr.err, "libembree3")) << "no loader log";
  EXPECT_FALSE(contains(exr.err, "libOpenImageIO")) << "an EXR render loaded OpenImageIO";
  EXPECT_FALSE(contains(exr.err, "libxanim_oiio"));
  EXPECT_TRUE(contains(png.err, "libxanim_oiio.so"));
  EXPECT_TRUE(contains(png.err, "libOpenImageIO"));
  EXPECT_TRUE(fs::exists(dir / "p/a.0001.png"));
}

// On a terminal the bar moves within a long frame (by finished tiles), before the frame ends.
// `script` (util-linux) gives the command a pseudo-terminal and records what it drew. The frame
// takes about 2 s on one thread here, eight of the bar's 250 ms ticks: enough for two redraws
// however fast the renderer gets.
TEST(CliRender, ProgressBarMovesWithinAFrameOnATerminal) {
  if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1)";
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const std::string command = std::string(XANIM_BINARY) + " render " + (dir / "a.x") +
                              " --frames 0 --size 320x240 --spp 160 --threads 1 --out " +
                              (dir / "t.exr");
  const fs::path transcript = dir / "typescript";
  const std::string run = "script -qec '" + command + "' " + transcript.string() + " > /dev/null";
  ASSERT_EQ(std::system(run.c_str()), 0);
  const std::string out = xanim::test::read_bytes(transcript);
  // Every redraw starts with a carriage return; those before the frame ends say 0/1.
  std::set<std::string> partial;
  for (std::size_t at = out.find("\r["); at != std::string::npos; at = out.find("\r[", at + 1)) {
    const std::string bar = out.substr(at + 1, 32);
    if (out.compare(at + 33, 11, " 0/1 frames") == 0) partial.insert(bar);
  }
  EXPECT_GE(partial.size(), 2u) << "no movement within the frame:\n" << out;
  EXPECT_TRUE(contains(out, "1/1 frames")) << out;
  EXPECT_TRUE(fs::exists(dir / "t.exr"));
}

// --- chunks, farm, assemble (the Slurm suites run them against a real cluster) ------------------

// The shot of a bare model is one period of its set: 2 s at 30 fps = frames 0-59.
TEST(CliChunks, PrintsTheShotsRanges) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  CliRun r = xanim({"chunks", dir / "a.x", "--chunk", "25"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "0-24\n25-49\n50-59\n");
  r = xanim({"chunks", dir / "a.x", "--chunk", "40", "--frames", "10-50", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["count"], 2);
  EXPECT_EQ(j["chunks"][1]["frames"], "50");
  EXPECT_EQ(xanim({"chunks", dir / "a.x", "--chunk", "0"}).code, 2);
  EXPECT_EQ(xanim({"chunks", dir / "a.x"}).code, 2);  // --chunk is required
  EXPECT_EQ(xanim({"chunks", dir / "missing.x", "--chunk", "4"}).code, 3);
}

TEST(CliFarm, DryRunPrintsTheScriptsAndWritesNothing) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  CliRun r = xanim({"farm", "slurm", dir / "a.x", "--chunk", "20", "--size", "32x24", "--out",
                    dir / "o/f.####.exr", "--preview", dir / "o/p.mp4", "--dry-run"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "#SBATCH --array=0-2\n")) << r.out;  // task ids: chunk indices
  EXPECT_TRUE(contains(r.out, "--size 32x24")) << r.out;
  EXPECT_TRUE(contains(r.out, "assemble " + dir / "o" + " --preview " + dir / "o/p.mp4")) << r.out;
  EXPECT_FALSE(fs::exists(dir / "o"));
  // A render flag the farm owns, and a bad render flag, are usage errors.
  r = xanim({"farm", "slurm", dir / "a.x", "--chunk", "20", "--threads", "2", "--dry-run"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--threads")) << r.err;
  r = xanim({"farm", "slurm", dir / "a.x", "--chunk", "20", "--spp", "0", "--dry-run"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "spp")) << r.err;
  r = xanim({"farm", "status", dir / "nowhere"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "farm.json")) << r.err;
  r = xanim(
      {"farm", "slurm", dir / "a.x", "--chunk", "20", "--dry-run", "--write-only", dir / "w"});
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(dir / "w"));
}

// Fake Slurm client programs in DIR/bin, for farm commands run without a cluster (the Slurm
// suites of tests/scenes/farm run them against a real one): sbatch prints `sbatch_body`'s
// output (a job id by default), scontrol the default MaxArraySize, squeue and sacct nothing.
std::vector<std::pair<std::string, std::string>> fake_slurm(
    const TempDir& dir, const std::string& sbatch_body = "echo 42") {
  fs::create_directories(dir / "bin");
  const std::vector<std::pair<std::string, std::string>> programs = {
      {"sbatch", sbatch_body},
      {"scontrol", "echo 'MaxArraySize            = 1001'"},
      {"squeue", "exit 0"},
      {"sacct", "exit 0"}};
  for (const auto& [name, body] : programs) {
    const fs::path program = fs::path(dir / "bin") / name;
    write_text(program, "#!/bin/bash\n" + body + "\n");
    fs::permissions(program, fs::perms::owner_all);
  }
  const char* path = std::getenv("PATH");
  return {{"PATH", dir / "bin" + ":" + (path ? path : "/usr/bin:/bin")}};
}

// A submission sbatch refuses exits with the submission code (6), not a frame's failure (1).
TEST(CliFarm, FailedSbatchExitsWithTheSubmissionCode) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const auto env = fake_slurm(
      dir, "echo 'sbatch: error: Batch job submission failed: Invalid account' >&2; exit 1");
  const CliRun r = xanim({"farm", "slurm", dir / "a.x", "--chunk", "20", "--size", "32x24", "--out",
                          dir / "o/f.####.exr"},
                         env);
  EXPECT_EQ(r.code, 6) << r.err;
  EXPECT_TRUE(contains(r.err, "Invalid account")) << r.err;
}

// `assemble` and `farm status` trust a frame only when it is whole and this job's: another job's
// frame under a frame's name (here rendered at 2 spp) is named, and nothing is assembled.
TEST(CliFarm, AssembleAndStatusRefuseAnotherJobsFrame) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const auto env = fake_slurm(dir);
  CliRun r = xanim({"farm", "slurm", dir / "a.x", "--chunk", "3", "--frames", "0-5", "--size",
                    "32x24", "--spp", "1", "--out", dir / "o/a.####.exr"},
                   env);
  ASSERT_EQ(r.code, 0) << r.err;
  // What the two tasks render, done here by hand.
  r = xanim({"render", dir / "a.x", "--size", "32x24", "--spp", "1", "--out", dir / "o/a.####.exr",
             "--frames", "0-5", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  r = xanim({"render", dir / "a.x", "--size", "32x24", "--spp", "2", "--out",
             dir / "other/a.####.exr", "--frames", "4", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  fs::copy_file(dir / "other/a.0004.exr", dir / "o/a.0004.exr",
                fs::copy_options::overwrite_existing);

  r = xanim({"assemble", dir / "o", "--preview", dir / "o/p.mp4"});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, "frame 4")) << r.err;
  EXPECT_TRUE(contains(r.err, "xanim:spp")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o/p.mp4"));
  r = xanim({"farm", "status", dir / "o"}, env);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "1 done")) << r.out;
  EXPECT_TRUE(contains(r.out, "another job")) << r.out;
  EXPECT_TRUE(contains(r.out, "xanim:spp")) << r.out;
}

// Errors about the job's record name it as their place (`farm slurm` used to print the message
// alone): a shot submitted twice, and a record that is not JSON, at its line and column.
TEST(CliFarm, ErrorsAboutTheRecordNameIt) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const auto env = fake_slurm(dir);
  const std::vector<std::string> slurm = {"farm", "slurm", dir / "a.x",          "--chunk",
                                          "20",   "--out", dir / "o/f.####.exr", "--size",
                                          "32x24"};
  CliRun r = xanim(slurm, env);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string record = dir / "o/farm/farm.json";
  ASSERT_TRUE(fs::is_regular_file(record));
  r = xanim(slurm, env);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("xanim farm slurm: " + record + ": the shot was submitted already", 0), 0u)
      << r.err;
  write_text(record, "{\n  \"format\": \"xanim-farm\",\n  \"version\" 2\n}\n");
  r = xanim({"farm", "status", dir / "o"}, env);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(r.err, "xanim farm status: " + record + ":3:13: not valid JSON\n");
}

// More chunks than the cluster's MaxArraySize (here a fake scontrol's 2) are refused before
// anything is written or submitted, --dry-run included, naming the --chunk that fits.
TEST(CliFarm, MoreChunksThanMaxArraySizeAreAUsageError) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  auto env = fake_slurm(dir);
  write_text(fs::path(dir / "bin") / "scontrol", "#!/bin/bash\necho 'MaxArraySize = 2'\n");
  for (const bool dry_run : {true, false}) {
    std::vector<std::string> args = {"farm", "slurm", dir / "a.x",         "--chunk",
                                     "20",   "--out", dir / "o/f.####.exr"};  // 3 chunks
    if (dry_run) args.push_back("--dry-run");
    const CliRun r = xanim(args, env);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(contains(r.err,
                         "make 3 array tasks (ids 0-2), but this cluster's MaxArraySize "
                         "is 2 (ids 0-1): give --chunk 30 or more (2 tasks)"))
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "o"));
  }
  const CliRun r = xanim(
      {"farm", "slurm", dir / "a.x", "--chunk", "30", "--out", dir / "o/f.####.exr", "--dry-run"},
      env);
  EXPECT_EQ(r.code, 0) << r.err;
}

// The README's GNU parallel recipe, run as written but on this machine only (":"), for a small
// generated model: every frame of the shot arrives, equal to a single render's, and the MP4.
TEST(CliFarmRecipes, ReadmeGnuParallelRecipeRuns) {
  if (std::system("command -v parallel > /dev/null 2>&1") != 0) GTEST_SKIP() << "no GNU parallel";
  const std::string readme = xanim::test::read_bytes(std::string(XANIM_SOURCE_DIR) + "/README.md");
  const std::string begin = "<!-- recipe: gnu-parallel -->\n```sh\n";
  const std::size_t at = readme.find(begin);
  ASSERT_NE(at, std::string::npos) << "the README lost its GNU parallel recipe";
  const std::size_t end = readme.find("```", at + begin.size());
  std::string recipe = readme.substr(at + begin.size(), end - at - begin.size());
  auto replace_all = [&](const std::string& from, const std::string& to) {
    int n = 0;
    for (std::size_t p = recipe.find(from); p != std::string::npos;
         p = recipe.find(from, p + to.size())) {
      recipe.replace(p, from.size(), to);
      ++n;
    }
    return n;
  };
  ASSERT_EQ(replace_all("--sshlogin :,2/render1,2/render2", "--sshlogin :"), 1) << recipe;
  ASSERT_EQ(replace_all("scene.json", "a.x --size 32x24 --spp 1"), 3) << recipe;
  ASSERT_EQ(replace_all("xanim ", std::string("'") + XANIM_BINARY + "' "), 3) << recipe;
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  write_text(dir / "recipe.sh", "set -euo pipefail\ncd '" + dir.path().string() + "'\n" + recipe);
  ASSERT_EQ(std::system(("bash '" + dir / "recipe.sh" + "' > '" + dir / "log" + "' 2>&1").c_str()),
            0)
      << xanim::test::read_bytes(dir / "log");
  for (int k = 0; k < 60; ++k) {  // the shot: one 2 s period at 30 fps
    char name[32];
    std::snprintf(name, sizeof name, "shot/frame.%04d.exr", k);
    ASSERT_TRUE(fs::exists(dir / name)) << name;
  }
  EXPECT_FALSE(fs::exists(dir / "shot/frame.0060.exr"));
  // The same shot in one process, from the same folder (the EXRs record the model's path as
  // given).
  ASSERT_EQ(std::system(("cd '" + dir.path().string() + "' && '" + XANIM_BINARY +
                         "' render a.x --size 32x24 --spp 1 --quiet --out one/frame.####.exr")
                            .c_str()),
            0);
  for (const char* k : {"0000", "0013", "0037", "0059"}) {
    EXPECT_TRUE(xanim::test::read_bytes(dir / ("shot/frame." + std::string(k) + ".exr")) ==
                xanim::test::read_bytes(dir / ("one/frame." + std::string(k) + ".exr")))
        << "frame " << k;
  }
  std::FILE* probe = ::popen(("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                              "stream=nb_read_frames -of default=nw=1:nk=1 '" +
                              dir / "shot/shot.mp4" + "'")
                                 .c_str(),
                             "r");
  ASSERT_NE(probe, nullptr);
  char frames[32] = {0};
  ASSERT_NE(std::fgets(frames, sizeof frames, probe), nullptr);
  ::pclose(probe);
  EXPECT_EQ(std::string(frames), "60\n");
}

// --- check ---------------------------------------------------------------------------------------

// The README's CI recipe (README "Three uses"), run as written on a small generated model: the
// first line writes the references, the second passes; after the model changes, the second
// fails with exit 1, a JUnit file xmllint accepts and a report headless Chromium renders.
TEST(CliCheck, ReadmeRecipeWritesReferencesThenCatchesARegression) {
  const std::string readme = xanim::test::read_bytes(std::string(XANIM_SOURCE_DIR) + "/README.md");
  const std::string begin = "<!-- recipe: ci-check -->\n```sh\n";
  const std::size_t at = readme.find(begin);
  ASSERT_NE(at, std::string::npos) << "the README lost its CI recipe";
  const std::size_t end = readme.find("```", at + begin.size());
  std::string recipe = readme.substr(at + begin.size(), end - at - begin.size());
  auto replace_all = [&](std::string& text, const std::string& from, const std::string& to) {
    int n = 0;
    for (std::size_t p = text.find(from); p != std::string::npos;
         p = text.find(from, p + to.size())) {
      text.replace(p, from.size(), to);
      ++n;
    }
    return n;
  };
  ASSERT_EQ(replace_all(recipe, "scene.json", "a.x"), 2) << recipe;
  ASSERT_EQ(replace_all(recipe, "xanim ", std::string("'") + XANIM_BINARY + "' "), 2) << recipe;
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  auto run = [&](const std::string& script) {
    write_text(dir / "recipe.sh", "set -euo pipefail\ncd '" + dir.path().string() + "'\n" + script);
    const int status =
        std::system(("bash '" + dir / "recipe.sh" + "' > '" + dir / "log" + "' 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  ASSERT_EQ(run(recipe), 0) << xanim::test::read_bytes(dir / "log");
  for (const char* k : {"0000", "0031", "0059"}) {
    EXPECT_TRUE(fs::exists(dir / ("ci/refs/a." + std::string(k) + ".exr"))) << k;
  }
  EXPECT_FALSE(fs::exists(dir / "ci/refs/a.0060.exr"));
  EXPECT_TRUE(fs::exists(dir / "ci/refs/timeline.json"));
  EXPECT_TRUE(fs::exists(dir / "ci/refs/check.json"));
  ASSERT_EQ(std::system(("xmllint --noout '" + dir / "check.xml" + "'").c_str()), 0);
  std::string junit = xanim::test::read_bytes(dir / "check.xml");
  EXPECT_TRUE(contains(junit, "tests=\"60\" failures=\"0\" errors=\"0\"")) << junit.substr(0, 300);

  // The box now slides along +Y: every frame but the first changes.
  XFile moved = animated();
  moved.sets[0].animations[0].translation = {{0, {-1, 0, 0}}, {30, {-1, 1, 0}}, {60, {-1, 0, 0}}};
  xanim::test::write(dir / "a.x", moved);
  const std::string ci_line = recipe.substr(recipe.rfind(XANIM_BINARY) - 1);
  EXPECT_EQ(run(ci_line), 1) << xanim::test::read_bytes(dir / "log");
  const std::string log = xanim::test::read_bytes(dir / "log");
  EXPECT_TRUE(contains(log, "frame 30: FAILED")) << log;
  ASSERT_EQ(std::system(("xmllint --noout '" + dir / "check.xml" + "'").c_str()), 0);
  junit = xanim::test::read_bytes(dir / "check.xml");
  EXPECT_TRUE(contains(junit, "<failure message=\"FAILED")) << junit.substr(0, 600);
  EXPECT_FALSE(contains(junit, "failures=\"0\"")) << junit.substr(0, 300);
  // The references are untouched by a failing check.
  EXPECT_TRUE(fs::exists(dir / "ci/refs/a.0030.exr"));

  // The report, as a browser sees it: the banner counts the failures, every picture exists.
  const std::string dom_file = dir / "dom.html";
  const int browsed = std::system(
      ("timeout 120 chromium --headless --no-sandbox --disable-gpu --dump-dom 'file://" +
       (dir / "check/report.html") + "' > '" + dom_file + "' 2>/dev/null")
          .c_str());
  ASSERT_EQ(browsed, 0) << "chromium could not load the report";
  const std::string dom = xanim::test::read_bytes(dom_file);
  EXPECT_TRUE(contains(dom, "id=\"summary\">60 frames, ")) << dom.substr(0, 2000);
  EXPECT_TRUE(contains(dom, "FAILED")) << dom.substr(0, 2000);
  EXPECT_TRUE(contains(dom, "class=\"flicker\"")) << dom.substr(0, 2000);
  for (const char* kind : {"new", "ref", "diff"}) {
    EXPECT_TRUE(fs::exists(dir / ("check/png/a.0030." + std::string(kind) + ".png"))) << kind;
  }
}

// check --anim (issue 13): a model with its clip checks clean against references rendered from
// the merged file, pictures and controller state alike.
TEST(CliCheck, AModelWithItsClipChecksAgainstTheMergedFile) {
  TempDir dir;
  ASSERT_EQ(xanim({"merge", clip("clips.x"), clip("wave.x"), "-o", dir / "arm.x"}).code, 0);
  const std::vector<std::string> shot = {"--set",  "Wave",       "--frames", "0-40x8",
                                         "--size", "48x32",      "--spp",    "1",
                                         "--refs", dir / "refs", "--quiet"};
  std::vector<std::string> update = {"check",    dir / "arm.x",    "--out",   dir / "m/x.####.exr",
                                     "--report", dir / "m/report", "--update"};
  update.insert(update.end(), shot.begin(), shot.end());
  CliRun r = xanim(update);
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> args = {"check",   clip("clips.x"),      "--anim",   clip("wave.x"),
                                   "--out",   dir / "s/x.####.exr", "--report", dir / "report",
                                   "--junit", dir / "j.xml"};
  args.insert(args.end(), shot.begin(), shot.end());
  r = xanim(args);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "check: 6 frames, 0 failing")) << r.out;
  EXPECT_TRUE(contains(xanim::test::read_bytes(dir / "j.xml"), "tests=\"6\" failures=\"0\""));
}

// Every way the references can be unusable is reported per frame (exit 3), a state difference
// is a regression (exit 1), and nothing under --refs changes without --update.
TEST(CliCheck, BadReferencesAreReportedAndNeverOverwritten) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const std::vector<std::string> small = {"--size", "32x24",    "--spp",
                                          "1",      "--report", dir / "report"};
  auto check = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"check", dir / "a.x", "--refs", dir / "refs"};
    args.insert(args.end(), small.begin(), small.end());
    args.insert(args.end(), extra.begin(), extra.end());
    return xanim(args);
  };
  CliRun r = check({});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "refs does not exist (write it with --update)")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "refs"));

  r = check({"--update"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "wrote 60 references")) << r.out;
  r = check({});
  ASSERT_EQ(r.code, 0) << r.out << r.err;

  // A reference beyond the shot: extra.
  fs::copy_file(dir / "refs/a.0001.exr", dir / "refs/a.0075.exr");
  r = check({});
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(contains(r.out, "frame 75: EXTRA REFERENCE")) << r.out;
  // ... not when only some frames are checked.
  r = check({"--frames", "0-3"});
  EXPECT_EQ(r.code, 0) << r.out;

  // Missing, unreadable, another size.
  fs::remove(dir / "refs/a.0002.exr");
  xanim::test::write_text(dir / "refs/a.0001.exr", "not an EXR");
  ASSERT_EQ(xanim({"render", dir / "a.x", "--size", "16x12", "--spp", "1", "--frames", "3",
                   "--quiet", "--out", dir / "small/a.####.exr"})
                .code,
            0);
  fs::copy_file(dir / "small/a.0003.exr", dir / "refs/a.0003.exr",
                fs::copy_options::overwrite_existing);
  const std::string unreadable_before = xanim::test::read_bytes(dir / "refs/a.0001.exr");
  r = check({"--frames", "0-3"});
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(contains(r.out, "frame 0: OK")) << r.out;
  EXPECT_TRUE(contains(r.out, "frame 1: UNREADABLE")) << r.out;
  EXPECT_TRUE(contains(r.out, (dir / "refs/a.0001.exr") + ": cannot read")) << r.out;
  EXPECT_TRUE(contains(r.out, "frame 2: NO REFERENCE")) << r.out;
  EXPECT_TRUE(contains(r.out, "frame 3: MISMATCH")) << r.out;
  EXPECT_TRUE(contains(r.out, "is 32x24 with R, G, B, A but the reference")) << r.out;
  EXPECT_EQ(xanim::test::read_bytes(dir / "refs/a.0001.exr"), unreadable_before);
  EXPECT_FALSE(fs::exists(dir / "refs/a.0002.exr"));

  // Rendering into the references is refused: only --update writes there.
  r = check({"--frames", "0", "--out", dir / "refs/a.####.exr"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "would render into the references' folder")) << r.err;
  EXPECT_EQ(xanim::test::read_bytes(dir / "refs/a.0001.exr"), unreadable_before);

  // Other channels than the references were made to be compared in: a contradiction of
  // check.json, named with both values.
  r = check({"--frames", "0", "--channels", "R,G,B,A,Z"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.err, (dir / "refs/check.json") + ":")) << r.err;
  EXPECT_TRUE(contains(r.err,
                       "channels is R,G,B,A, --channels gives R,G,B,A,Z; run with "
                       "--update to make new references"))
      << r.err;
  // A channel the files lack, in references made before check.json (they still work, with a
  // note).
  fs::rename(dir / "refs/check.json", dir / "check.json.kept");
  r = check({"--frames", "0", "--channels", "R,G,B,A,Z"});
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(contains(r.out, "no channel 'Z' (the file has R, G, B, A)")) << r.out;
  EXPECT_TRUE(contains(r.err, "note: " + (dir / "refs") + " has no check.json")) << r.err;
  fs::rename(dir / "check.json.kept", dir / "refs/check.json");

  // The controller state: a weight edited in the reference timeline.
  nlohmann::json t = nlohmann::json::parse(xanim::test::read_bytes(dir / "refs/timeline.json"));
  t["frames"][0]["tracks"][0]["weight"] = 0.5;
  write_text(dir / "refs/timeline.json", t.dump(2));
  r = check({"--frames", "0"});
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "frame 0: STATE")) << r.out;
  EXPECT_TRUE(contains(r.out, "tracks[0].weight: 1 here, 0.5 in the reference")) << r.out;

  // --images: the frames of an earlier render, here the references themselves.
  r = xanim({"check", dir / "a.x", "--refs", dir / "refs", "--images", dir / "nowhere"});
  EXPECT_EQ(r.code, 2) << r.err;  // CLI11: the folder must exist
  r = check({"--images", dir / "refs", "--frames", "0"});
  EXPECT_EQ(r.code, 1) << r.out;  // the edited state still differs; the image itself agrees
  EXPECT_TRUE(contains(r.out, "frame 0: STATE (max error 0, 0.0000 % over)")) << r.out;
}

// Runs `script` with bash in `dir` (stdout and stderr to `log`); its exit code.
int run_shell(const fs::path& dir, const std::string& script, std::string* log = nullptr) {
  write_text(dir / "script.sh", "cd '" + dir.string() + "'\n" + script + "\n");
  const int status = std::system(
      ("bash '" + (dir / "script.sh").string() + "' > '" + (dir / "script.log").string() + "' 2>&1")
          .c_str());
  if (log) *log = xanim::test::read_bytes(dir / "script.log");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The text of an HTML fragment (the entities the report writes, decoded).
std::string html_text(std::string s) {
  const std::pair<const char*, const char*> entities[] = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}};
  for (const auto& [entity, c] : entities) {
    for (std::size_t p = s.find(entity); p != std::string::npos; p = s.find(entity, p + 1)) {
      s.replace(p, std::strlen(entity), c);
    }
  }
  return s;
}

// The update command the report's banner shows, as text (a user copies it from there).
std::string report_update_command(const fs::path& report) {
  const std::string html = xanim::test::read_bytes(report);
  const std::size_t at = html.find("<code");
  if (at == std::string::npos) return "";
  const std::size_t begin = html.find('>', at) + 1;
  return html_text(html.substr(begin, html.find("</code>", begin) - begin));
}

// The printed command run as printed, by a shell, with `xanim` being the binary under test.
std::string with_binary(const std::string& command) {
  EXPECT_TRUE(command.starts_with("xanim ")) << command;
  return "'" + std::string(XANIM_BINARY) + "'" + command.substr(5);
}

// Issue 29, wrong result 2: after a failure the report suggested `xanim check MODEL --refs DIR
// --update`, dropping every other flag, so running it as printed rewrote the references at the
// default size and samples and the next CI run failed with "other size". References now carry
// their settings (check.json) and the printed command is complete: run as printed, it makes
// references that the original CI command then passes.
TEST(CliCheck, ThePrintedUpdateCommandReproducesTheReferences) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const std::vector<std::string> ci = {"check",    dir / "a.x", "--refs",   dir / "refs",
                                       "--size",   "32x18",     "--spp",    "1",
                                       "--frames", "0-3",       "--report", dir / "report"};
  std::vector<std::string> update = ci;
  update.push_back("--update");
  CliRun r = xanim(update);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  ASSERT_EQ(xanim(ci).code, 0);

  // The box now slides along +Y: the frames after the first fail.
  XFile moved = animated();
  moved.sets[0].animations[0].translation = {{0, {-1, 0, 0}}, {30, {-1, 1, 0}}, {60, {-1, 0, 0}}};
  xanim::test::write(dir / "a.x", moved);
  r = xanim(ci);
  ASSERT_EQ(r.code, 1) << r.out << r.err;
  const std::string printed = report_update_command(dir / "report/report.html");
  ASSERT_FALSE(printed.empty()) << "the report shows no update command";
  // The console prints the same command.
  EXPECT_TRUE(contains(r.out, "to make these frames the references: " + printed + "\n")) << r.out;

  std::string log;
  ASSERT_EQ(run_shell(dir.path(), with_binary(printed), &log), 0) << printed << "\n" << log;
  r = xanim(ci);
  EXPECT_EQ(r.code, 0) << "after running " << printed << ":\n" << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "check: 4 frames, 0 failing")) << r.out;
  // They are the very references the first update command makes of the changed model.
  std::vector<std::string> again = update;
  again[3] = dir / "again";
  ASSERT_EQ(xanim(again).code, 0);
  for (const char* file : {"a.0000.exr", "a.0001.exr", "a.0002.exr", "a.0003.exr"}) {
    EXPECT_EQ(xanim::test::read_bytes(dir / ("refs/" + std::string(file))),
              xanim::test::read_bytes(dir / ("again/" + std::string(file))))
        << file;
  }
  EXPECT_EQ(nlohmann::json::parse(xanim::test::read_bytes(dir / "refs/timeline.json")),
            nlohmann::json::parse(xanim::test::read_bytes(dir / "again/timeline.json")));
}

// Friction (issue 29): with no references — no --refs folder, or an empty one — the check still
// writes the JUnit file (an error per frame and one for the controller state) and the report,
// exits 3, and creates nothing under --refs.
TEST(CliCheck, MissingReferencesAreErrorsInTheJunitFileAndTheReport) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  fs::create_directories(dir / "empty");
  for (const std::string refs : {"none", "empty"}) {
    SCOPED_TRACE(refs);
    fs::remove_all(dir / "report");
    fs::remove(dir / "j.xml");
    CliRun r = xanim({"check", dir / "a.x", "--refs", dir / refs, "--size", "16x12", "--spp", "1",
                      "--frames", "0-2", "--report", dir / "report", "--junit", dir / "j.xml"});
    EXPECT_EQ(r.code, 3) << r.out << r.err;
    EXPECT_TRUE(contains(r.err, refs == "none" ? "does not exist (write it with --update)"
                                               : "holds no a.####.exr references"))
        << r.err;
    ASSERT_EQ(std::system(("xmllint --noout '" + dir / "j.xml" + "'").c_str()), 0);
    const std::string junit = xanim::test::read_bytes(dir / "j.xml");
    EXPECT_TRUE(contains(junit, "tests=\"4\" failures=\"0\" errors=\"4\"")) << junit;
    EXPECT_TRUE(contains(junit, "<error message=\"NO REFERENCE: " + (dir / refs) + "/a.0002.exr"))
        << junit;
    EXPECT_TRUE(contains(junit, "timeline.json is missing")) << junit;
    const std::string report = xanim::test::read_bytes(dir / "report/report.html");
    EXPECT_TRUE(contains(report, "id=summary>3 frames, 4 failing")) << report;
    EXPECT_TRUE(contains(report, "does not exist") || contains(report, "holds no")) << report;
    // The frames a --update would make are shown for review.
    EXPECT_TRUE(fs::exists(dir / "report/png/a.0001.new.png"));
    EXPECT_EQ(fs::exists(dir / "none"), false);
    EXPECT_TRUE(fs::is_empty(dir / "empty"));
  }
}

// --images DIR with a frame of the range missing there: that frame is a NO OUTPUT error naming
// the file (console, JUnit, report), the other two are compared, exit 3.
TEST(CliCheck, AFrameMissingFromImagesIsAnErrorAndTheOthersAreCompared) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  auto check = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"check",    dir / "a.x", "--refs",   dir / "refs",
                                     "--size",   "16x12",     "--spp",    "1",
                                     "--frames", "0-2",       "--report", dir / "report"};
    args.insert(args.end(), extra.begin(), extra.end());
    return xanim(args);
  };
  ASSERT_EQ(check({"--update"}).code, 0);
  fs::create_directories(dir / "shots");
  fs::copy_file(dir / "refs/a.0000.exr", dir / "shots/a.0000.exr");
  fs::copy_file(dir / "refs/a.0002.exr", dir / "shots/a.0002.exr");
  CliRun r = check({"--images", dir / "shots", "--junit", dir / "j.xml"});
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "frame 0: OK")) << r.out;
  EXPECT_TRUE(contains(r.out, "frame 1: NO OUTPUT")) << r.out;
  EXPECT_TRUE(contains(r.out, "frame 2: OK")) << r.out;
  ASSERT_EQ(std::system(("xmllint --noout '" + dir / "j.xml" + "'").c_str()), 0);
  const std::string junit = xanim::test::read_bytes(dir / "j.xml");
  EXPECT_TRUE(contains(junit, "tests=\"3\" failures=\"0\" errors=\"1\"")) << junit;
  EXPECT_TRUE(
      contains(junit, "<error message=\"NO OUTPUT: " + (dir / "shots/a.0001.exr") + " is missing"))
      << junit;
  const std::string report = xanim::test::read_bytes(dir / "report/report.html");
  EXPECT_TRUE(contains(report, "id=summary>3 frames, 1 failing")) << report;
  EXPECT_TRUE(contains(report, (dir / "shots/a.0001.exr") + " is missing")) << report;

  // Cut short there, with --png (PNGs made beside the images): UNREADABLE, the others compared.
  const std::string middle = xanim::test::read_bytes(dir / "refs/a.0001.exr");
  write_text(dir / "shots/a.0001.exr", middle.substr(0, middle.size() / 2));
  r = check({"--images", dir / "shots", "--junit", dir / "j.xml", "--png"});
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "frame 0: OK")) << r.out;
  EXPECT_TRUE(contains(r.out, "frame 1: UNREADABLE")) << r.out;
  EXPECT_TRUE(contains(r.out, "frame 2: OK")) << r.out;
  EXPECT_TRUE(
      contains(xanim::test::read_bytes(dir / "j.xml"),
               "<error message=\"UNREADABLE: " + (dir / "shots/a.0001.exr") + ": cannot read"));
  EXPECT_TRUE(fs::exists(dir / "shots/a.0002.png"));
}

// A check with an overlay compares what the user sees: the overlay is in the EXRs, so
// references made with it keep it in check.json (one comma list, in the order given), a check
// without the flag takes it from there, and another overlay is a contradiction. --burn-in, which
// labels only the PNGs and movies, is not kept.
TEST(CliCheck, AnOverlayIsPartOfTheReferences) {
  TempDir dir;
  const std::string model = (dir.path() / "a.x").string();
  xanim::test::write(model, animated());
  const std::string refs = (dir.path() / "refs").string();
  auto check = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {
        "check",  model,   "--refs", refs, "--report", (dir.path() / "report").string(),
        "--size", "32x18", "--spp",  "1",  "--frames", "0-1"};
    args.insert(args.end(), extra.begin(), extra.end());
    return xanim(args);
  };
  CliRun r = check({"--overlay", "wireframe", "--overlay", "skeleton-xray", "--burn-in",
                    "--update"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json flags =
      nlohmann::json::parse(xanim::test::read_bytes(refs + "/check.json"))["flags"];
  EXPECT_EQ(flags["overlay"], "wireframe,skeleton-xray") << flags.dump();
  EXPECT_FALSE(flags.contains("burn-in")) << flags.dump();
  r = check({});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  r = check({"--overlay", "wireframe,skeleton-xray"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  r = check({"--overlay", "none"});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "overlay is wireframe,skeleton-xray, --overlay gives none")) << r.err;
}

// check.json (issue 29): references keep the flags they were made with. A check takes the flags
// it does not give from there; one that contradicts a stored value is a usage error naming both
// values and the file; with --update the flags win and the file is written again; a damaged file
// or one of another schema is an input error naming its line and column. The update command a
// failing check prints survives paths with spaces and quotes and values that start with '-'.
// check.json records the xanim that made the references; a check by another version says so in
// a note, and the version alone never fails it (nor contradicts a flag).
TEST(CliCheck, ReferencesOfAnotherVersionGetANoteNotAFailure) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const std::vector<std::string> check = {"check",      dir / "a.x", "--refs",
                                          dir / "refs", "--report",  dir / "report"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = check;
    args.insert(args.end(), extra.begin(), extra.end());
    return xanim(args);
  };
  CliRun r = with({"--size", "32x18", "--spp", "1", "--frames", "0", "--update"});
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(xanim::test::read_bytes(dir / "refs/check.json"));
  const std::string version_text = xanim({"--version"}).out;  // "xanim 0.1.0 (git …)\n…"
  const std::string ours = version_text.substr(6, version_text.find('\n') - 6);
  EXPECT_EQ(j["xanim"], ours);
  const nlohmann::json timeline =
      nlohmann::json::parse(xanim::test::read_bytes(dir / "refs/timeline.json"));
  EXPECT_EQ(timeline["xanim"], ours);
  r = with({});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(contains(r.err, "were made by")) << r.err;
  j["xanim"] = "0.0.1 (git 000000000000)";
  write_text(dir / "refs/check.json", j.dump(2));
  r = with({});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "note: the references in " + (dir / "refs") +
                                  " were made by xanim 0.0.1 (git 000000000000), this is xanim " +
                                  ours))
      << r.err;
}

TEST(CliCheck, ReferencesKeepTheirSettingsInCheckJson) {
  TempDir dir;
  const fs::path work = dir.path() / "it's here";
  fs::create_directories(work);
  const std::string model = (work / "a.x").string();
  xanim::test::write(model, animated());
  const std::string refs = (work / "ci refs").string();
  const std::string check_json = refs + "/check.json";
  const std::string report = (work / "report").string();
  auto check = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"check", model, "--refs", refs, "--report", report};
    args.insert(args.end(), extra.begin(), extra.end());
    return xanim(args);
  };
  CliRun r = check({"--size", "32x18", "--spp", "1", "--frames", "0-6x3", "--key-dir", "-1,1,-1",
                    "--fail", "0.01", "--turntable", "90", "--update"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "wrote 3 references, timeline.json and check.json")) << r.out;
  nlohmann::json j = nlohmann::json::parse(xanim::test::read_bytes(check_json));
  EXPECT_EQ(j["schema"], "xanim-check/1");
  EXPECT_EQ(j["input"], model);
  EXPECT_EQ(j["references"],
            nlohmann::json::parse(
                R"({"files": "a.####.exr", "frames": "0-6x3", "size": "32x18", "spp": 1,
                    "sampler": "sobol"})"));
  const nlohmann::json& flags = j["flags"];
  EXPECT_EQ(flags["size"], "32x18");
  EXPECT_EQ(flags["spp"], 1);
  EXPECT_EQ(flags["frames"], "0-6x3");
  EXPECT_EQ(flags["key-dir"], "-1,1,-1");
  EXPECT_EQ(flags["turntable"], 90);
  EXPECT_EQ(flags["fail"], 0.01);
  EXPECT_EQ(flags["channels"], "R,G,B,A");  // comparison settings are kept even when defaulted
  EXPECT_EQ(flags["failpercent"], 0.02);
  EXPECT_FALSE(flags.contains("report"));  // where things go is not a setting
  // The update writes the report too: the new references as thumbnails, for review.
  std::string html = xanim::test::read_bytes(work / "report/report.html");
  EXPECT_TRUE(contains(html, "3 references written")) << html;
  for (const char* k : {"0000", "0003", "0006"}) {
    EXPECT_TRUE(contains(html, "png/a." + std::string(k) + ".thumb.png")) << k;
    EXPECT_TRUE(fs::exists(work / ("report/png/a." + std::string(k) + ".thumb.png"))) << k;
  }

  // No flag given: every setting comes from check.json.
  r = check({});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "check: 3 frames, 0 failing")) << r.out;
  // The same values spelled otherwise agree; other values are refused, naming both.
  EXPECT_EQ(check({"--fail", "1e-2", "--spp", "1"}).code, 0);
  r = check({"--size", "64x36"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.err, check_json + ":")) << r.err;
  EXPECT_TRUE(contains(r.err,
                       "size is 32x18, --size gives 64x36; run with --update to make new "
                       "references"))
      << r.err;
  r = check({"--camera-from", "0,0,10"});  // an explicit camera cannot turn
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "turntable is 90, which --camera-from cannot be combined with"))
      << r.err;
  // --frames chooses frames to check: never a contradiction.
  r = check({"--frames", "3"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "check: 1 frames, 0 failing")) << r.out;

  // A regression: the printed command, pasted into a shell, makes references the plain check
  // then passes; check.json keeps that very command.
  XFile moved = animated();
  moved.sets[0].animations[0].translation = {{0, {-1, 0, 0}}, {30, {-1, 1, 0}}, {60, {-1, 0, 0}}};
  xanim::test::write(model, moved);
  r = check({});
  ASSERT_EQ(r.code, 1) << r.out << r.err;
  const std::string marker = "to make these frames the references: ";
  ASSERT_TRUE(contains(r.out, marker)) << r.out;
  const std::size_t at = r.out.find(marker) + marker.size();
  const std::string printed = r.out.substr(at, r.out.find('\n', at) - at);
  std::string quoted = refs;  // as a shell reads it in single quotes
  for (std::size_t p = quoted.find('\''); p != std::string::npos; p = quoted.find('\'', p + 4)) {
    quoted.replace(p, 1, "'\\''");
  }
  EXPECT_TRUE(contains(printed, "--refs '" + quoted + "' ")) << printed;
  EXPECT_TRUE(contains(printed, "--key-dir=-1,1,-1")) << printed;
  EXPECT_TRUE(contains(printed, "--frames 0-6x3")) << printed;
  EXPECT_EQ(report_update_command(work / "report/report.html"), printed);
  std::string log;
  ASSERT_EQ(run_shell(dir.path(), with_binary(printed), &log), 0) << printed << "\n" << log;
  r = check({});
  EXPECT_EQ(r.code, 0) << printed << "\n" << r.out << r.err;
  j = nlohmann::json::parse(xanim::test::read_bytes(check_json));
  EXPECT_EQ(j["command"], printed);

  // --update: a flag given wins, the rest is kept.
  r = check({"--size", "48x27", "--update"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  j = nlohmann::json::parse(xanim::test::read_bytes(check_json));
  EXPECT_EQ(j["flags"]["size"], "48x27");
  EXPECT_EQ(j["flags"]["spp"], 1);
  EXPECT_EQ(j["flags"]["frames"], "0-6x3");
  EXPECT_EQ(check({}).code, 0);

  // A damaged file, another schema, a flag it cannot hold, a value its flag refuses: input
  // errors naming the file, line and column, before anything is rendered.
  const std::string kept = xanim::test::read_bytes(check_json);
  const std::pair<std::string, std::string> bad[] = {
      {"{\n  \"schema\": \"xanim-check/1\",\n  \"flags\": {\"size\": \n}\n}\n", ":4:1: "},
      {R"({"schema": "xanim-check/2"})",
       ":1:12: schema: is \"xanim-check/2\"; this xanim reads "
       "xanim-check/1"},
      {"{\"schema\": \"xanim-check/1\",\n \"flags\": {\"sizee\": \"1x1\"}}",
       ":2:21: flags.sizee: not a flag that check.json keeps (xanim check has no --sizee)"},
      {"{\"schema\": \"xanim-check/1\",\n \"flags\": {\"size\": \"32y18\"}}",
       ":2:20: flags.size: "},
  };
  for (const auto& [text, message] : bad) {
    write_text(check_json, text);
    r = check({});
    EXPECT_EQ(r.code, 3) << text << "\n" << r.out;
    EXPECT_TRUE(contains(r.err, "xanim check: " + check_json + message)) << text << "\n" << r.err;
    EXPECT_FALSE(contains(r.out, "check: frames")) << "rendered before the error";
  }
  write_text(check_json, kept);
}

// Friction (issue 29): every string of the report that comes from a file is text. A model whose
// file name is markup, with a texture named as a script (its "not found" warning reaches the
// report), gives a report in which Chromium finds only what the report wrote: its one script,
// no element or handler of the names', the names shown as written.
// Motion blur (issue 22) through the verbs: a check's references keep the shutter in
// check.json, so a check without the flags renders with blur and passes, and one that asks
// for no blur is told the references have it; the page renders its frames with blur, as the
// EXR's header read by OIIO's iinfo says.
TEST(CliCheck, ReferencesMadeWithBlurKeepTheShutter) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const std::string refs = dir / "refs";
  auto check = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"check", dir / "a.x", "--refs", refs, "--report",
                                     dir / "report"};
    args.insert(args.end(), extra.begin(), extra.end());
    return xanim(args);
  };
  CliRun r = check({"--size", "32x18", "--spp", "1", "--frames", "2", "--shutter", "0.5",
                    "--shutter-position", "end", "--motion-steps", "4", "--update"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json flags =
      nlohmann::json::parse(xanim::test::read_bytes(refs + "/check.json"))["flags"];
  EXPECT_EQ(flags["shutter"], 0.5);
  EXPECT_EQ(flags["shutter-position"], "end");
  EXPECT_EQ(flags["motion-steps"], 4);
  r = check({});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  r = check({"--shutter", "0"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "shutter is 0.5, --shutter gives 0")) << r.err;

  write_text(dir / "s.json", R"({"model": "a.x", "timeline": {"fps": 4, "frames": "0-1"},
    "render": {"size": "32x18", "spp": 1, "shutter": 1, "camera_blur": true}})");
  r = xanim({"page", dir / "s.json", "-o", dir / "pg", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  int status = 0;
  const std::string header =
      xanim::test::shell_output("iinfo -v '" + (dir / "pg/frames/s.0001.exr") + "'", &status);
  EXPECT_EQ(status, 0) << header;
  EXPECT_TRUE(contains(header, "xanim:shutter: \"1 center, 3 steps, camera blur\"")) << header;
}

// The sampler (issue 25): references record theirs (check.json's references.sampler, the EXRs'
// xanim:sampler as OIIO's iinfo reads it, absent for stratified), and a check renders with it;
// references whose check.json predates the field were stratified and keep passing after the
// default became sobol, and a --sampler that contradicts them is refused, naming the flag.
TEST(CliCheck, ReferencesKeepTheirSampler) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const std::string refs = dir / "refs";
  auto check = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"check", dir / "a.x", "--refs",
                                     refs,    "--report",  dir / "report"};
    args.insert(args.end(), extra.begin(), extra.end());
    return xanim(args);
  };
  CliRun r = xanim({"render", dir / "a.x", "--sampler", "halton"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "'halton' is not a sampler: expected sobol or stratified")) << r.err;

  r = check({"--size", "32x18", "--spp", "1", "--frames", "2", "--update"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  nlohmann::json json = nlohmann::json::parse(xanim::test::read_bytes(refs + "/check.json"));
  EXPECT_EQ(json["references"]["sampler"], "sobol");
  int status = 0;
  std::string header = xanim::test::shell_output("iinfo -v '" + refs + "/a.0002.exr'", &status);
  EXPECT_EQ(status, 0) << header;
  EXPECT_TRUE(contains(header, "xanim:sampler: \"sobol\"")) << header;
  r = check({"--sampler", "stratified"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "sampler is sobol, --sampler gives stratified")) << r.err;

  // References as an older xanim made them: stratified, and no sampler in check.json.
  r = check({"--sampler", "stratified", "--update"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  header = xanim::test::shell_output("iinfo -v '" + refs + "/a.0002.exr'", &status);
  EXPECT_FALSE(contains(header, "xanim:sampler")) << header;
  json = nlohmann::json::parse(xanim::test::read_bytes(refs + "/check.json"));
  json["references"].erase("sampler");
  json["flags"].erase("sampler");
  write_text(refs + "/check.json", json.dump(2));
  r = check({});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  r = check({"--sampler", "sobol"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "sampler is stratified, --sampler gives sobol; run with --update"))
      << r.err;
  // Without check.json at all, the note names the flag the references need.
  std::filesystem::remove(refs + "/check.json");
  r = check({"--size", "32x18", "--spp", "1", "--frames", "2"});
  EXPECT_TRUE(contains(r.out + r.err, "give --sampler stratified")) << r.out << r.err;
}

TEST(CliCheck, HostileNamesInTheReportStayText) {
  TempDir dir;
  const std::string name = "<img src=q onerror=document.body.dataset.pwned=1>";
  XFile f = animated();
  xanim::test::XMaterial hostile;
  hostile.texture = "</script><script>document.body.dataset.pwned=2</script>.png";
  f.frames[0].children[0].meshes[0].materials = {hostile};
  f.frames[0].children[0].meshes[0].uvs.assign(f.frames[0].children[0].meshes[0].positions.size(),
                                               glm::dvec2(0.5));
  xanim::test::write(dir / (name + ".x"), f);
  CliRun r = xanim({"check", dir / (name + ".x"), "--refs", dir / "refs", "--size", "16x12",
                    "--spp", "1", "--frames", "0-1", "--report", dir / "report"});
  EXPECT_EQ(r.code, 3) << r.out << r.err;                      // no references yet
  EXPECT_TRUE(contains(r.err, "</script><script>")) << r.err;  // the warning, as the loader says it
  const std::string dom_file = dir / "dom.html";
  ASSERT_EQ(std::system(("timeout 120 chromium --headless --no-sandbox --disable-gpu --dump-dom "
                         "'file://" +
                         (dir / "report/report.html") + "' > '" + dom_file + "' 2>/dev/null")
                            .c_str()),
            0);
  const std::string dom = xanim::test::read_bytes(dom_file);
  ASSERT_TRUE(contains(dom, "id=\"summary\">2 frames")) << dom.substr(0, 2000);
  EXPECT_FALSE(contains(dom, "pwned=\"")) << dom;  // no script ran
  std::size_t scripts = 0;
  for (std::size_t p = dom.find("<script"); p != std::string::npos;
       p = dom.find("<script", p + 1)) {
    ++scripts;
  }
  EXPECT_EQ(scripts, 1u) << dom;
  EXPECT_FALSE(contains(dom, "<img src=\"q\"")) << dom;
  EXPECT_FALSE(contains(dom, "onerror=\"")) << dom;
  // The names as text: the title, the frames' notes and the warning.
  EXPECT_TRUE(contains(dom,
                       "<title>xanim check: &lt;img src=q onerror=document.body.dataset."
                       "pwned=1&gt;</title>"))
      << dom.substr(0, 2000);
  EXPECT_TRUE(contains(dom, "&lt;/script&gt;&lt;script&gt;document.body.dataset.pwned=2")) << dom;
}

// --frames takes lists and steps as Blender, Nuke and oiiotool do; a farm needs a range.
TEST(CliRender, FrameListsAndSteps) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  CliRun r = xanim({"render", dir / "a.x", "--size", "16x12", "--spp", "1", "--frames",
                    "1,5,9-10,20-30x5", "--out", dir / "f.####.exr"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "rendering frames 1,5,9-10,20,25,30 (7 frames)")) << r.out;
  std::set<std::string> written;
  for (const fs::directory_entry& e : fs::directory_iterator(dir.path())) {
    if (e.path().extension() == ".exr") written.insert(e.path().filename().string());
  }
  EXPECT_EQ(written, (std::set<std::string>{"f.0001.exr", "f.0005.exr", "f.0009.exr", "f.0010.exr",
                                            "f.0020.exr", "f.0025.exr", "f.0030.exr"}));
  r = xanim({"render", dir / "a.x", "--frames", "1,,2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "frame list '1,,2': '': an empty item")) << r.err;
  r = xanim({"render", dir / "a.x", "--frames", "1,5", "--preview", dir / "p.mp4"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "not a frame list")) << r.err;
  r = xanim({"chunks", dir / "a.x", "--chunk", "4", "--frames", "1,5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "give --frames A-B, not a frame list")) << r.err;
}

TEST(CliAssemble, NeedsAFarmFolderWithEveryFrame) {
  TempDir dir;
  CliRun r = xanim({"assemble", dir / "o"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "farm.json")) << r.err;
  EXPECT_TRUE(contains(r.err, "--skip-existing")) << r.err;
}

TEST(CliRender, FlagsAreValidatedBeforeAnyWork) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const std::string out = dir / "o/a.####.exr";
  struct Case {
    std::vector<std::string> flags;
    std::string message;
  };
  const Case cases[] = {
      {{"--frames", "5-2"}, "inverted"},
      {{"--frames", ""}, "frame list '': no frames"},
      {{"--frames", "0-3", "--duration", "2"}, "excludes"},
      {{"--size", "0x10"}, "WIDTHxHEIGHT"},
      {{"--spp", "0"}, "spp"},
      {{"--fps", "0"}, "fps"},
      {{"--camera-to", "0,0,0"}, "camera-from"},
      {{"--camera-from", "0,0,-5", "--turntable", "90"}, "excludes"},
      {{"--camera-from", "1,2"}, "X,Y,Z"},
      {{"--elevation", "95"}, "elevation"},
      {{"--pixel", "3,4", "--png"}, "excludes"},
      {{"--ground", "mud"}, "ground"},
      {{"--preview", dir / "p.avi"}, "must end in .mp4 or .gif"},
      {{"--preview", dir / "p.gif", "--preview", dir / "p.gif"}, "given twice"},
      {{"--preview", dir / "p.gif", "--fps", "2000"}, "fps"},
      {{"--fps", "30000/0"}, "fraction such as 30000/1001"},
      {{"--tiles", "6"}, "requires --contact-sheet"},
      {{"--contact-sheet", dir / "s.png", "--tiles", "0"}, "--tiles"},
      {{"--contact-sheet", dir / "s.png", "--tile-size", "8"}, "--tile-size"},
      {{"--up-axis", "Z"}, "--up-axis: 'Z' is not an axis: expected one of +Y, -Y, +Z, -Z, +X, -X"},
      {{"--up-axis", "+W"}, "--up-axis"},
      {{"--compression", "zip2"}, "not an EXR compression: expected auto or one of none, rle"},
      {{"--out", dir / "a.png"}, ".exr"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"render", dir / "a.x"};
    if (c.flags[0] != "--out") args.insert(args.end(), {"--out", out});
    args.insert(args.end(), c.flags.begin(), c.flags.end());
    const CliRun r = xanim(args);
    EXPECT_EQ(r.code, 2) << c.flags[0] << ": " << r.err;
    EXPECT_TRUE(contains(r.err, c.message)) << c.flags[0] << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "o"));
}

TEST(CliRender, InputAndOutputErrorsHaveTheirExitCodes) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  CliRun r = xanim({"render", dir / "a.x", "--set", "Run", "--out", dir / "a.####.exr"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "no animation set named \"Run\" (the model has: \"Slide\")"))
      << r.err;
  xanim::test::write_text(dir / "file", "x");
  r = xanim({"render", dir / "a.x", "--out", dir / "file/a.####.exr"});
  EXPECT_EQ(r.code, 4);
  EXPECT_TRUE(contains(r.err, "cannot create output folder")) << r.err;
  fs::create_directories(dir / "o/a.0001.exr");  // frame 1 cannot be written
  r = xanim({"render", dir / "a.x", "--frames", "0-2", "--size", "16x16", "--spp", "1", "--out",
             dir / "o/a.####.exr"});
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.err, "xanim render: frame 1: ")) << r.err;
  r = xanim({"render", dir / "a.x", "--out", dir / "one.exr"});  // 60 frames, one name
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "placeholder")) << r.err;
}

// --texture-path DIR (repeatable): extra folders searched for textures after the model's own.
// A uniform texture (a PPM of 8-bit sRGB (200, 100, 50)) lives in a folder apart from the
// model. Shading is linear in the albedo (no specular or emissive here), so with the same seed
// the textured centre pixel is the untextured one times the texel decoded from sRGB, channel
// by channel; EXR half precision bounds the error at ~1e-3 relative.
// --anim on render (issue 13): the clip's sets are there for --set, and a clip that cannot be
// used stops the job before any frame, naming it.
TEST(CliRender, AnimAddsTheClipsSetsBeforeSetChoosesOne) {
  TempDir dir;
  CliRun r =
      xanim({"render", clip("clips.x"), "--anim", clip("wave.x"), "--set", "Wave", "--frames",
             "0-1", "--size", "32x18", "--spp", "1", "--quiet", "--out", dir / "f.####.exr"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "f.0001.exr"));
  const nlohmann::json tl = nlohmann::json::parse(xanim::test::read_bytes(dir / "timeline.json"));
  EXPECT_EQ(tl["frames"][0]["tracks"][0]["set"], "Wave") << tl.dump();
  r = xanim({"render", clip("clips.x"), "--anim", dir / "gone.x", "--frames", "0", "--size",
             "32x18", "--spp", "1", "--quiet", "--out", dir / "g.####.exr"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, dir / "gone.x")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "g.0000.exr"));
}

// Issue 29, warnings: one line per animation file first; the warnings that matter (a texture
// not found, a defaulted rate) are never cut from a long list, which ends by counting what it
// hid, by kind. The model: a textured wall whose texture is nowhere; the clip: no
// AnimTicksPerSecond, one animation of the wall and 30 of frames the model lacks.
TEST(CliWarnings, EachAnimationFileIsSummarisedFirstAndImportantWarningsAreNeverHidden) {
  TempDir dir;
  xanim::test::write(dir / "wall.x", quad_with_file_problems());
  std::string clip_text = "xof 0303txt 0032\nAnimationSet Sway {\n";
  clip_text += " Animation { { Root } AnimationKey { 2; 2; 0;3; 0,0,0;;, 4800;3; 1,0,0;;; } }\n";
  for (int i = 0; i < 30; ++i) {
    clip_text +=
        " Animation { { Ghost" + std::to_string(i) + " } AnimationKey { 2; 1; 0;3; 0,0,0;;; } }\n";
  }
  clip_text += "}\n";
  write_text(dir / "sway.x", clip_text);
  CliRun r = xanim({"render", dir / "wall.x", "--anim", dir / "sway.x", "--frames", "0", "--size",
                    "16x9", "--spp", "1", "--quiet", "--out", dir / "f.exr"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.starts_with("animation file: " + (dir / "sway.x") +
                                ": 1 of 31 animations "
                                "bind to " +
                                (dir / "wall.x") +
                                "'s frames; 30 of 32 keys drive "
                                "nothing (Ghost0, Ghost1, Ghost2, Ghost3, Ghost4 and 25 more "
                                "name no frame)\n"))
      << r.err;
  // The important ones come before the details, however many details there are.
  const std::size_t texture = r.err.find("texture 'maps\\nowhere.png' not found");
  const std::size_t ticks = r.err.find(dir / "sway.x" + ": no AnimTicksPerSecond");
  const std::size_t first_detail = r.err.find("'Ghost0'");
  ASSERT_NE(texture, std::string::npos) << r.err;
  ASSERT_NE(ticks, std::string::npos) << r.err;
  ASSERT_NE(first_detail, std::string::npos) << r.err;
  EXPECT_LT(texture, first_detail);
  EXPECT_LT(ticks, first_detail);
  EXPECT_TRUE(contains(r.err, "--ticks-per-second")) << r.err;
  // 31 details (the zero normal, then the 30 unbound animations): 20 shown, 11 counted.
  const std::multiset<std::string> shown = stderr_warnings(r.err);
  EXPECT_EQ(shown.size(), 2u + 20u + 1u) << r.err;
  EXPECT_TRUE(contains(r.err,
                       "warning: ... and 11 more warnings (11 missing_animation_target); "
                       "`xanim info` lists every loader warning"))
      << r.err;
  // info lists every one, and the same summary.
  CliRun info = xanim({"info", dir / "wall.x", "--anim", dir / "sway.x"});
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_TRUE(contains(info.out, "animation files: 1\n  " + (dir / "sway.x") + ": 1 of 31"))
      << info.out;
  EXPECT_EQ(info_text_warnings(info.out).size(), 2u + 31u) << info.out;
  // timeline prints render's summary line first too, on stderr: its JSON and CSV stay clean.
  const std::string summary = r.err.substr(0, r.err.find('\n') + 1);
  for (const char* format : {"--json", "--csv"}) {
    SCOPED_TRACE(format);
    CliRun tl =
        xanim({"timeline", dir / "wall.x", "--anim", dir / "sway.x", "--frames", "0-1", format});
    ASSERT_EQ(tl.code, 0) << tl.err;
    EXPECT_TRUE(tl.err.starts_with(summary)) << tl.err;
    EXPECT_FALSE(contains(tl.out, "animation file")) << tl.out;
    if (std::string(format) == "--json") {
      EXPECT_TRUE(nlohmann::json::accept(tl.out)) << tl.out;
    } else {
      EXPECT_TRUE(tl.out.starts_with("frame,")) << tl.out;
    }
  }
}

// Issue 29: an animation file in which nothing binds is an input error on every verb that takes
// --anim, and on merge, unless --allow-unbound (documented in each one's --help).
TEST(CliWarnings, AnAnimationFileThatBindsNothingNeedsAllowUnbound) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  write_text(dir / "legs.x", R"(xof 0303txt 0032
AnimTicksPerSecond { 30; }
AnimationSet Kick { Animation { { LeftLeg } AnimationKey { 2; 2; 0;3; 0,0,0;;, 30;3; 1,0,0;;; } } }
)");
  const std::vector<std::vector<std::string>> runs = {
      {"info", dir / "a.x", "--anim", dir / "legs.x"},
      {"timeline", dir / "a.x", "--anim", dir / "legs.x", "--frames", "0-1"},
      {"render", dir / "a.x", "--anim", dir / "legs.x", "--frames", "0", "--size", "16x9", "--spp",
       "1", "--quiet", "--out", dir / "f.exr"},
      {"merge", dir / "a.x", dir / "legs.x", "-o", dir / "m.x"}};
  for (std::vector<std::string> args : runs) {
    SCOPED_TRACE(args[0]);
    CliRun r = xanim(args);
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_TRUE(contains(r.err, dir / "legs.x" + ": none of its 1 animations names a frame"))
        << r.err;
    EXPECT_TRUE(contains(r.err, "--allow-unbound")) << r.err;
    EXPECT_FALSE(fs::exists(args[0] == "merge" ? dir / "m.x" : dir / "f.exr"))
        << "written before the error";
    args.push_back("--allow-unbound");
    r = xanim(args);
    EXPECT_EQ(r.code, 0) << r.err;
  }
  // farm slurm takes the render flags (its --help points to render's).
  for (const char* verb : {"render", "page", "timeline", "info", "check", "chunks", "merge"}) {
    SCOPED_TRACE(verb);
    CliRun help = xanim({verb, "--help"});
    EXPECT_TRUE(contains(help.out, "--allow-unbound")) << help.out;
    if (std::string(verb) != "merge") {
      EXPECT_TRUE(contains(help.out, "FILE[@TPS]")) << help.out;
    }
  }
}

// Issue 29: --anim FILE@TPS gives one file its rate; a name with an '@' stays usable.
TEST(CliWarnings, AnimFileAtTicksPerSecond) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const std::string clip_text = R"(xof 0303txt 0032
AnimationSet Reach { Animation { { Box } AnimationKey { 2; 2; 0;3; 0,0,0;;, 90;3; 1,0,0;;; } } }
)";
  write_text(dir / "reach.x", clip_text);
  write_text(dir / "odd@30", clip_text);
  CliRun r = xanim({"info", dir / "a.x", "--anim", dir / "reach.x" + "@30", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["animation_sets"][1]["period_s"].get<double>(), 3.0);
  EXPECT_EQ(j["animation_sets"][1]["ticks_per_second_overridden"], true);
  // Without the rate: D3DX's 4800, and the warning says how to give one.
  r = xanim({"info", dir / "a.x", "--anim", dir / "reach.x"});
  EXPECT_TRUE(contains(r.out, "--anim " + (dir / "reach.x") + "@T")) << r.out;
  // The file "odd@30": named with a trailing '@'; without it the '@30' is read as a rate.
  r = xanim({"info", dir / "a.x", "--anim", dir / "odd@30" + "@", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["animation_sets"][1]["file"], dir / "odd@30");
  r = xanim({"info", dir / "a.x", "--anim", dir / "odd@30"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "write '" + (dir / "odd@30") + "@'")) << r.err;
  EXPECT_EQ(xanim({"info", dir / "a.x", "--anim", dir / "reach.x" + "@0"}).code, 2);
  // merge takes the same syntax.
  r = xanim({"merge", dir / "a.x", dir / "reach.x" + "@30", "-o", dir / "m.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "Reach: 3 s at 30 ticks/s")) << r.out;
}

// Issue 29 wrong result 7: a set whose one constant curve has a key far past every other
// curve's last key plays, then holds still; info and render both say which curve and why.
TEST(CliWarnings, InfoAndRenderNameTheCurveThatSetsTheFreezingPeriod) {
  TempDir dir;
  XFile f = animated();  // Slide: Box moves over ticks 0-60 at 30/s
  f.sets[0].animations.push_back({"Root", {}, {{0, {0, 0, 0}}, {90, {0, 0, 0}}}, {}});
  xanim::test::write(dir / "freeze.x", f);
  const std::string expected = "AnimationSet 'Slide': animation 'Root' sets its period of 3 s";
  CliRun info = xanim({"info", dir / "freeze.x"});
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_TRUE(contains(info.out, "period: " + (dir / "freeze.x"))) << info.out;
  EXPECT_TRUE(contains(info.out, expected)) << info.out;
  EXPECT_TRUE(contains(info.out, "so for the last 33 % of every loop nothing moves")) << info.out;
  CliRun render = xanim({"render", dir / "freeze.x", "--frames", "0", "--size", "16x9", "--spp",
                         "1", "--quiet", "--out", dir / "f.exr"});
  ASSERT_EQ(render.code, 0) << render.err;
  EXPECT_TRUE(contains(render.err, "warning: " + (dir / "freeze.x"))) << render.err;
  EXPECT_TRUE(contains(render.err, expected)) << render.err;
}

TEST(CliRender, TexturePathFindsTexturesElsewhere) {
  TempDir dir;
  fs::create_directories(dir.path() / "model");
  fs::create_directories(dir.path() / "maps");
  std::string ppm = "P6 4 4 255\n";
  for (int i = 0; i < 16; ++i) ppm += std::string{'\xc8', '\x64', '\x32'};
  write_text(dir.path() / "maps" / "wall.ppm", ppm);
  XFile f;
  xanim::test::XMesh quad = xanim::test::quad(1.0);
  xanim::test::XMaterial m;
  m.rgba = {0.5, 0.5, 0.5, 1.0};
  m.texture = "wall.ppm";
  quad.materials = {m};
  f.frames.push_back({"Wall", glm::dmat4(1.0), {quad}, {}});
  xanim::test::write(dir.path() / "model" / "wall.x", f);
  const std::vector<std::string> common = {"render",   (dir.path() / "model" / "wall.x").string(),
                                           "--frames", "0",
                                           "--size",   "33x33",
                                           "--spp",    "2",
                                           "--quiet"};
  auto run = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--out", dir / out});
    args.insert(args.end(), extra.begin(), extra.end());
    return xanim(args);
  };
  CliRun r = run("plain.exr", {});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "texture 'wall.ppm' not found")) << r.err;
  r = run("textured.exr", {"--texture-path", dir / "nowhere", "--texture-path", dir / "maps"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, dir / "nowhere")) << r.err;
  r = run("textured.exr", {"--texture-path", dir / "model", "--texture-path", dir / "maps"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(contains(r.err, "wall.ppm")) << r.err;
  const auto plain = xanim::test::read_exr(dir / "plain.exr");
  const auto textured = xanim::test::read_exr(dir / "textured.exr");
  ASSERT_TRUE(plain && textured);
  const std::size_t centre = 16 * 33 + 16;
  auto srgb_to_linear = [](double v) {
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  const double texel[3] = {srgb_to_linear(200 / 255.0), srgb_to_linear(100 / 255.0),
                           srgb_to_linear(50 / 255.0)};
  for (int c = 0; c < 3; ++c) {
    const double base = plain->rgba[centre][c];
    ASSERT_GT(base, 0.01) << c;
    EXPECT_NEAR(textured->rgba[centre][c] / base, texel[c], 2e-3 + 2e-3 * texel[c]) << c;
  }
}

// README (materials): alpha is drawn as Direct3D 9 draws it by default, with alpha blending
// off: a wall whose material has alpha 0 is solid, and the warning names --alpha-blend; with
// the flag, or a scene file's "render": {"alpha_blend": true}, it is not there at all.
TEST(CliRender, AlphaBlendComesFromTheFlagOrTheSceneFile) {
  TempDir dir;
  XFile f;
  xanim::test::XMesh quad = xanim::test::quad(1.0);
  xanim::test::XMaterial m;
  m.rgba = {0.5, 0.5, 0.5, 0.0};
  quad.materials = {m};
  f.frames.push_back({"Wall", glm::dmat4(1.0), {quad}, {}});
  xanim::test::write(dir / "wall.x", f);
  const std::vector<std::string> small = {"--frames", "0",        "--size", "16x16",  "--spp",
                                          "1",        "--ground", "none",   "--quiet"};
  auto coverage_of = [&](std::vector<std::string> args, const std::string& out,
                         const std::string& said) {
    args.insert(args.end(), small.begin(), small.end());
    args.insert(args.end(), {"--out", dir / out});
    const CliRun r = xanim(args);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(contains(r.err, "every material its faces use has diffuse alpha 0")) << r.err;
    EXPECT_TRUE(contains(r.err, said)) << r.err;
    const auto img = xanim::test::read_exr(dir / out);
    return img ? xanim::test::coverage(*img) : -1.0;
  };
  EXPECT_GT(coverage_of({"render", dir / "wall.x"}, "solid.exr", "drawn opaque"), 50.0);
  EXPECT_EQ(coverage_of({"render", dir / "wall.x", "--alpha-blend"}, "flag.exr",
                        "nothing of the model is seen"),
            0.0);
  write_text(dir / "s.json", R"({"model": "wall.x", "render": {"alpha_blend": true}})");
  EXPECT_EQ(coverage_of({"render", dir / "s.json"}, "scene.exr", "nothing of the model is seen"),
            0.0);
  const CliRun help = xanim({"render", "--help"});
  EXPECT_TRUE(contains(help.out, "--alpha-blend")) << help.out;
  // One list of loader warnings: info says what render says, in text and JSON.
  const CliRun info = xanim({"info", dir / "wall.x"});
  EXPECT_EQ(info.code, 0) << info.err;
  EXPECT_TRUE(contains(info.out, "every material its faces use has diffuse alpha 0")) << info.out;
  const CliRun json = xanim({"info", dir / "wall.x", "--json"});
  EXPECT_TRUE(contains(json.out, "\"kind\": \"transparent\"")) << json.out;
}

TEST(CliRender, PixelPrintsTheSamples) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const CliRun r = xanim({"render", dir / "a.x", "--frames", "15", "--size", "32x24", "--spp", "4",
                          "--pixel", "16,12", "--out", dir / "a.####.exr"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "pixel 16,12 of frame 15")) << r.out;
  EXPECT_TRUE(contains(r.out, "sample 3:")) << r.out;
  EXPECT_TRUE(contains(r.out, "depth")) << r.out;  // frame 15: the box is at x = 0, centred
  EXPECT_TRUE(contains(r.out, "pixel rgba")) << r.out;
  EXPECT_TRUE(dir.entries().size() == 1u) << "--pixel writes no file";
  const CliRun outside = xanim(
      {"render", dir / "a.x", "--size", "32x24", "--pixel", "40,0", "--out", dir / "a.####.exr"});
  EXPECT_EQ(outside.code, 2);
  EXPECT_TRUE(contains(outside.err, "outside the 32x24 image")) << outside.err;
}

// A render killed by a signal leaves only complete frames under final names; rerunning with
// --skip-existing completes the range, and the frames equal an uninterrupted render's.
TEST(CliRender, KilledRenderResumesWithSkipExisting) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const std::vector<std::string> args = {"render",    dir / "a.x", "--frames", "0-29",
                                         "--size",    "160x120",   "--spp",    "16",
                                         "--threads", "1",         "--out",    dir / "o/a.####.exr",
                                         "--quiet"};
  const pid_t pid = spawn(args, dir / "log.out", dir / "log.err");
  ASSERT_GT(pid, 0);
  // Wait for a few finished frames, then kill without warning.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  auto finished = [&] {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir / "o", ec)) {
      n += e.path().filename().string()[0] != '.';
    }
    return n;
  };
  while (finished() < 3 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait(pid), 128 + SIGKILL) << "the render finished before it could be killed";
  int complete = 0;
  for (const auto& e : fs::directory_iterator(dir / "o")) {
    const std::string name = e.path().filename().string();
    if (name[0] == '.') continue;  // a temporary: not a final name
    std::string error;
    const auto img = xanim::test::read_exr(e.path(), &error);
    ASSERT_TRUE(img.has_value()) << name << " is not a complete EXR: " << error;
    EXPECT_EQ(img->width, 160);
    ++complete;
  }
  EXPECT_GE(complete, 3);
  EXPECT_LT(complete, 30);

  // The same command without --quiet (to see the summary), plus --skip-existing.
  std::vector<std::string> resume(args.begin(), args.end() - 1);
  resume.push_back("--skip-existing");
  const CliRun r = xanim(resume);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "skipped " + std::to_string(complete))) << r.out;
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "o")) {
    const std::string name = e.path().filename().string();
    EXPECT_NE(name[0], '.') << "temporary left behind: " << name;
    frames += e.path().extension() == ".exr";
  }
  EXPECT_EQ(frames, 30);
  EXPECT_TRUE(fs::exists(dir / "o/timeline.json"));  // the resumed run's timeline covers them all
  // A resumed frame equals the same frame of an uninterrupted render of that chunk, with no
  // extra flag: the automatic camera frames the shot, whatever frames are rendered.
  const CliRun again = xanim({"render", dir / "a.x", "--frames", "28-29", "--size", "160x120",
                              "--spp", "16", "--out", dir / "p/a.####.exr", "--quiet"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(xanim::test::read_bytes(dir / "o/a.0029.exr") ==
              xanim::test::read_bytes(dir / "p/a.0029.exr"));
}

// --skip-existing keeps a frame only when its EXR is whole and this job's: a frame cut short (a
// copy interrupted) and another job's frame under the same name (2 spp, not 1) are rendered
// again, the progress line says why, and the preview movie gets every frame.
TEST(CliRender, SkipExistingRendersTruncatedAndOtherJobsFramesAgain) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  auto job = [&](const std::string& spp, const std::string& frames, const std::string& out) {
    return std::vector<std::string>{"render", dir / "a.x", "--frames", frames,  "--size",
                                    "32x24",  "--spp",     spp,        "--out", out};
  };
  std::vector<std::string> args = job("1", "0-5", dir / "fresh/a.####.exr");
  args.push_back("--quiet");
  ASSERT_EQ(xanim(args).code, 0);
  args = job("1", "0-5", dir / "o/a.####.exr");
  args.push_back("--quiet");
  ASSERT_EQ(xanim(args).code, 0);
  const std::string frame2 = xanim::test::read_bytes(dir / "o/a.0002.exr");
  write_text(dir / "o/a.0002.exr", frame2.substr(0, frame2.size() / 2));
  args = job("2", "4", dir / "other/a.####.exr");
  args.push_back("--quiet");
  ASSERT_EQ(xanim(args).code, 0);
  fs::copy_file(dir / "other/a.0004.exr", dir / "o/a.0004.exr",
                fs::copy_options::overwrite_existing);

  args = job("1", "0-5", dir / "o/a.####.exr");
  args.insert(args.end(), {"--skip-existing", "--preview", dir / "o/p.mp4"});
  const CliRun r = xanim(args);
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_TRUE(contains(r.out, "rendered 2 frames, skipped 4")) << r.out;
  std::istringstream lines(r.out);
  std::string line2, line4;
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with("frame 2 ")) line2 = line;
    if (line.starts_with("frame 4 ")) line4 = line;
  }
  EXPECT_TRUE(contains(line2, "rendered again")) << r.out;
  EXPECT_TRUE(contains(line2, "damaged")) << r.out;
  EXPECT_TRUE(contains(line4, "rendered again")) << r.out;
  EXPECT_TRUE(contains(line4, "another job")) << r.out;
  EXPECT_TRUE(contains(line4, "xanim:spp is 2 there, 1 in this job")) << r.out;
  for (const char* frame : {"0002", "0004"}) {
    const std::string name = std::string("a.") + frame + ".exr";
    EXPECT_TRUE(xanim::test::read_bytes(fs::path(dir / "o") / name) ==
                xanim::test::read_bytes(fs::path(dir / "fresh") / name))
        << name << " was not rendered again";
  }
  // The movie, as ffprobe reads it: all six frames.
  const std::string probe =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of default=nw=1:nk=1 '" +
      dir / "o/p.mp4" + "' 2>&1";
  std::string frames;
  if (FILE* pipe = ::popen(probe.c_str(), "r")) {
    char buf[128];
    while (std::fgets(buf, sizeof buf, pipe)) frames += buf;
    ::pclose(pipe);
  }
  EXPECT_EQ(frames, "6\n");
}

TEST(CliRender, InterruptStopsBetweenFramesWithItsExitCode) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  const pid_t pid = spawn({"render", dir / "a.x", "--frames", "0-59", "--size", "160x120", "--spp",
                           "16", "--threads", "1", "--out", dir / "o/a.####.exr"},
                          dir / "log.out", dir / "log.err");
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(dir / "o/a.0001.exr") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGTERM);
  EXPECT_EQ(wait(pid), 5);
  EXPECT_TRUE(contains(xanim::test::read_bytes(dir / "log.err"), "interrupted before frame"));
  for (const auto& e : fs::directory_iterator(dir / "o")) {
    EXPECT_NE(e.path().filename().string()[0], '.') << "temporary left after a clean stop";
  }
}
#endif

// --- timeline and scene files ------------------------------------------------------------------

// Python's json module (what most users read the JSON with) loads a timeline whose set name is
// not UTF-8 (Latin-1 "Lan\xE7"): the byte arrives as U+FFFD; the document names its schema.
TEST(CliTimeline, JsonIsUtf8ForAnyNameAndNamesItsSchema) {
  TempDir dir;
  XFile f = animated();
  f.sets[0].name = "Lan\xE7";
  xanim::test::write(dir / "a.x", f);
  const CliRun r = xanim({"timeline", dir / "a.x", "--json", "--frames", "0-1"});
  ASSERT_EQ(r.code, 0) << r.err;
  write_text(dir / "t.json", r.out);
  const std::string cmd =
      "python3 -c 'import json,sys; d=json.load(open(sys.argv[1], encoding=\"utf-8\"));"
      " print(d[\"schema\"], ascii(d[\"frames\"][0][\"tracks\"][0][\"set\"]))' " +
      (dir / "t.json") + " > " + (dir / "py.txt") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << xanim::test::read_bytes(dir / "py.txt");
  EXPECT_EQ(xanim::test::read_bytes(dir / "py.txt"), "xanim-timeline/1 'Lan\\ufffd'\n");
}

TEST(CliTimeline, PrintsTheDocumentedJsonForASceneOrAModel) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  write_text(dir / "s.json", R"({"model": "a.x", // a comment
    "callbacks": {"Slide": [{"time_s": 0.5, "label": "half"}]},
    "events": [{"type": "speed", "track": 0, "speed": 2, "start": 1, "duration": 0}],
    "timeline": {"fps": 4, "frames": "0-7"}})");
  const CliRun scene = xanim({"timeline", dir / "s.json", "--json", "--outputs"});
  ASSERT_EQ(scene.code, 0) << scene.err;
  const auto j = nlohmann::json::parse(scene.out);
  ASSERT_EQ(j["frames"].size(), 8u);
  EXPECT_EQ(j["frames"][2]["callbacks"][0]["label"], "half");
  EXPECT_EQ(j["frames"][2]["callbacks"][0]["global_time"], 0.5);
  EXPECT_EQ(j["frames"][6]["tracks"][0]["speed"], 2.0);
  EXPECT_TRUE(j["frames"][0]["outputs"].contains("Box"));

  const CliRun model = xanim({"timeline", dir / "a.x", "--frames", "2-3", "--fps", "2"});
  ASSERT_EQ(model.code, 0) << model.err;
  EXPECT_TRUE(contains(model.out, "Slide")) << model.out;

  const CliRun csv = xanim({"timeline", dir / "s.json", "--csv", "--plot", dir / "p.svg"});
  ASSERT_EQ(csv.code, 0) << csv.err;
  EXPECT_TRUE(contains(csv.out, "frame,time,global_time")) << csv.out;
  EXPECT_TRUE(contains(xanim::test::read_bytes(dir / "p.svg"), "<svg"));
}

TEST(CliTimeline, BadScenesNameTheFileLineColumnAndField) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  write_text(dir / "s.json", "{\"model\": \"a.x\",\n  \"trakcs\": []}");
  const CliRun r = xanim({"timeline", dir / "s.json"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, (dir / "s.json") + ":2:3: trakcs: unknown field")) << r.err;
  write_text(dir / "t.json", R"({"model": "a.x", "tracks": [{"track": 0, "set": "Run"}]})");
  const CliRun t = xanim({"timeline", dir / "t.json"});
  EXPECT_EQ(t.code, 3);
  EXPECT_TRUE(contains(t.err, "tracks[0].set: no animation set named \"Run\"")) << t.err;
  EXPECT_EQ(xanim({"timeline", dir / "s.json", "--json", "--csv"}).code, 2);
  const CliRun missing = xanim({"timeline", dir / "missing.json"});
  EXPECT_EQ(missing.code, 3);
  EXPECT_TRUE(contains(missing.err, "missing.json")) << missing.err;
  const CliRun missing_model = xanim({"render", dir / "missing.x"});
  EXPECT_EQ(missing_model.code, 3);
  EXPECT_TRUE(contains(missing_model.err, "missing.x")) << missing_model.err;
}

#if XANIM_HAVE_RENDER
// A scene renders; its EXRs carry the frame's timeline and a timeline.json lands beside them.
TEST(CliRender, ScenesRenderWithTheirTimeline) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  write_text(dir / "s.json", R"({"model": "a.x",
    "callbacks": {"Slide": [{"time_s": 0.5, "label": "half"}]},
    "timeline": {"fps": 4, "frames": "0-3"},
    "render": {"size": "64x36", "spp": 1, "out": "o/f.####.exr"}})");
  const CliRun r = xanim({"render", dir / "s.json", "--frames", "1-2", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o/f.0000.exr"));  // --frames won over the scene's range
  std::string error;
  const auto img = xanim::test::read_exr(dir / "o/f.0002.exr", &error);
  ASSERT_TRUE(img.has_value()) << error;
  EXPECT_EQ(img->width, 64);  // the scene's size
  const auto meta = nlohmann::json::parse(img->attributes.at("xanim:timeline"));
  EXPECT_EQ(meta["frame"], 2);
  EXPECT_EQ(meta["callbacks"][0]["label"], "half");
  const auto timeline = nlohmann::json::parse(xanim::test::read_bytes(dir / "o/timeline.json"));
  ASSERT_EQ(timeline["frames"].size(), 2u);
  EXPECT_EQ(timeline["frames"][1]["frame"], 2);
  // A bad scene is an input error naming the place.
  write_text(dir / "bad.json", R"({"model": "a.x", "render": {"spp": "many"}})");
  const CliRun bad = xanim({"render", dir / "bad.json"});
  EXPECT_EQ(bad.code, 3);
  EXPECT_TRUE(contains(bad.err, "render.spp: expected a number, found a string")) << bad.err;
}

// Issue 9: `xanim page` renders the frames into DIR/frames/ and writes DIR/index.html whose data
// holds exactly what `xanim timeline --json` prints for the rendered range (the browser tests in
// tests/scenes/page check what the page shows).
TEST(CliPage, WritesThePageWithTheTimelineOfTheRenderedFrames) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  write_text(dir / "s.json", R"({"model": "a.x",
    "callbacks": {"Slide": [{"time_s": 0.5, "label": "half"}]},
    "timeline": {"fps": 4, "frames": "0-3"},
    "render": {"size": "64x36", "spp": 1}})");
  const CliRun r = xanim({"page", dir / "s.json", "-o", dir / "pg", "--frames", "1-2", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "pg/index.html"));
  EXPECT_TRUE(fs::is_regular_file(dir / "pg/frames/s.0001.png"));  // named after s.json
  const std::string data = xanim::test::read_bytes(dir / "pg/data.js");
  const CliRun tl = xanim({"timeline", dir / "s.json", "--json", "--frames", "1-2"});
  ASSERT_EQ(tl.code, 0) << tl.err;
  const auto expected = nlohmann::json::parse(tl.out);
  const std::size_t at = data.find("\"timeline\": ");
  ASSERT_NE(at, std::string::npos) << data.substr(0, 400);
  // data.js goes on after the timeline object: read that one JSON value.
  std::istringstream in(data.substr(at + 12));
  nlohmann::json shown;
  in >> shown;
  EXPECT_EQ(shown["frames"], expected["frames"]);

  // `render --page` does the same beside a normal render, with the outputs' curves.
  const CliRun r2 = xanim({"render", dir / "s.json", "--page", dir / "pg2", "--outputs", "Box",
                           "--out", dir / "o/f.####.exr", "--quiet"});
  EXPECT_EQ(r2.code, 0) << r2.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "o/f.0000.png"));  // --page implies --png
  EXPECT_TRUE(fs::is_regular_file(dir / "pg2/index.html"));

  // Usage errors: no folder, --pixel.
  EXPECT_EQ(xanim({"page", dir / "s.json"}).code, 2);
  EXPECT_EQ(xanim({"page", dir / "s.json", "-o", dir / "pg5", "--pixel", "1,1"}).code, 2);
}

// Issue 29: an unknown --outputs name is a usage error before the first frame renders (it used
// to be found after every frame was rendered, leaving them behind): the message names it and
// lists the model's outputs, and no frame, page or timeline.json is written.
TEST(CliPage, UnknownOutputsFailBeforeAnyFrameRenders) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  write_text(dir / "s.json", R"({"model": "a.x", "timeline": {"fps": 4, "frames": "0-3"},
    "render": {"size": "32x18", "spp": 1}})");
  const CliRun page =
      xanim({"page", dir / "s.json", "-o", dir / "pg", "--outputs", "Box,Nope", "--quiet"});
  EXPECT_EQ(page.code, 2);
  EXPECT_TRUE(contains(page.err, "xanim page: --outputs Nope")) << page.err;
  EXPECT_TRUE(contains(page.err, "it has: Root, Box")) << page.err;
  EXPECT_FALSE(fs::exists(dir / "pg")) << "frames were rendered before the check";
  const CliRun render =
      xanim({"render", dir / "a.x", "--page", dir / "pg2", "--outputs", "Lid", "--size", "32x18",
             "--spp", "1", "--frames", "0-2", "--out", dir / "o/f.####.exr", "--quiet"});
  EXPECT_EQ(render.code, 2);
  EXPECT_TRUE(contains(render.err, "--outputs Lid")) << render.err;
  EXPECT_FALSE(fs::exists(dir / "o")) << "frames were rendered before the check";
  EXPECT_FALSE(fs::exists(dir / "pg2"));
}

// Issue 29: the page shows the paths the user gave, never made absolute or canonical: the model
// and an --anim clip as typed (a relative path with ./ and .. kept), a scene file's model and
// clips resolved against the scene's folder, lexically.
TEST(CliPage, PathsAreShownAsGiven) {
  TempDir dir;
  xanim::test::write(dir / "a.x", animated());
  XFile clip;
  clip.sets.push_back({"Back", 30.0, {{"Box", {}, {{0, {0, 0, 0}}, {30, {2, 0, 0}}}, {}}}});
  fs::create_directories(dir / "sub");
  xanim::test::write(dir / "clip.x", clip);
  // Relative to the test's working folder, through sub/.. and ./.
  const std::string rel = fs::relative(dir.path(), fs::current_path()).string();
  const std::string model = rel + "/sub/../a.x", anim = rel + "/./clip.x";
  const CliRun r = xanim({"page", model, "--anim", anim, "-o", dir / "pg", "--frames", "0",
                          "--size", "32x18", "--spp", "1", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  auto data_of = [](const fs::path& page_dir) {
    const std::string text = xanim::test::read_bytes(page_dir / "data.js");
    const std::size_t at = text.find("window.xanimPage = ");
    const std::size_t end = text.rfind("};");
    return nlohmann::json::parse(text.substr(at + 19, end + 1 - (at + 19)));
  };
  const nlohmann::json data = data_of(dir / "pg");
  EXPECT_EQ(data["source"], model);
  EXPECT_EQ(data["model"], "");  // the source is the model
  EXPECT_EQ(data["info"]["file"], model);
  ASSERT_EQ(data["info"]["animation_sets"].size(), 2u);
  EXPECT_TRUE(data["info"]["animation_sets"][0]["file"].is_null());
  EXPECT_EQ(data["info"]["animation_sets"][1]["file"], anim);
  // A scene file: its own path as typed; its model and clip against its folder, lexically.
  write_text(dir / "sub/s.json",
             R"({"model": "./../a.x", "animation_files": [{"file": "../clip.x"}],
    "timeline": {"frames": "0-0"}, "render": {"size": "32x18", "spp": 1}})");
  const std::string scene = rel + "/./sub/s.json";
  const CliRun s = xanim({"page", scene, "-o", dir / "pg2", "--quiet"});
  ASSERT_EQ(s.code, 0) << s.err;
  const nlohmann::json sd = data_of(dir / "pg2");
  EXPECT_EQ(sd["source"], scene);
  EXPECT_EQ(sd["model"], (fs::path(rel) / "a.x").lexically_normal().string());
  EXPECT_EQ(sd["info"]["animation_sets"][1]["file"],
            (fs::path(rel) / "clip.x").lexically_normal().string());
  EXPECT_FALSE(fs::path(sd["model"].get<std::string>()).is_absolute());
}

// Two sets and an unnamed one: Slide (Box −1 → 1 → −1 over 2 s), Back (Box 0 → 2 over 1 s),
// (unnamed) (Box 0 → 0.5 over 0.5 s); the file's controller plays the last, the unnamed set.
XFile three_sets() {
  XFile f = animated();
  f.sets.push_back({"Back", 30.0, {{"Box", {}, {{0, {0, 0, 0}}, {30, {2, 0, 0}}}, {}}}});
  f.sets.push_back({"", 30.0, {{"Box", {}, {{0, {0, 0, 0}}, {15, {0.5, 0, 0}}}, {}}}});
  return f;
}

// The timeline object data.js holds (the page's states).
nlohmann::json page_timeline(const fs::path& page_dir) {
  const std::string data = xanim::test::read_bytes(page_dir / "data.js");
  const std::size_t at = data.find("\"timeline\": ");
  if (at == std::string::npos) return nullptr;
  std::istringstream in(data.substr(at + 12));
  nlohmann::json shown;
  in >> shown;
  return shown;
}

// Every frame the page documents against its EXR's `xanim:timeline` (what the render played).
void expect_page_states_are_the_frames(const fs::path& page_dir, const std::string& stem,
                                       std::size_t frames) {
  const nlohmann::json shown = page_timeline(page_dir);
  ASSERT_TRUE(shown.is_object());
  ASSERT_EQ(shown["frames"].size(), frames);
  for (const nlohmann::json& f : shown["frames"]) {
    const long k = f["frame"].get<long>();
    char name[64];
    std::snprintf(name, sizeof name, "%s.%04ld.exr", stem.c_str(), k);
    std::string error;
    const auto img = xanim::test::read_exr(page_dir / "frames" / name, &error);
    ASSERT_TRUE(img.has_value()) << error;
    EXPECT_EQ(nlohmann::json::parse(img->attributes.at("xanim:timeline")), f) << "frame " << k;
  }
}

// Issue 29: `page MODEL.x --set X` documents X played alone on track 0, as `render --set` plays
// it: the page's states are the rendered frames' metadata and `timeline --set X --json`; an
// unnamed set is selected as `info` prints it, "(unnamed)"; an unknown set lists the sets (as
// info names them) before anything renders.
TEST(CliPage, SetOnABareModelDocumentsThatSetAlone) {
  TempDir dir;
  xanim::test::write(dir / "a.x", three_sets());
  const std::vector<std::string> small = {"--size", "32x18", "--spp", "1", "--quiet"};
  auto page = [&](const std::string& folder, const std::string& set,
                  std::vector<std::string> more) {
    std::vector<std::string> args = {"page", dir / "a.x", "-o", dir / folder, "--set", set};
    args.insert(args.end(), more.begin(), more.end());
    args.insert(args.end(), small.begin(), small.end());
    return xanim(args);
  };
  const CliRun back = page("back", "Back", {"--frames", "0-3"});
  ASSERT_EQ(back.code, 0) << back.err;
  expect_page_states_are_the_frames(dir / "back", "a", 4);
  const nlohmann::json shown = page_timeline(dir / "back");
  for (const nlohmann::json& f : shown["frames"]) {
    EXPECT_EQ(f["tracks"][0]["set"], "Back");
    EXPECT_EQ(f["tracks"][0]["enable"], true);
    for (std::size_t t = 1; t < f["tracks"].size(); ++t)
      EXPECT_TRUE(f["tracks"][t]["set"].is_null());
  }
  // Frame 3 at 0.1 s: Back's position, not the file controller's unnamed set.
  EXPECT_EQ(shown["frames"][3]["tracks"][0]["position"], 0.1);
  const CliRun tl = xanim({"timeline", dir / "a.x", "--set", "Back", "--json", "--frames", "0-3"});
  ASSERT_EQ(tl.code, 0) << tl.err;
  EXPECT_EQ(nlohmann::json::parse(tl.out)["frames"], shown["frames"]);

  // The unnamed set, as info prints it; its 0.5 s period at 30 fps: frames 0-14 render.
  const CliRun info = xanim({"info", dir / "a.x"});
  ASSERT_TRUE(contains(info.out, "  (unnamed): 0.5 s")) << info.out;
  const CliRun unnamed = page("unnamed", "(unnamed)", {});
  ASSERT_EQ(unnamed.code, 0) << unnamed.err;
  expect_page_states_are_the_frames(dir / "unnamed", "a", 15);
  EXPECT_EQ(page_timeline(dir / "unnamed")["frames"][0]["tracks"][0]["set"], "");
  // timeline's default range is one period of the chosen set, its end frame included.
  const CliRun tl_unnamed = xanim({"timeline", dir / "a.x", "--set", "(unnamed)", "--json"});
  ASSERT_EQ(tl_unnamed.code, 0) << tl_unnamed.err;
  const auto j = nlohmann::json::parse(tl_unnamed.out);
  ASSERT_EQ(j["frames"].size(), 16u);
  EXPECT_EQ(j["frames"][15]["tracks"][0]["set"], "");
  const CliRun tl_slide = xanim({"timeline", dir / "a.x", "--set", "Slide", "--json"});
  ASSERT_EQ(tl_slide.code, 0) << tl_slide.err;
  EXPECT_EQ(nlohmann::json::parse(tl_slide.out)["frames"].size(), 61u);  // 2 s at 30 fps
  EXPECT_TRUE(contains(xanim({"timeline", dir / "a.x", "--set", "(unnamed)"}).out, "(unnamed) on"));

  // An unknown set: an input error listing the sets, before any frame.
  const CliRun unknown = page("none", "Run", {});
  EXPECT_EQ(unknown.code, 3);
  EXPECT_TRUE(contains(unknown.err,
                       "no animation set named \"Run\" (the model has: \"Slide\", "
                       "\"Back\", (unnamed))"))
      << unknown.err;
  EXPECT_FALSE(fs::exists(dir / "none"));
  const CliRun tl_unknown = xanim({"timeline", dir / "a.x", "--set", "Run"});
  EXPECT_EQ(tl_unknown.code, 3);
  EXPECT_TRUE(contains(tl_unknown.err, "(the model has: \"Slide\", \"Back\", (unnamed))"))
      << tl_unknown.err;
  // On a scene file, the rule of render (README "Flags and scene files"): --set plays after the
  // scene's set-up, and is refused, naming the field, when the scene has "tracks".
  write_text(dir / "s.json", R"({"model": "a.x"})");
  const CliRun scene = xanim({"timeline", dir / "s.json", "--set", "Back", "--json"});
  ASSERT_EQ(scene.code, 0) << scene.err;
  EXPECT_EQ(nlohmann::json::parse(scene.out)["frames"][0]["tracks"][0]["set"], "Back");
  write_text(dir / "t.json", R"({"model": "a.x",
    "tracks": [{"track": 0, "set": "Slide"}]})");
  const CliRun tracks = xanim({"timeline", dir / "t.json", "--set", "Back"});
  EXPECT_EQ(tracks.code, 2);
  EXPECT_TRUE(contains(tracks.err, "t.json:2:5: tracks: --set Back conflicts")) << tracks.err;
}

// The same on a real export with three sets (the corpus' Testwuson.X) and an unnamed set
// (tiny.x): the page plays the chosen set, its states are the frames' metadata.
// Issue 27: `page --split` adds the range editor for the set track 0 plays, refused (exit 2,
// before any frame renders) where split could not cut what the page shows.
TEST(CliPage, SplitEditorForTheSetTheModelPlays) {
  TempDir dir;
  xanim::test::write(dir / "a.x", three_sets());  // Slide, Back, (unnamed)
  const std::vector<std::string> small = {"--size",   "16x9", "--spp",   "1",
                                          "--frames", "0-1",  "--quiet", "--split"};
  auto page = [&](std::vector<std::string> args) {
    args.insert(args.end(), small.begin(), small.end());
    return xanim(args);
  };
  CliRun r = page({"page", dir / "a.x", "-o", dir / "p1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--split: ")) << r.err;
  EXPECT_TRUE(contains(r.err,
                       "has 3 animation sets (\"Slide\", \"Back\", (unnamed)): choose "
                       "the one to split with --set"))
      << r.err;
  r = page({"page", dir / "a.x", "-o", dir / "p2", "--set", "(unnamed)"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "this one has no name")) << r.err;
  write_text(dir / "s.json", R"({"model": "a.x", "timeline": {"fps": 4, "frames": "0-3"}})");
  r = page({"page", dir / "s.json", "-o", dir / "p3"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "not a scene file")) << r.err;
  for (const char* p : {"p1", "p2", "p3"}) EXPECT_FALSE(fs::exists(dir / p)) << p;
  // --set Back of three: the command names it, the other two stay in the file.
  r = page({"page", dir / "a.x", "-o", dir / "p4", "--set", "Back", "--ticks-per-second", "60"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string data = xanim::test::read_bytes(dir / "p4/data.js");
  const std::size_t at = data.find("\"split\": ");
  ASSERT_NE(at, std::string::npos);
  std::istringstream in(data.substr(at + 9));
  nlohmann::json split;
  in >> split;
  EXPECT_EQ(split["set"], "Back");
  EXPECT_EQ(split["set_flag"], true);
  EXPECT_EQ(split["ticks_per_second"], 60);
  EXPECT_EQ(split["ticks_per_second_flag"], 60);
  EXPECT_EQ(split["period_ticks"], 30);
  EXPECT_EQ(split["key_ticks"], nlohmann::json({0, 30}));
  EXPECT_EQ(split["kept_names"], nlohmann::json({"Slide", ""}));
  EXPECT_EQ(split["out"], dir / "a_split.x");
  // Without --split the page has no editor.
  r = xanim({"page", dir / "a.x", "-o", dir / "p5", "--set", "Back", "--size", "16x9", "--spp", "1",
             "--frames", "0-1", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(xanim::test::read_bytes(dir / "p5/data.js").find("\"split\": null"),
            std::string::npos);
}

TEST(CliPage, SetOnCorpusModels) {
  const auto wuson = xanim::test::corpus_file("assimp/Testwuson.X");
  const auto tiny = xanim::test::corpus_file("dxsdk/tiny.x");
  if (!wuson || !tiny) GTEST_SKIP() << "shared corpus (Testwuson.X, tiny.x) not present";
  TempDir dir;
  const CliRun walk = xanim({"page", *wuson, "-o", dir / "walk", "--set", "Wuson_Walk", "--frames",
                             "0-2", "--size", "32x18", "--spp", "1", "--quiet"});
  ASSERT_EQ(walk.code, 0) << walk.err;
  expect_page_states_are_the_frames(dir / "walk", "Testwuson", 3);
  for (const auto& f : page_timeline(dir / "walk")["frames"]) {
    EXPECT_EQ(f["tracks"][0]["set"], "Wuson_Walk");
  }
  const CliRun tl = xanim({"timeline", *wuson, "--set", "Wuson_Run", "--json", "--frames", "0-2"});
  ASSERT_EQ(tl.code, 0) << tl.err;
  EXPECT_EQ(nlohmann::json::parse(tl.out)["frames"][2]["tracks"][0]["set"], "Wuson_Run");
  const CliRun unnamed = xanim({"page", *tiny, "-o", dir / "tiny", "--set", "(unnamed)", "--frames",
                                "0-1", "--size", "32x18", "--spp", "1", "--quiet"});
  ASSERT_EQ(unnamed.code, 0) << unnamed.err;
  expect_page_states_are_the_frames(dir / "tiny", "tiny", 2);
  EXPECT_EQ(page_timeline(dir / "tiny")["frames"][1]["tracks"][0]["set"], "");
}
#endif

#if XANIM_HAVE_RENDER
// A plain name that is no file is a bundled scene (scenes/file/bundled_scenes.h): the build
// tree's programs read the source tree's scenes, installed ones share/xanim/scenes
// (tests/package). A file of that name wins; a name that is neither is the load's missing file.
TEST(Cli, BundledScenesByName) {
  CliRun r = xanim({"timeline", "sequencer", "--json", "--frames", "0-1"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json by_name = nlohmann::json::parse(r.out);
  r = xanim({"timeline", std::string(XANIM_SOURCE_DIR) + "/scenes/bundled/sequencer/scene.json",
             "--json", "--frames", "0-1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(by_name, nlohmann::json::parse(r.out));
  TempDir dir;
  r = xanim({"render", "spaceport", "--size", "32x18", "--spp", "1", "--frames", "0", "--quiet",
             "--out", dir / "s.####.exr"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "s.0000.exr"));
  r = xanim({"timeline", "no_such_scene"});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, "no_such_scene")) << r.err;
  // A file called like a bundled scene is that file.
  write_text(dir / "sequencer", "not a model");
  const std::string cwd = fs::current_path().string();
  fs::current_path(dir.path());
  r = xanim({"timeline", "sequencer"});
  fs::current_path(cwd);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, "sequencer")) << r.err;
}
#endif

TEST(Cli, HelpAndUnknownCommands) {
  CliRun r = xanim({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(contains(r.out, "info")) << r.out;
  r = xanim({"frobnicate"});
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(contains(r.err, "did you mean")) << r.err;  // nothing is near
  r = xanim({"demo", "--fps", "2", "--duration", "1"});
  EXPECT_EQ(r.code, 0) << r.err;
  r = xanim({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("xanim 0.", 0), 0u) << r.out;  // the version first, then the libraries
#if XANIM_HAVE_RENDER
  for (const char* library : {"\nEmbree 3.", "\nOpenEXR 3.", "\nOpenImageIO 2.", "\nTBB 20"}) {
    EXPECT_TRUE(contains(r.out, library)) << library << " in " << r.out;
  }
#endif
  // The generators of the man page and the completion are not in --help.
  r = xanim({"--help"});
  EXPECT_FALSE(contains(r.out, "--man-page")) << r.out;
  EXPECT_FALSE(contains(r.out, "--bash-completion")) << r.out;
  r = xanim({"--man-page"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, ".TH XANIM 1 ")) << r.out.substr(0, 300);
  EXPECT_TRUE(contains(r.out, ".SS \"xanim farm slurm [OPTIONS] model\"")) << r.out;
  r = xanim({"--bash-completion"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "complete -o bashdefault -o default -F _xanim xanim")) << r.out;
  // Typos get the nearest name (one slip, or two neighbouring keys swapped).
  r = xanim({"rendr"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "did you mean 'render'?")) << r.err;
  r = xanim({"tiemline"});
  EXPECT_TRUE(contains(r.err, "did you mean 'timeline'?")) << r.err;
  r = xanim({"demo", "--fsp", "2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "did you mean '--fps'?")) << r.err;
}

}  // namespace
