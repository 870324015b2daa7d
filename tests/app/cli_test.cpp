// SPDX-License-Identifier: MIT
// The `xanim` binary run as a user would: exit codes, messages, files. Fixtures are .X text the
// tests write (tests/scenes/pipeline/pipeline_test_util.h).
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pipeline_test_util.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using xanim::test::TempDir;
using xanim::test::XFile;
using xanim::test::XFrame;

struct CliRun {
  int code = -1;
  std::string out, err;
};

// Starts the binary with stdout/stderr to files in `dir`; returns the pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err,
            char* const* envp = environ) {
  std::vector<std::string> all = {XANIM_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(rc, 0) << "cannot start " << argv[0];
  return rc == 0 ? pid : -1;
}

int wait(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// `env`: variables set (or replaced) on top of this process's environment.
CliRun xanim(const std::vector<std::string>& args,
             const std::vector<std::pair<std::string, std::string>>& env = {}) {
  static int counter = 0;
  const fs::path base = fs::temp_directory_path() / ("xanim-cli-" + std::to_string(::getpid()) +
                                                     "-" + std::to_string(counter++));
  std::vector<std::string> entries;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    bool replaced = false;
    for (const auto& [name, value] : env) replaced = replaced || entry.starts_with(name + "=");
    if (!replaced) entries.push_back(entry);
  }
  for (const auto& [name, value] : env) entries.push_back(name + "=" + value);
  std::vector<char*> envp;
  for (std::string& e : entries) envp.push_back(e.data());
  envp.push_back(nullptr);
  CliRun r;
  const pid_t pid = spawn(args, base.string() + ".out", base.string() + ".err", envp.data());
  if (pid < 0) return r;
  r.code = wait(pid);
  r.out = xanim::test::read_bytes(base.string() + ".out");
  r.err = xanim::test::read_bytes(base.string() + ".err");
  fs::remove(base.string() + ".out");
  fs::remove(base.string() + ".err");
  return r;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// One box moving along +X for 2 s (60 ticks at 30/s), under a root.
XFile animated() {
  XFile f;
  XFrame root{"Root", glm::dmat4(1.0), {}, {}};
  XFrame box{"Box", glm::dmat4(1.0), {xanim::test::box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5})}, {}};
  root.children.push_back(box);
  f.frames.push_back(root);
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
  EXPECT_EQ(via_scene.err, "");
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
  std::vector<std::string> update = {"check", dir / "arm.x", "--out", dir / "m/x.####.exr",
                                     "--update"};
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

  // A channel the files lack.
  r = check({"--frames", "0", "--channels", "R,G,B,A,Z"});
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(contains(r.out, "no channel 'Z' (the file has R, G, B, A)")) << r.out;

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
  EXPECT_TRUE(fs::is_regular_file(dir / "pg/frames/" + fs::path(dir.path()).filename().string() +
                                  ".0001.png"));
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

  // Usage errors: no folder, an unknown output, --set on a bare model, --pixel.
  EXPECT_EQ(xanim({"page", dir / "s.json"}).code, 2);
  const CliRun unknown =
      xanim({"page", dir / "s.json", "-o", dir / "pg3", "--outputs", "Nope", "--quiet"});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_TRUE(contains(unknown.err, "--outputs Nope")) << unknown.err;
  EXPECT_FALSE(fs::exists(dir / "pg3/index.html"));
  const CliRun set = xanim({"page", dir / "a.x", "-o", dir / "pg4", "--set", "Slide"});
  EXPECT_EQ(set.code, 2);
  EXPECT_TRUE(contains(set.err, "--set")) << set.err;
  EXPECT_EQ(xanim({"page", dir / "s.json", "-o", dir / "pg5", "--pixel", "1,1"}).code, 2);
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
  EXPECT_TRUE(contains(r.out, "xanim ")) << r.out;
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
