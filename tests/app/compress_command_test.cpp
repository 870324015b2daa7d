// SPDX-License-Identifier: MIT
// Compression for users (issue 28), run as a user runs it: `xanim compress` (app/
// compress_command.cpp) writes a keyframed .X that keeps the keys a bound needs, and a scene's
// "compress" entries or `--compress SET=LOSSINESS` on timeline, render and check play the
// compressed set in the keyframed one's place (scenes/file/scene_compress.h). Fixtures are .X
// text the tests write (cli_test_util.h).
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"
#include "tests/support/cli_run.h"

namespace {

namespace fs = std::filesystem;
using xanim::test::TempDir;
using xanim::test::XFile;
using xanim::test_support::CliRun;

CliRun xanim(const std::vector<std::string>& args) {
  return xanim::test_support::run_program(XANIM_BINARY, args);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A box under a root, both at the origin (model size H = 1, so lossiness L bounds a vertex's
// move by L / 200), with two sets at 30 ticks/s:
//   Wave   61 keys, ticks 0-60: x goes 0 → 1 along a line, y = 0.1 sin(2π t / 60)
//   Slide   3 keys: x = −1, 1, −1 at ticks 0, 30, 60
XFile two_sets() {
  XFile f = xanim::test::box_under_root();
  xanim::test::XAnimationSet wave{"Wave", 30.0, {}};
  xanim::test::XAnimation box{"Box", {}, {}, {}};
  for (int k = 0; k <= 60; ++k) {
    box.translation.push_back(
        {double(k), {k / 60.0, 0.1 * std::sin(2.0 * std::numbers::pi * k / 60.0), 0.0}});
  }
  wave.animations.push_back(box);
  f.sets.push_back(wave);
  xanim::test::XAnimationSet slide{"Slide", 30.0, {}};
  slide.animations.push_back({"Box", {}, {{0, {-1, 0, 0}}, {30, {1, 0, 0}}, {60, {-1, 0, 0}}}, {}});
  f.sets.push_back(slide);
  return f;
}

// Box's translation in every frame of `timeline --json --outputs`.
std::vector<std::vector<double>> box_translations(const std::string& json) {
  std::vector<std::vector<double>> out;
  for (const auto& frame : nlohmann::json::parse(json)["frames"]) {
    out.push_back(frame["outputs"]["Box"]["translation"].get<std::vector<double>>());
  }
  return out;
}

double largest_distance(const std::vector<std::vector<double>>& a,
                        const std::vector<std::vector<double>>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    worst = std::max(worst, std::hypot(a[i][0] - b[i][0], a[i][1] - b[i][1], a[i][2] - b[i][2]));
  }
  return worst;
}

// --- xanim compress: invalid input first ---------------------------------------------------

TEST(CliCompress, BadInputFailsWithClearMessagesAndWritesNothing) {
  TempDir dir;
  xanim::test::write(dir / "a.x", two_sets());
  const std::string out = dir / "o.x";
  CliRun r = xanim({"compress", dir / "a.x", "--lossiness", "0.4"});
  EXPECT_EQ(r.code, 2);  // -o is required
  EXPECT_TRUE(contains(r.err, "--out")) << r.err;
  r = xanim({"compress", dir / "a.x", "--lossiness", "0.4", "--error", "0.1", "-o", out});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "excludes")) << r.err;
  r = xanim({"compress", dir / "a.x", "-o", out});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "give the bound: --lossiness L (0 to 1) or --error E")) << r.err;
  r = xanim({"compress", dir / "a.x", "--lossiness", "1.5", "-o", out});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--lossiness")) << r.err;
  r = xanim({"compress", dir / "a.x", "--error", "-1", "-o", out});
  EXPECT_EQ(r.code, 2);
  r = xanim({"compress", dir / "a.x", "--lossiness", "0.4", "--set", "Walk", "-o", out});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "xanim compress: " + (dir / "a.x") +
                                  ": no animation set named \"Walk\" (the model has: \"Wave\", "
                                  "\"Slide\")"))
      << r.err;
  r = xanim(
      {"compress", dir / "a.x", "--lossiness", "0.4", "--set", "Wave", "--set", "Wave", "-o", out});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "--set Wave is given twice")) << r.err;
  r = xanim({"compress", dir / "missing.x", "--lossiness", "0.4", "-o", out});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "missing.x")) << r.err;
  xanim::test::write_text(dir / "junk.x", "not an x file");
  r = xanim({"compress", dir / "junk.x", "--lossiness", "0.4", "-o", out});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "junk.x")) << r.err;
  xanim::test::write(dir / "still.x", xanim::test::box_under_root());
  r = xanim({"compress", dir / "still.x", "--lossiness", "0.4", "-o", out});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "still.x: the file has no animation sets")) << r.err;
  EXPECT_FALSE(fs::exists(out));
  xanim::test::write_text(dir / "file", "x");
  r = xanim({"compress", dir / "a.x", "--lossiness", "0.4", "-o", dir / "file/o.x"});
  EXPECT_EQ(r.code, 4);
  EXPECT_TRUE(contains(r.err, "o.x")) << r.err;
}

