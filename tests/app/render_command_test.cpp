// SPDX-License-Identifier: MIT
// `xanim render` and the verbs built on its flags (page, check, chunks, farm, timeline) run as a
// user runs them, for what they decide (scenes/pipeline/command_job.h) or print
// (app/render_command.cpp, app/progress.cpp): how the flags meet a scene
// file (scenes/pipeline/scene_render.h), the plan line, the up-axis note, what is checked before
// the first frame, a model with nothing to render, the outputs' default names. Fixtures are .X
// text the tests write (cli_test_util.h); images are 8x8 at 1 sample.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"
#include "tests/support/cli_run.h"

// Every test here runs `xanim render` or a verb built on it (the sanitizer build has none).
#if XANIM_HAVE_RENDER
namespace {

namespace fs = std::filesystem;
using xanim::test::TempDir;
using xanim::test::XFile;
using xanim::test::XFrame;
using xanim::test_support::CliRun;

CliRun xanim(const std::vector<std::string>& args) {
  return xanim::test_support::run_program(XANIM_BINARY, args);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++n;
  }
  return n;
}

// "line:column" of the first `needle` in `text` (1-based), as scene errors print it.
std::string position_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  const std::size_t line_start = text.rfind('\n', at);
  const std::size_t line =
      1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + at, '\n'));
  const std::size_t column = line_start == std::string::npos ? at + 1 : at - line_start;
  return std::to_string(line) + ":" + std::to_string(column);
}

// A box under a root; `sets` slide it along +X, each over its own number of ticks at 30/s.
XFile model(const std::vector<std::pair<std::string, double>>& sets,
           glm::dvec3 half = {0.5, 0.5, 0.5}) {
  return xanim::test::sliding_box(sets, half);
}

const std::vector<std::string> kTiny = {"--size", "8x8", "--spp", "1", "--quiet"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

std::string exr_attribute(const fs::path& exr, const std::string& name) {
  std::string error;
  const auto img = xanim::test::read_exr(exr, &error);
  EXPECT_TRUE(img.has_value()) << error;
  if (!img || !img->attributes.contains(name)) return "";
  return img->attributes.at(name);
}

// The timeline object a behaviour page's data.js holds.
nlohmann::json page_timeline(const fs::path& page_dir) {
  const std::string data = xanim::test::read_bytes(page_dir / "data.js");
  const std::size_t at = data.find("\"timeline\": ");
  EXPECT_NE(at, std::string::npos) << data.substr(0, 400);
  if (at == std::string::npos) return {};
  std::istringstream in(data.substr(at + 12));
  nlohmann::json shown;
  in >> shown;
  return shown;
}

// --- flags and scene files (issue 29, wrong result 1) --------------------------------------------

// The scene's tracks put Run on track 0 and its events would address them: --set Walk cannot win
// without contradicting them, so every verb refuses it before any work, naming the field.
TEST(CliRenderFlags, SetAgainstTheScenesTracksIsRefusedNamingTheField) {
  TempDir dir;
  xanim::test::write(dir / "m.x", model({{"Walk", 30}, {"Run", 60}}));
  const std::string scene = R"({"model": "m.x",
  "timeline": {"frames": "0-1"},
  "tracks": [{"track": 0, "set": "Run"}, {"track": 1, "set": "Walk", "weight": 0.5}],
  "render": {"size": "8x8", "spp": 1, "out": "o/f.####.exr"}})";
  xanim::test::write_text(dir / "s.json", scene);
  const std::string message = dir / "s.json:" + position_of(scene, "\"tracks\"") +
                              ": tracks: --set Walk conflicts with the scene's tracks (track 0 "
                              "plays \"Run\", track 1 plays \"Walk\"); drop --set or edit the "
                              "tracks";
  const std::vector<std::vector<std::string>> verbs = {
      {"render", dir / "s.json"},
      {"page", dir / "s.json", "-o", dir / "pg"},
      {"check", dir / "s.json", "--refs", dir / "refs", "--update", "--report", dir / "rep"},
      {"chunks", dir / "s.json", "--chunk", "1"},
      {"farm", "slurm", dir / "s.json", "--chunk", "1", "--dry-run"},
  };
  for (const auto& verb : verbs) {
    const CliRun r = xanim(with(verb, {"--set", "Walk"}));
    EXPECT_EQ(r.code, 2) << verb[0] << ": " << r.err;
    EXPECT_TRUE(contains(r.err, message)) << verb[0] << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "o"));
  EXPECT_FALSE(fs::exists(dir / "pg"));
  EXPECT_FALSE(fs::exists(dir / "refs"));
  EXPECT_FALSE(fs::exists(dir / "rep"));
  // Without --set the scene plays as written.
  EXPECT_EQ(xanim({"render", dir / "s.json", "--quiet"}).code, 0);
  EXPECT_EQ(exr_attribute(dir / "o/f.0000.exr", "xanim:set"), "Run");
}