// --- xanim compress ------------------------------------------------------------------------

// The written file keeps fewer keys (Wave's straight x and gentle y need few), plays within the
// bound of the original at every frame (the frames are Wave's key times), and `info` reads it.
TEST(CliCompress, WritesAKeyframedFileWithinTheBound) {
  TempDir dir;
  xanim::test::write(dir / "a.x", two_sets());
  CliRun r =
      xanim({"compress", dir / "a.x", "--lossiness", "1", "--set", "Wave", "-o", dir / "o.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  // Lossiness 1 on a model of size 1: 0.005 model units.
  EXPECT_TRUE(contains(r.out, "1 set reduced -> " + (dir / "o.x"))) << r.out;
  EXPECT_TRUE(contains(r.out, "  Wave: keys 61 -> ")) << r.out;
  EXPECT_TRUE(contains(r.out, "bound 0.005 (world space")) << r.out;
  EXPECT_TRUE(contains(r.out, "max world error ")) << r.out;
  r = xanim({"info", dir / "o.x", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["animation_sets"].size(), 2u);
  EXPECT_EQ(j["animation_sets"][0]["name"], "Wave");
  const int kept = j["animation_sets"][0]["keys"]["translation"].get<int>();
  EXPECT_LT(kept, 20);
  EXPECT_GE(kept, 3);
  EXPECT_EQ(j["animation_sets"][0]["period_s"], 2.0);
  EXPECT_EQ(j["animation_sets"][1]["keys"]["translation"], 3);  // Slide: not asked for
  for (const char* set : {"Wave", "Slide"}) {
    SCOPED_TRACE(set);
    const CliRun before = xanim({"timeline", dir / "a.x", "--set", set, "--json", "--outputs"});
    const CliRun after = xanim({"timeline", dir / "o.x", "--set", set, "--json", "--outputs"});
    ASSERT_EQ(before.code, 0) << before.err;
    ASSERT_EQ(after.code, 0) << after.err;
    EXPECT_LE(largest_distance(box_translations(before.out), box_translations(after.out)), 0.005);
  }
  // Every set by default; an explicit bound in model units.
  r = xanim({"compress", dir / "a.x", "--error", "0.05", "-o", dir / "all.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "2 sets reduced")) << r.out;
  EXPECT_TRUE(contains(r.out, "bound 0.05 (world space")) << r.out;
}

// --- scene files and --compress ------------------------------------------------------------

TEST(CliCompress, SceneEntriesAndFlagsPlayTheCompressedSetWithinTheBound) {
  TempDir dir;
  xanim::test::write(dir / "a.x", two_sets());
  xanim::test::write_text(dir / "plain.json", R"({"model": "a.x",
    "tracks": [{"track": 0, "set": "Wave", "enable": true}],
    "callbacks": {"Wave": [{"time_s": 0.5, "label": "half"}]},
    "timeline": {"fps": 30, "frames": "0-60"}})");
  xanim::test::write_text(dir / "s.json", R"({"model": "a.x",
    "tracks": [{"track": 0, "set": "Wave", "enable": true}],
    "callbacks": {"Wave": [{"time_s": 0.5, "label": "half"}]},
    "compress": [{"set": "Wave", "lossiness": 1}],
    "timeline": {"fps": 30, "frames": "0-60"}})");
  const CliRun plain = xanim({"timeline", dir / "plain.json", "--json", "--outputs"});
  const CliRun compressed = xanim({"timeline", dir / "s.json", "--json", "--outputs"});
  ASSERT_EQ(plain.code, 0) << plain.err;
  ASSERT_EQ(compressed.code, 0) << compressed.err;
  EXPECT_TRUE(plain.out != compressed.out);
  EXPECT_LE(largest_distance(box_translations(plain.out), box_translations(compressed.out)), 0.005);
  // The callback key carried over fires at the same time; the track still plays "Wave".
  const auto j = nlohmann::json::parse(compressed.out);
  EXPECT_EQ(j["frames"][15]["callbacks"][0]["label"], "half");
  EXPECT_EQ(j["frames"][15]["callbacks"][0]["global_time"], 0.5);
  EXPECT_EQ(j["frames"][15]["tracks"][0]["set"], "Wave");
  // A flag wins over the scene's entry for its set: lossless, the scene's poses within float
  // rounding.
  const CliRun flag =
      xanim({"timeline", dir / "s.json", "--json", "--outputs", "--compress", "Wave=0"});
  ASSERT_EQ(flag.code, 0) << flag.err;
  EXPECT_LE(largest_distance(box_translations(plain.out), box_translations(flag.out)), 1e-6);
  // --compress on a bare model, with --set: the compressed set alone on track 0.
  const CliRun model = xanim(
      {"timeline", dir / "a.x", "--set", "Wave", "--compress", "Wave=1", "--json", "--outputs"});
  const CliRun model_plain =
      xanim({"timeline", dir / "a.x", "--set", "Wave", "--json", "--outputs"});
  ASSERT_EQ(model.code, 0) << model.err;
  EXPECT_TRUE(model.out != model_plain.out);
  EXPECT_LE(largest_distance(box_translations(model_plain.out), box_translations(model.out)),
            0.005);
}

TEST(CliCompress, BadEntriesAndFlagsNameTheirPlace) {
  TempDir dir;
  xanim::test::write(dir / "a.x", two_sets());
  xanim::test::write_text(dir / "s.json", R"({"model": "a.x",
    "compress": [{"set": "Walk", "lossiness": 0.4}]})");
  CliRun r = xanim({"timeline", dir / "s.json"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, (dir / "s.json") +
                                  ":2:26: compress[0].set: no animation set named \"Walk\" (the "
                                  "model has: \"Wave\", \"Slide\")"))
      << r.err;
  xanim::test::write_text(dir / "t.json", R"({"model": "a.x",
    "compress": [{"set": "Wave", "lossiness": 2}]})");
  r = xanim({"timeline", dir / "t.json"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, (dir / "t.json") +
                                  ":2:47: compress[0].lossiness: expected a number ≥ 0 and ≤ 1, "
                                  "found 2"))
      << r.err;
  r = xanim({"timeline", dir / "a.x", "--compress", "Walk=0.4"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(
      contains(r.err, (dir / "a.x") + ": --compress Walk=0.4: no animation set named \"Walk\""))
      << r.err;
  for (const char* bad : {"Wave", "=0.4", "Wave=1.5", "Wave=much"}) {
    SCOPED_TRACE(bad);
    r = xanim({"timeline", dir / "a.x", "--compress", bad});
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(contains(r.err, "expected SET=LOSSINESS, LOSSINESS from 0 to 1")) << r.err;
  }
  r = xanim({"timeline", dir / "a.x", "--compress", "Wave=0.4", "--compress", "Wave=0.8"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "set Wave is compressed twice")) << r.err;
#if XANIM_HAVE_RENDER
  // render checks it before the first frame.
  r = xanim({"render", dir / "a.x", "--compress", "Walk=0.4", "--size", "8x8", "--spp", "1",
             "--out", dir / "f.####.exr", "--quiet"});
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.err, "--compress Walk=0.4: no animation set named")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "f.0000.exr"));
#endif
}

#if XANIM_HAVE_RENDER
// render plays the compressed set (the EXRs' timeline names it on track 0), and check's
// references keep --compress in check.json: another lossiness contradicts them.
TEST(CliCompress, RenderAndCheckTakeTheFlag) {
  TempDir dir;
  xanim::test::write(dir / "a.x", two_sets());
  const std::string refs = dir / "refs";
  CliRun r = xanim({"check", dir / "a.x", "--refs", refs, "--set", "Wave", "--compress", "Wave=0.4",
                    "--size", "8x8", "--spp", "1", "--frames", "0-1", "--report", dir / "report",
                    "--update"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(xanim::test::read_bytes(refs + "/check.json"));
  EXPECT_EQ(j["flags"]["compress"], "Wave=0.4");
  EXPECT_TRUE(contains(j["command"].get<std::string>(), "--compress Wave=0.4")) << j["command"];
  r = xanim({"check", dir / "a.x", "--refs", refs, "--report", dir / "report"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  r = xanim(
      {"check", dir / "a.x", "--refs", refs, "--report", dir / "report", "--compress", "Wave=0.8"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "compress is Wave=0.4, --compress gives Wave=0.8")) << r.err;
}
#endif

}  // namespace