// A scene without tracks leaves track 0 to the file's controller: --set replaces it, and what
// is rendered, recorded (EXR, timeline.json) and documented (the page) is that set. Before the
// fix the scene's set-up ran after --set and put Run (the last set) back, without a word.
TEST(CliRenderFlags, SetOnASceneWithoutTracksIsWhatPlays) {
  TempDir dir;
  xanim::test::write(dir / "m.x", model({{"Walk", 30}, {"Run", 60}}));
  xanim::test::write_text(dir / "s.json", R"({"model": "m.x",
    "callbacks": {"Walk": [{"time_s": 0.0, "label": "step"}]},
    "timeline": {"frames": "0-1"},
    "render": {"size": "8x8", "spp": 1, "out": "o/f.####.exr"}})");
  const CliRun r = xanim({"render", dir / "s.json", "--set", "Walk"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, ", set Walk")) << r.out;
  EXPECT_EQ(exr_attribute(dir / "o/f.0001.exr", "xanim:set"), "Walk");
  nlohmann::json timeline = nlohmann::json::parse(xanim::test::read_bytes(dir / "o/timeline.json"));
  EXPECT_EQ(timeline["frames"][0]["tracks"][0]["set"], "Walk");
  // The scene's callback key on Walk is played with it (the set is chosen after the set-up).
  ASSERT_EQ(timeline["frames"][0]["callbacks"].size(), 1u) << timeline["frames"][0].dump();
  EXPECT_EQ(timeline["frames"][0]["callbacks"][0]["label"], "step");
  // The page records the frames again on a fresh set-up: the same set.
  ASSERT_EQ(xanim(with({"page", dir / "s.json", "-o", dir / "pg", "--set", "Walk"}, kTiny)).code,
            0);
  EXPECT_EQ(page_timeline(dir / "pg")["frames"][1]["tracks"][0]["set"], "Walk");
}

// --start is the time of frame 0 in the frames and in what records them; the recorder used to
// take the scene file's start, so timeline.json disagreed with the EXRs.
TEST(CliRenderFlags, StartIsRecordedAsPlayed) {
  TempDir dir;
  xanim::test::write(dir / "m.x", model({{"Walk", 30}}));
  xanim::test::write_text(dir / "s.json", R"({"model": "m.x",
    "timeline": {"fps": 10, "start": 1.0, "frames": "0-1"},
    "render": {"size": "8x8", "spp": 1, "out": "o/f.####.exr"}})");
  ASSERT_EQ(xanim({"render", dir / "s.json", "--start", "0.25", "--quiet"}).code, 0);
  const auto timeline = nlohmann::json::parse(xanim::test::read_bytes(dir / "o/timeline.json"));
  EXPECT_EQ(timeline["start"], 0.25);
  EXPECT_EQ(timeline["frames"][1]["time"], 0.35);
  const auto frame = nlohmann::json::parse(exr_attribute(dir / "o/f.0001.exr", "xanim:timeline"));
  EXPECT_EQ(frame["time"], 0.35);
}

// --ticks-per-second replaces every set's rate, the scene's animation files' own included (it
// used to lose to an animation file's "ticks_per_second"). A clip of 60 ticks: 4 s at the
// scene's 15/s, 1 s at the flag's 60/s — render and timeline alike.
TEST(CliRenderFlags, TicksPerSecondBeatsTheScenesAnimationFileRate) {
  TempDir dir;
  XFile base = model({});
  xanim::test::write(dir / "m.x", base);
  XFile clip;
  clip.sets.push_back({"Clip", 30.0, {{"Box", {}, {{0, {-1, 0, 0}}, {60, {1, 0, 0}}}, {}}}});
  xanim::test::write(dir / "clip.x", clip);
  xanim::test::write_text(dir / "s.json", R"({"model": "m.x",
    "animation_files": [{"file": "clip.x", "ticks_per_second": 15}]})");
  CliRun r = xanim({"chunks", dir / "s.json", "--chunk", "1000"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "0-119\n");  // the scene's 15/s: 4 s at 30 fps
  r = xanim({"chunks", dir / "s.json", "--chunk", "1000", "--ticks-per-second", "60"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "0-29\n");
  r = xanim({"timeline", dir / "s.json", "--json", "--ticks-per-second", "60"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["frames"].size(), 31u);  // frames 0..30, 1 s
}

// Camera flags against a scene's camera block: a flag wins over the field that sets the same
// value; --camera-from replaces the scene's automatic camera; the automatic camera's flags
// cannot win over the scene's explicit camera, and are refused naming it.
TEST(CliRenderFlags, CameraFlagsAgainstTheScenesCamera) {
  TempDir dir;
  xanim::test::write(dir / "m.x", model({{"Walk", 30}}));
  xanim::test::write_text(dir / "auto.json", R"({"model": "m.x",
    "camera": {"turntable": 90, "azimuth": 30, "elevation": 10},
    "timeline": {"frames": "0-0"},
    "render": {"size": "8x8", "spp": 1, "out": "a/f.####.exr"}})");
  CliRun r = xanim({"render", dir / "auto.json", "--camera-from", "0,0,-5", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;  // was refused: "turntable ... not to an explicit --camera-from"

  const std::string explicit_scene = R"({"model": "m.x",
  "camera": {"from": [0, 0, -5], "to": [0, 0, 0]},
  "timeline": {"frames": "0-0"},
  "render": {"size": "8x8", "spp": 1, "out": "e/f.####.exr"}})";
  xanim::test::write_text(dir / "explicit.json", explicit_scene);
  for (const char* flag : {"--turntable", "--azimuth", "--elevation", "--margin"}) {
    r = xanim({"render", dir / "explicit.json", flag, "5"});
    EXPECT_EQ(r.code, 2) << flag;
    EXPECT_TRUE(contains(r.err, dir / "explicit.json:" + position_of(explicit_scene, "\"from\"") +
                                    ": camera.from: " + flag +
                                    " applies to the automatic camera, but the scene sets an "
                                    "explicit one; drop " +
                                    flag + " or remove the scene's camera.from and camera.to"))
        << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "e"));
  // --camera-to and --up change the scene's explicit camera (they needed --camera-from).
  r = xanim(
      {"render", dir / "explicit.json", "--camera-to", "0,0.2,0", "--up", "0,1,0.1", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  // They still need an explicit camera somewhere.
  r = xanim({"render", dir / "auto.json", "--camera-to", "0,0,0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--camera-to applies to an explicit camera")) << r.err;
}

// --- the plan line (issue 29, wrong result 6) ----------------------------------------------------

// A 91-frame shot (a 91-tick set at 30/s and 30 fps) rendered as 60 frames: the turntable spans
// the shot, so those frames turn 0°-233° (360° · 59/91), and the first line says so and how to
// make them a full turn.
TEST(CliRenderPlan, TheFirstLineSaysWhatTheTurntableSpans) {
  TempDir dir;
  xanim::test::write(dir / "m.x", model({{"Walk", 91}}));
  const std::vector<std::string> render = {
      "render", dir / "m.x",   "--size", "8x8",   "--spp",
      "1",      "--turntable", "360",    "--out", dir / "o/f.####.exr"};
  CliRun r = xanim(with(render, {"--frames", "0-59"}));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string first = r.out.substr(0, r.out.find('\n'));
  EXPECT_EQ(first,
            "rendering frames 0-59 (60 frames), 1 meshes (0 skinned), set Walk; turntable 360° "
            "over shot 0-90; these frames 0-59 turn 0°-233° (for a full turn over them: "
            "--framing 0-59)");
  r = xanim(with(render, {"--frames", "0-59", "--framing", "0-59", "--skip-existing"}));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(
      r.out.substr(0, r.out.find('\n')).ends_with("; turntable 360° over framing 0-59 (shot 0-90)"))
      << r.out;
  EXPECT_FALSE(contains(r.out, "these frames")) << r.out;
  // No turntable, nothing said.
  r = xanim({"render", dir / "m.x", "--size", "8x8", "--spp", "1", "--frames", "0", "--out",
             dir / "s/f.####.exr"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(contains(r.out, "turntable")) << r.out;
}

TEST(CliRenderPlan, HelpOfFramingSaysTheShot) {
  const CliRun r = xanim({"render", "--help"});
  ASSERT_EQ(r.code, 0);
  const std::size_t at = r.out.find("--framing");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
  EXPECT_TRUE(contains(line, "(default: the shot")) << line;
  EXPECT_FALSE(contains(line, "the rendered frames")) << line;
}

// --- the up axis (issue 29, friction) ------------------------------------------------------------

// A box 4 long along Z, 1 along Y and X: more than 1.5 times as long as it is tall for +Y, and
// not wide, so the render says once, before the first frame, which up axis it uses and how to
// change it.
TEST(CliRenderUpAxis, ALyingModelGetsOneNoteNamingTheFlag) {
  TempDir dir;
  xanim::test::write(dir / "long.x", model({}, {0.5, 0.5, 2.0}));
  xanim::test::write(dir / "tall.x", model({}, {0.5, 2.0, 0.5}));
  const std::vector<std::string> tiny = {"--frames", "0-1", "--size", "8x8", "--spp", "1"};
  CliRun r = xanim(with({"render", dir / "long.x", "--out", dir / "l/f.####.exr"}, tiny));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(count(r.err, "note: "), 1u) << r.err;
  EXPECT_TRUE(contains(r.err, "note: " + dir / "long.x" +
                                  ": the bind pose is 4x longer along Z than along the up axis "
                                  "in use, +Y: if the model lies on its side, turn it upright "
                                  "with --up-axis +Z (a scene file: \"up_axis\": \"+Z\"; -Z if "
                                  "it then stands on its head)"))
      << r.err;
  r = xanim(
      with({"render", dir / "long.x", "--up-axis", "+Z", "--out", dir / "z/f.####.exr"}, tiny));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(contains(r.err, "note: ")) << r.err;
  r = xanim(with({"render", dir / "tall.x", "--out", dir / "t/f.####.exr"}, tiny));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(contains(r.err, "note: ")) << r.err;
  // But the tall box read as Z-up lies down.
  r = xanim(
      with({"render", dir / "tall.x", "--up-axis", "+Z", "--out", dir / "y/f.####.exr"}, tiny));
  EXPECT_TRUE(contains(r.err, "4x longer along Y than along the up axis in use, +Z")) << r.err;
}

// `info`'s extent is a neutral measurement; the hint comes only with the render's criterion.
TEST(CliRenderUpAxis, InfoExtentIsNoVerdict) {
  TempDir dir;
  xanim::test::write(dir / "long.x", model({}, {0.5, 0.5, 2.0}));
  xanim::test::write(dir / "flat.x", model({}, {1.5, 1.0, 1.0}));  // longest along X, 1.5x
  CliRun r = xanim({"info", dir / "flat.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "extent: x 3, y 2, z 2\n")) << r.out;
  EXPECT_FALSE(contains(r.out, "largest")) << r.out;
  r = xanim({"info", dir / "long.x"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out,
                       "extent: x 1, y 1, z 4 (4x longer along Z than along Y, the "
                       "render's default up axis: if the model lies on its side, render "
                       "it with --up-axis +Z)\n"))
      << r.out;
}

// --- checked before rendering (issue 29, friction) -----------------------------------------------

// A contact sheet or page that cannot be written fails before the first frame: no frame is
// rendered (they used to be rendered in full, then the sheet or the page failed).
TEST(CliRenderChecks, ContactSheetAndPageArePlacesCheckedBeforeTheFirstFrame) {
  TempDir dir;
  xanim::test::write(dir / "m.x", model({{"Walk", 30}}));
  xanim::test::write_text(dir / "file", "not a folder");
  fs::create_directories(dir / "folder.png");
  const std::vector<std::string> render = {
      "render", dir / "m.x", "--frames", "0-2",   "--size",
      "8x8",    "--spp",     "1",        "--out", dir / "o/f.####.exr"};
  struct Case {
    std::vector<std::string> flags;
    int code;
    std::string message;
  };
  const Case cases[] = {
      {{"--contact-sheet", dir / "sheet.jpg"},
       2,
       "contact sheet " + dir / "sheet.jpg" + ": the file must end in .png"},
      {{"--contact-sheet", dir / "file/sheet.png"}, 4, "contact sheet " + dir / "file/sheet.png"},
      {{"--contact-sheet", dir / "folder.png"}, 4, "is a folder, not a file"},
      {{"--page", dir / "file/page"}, 4, "page " + dir / "file/page"},
  };
  for (const Case& c : cases) {
    const CliRun r = xanim(with(render, c.flags));
    EXPECT_EQ(r.code, c.code) << c.flags[1] << ": " << r.err;
    EXPECT_TRUE(contains(r.err, c.message)) << c.flags[1] << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "o/f.0000.exr")) << c.flags[1];
  }
  // `page -o DIR` alike (its frames elsewhere, so only the page's folder is wrong).
  const CliRun r = xanim({"page", dir / "m.x", "-o", dir / "file/p", "--frames", "0-2", "--size",
                          "8x8", "--spp", "1", "--out", dir / "o/f.####.exr"});
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_FALSE(fs::exists(dir / "o/f.0000.exr"));
  // A good sheet in a folder still to be made works.
  EXPECT_EQ(xanim(with(render, {"--contact-sheet", dir / "new/sheet.png", "--quiet"})).code, 0);
  EXPECT_TRUE(fs::is_regular_file(dir / "new/sheet.png"));
}

// --- nothing to render (issue 29, friction) ------------------------------------------------------

TEST(CliRenderChecks, AModelWithNoMeshIsAnInputErrorUnlessAllowed) {
  TempDir dir;
  XFile bare = model({{"Walk", 30}});
  bare.frames[0].children[0].meshes.clear();
  xanim::test::write(dir / "bare.x", bare);
  XFile flat = model({{"Walk", 30}});
  // One triangle whose corners lie on a line: no area, nothing to see.
  flat.frames[0].children[0].meshes = {
      {"Line", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}}, {}, {}, {}, {}, {}, {}}};
  xanim::test::write(dir / "flat.x", flat);
  for (const char* file : {"bare.x", "flat.x"}) {
    const std::vector<std::string> render = {
        "render", dir / file, "--frames", "0-1",   "--size",
        "8x8",    "--spp",    "1",        "--out", dir / "o/f.####.exr"};
    CliRun r = xanim(render);
    EXPECT_EQ(r.code, 3) << file << ": " << r.err;
    EXPECT_TRUE(contains(r.err, dir / file + " has no mesh to render")) << r.err;
    EXPECT_TRUE(contains(r.err, "--allow-empty")) << r.err;
    EXPECT_FALSE(fs::exists(dir / "o"));
    r = xanim(with(render, {"--allow-empty", "--quiet"}));
    EXPECT_EQ(r.code, 0) << file << ": " << r.err;
    EXPECT_TRUE(fs::is_regular_file(dir / "o/f.0001.exr")) << file;
    fs::remove_all(dir / "o");
  }
}

// --- output names (issue 29, friction) -----------------------------------------------------------

// scene.json is named after its folder (the bundled scenes and the golden references rely on
// it); any other scene file after its own stem, so two scenes in one folder never write the same
// frames.
TEST(CliRenderOutputs, SceneFilesAreNamedAfterTheirStemExceptSceneJson) {
  TempDir dir;
  fs::create_directories(dir / "shots");
  xanim::test::write(dir / "shots/m.x", model({{"Walk", 30}}));
  for (const char* name : {"a.json", "b.json", "scene.json"}) {
    xanim::test::write_text(dir.path() / "shots" / name,
                            R"({"model": "m.x", "timeline": {"frames": 1}})");
  }
  for (const auto& [scene, frames] : std::map<std::string, std::string>{
           {"a.json", "a.0000.exr"}, {"b.json", "b.0000.exr"}, {"scene.json", "shots.0000.exr"}}) {
    const CliRun r = xanim(with({"page", dir / ("shots/" + scene), "-o", dir / "pg"}, kTiny));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::is_regular_file(dir.path() / "pg/frames" / frames)) << scene;
  }
}

// --- adaptive sampling (issue 25, item 3) --------------------------------------------------------

// --noise-threshold through the verbs: a bad value is a usage error naming the flag; 0 is the
// render without the flag, byte for byte; a frame rendered alone is the frame of a range, byte for
// byte; --aovs adds the spp channel and the EXR records the threshold (both read with OIIO's
// oiiotool); the scene's "noise_threshold" is taken and the flag wins over it; check.json keeps
// the flag, so a check that asks for another threshold is told.
TEST(CliRenderAdaptive, NoiseThresholdThroughTheVerbs) {
  TempDir dir;
  xanim::test::write(dir / "a.x", model({{"Slide", 1.0}}));
  for (const char* bad : {"-0.1", "nan", "inf", "low"}) {
    const CliRun r = xanim(with(
        {"render", dir / "a.x", "--out", dir / "bad.####.exr", "--noise-threshold", bad}, kTiny));
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_TRUE(contains(r.err, "--noise-threshold")) << bad << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "bad.0000.exr"));
  const std::vector<std::string> small = {"--size", "32x18", "--spp", "16", "--quiet"};
  auto render = [&](const std::string& input, const std::string& name,
                    const std::vector<std::string>& extra) {
    const CliRun r =
        xanim(with(with({"render", input, "--out", dir / (name + ".####.exr")}, small), extra));
    EXPECT_EQ(r.code, 0) << name << ": " << r.err;
    return dir / (name + ".0002.exr");
  };
  using xanim::test::read_bytes;
  EXPECT_EQ(read_bytes(render(dir / "a.x", "plain", {"--frames", "2"})),
            read_bytes(render(dir / "a.x", "zero", {"--frames", "2", "--noise-threshold", "0"})));
  const std::vector<std::string> adaptive = {"--noise-threshold", "0.05", "--aovs"};
  const std::string alone = render(dir / "a.x", "alone", with({"--frames", "2"}, adaptive));
  EXPECT_EQ(read_bytes(alone),
            read_bytes(render(dir / "a.x", "range", with({"--frames", "0-3"}, adaptive))));
  int status = 0;
  const std::string info = xanim::test::shell_output(
      "oiiotool --info -v '" + alone + "' --ch spp --printstats", &status);
  EXPECT_EQ(status, 0) << info;
  EXPECT_TRUE(contains(info, "spp (float)")) << info;
  EXPECT_TRUE(contains(info, "xanim:noise_threshold: 0.05")) << info;
  // At 16 samples the first pass is 4: the background's 4 x 4 blocks stop there, the blocks on
  // the box's edges take 16.
  EXPECT_TRUE(contains(info, "Stats Min: 4.000000")) << info;
  EXPECT_TRUE(contains(info, "Stats Max: 16.000000")) << info;
  EXPECT_NE(read_bytes(alone), read_bytes(dir / "plain.0002.exr"));
  // The threshold is part of the frames' identity: a resume without it renders the frame again.
  const CliRun resume = xanim({"render", dir / "a.x", "--out", dir / "alone.####.exr", "--frames",
                               "2", "--size", "32x18", "--spp", "16", "--skip-existing"});
  EXPECT_EQ(resume.code, 0) << resume.err;
  EXPECT_TRUE(
      contains(resume.out + resume.err, "(it has xanim:noise_threshold 0.05, this job has none)"))
      << resume.out << resume.err;

  xanim::test::write_text(dir / "s.json",
                          R"({"model": "a.x", "render": {"noise_threshold": 0.1}})");
  // A double, the float's shortest decimal (0.1, not 0.100000001).
  EXPECT_EQ(std::stod(exr_attribute(render(dir / "s.json", "field", {"--frames", "2"}),
                                    "xanim:noise_threshold")),
            0.1);
  EXPECT_EQ(std::stod(exr_attribute(
                render(dir / "s.json", "flag", {"--frames", "2", "--noise-threshold", "0.2"}),
                "xanim:noise_threshold")),
            0.2);

  const std::string refs = dir / "refs";
  auto check = [&](const std::vector<std::string>& extra) {
    return xanim(with({"check", dir / "a.x", "--refs", refs, "--report", dir / "report", "--size",
                       "16x8", "--spp", "16", "--frames", "1"},
                      extra));
  };
  CliRun r = check({"--noise-threshold", "0.05", "--update"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(read_bytes(refs + "/check.json"))["flags"]["noise-threshold"],
            0.05);
  r = check({});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  r = check({"--noise-threshold", "0"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "noise-threshold is 0.05, --noise-threshold gives 0")) << r.err;
}

}  // namespace
#endif  // XANIM_HAVE_RENDER
