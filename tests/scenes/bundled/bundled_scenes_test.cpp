// SPDX-License-Identifier: MIT
//
// The bundled scenes (scenes/bundled/<name>/): the generator reproduces the committed models, the
// models load cleanly, each scene's timeline matches its committed expected JSON, and the key facts
// each scene's README states hold, computed here by hand from the scene's numbers (not through the
// controller).
//
// Expected timelines: tests/scenes/bundled/expected/<name>.timeline.json. To regenerate them after
// a deliberate change, run these tests with XANIM_UPDATE_GOLDEN=1 (they then write the files and
// fail, so an update never passes silently) and commit the files on their own.
#include "anim/xfile/animation_files.h"
#include "anim/xfile/loader.h"
#include "base/version.h"
#include "bundled_json_diff.h"
#include "scenes/file/scene_file.h"
#include "scenes/file/scene_setup.h"
#include "scenes/file/timeline.h"
#include "scenes/playback/frame_loop.h"
#include "tests/support/corpus.h"
#include "tests/support/files.h"
#include "tests/support/sequencer_scene.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace xanim::scenes::bundled {
namespace {

namespace fs = std::filesystem;
using anim::Vec3;
using test_support::read_bytes;
using test_support::TempDir;

const fs::path kSourceDir = XANIM_SOURCE_DIR;
const fs::path kScenesDir = kSourceDir / "scenes" / "bundled";
const fs::path kExpectedDir = kSourceDir / "tests" / "scenes" / "bundled" / "expected";

// The scenes whose models the generator writes (tiny plays the shared corpus's tiny.x).
const std::vector<std::string> kGenerated = {"spaceport", "blending",  "priority", "pingpong",
                                             "sequencer", "callbacks", "clips"};
// The animation files the generator writes beside a model (scenes/bundled/<scene>/<file>).
const std::vector<std::string> kGeneratedAnimationFiles = {"clips/wave.x", "clips/reach.x"};

fs::path scene_file(const std::string& name) {
  return kScenesDir / name / "scene.json";
}

// A scene prepared and played through its timeline (with outputs).
struct Recorded {
  file::PreparedScene scene;
  file::Timeline timeline;

  const file::FrameRecord& frame(long k) const {
    const long first = timeline.frames.front().frame;
    return timeline.frames.at(static_cast<std::size_t>(k - first));
  }
};

// Records a bundled scene; on failure adds a test failure and returns nothing.
std::optional<Recorded> record(const std::string& name) {
  auto spec = file::load_scene_file(scene_file(name));
  if (!spec) {
    ADD_FAILURE() << spec.error().message;
    return std::nullopt;
  }
  auto prepared = file::prepare_scene(std::move(*spec));
  if (!prepared) {
    ADD_FAILURE() << prepared.error().message;
    return std::nullopt;
  }
  Recorded r{std::move(*prepared), {}};
  auto tl = file::record_timeline(r.scene, true);
  if (!tl) {
    ADD_FAILURE() << tl.error().message;
    return std::nullopt;
  }
  r.timeline = std::move(*tl);
  if (r.timeline.frames.empty()) {
    ADD_FAILURE() << name << ": the timeline has no frames";
    return std::nullopt;
  }
  return r;
}

const file::OutputSrt& output(const file::FrameRecord& f, std::string_view name) {
  for (const file::OutputSrt& o : f.outputs) {
    if (o.name == name) return o;
  }
  ADD_FAILURE() << "frame " << f.frame << " has no output named " << name;
  static const file::OutputSrt kNone;
  return kNone;
}

// The angle in degrees, in (−180, 180], of a rotation about `axis` (0 x, 1 y, 2 z) as a
// quaternion in GetSRT's convention; q and −q are the same rotation.
double angle_about(const anim::Quat& q, int axis) {
  const double s = axis == 0 ? q.x : axis == 1 ? q.y : q.z;
  double deg = 2.0 * std::atan2(s, q.w) * 180.0 / std::numbers::pi;
  while (deg > 180.0) deg -= 360.0;
  while (deg <= -180.0) deg += 360.0;
  return deg;
}

// a − b as an angle difference in (−180, 180].
double angle_diff(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

void expect_vec(const Vec3& actual, const Vec3& expected, double tol, const std::string& what) {
  EXPECT_NEAR(actual.x, expected.x, tol) << what;
  EXPECT_NEAR(actual.y, expected.y, tol) << what;
  EXPECT_NEAR(actual.z, expected.z, tol) << what;
}

// LOOP's periodic position (SEMANTICS 1.3).
double loop(double x, double period) {
  return x - period * std::floor(x / period);
}

std::string at_time(const file::FrameRecord& f) {
  return std::string("frame ")
      .append(std::to_string(f.frame))
      .append(", t = ")
      .append(std::to_string(f.time_s));
}

// --- The comparer itself ---------------------------------------------------------------------

TEST(BundledJsonDiff, NamesTheFirstDifferenceWithItsFrame) {
  const auto e = nlohmann::json::parse(R"({"frames": [{"frame": 7, "x": [1.0, 2.0]},
                                                      {"frame": 8, "x": [1.0, 2.0]}]})");
  auto a = e;
  EXPECT_EQ(testing::first_json_difference(e, a), std::nullopt);
  a["frames"][1]["x"][1] = 2.0 * (1.0 + 1e-12);  // within 1e-9 relative
  EXPECT_EQ(testing::first_json_difference(e, a), std::nullopt);
  a["frames"][1]["x"][1] = 2.0 * (1.0 + 1e-8);
  const auto d = testing::first_json_difference(e, a);
  ASSERT_TRUE(d.has_value());
  EXPECT_NE(d->find("frames[1] (frame 8).x[1]"), std::string::npos) << *d;
}

TEST(BundledJsonDiff, ReportsMissingExtraAndRetypedMembers) {
  const auto e = nlohmann::json::parse(R"({"a": 1, "b": "s", "c": [1, 2]})");
  // "" when they agree, so a missed difference fails the find below instead of crashing.
  auto diff = [&](const char* actual) {
    return testing::first_json_difference(e, nlohmann::json::parse(actual)).value_or("");
  };
  EXPECT_NE(diff(R"({"a": 1, "c": [1, 2]})").find("missing member \"b\""), std::string::npos);
  EXPECT_NE(diff(R"({"a": 1, "b": "s", "c": [1, 2], "d": 0})").find("unexpected member \"d\""),
            std::string::npos);
  EXPECT_NE(diff(R"({"a": 1, "b": null, "c": [1, 2]})").find("b: expected \"s\""),
            std::string::npos);
  EXPECT_NE(diff(R"({"a": 1, "b": "s", "c": [1, 2, 3]})").find("c: expected 2 elements, got 3"),
            std::string::npos);
  EXPECT_EQ(diff(R"({"a": 1.0, "b": "s", "c": [1, 2]})"), "");  // 1 and 1.0 are one number
  // Near zero the tolerance is absolute: ±1e-17 agree with 0, 1e-6 does not.
  EXPECT_TRUE(testing::numbers_agree(0.0, -1e-17, 1e-9));
  EXPECT_FALSE(testing::numbers_agree(0.0, 1e-6, 1e-9));
  EXPECT_TRUE(testing::numbers_agree(1e6, 1e6 + 1e-4, 1e-9));
  EXPECT_FALSE(testing::numbers_agree(1e6, 1e6 + 1e-2, 1e-9));
}

// --- Models --------------------------------------------------------------------------------

// The committed .x files are what the generator writes now, byte for byte (they can't drift
// from scenes/bundled/generator/scene_models.cpp), and it writes no other scene.
TEST(BundledModels, GeneratorReproducesTheCommittedFiles) {
  TempDir dir;
  const fs::path log = dir.path() / "log.txt";
  std::string command("\"");
  command.append(XANIM_MAKE_SCENES)
      .append("\" \"")
      .append((dir.path() / "out").string())
      .append("\" > \"")
      .append(log.string())
      .append("\" 2>&1");
  ASSERT_EQ(std::system(command.c_str()), 0) << command << "\n" << read_bytes(log);
  std::vector<std::string> written;
  for (const auto& entry : fs::directory_iterator(dir.path() / "out")) {
    written.push_back(entry.path().filename().string());
  }
  std::sort(written.begin(), written.end());
  std::vector<std::string> expected = kGenerated;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(written, expected);
  std::vector<std::string> files;
  for (const std::string& name : kGenerated) files.push_back(name + "/" + name + ".x");
  files.insert(files.end(), kGeneratedAnimationFiles.begin(), kGeneratedAnimationFiles.end());
  for (const std::string& file : files) {
    const fs::path committed = kScenesDir / file;
    const std::string now = read_bytes(dir.path() / "out" / file);
    const std::string then = read_bytes(committed);
    if (now == then) continue;
    // Say where: the first differing line.
    std::istringstream a(then), b(now);
    std::string la, lb;
    std::size_t line = 0;
    while (true) {
      ++line;
      const bool ga = static_cast<bool>(std::getline(a, la));
      const bool gb = static_cast<bool>(std::getline(b, lb));
      if (!ga && !gb) break;
      if (!ga || !gb || la != lb) break;
    }
    ADD_FAILURE()
        << committed.string() << " differs from what xanim_make_scenes writes now (line " << line
        << ": committed \"" << la << "\", generated \"" << lb
        << "\"). Regenerate with `xanim_make_scenes scenes/bundled` from the repository root "
           "and commit the result.";
  }
}

TEST(BundledModels, CommittedFilesLoadWithoutWarnings) {
  for (const std::string& name : kGenerated) {
    const fs::path file = kScenesDir / name / (name + ".x");
    auto model = anim::xfile::load_file(file);
    ASSERT_TRUE(model) << model.error().message;
    for (const auto& w : model->warnings) ADD_FAILURE() << file.string() << ": " << w.message;
    EXPECT_FALSE(model->meshes.empty()) << name;
    EXPECT_FALSE(model->animation_sets.empty()) << name;
    // Every mesh hangs from a named frame of its own (golden-image masks are per frame).
    std::map<std::size_t, int> per_frame;
    for (const auto& m : model->meshes) {
      EXPECT_FALSE(model->hierarchy.name(m.frame).empty()) << name << ": mesh " << m.name;
      EXPECT_FALSE(m.normals.empty()) << name << ": mesh " << m.name;
      EXPECT_EQ(m.face_materials.size(), m.faces.size()) << name << ": mesh " << m.name;
      EXPECT_EQ(++per_frame[m.frame], 1) << name << ": two meshes on one frame";
    }
  }
}

// chapter Lab 10.1: one set, five animations, one per animated frame, every one as long as the
// ship's (the chapter's note on the 2003 SDK: the radar domes' keys run the whole 20 s).
TEST(BundledModels, SpaceportHasOneSetOfFiveEquallyLongAnimations) {
  auto model = anim::xfile::load_file(kScenesDir / "spaceport" / "spaceport.x");
  ASSERT_TRUE(model) << model.error().message;
  ASSERT_EQ(model->animation_sets.size(), 1u);
  const auto& set = *model->animation_sets[0];
  EXPECT_EQ(set.name(), "Launch");
  EXPECT_DOUBLE_EQ(set.period_s(), 20.0);
  ASSERT_EQ(set.animation_count(), 5u);
  std::vector<std::string> names;
  for (std::size_t a = 0; a < set.animation_count(); ++a) {
    std::string_view n;
    set.animation_name(a, &n);
    names.emplace_back(n);
    double last = 0.0;
    for (const auto& k : set.translation_keys(a)) last = std::max(last, k.time_ticks);
    for (const auto& k : set.rotation_keys(a)) last = std::max(last, k.time_ticks);
    for (const auto& k : set.scale_keys(a)) last = std::max(last, k.time_ticks);
    EXPECT_DOUBLE_EQ(last, set.period_ticks()) << n << " ends before the set's period";
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"HangarDoorLeft", "HangarDoorRight", "RadarDomeA",
                                             "RadarDomeB", "Ship"}));
  // The domes turn many times in those 20 s: 5 and 4 turns, one key per 45°.
  std::size_t a = 0;
  ASSERT_EQ(set.animation_index("RadarDomeA", &a), anim::D3dxStatus::ok);
  EXPECT_EQ(set.rotation_key_count(a), 41u);
  ASSERT_EQ(set.animation_index("RadarDomeB", &a), anim::D3dxStatus::ok);
  EXPECT_EQ(set.rotation_key_count(a), 33u);
}

// --- Timelines against their expected files -------------------------------------------------

class BundledTimeline : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledTimeline, MatchesTheExpectedFile) {
  const std::string name = GetParam();
  auto spec = file::load_scene_file(scene_file(name));
  ASSERT_TRUE(spec) << spec.error().message;
  if (name == "tiny") XANIM_REQUIRE_CORPUS(spec->model);  // the model is the shared corpus's
  auto r = record(name);
  ASSERT_TRUE(r);
  std::string text = file::timeline_json(r->timeline, true);
  const fs::path expected_file = kExpectedDir / (name + ".timeline.json");
  // The version that wrote it is information, not behaviour: the expected files name none, so
  // they stay valid for every version (and an update writes none).
  const std::string version_line = "  \"xanim\": \"" + xanim::version_string() + "\",\n";
  const std::size_t version_at = text.find(version_line);
  ASSERT_NE(version_at, std::string::npos) << text.substr(0, 200);
  text.erase(version_at, version_line.size());
  const char* update = std::getenv("XANIM_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    fs::create_directories(kExpectedDir);
    std::ofstream(expected_file, std::ios::binary) << text;
    FAIL() << "XANIM_UPDATE_GOLDEN=1: wrote " << expected_file.string()
           << "; review it, commit it on its own, and rerun without the variable";
  }
  ASSERT_TRUE(fs::exists(expected_file))
      << expected_file.string() << " is missing: run with XANIM_UPDATE_GOLDEN=1 to write it";
  const auto expected = nlohmann::json::parse(read_bytes(expected_file), nullptr, false);
  ASSERT_FALSE(expected.is_discarded()) << expected_file.string() << " is not valid JSON";
  const auto actual = nlohmann::json::parse(text, nullptr, false);
  ASSERT_FALSE(actual.is_discarded()) << "timeline_json wrote invalid JSON";
  if (auto d = testing::first_json_difference(expected, actual)) {
    FAIL() << name << ": the timeline differs from " << expected_file.string() << " at " << *d
           << "\n(if the change is intended, regenerate with XANIM_UPDATE_GOLDEN=1)";
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, BundledTimeline,
                         ::testing::Values("spaceport", "blending", "priority", "pingpong",
                                           "sequencer", "callbacks", "clips", "tiny"),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           return param_info.param;
                         });

// --- What each scene's README says, by hand -----------------------------------------------------

// spaceport: the ship waits in the hangar to 5 s, taxis out to z = −15 by 8 s, lifts to
// (0, 9, −22) by 10 s, climbs away to (0, 33, −70) by 18 s and holds; the doors slide 11 apart
// over 2-5 s and back over 14-17 s; dome A turns +90°/s, dome B −72°/s about +Y.
TEST(BundledScenes, SpaceportShipDoorsAndDomes) {
  auto r = record("spaceport");
  ASSERT_TRUE(r);
  auto lerp = [](Vec3 a, Vec3 b, double s) { return a + (b - a) * s; };
  auto ship = [&](double t) {
    if (t <= 5) return Vec3(0, 3, 15);
    if (t <= 8) return lerp({0, 3, 15}, {0, 3, -15}, (t - 5) / 3);
    if (t <= 10) return lerp({0, 3, -15}, {0, 9, -22}, (t - 8) / 2);
    if (t <= 18) return lerp({0, 9, -22}, {0, 33, -70}, (t - 10) / 8);
    return Vec3(0, 33, -70);
  };
  auto door_open = [](double t) {  // 0 closed … 1 open
    if (t <= 2) return 0.0;
    if (t <= 5) return (t - 2) / 3;
    if (t <= 14) return 1.0;
    if (t <= 17) return 1.0 - (t - 14) / 3;
    return 0.0;
  };
  for (long k : {0L, 30L, 75L, 105L, 150L, 195L, 240L, 270L, 300L, 420L, 465L, 540L, 570L, 599L}) {
    const file::FrameRecord& f = r->frame(k);
    const double t = k / 30.0;
    expect_vec(output(f, "Ship").srt.translation, ship(t), 1e-9, at_time(f));
    const double open = door_open(t);
    expect_vec(output(f, "HangarDoorLeft").srt.translation, {-5.5 - 11 * open, 5.5, -0.5}, 1e-9,
               at_time(f));
    expect_vec(output(f, "HangarDoorRight").srt.translation, {5.5 + 11 * open, 5.5, -0.5}, 1e-9,
               at_time(f));
    EXPECT_NEAR(angle_diff(angle_about(output(f, "RadarDomeA").srt.rotation, 1), 90.0 * t), 0.0,
                1e-7)
        << at_time(f);
    EXPECT_NEAR(angle_diff(angle_about(output(f, "RadarDomeB").srt.rotation, 1), -72.0 * t), 0.0,
                1e-7)
        << at_time(f);
    expect_vec(output(f, "RadarDomeA").srt.translation, {0, 24, 0}, 1e-12, at_time(f));
  }
}

// blending (SEMANTICS 3.3): tracks 0 (+100) and 1 (−100) at weights 1/1 cancel (x = 0); from
// 10 s track 0 has 0.4 and x = (0.4·100f − 100f)/1.4 = −42.857·f, f the fraction of the loop.
// The bar blends identity (0.75) with 90° about +Y (0.25): 22.5°.
TEST(BundledScenes, BlendingCubeAndBar) {
  auto r = record("blending");
  ASSERT_TRUE(r);
  for (long k = 0; k < 160; k += 4) {
    const file::FrameRecord& f = r->frame(k);
    const double t = k / 8.0;
    const double frac = loop(t, 10.0) / 10.0;
    const double x = t < 10.0 ? 0.0 : (0.4 * 100.0 * frac + 1.0 * -100.0 * frac) / 1.4;
    expect_vec(output(f, "Cube").srt.translation, {x, 0, 0}, 1e-9, at_time(f));
    EXPECT_DOUBLE_EQ(f.tracks[0].weight, t < 10.0 ? 1.0 : 0.4) << at_time(f);
    EXPECT_DOUBLE_EQ(f.tracks[1].weight, 1.0) << at_time(f);
    const anim::Quat& q = output(f, "Bar").srt.rotation;
    EXPECT_NEAR(angle_about(q, 1), 22.5, 1e-9) << at_time(f);
    EXPECT_NEAR(q.x, 0.0, 1e-12) << at_time(f);
    EXPECT_NEAR(q.z, 0.0, 1e-12) << at_time(f);
    EXPECT_NEAR(q.w * q.w + q.y * q.y, 1.0, 1e-12) << at_time(f);
    expect_vec(output(f, "Bar").srt.translation, {0, 45, 0}, 1e-12, at_time(f));
  }
  // The chapter's number, at the end of the second loop.
  EXPECT_NEAR(output(r->frame(159), "Cube").srt.translation.x, -42.857142857142857 * 0.9875, 1e-9);
}

// priority (SEMANTICS 3.4): final = high + (low − high)·b with high = +100, low = −100.
TEST(BundledScenes, PriorityBlendSteps) {
  auto r = record("priority");
  ASSERT_TRUE(r);
  auto blend = [](double t) {
    if (t < 3) return 0.25;
    if (t < 6) return 0.5;
    if (t < 9) return 0.75;
    if (t < 10) return 0.0;
    if (t < 14) return (t - 10) / 4;
    return 1.0;
  };
  for (long k = 0; k < 128; ++k) {
    const file::FrameRecord& f = r->frame(k);
    const double t = k / 8.0;
    const double b = blend(t);
    EXPECT_NEAR(f.priority_blend, b, 1e-12) << at_time(f);
    expect_vec(output(f, "Cube").srt.translation, {100.0 + (-100.0 - 100.0) * b, 0, 0}, 1e-9,
               at_time(f));
  }
  // The chapter's three examples.
  EXPECT_NEAR(output(r->frame(12), "Cube").srt.translation.x, 50.0, 1e-12);   // b = 0.25
  EXPECT_NEAR(output(r->frame(36), "Cube").srt.translation.x, 0.0, 1e-12);    // b = 0.5
  EXPECT_NEAR(output(r->frame(60), "Cube").srt.translation.x, -50.0, 1e-12);  // b = 0.75
  EXPECT_EQ(r->frame(0).tracks[0].priority, anim::Priority::high);
  EXPECT_EQ(r->frame(0).tracks[1].priority, anim::Priority::low);
}

// pingpong (SEMANTICS 1.3): θ(p) = −45° + 45°·p over the 2 s period; LOOP wraps, ONCE clamps,
// PINGPONG mirrors. Bob i hangs 30 below its pivot (x_i, 40, 0), x = −40, 0, 40:
// bob = (x_i + 30 sin θ, 40 − 30 cos θ, 0).
TEST(BundledScenes, PingpongThreePlaybackTypes) {
  auto spec = file::load_scene_file(scene_file("pingpong"));
  ASSERT_TRUE(spec) << spec.error().message;
  auto prepared = file::prepare_scene(std::move(*spec));
  ASSERT_TRUE(prepared) << prepared.error().message;
  file::PreparedScene& scene = *prepared;
  const char* names[3] = {"Loop", "Once", "Pingpong"};
  const double pivot_x[3] = {-40.0, 0.0, 40.0};
  auto periodic = [](int playback, double t) {
    if (playback == 0) return loop(t, 2.0);
    if (playback == 1) return std::min(std::max(t, 0.0), 2.0);
    const double q = loop(t, 4.0);
    return q <= 2.0 ? q : 4.0 - q;
  };
  playback::FrameLoop frames(scene.controller(), scene.loop);
  std::vector<anim::Mat4> world(scene.model.hierarchy.size());
  int checked = 0;
  for (long k = 0; k <= 63; ++k) {
    ASSERT_TRUE(frames.next());
    const double t = k / 8.0;
    ASSERT_TRUE(scene.model.hierarchy.compute_world_from_local(world));
    anim::TrackDesc d;
    for (int i = 0; i < 3; ++i) {
      const double p = periodic(i, t);
      const double theta = -45.0 + 45.0 * p;
      const std::string what = std::string(names[i]).append(" at t = ").append(std::to_string(t));
      scene.controller().get_track_desc(static_cast<std::size_t>(i), &d);
      EXPECT_NEAR(scene.controller().track_animation_set(i)->periodic_position_s(d.position_s), p,
                  1e-12)
          << what;
      for (const file::OutputSrt& o : scene.outputs) {
        if (o.name == std::string("Pendulum") + names[i]) {
          EXPECT_NEAR(angle_about(o.srt.rotation, 2), theta, 1e-9) << what;
        }
      }
      const std::size_t bob = scene.model.hierarchy.find(std::string("Bob") + names[i]);
      ASSERT_NE(bob, anim::kNoFrame);
      const double rad = theta * std::numbers::pi / 180.0;
      expect_vec(Vec3(world[bob][3]),
                 {pivot_x[i] + 30.0 * std::sin(rad), 40.0 - 30.0 * std::cos(rad), 0.0}, 1e-9, what);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 64 * 3);
  // Past the period the three differ: at 2.5 s LOOP is back at −22.5°, ONCE holds +45°,
  // PINGPONG is on its way back at +22.5° (periodic positions 0.5, 2, 1.5).
  EXPECT_DOUBLE_EQ(-45.0 + 45.0 * periodic(0, 2.5), -22.5);
  EXPECT_DOUBLE_EQ(-45.0 + 45.0 * periodic(1, 2.5), 45.0);
  EXPECT_DOUBLE_EQ(-45.0 + 45.0 * periodic(2, 2.5), 22.5);
}

// sequencer (chapter 10.9): the ship's track is enabled on [0, 20), [30, 70), [100, 160),
// [180, 200] of each 200 s cycle; its position only grows while enabled, by 1 per second. The
// global time resets before frame 201 (fps 1), and every event fires again.
namespace seq = test_support::sequencer_scene;  // tests/support/sequencer_scene.h

TEST(BundledScenes, SequencerShipStationAndProbe) {
  auto r = record("sequencer");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->timeline.frames.size(), 401u);
  int checked = 0;
  for (long k :
       {0L,   10L,  19L,  20L,  25L,  30L,  43L,  45L,  50L,  63L,  69L,  70L,  85L,  100L, 110L,
        123L, 125L, 130L, 142L, 145L, 159L, 160L, 170L, 180L, 190L, 200L, 201L, 215L, 219L, 220L,
        235L, 243L, 245L, 270L, 300L, 323L, 325L, 343L, 345L, 365L, 380L, 395L, 400L}) {
    const file::FrameRecord& f = r->frame(k);
    const double g = k <= 200 ? static_cast<double>(k) : static_cast<double>(k - 200);
    EXPECT_DOUBLE_EQ(f.global_time_s, g) << at_time(f);
    EXPECT_EQ(f.reset_before, k == 201) << at_time(f);
    // Ship: track 1.
    const file::TrackState& ship = f.tracks[1];
    EXPECT_EQ(ship.enable, seq::ship_enabled(g)) << at_time(f);
    // In cycle 2 the position restarts from 140 mod 20 = 0 (ResetTime wraps it, SEMANTICS 4.6).
    EXPECT_NEAR(ship.position_s, seq::ship_position_s(g), 1e-9) << at_time(f);
    const double p = loop(seq::ship_position_s(g), 20.0);
    ASSERT_TRUE(ship.periodic_position_s.has_value());
    EXPECT_NEAR(*ship.periodic_position_s, p, 1e-9) << at_time(f);
    // A disabled track leaves the ship where the last frame before the disable put it: each
    // disable falls on a 20 s boundary, so that is the far end of the flight (SEMANTICS 3.4).
    expect_vec(output(f, "Ship").srt.translation,
               seq::ship_enabled(g) ? seq::ship_flight(p) : seq::ship_flight(19.0), 1e-9,
               at_time(f));
    // Station: track 0, one turn per 40 s about +Y.
    EXPECT_NEAR(angle_diff(angle_about(output(f, "Station").srt.rotation, 1), 9.0 * g), 0.0, 1e-7)
        << at_time(f);
    // Probe: tracks 2 and 3.
    EXPECT_NEAR(f.tracks[2].speed, seq::probe_drift_speed(g), 1e-12) << at_time(f);
    EXPECT_NEAR(f.tracks[2].position_s, seq::probe_drift_position_s(g), 1e-9) << at_time(f);
    EXPECT_NEAR(f.tracks[3].weight, seq::probe_lift_weight(g), 1e-12) << at_time(f);
    expect_vec(output(f, "Probe").srt.translation, seq::probe_world(g), 1e-9, at_time(f));
    ++checked;
  }
  EXPECT_EQ(checked, 43);
  // The chapter: the ship's final enable (180 s) plays twice before the rolled-around 20 s.
  EXPECT_TRUE(r->frame(219).tracks[1].enable);
  EXPECT_FALSE(r->frame(220).tracks[1].enable);
  EXPECT_NEAR(*r->frame(219).tracks[1].periodic_position_s, 19.0, 1e-12);
}

// callbacks (SEMANTICS 2.3): keys at 10, 20, 30 s of the 40 s loop; the track position x(t) is
// t to 50 s, then 50 + τ + τ²/20 (speed ramps 1 → 2 over 10 s), then 65 + 2(t − 60), then
// 125 + 0.5(t − 90) after the drop at 90 s. Every key fires once per loop at the exact t where
// x(t) crosses it; frames are at 0.125 + k/4.
TEST(BundledScenes, CallbacksFireOncePerLoopAtTheirExactTimes) {
  auto r = record("callbacks");
  ASSERT_TRUE(r);
  auto time_of = [](double x) {
    if (x <= 50) return x;
    if (x <= 65) return 50 + (-10 + std::sqrt(100 + 20 * (x - 50)));
    if (x <= 125) return 60 + (x - 65) / 2;
    return 90 + 2 * (x - 125);
  };
  const char* labels[3] = {"Explosion.wav", "Splash.wav", "DoorOpen.wav"};
  struct Fired {
    long frame;
    file::CallbackRecord record;
  };
  std::vector<Fired> fired;
  for (const file::FrameRecord& f : r->timeline.frames) {
    for (const file::CallbackRecord& c : f.callbacks) fired.push_back({f.frame, c});
  }
  const double last_t = r->timeline.frames.back().time_s;
  std::vector<double> positions;
  for (double loop_start = 0; time_of(loop_start) <= last_t; loop_start += 40) {
    for (double key : {10.0, 20.0, 30.0}) {
      if (time_of(loop_start + key) <= last_t) positions.push_back(loop_start + key);
    }
  }
  ASSERT_EQ(positions.size(), 12u);
  ASSERT_EQ(fired.size(), positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double x = positions[i];
    const double t = time_of(x);
    const file::CallbackRecord& c = fired[i].record;
    const std::string what = std::string("key at track position ").append(std::to_string(x));
    EXPECT_EQ(c.track, 0u) << what;
    EXPECT_EQ(c.set, "Cues") << what;
    ASSERT_TRUE(c.label.has_value()) << what;
    EXPECT_EQ(*c.label, labels[i % 3]) << what;
    EXPECT_NEAR(c.position_s, x, 1e-9) << what;
    EXPECT_NEAR(c.global_time_s, t, 1e-9) << what;
    // Reported by the frame whose advance crossed it: t_{k−1} < t ≤ t_k, t_k = 0.125 + k/4.
    EXPECT_EQ(fired[i].frame, static_cast<long>(std::ceil((t - 0.125) * 4))) << what;
  }
  // The ramp's cue: position 60 at 40 + 10·√3 s.
  EXPECT_NEAR(fired[4].record.global_time_s, 40 + 10 * std::sqrt(3.0), 1e-9);
  // The hand points at each cue's mark: −90°, −180°, −270° about +Z at 10, 20, 30 s.
  for (long k : {39L, 40L, 79L, 80L, 119L, 120L}) {
    const file::FrameRecord& f = r->frame(k);
    EXPECT_NEAR(angle_diff(angle_about(output(f, "Hand").srt.rotation, 2), -9.0 * f.time_s), 0.0,
                1e-7)
        << at_time(f);
  }
}

// clips (issue 13): the rigged arm with its animation files plays exactly as the single file
// `xanim merge` writes from them: the same timeline and the same mixed S, R, T of every output,
// frame by frame, bit for bit — through the scene file, and through a bare model with --anim.
void expect_same_timelines(const file::Timeline& a, const file::Timeline& b) {
  EXPECT_EQ(file::timeline_json(a, true), file::timeline_json(b, true));
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    const file::FrameRecord& x = a.frames[k];
    const file::FrameRecord& y = b.frames[k];
    ASSERT_EQ(x.outputs.size(), y.outputs.size()) << at_time(x);
    for (std::size_t o = 0; o < x.outputs.size(); ++o) {
      EXPECT_EQ(x.outputs[o].name, y.outputs[o].name);
      EXPECT_EQ(x.outputs[o].srt.scale, y.outputs[o].srt.scale) << at_time(x);
      EXPECT_EQ(x.outputs[o].srt.rotation, y.outputs[o].srt.rotation) << at_time(x);
      EXPECT_EQ(x.outputs[o].srt.translation, y.outputs[o].srt.translation) << at_time(x);
    }
  }
}

TEST(BundledScenes, ClipsPlayExactlyAsTheirMergedFile) {
  auto spec = file::load_scene_file(scene_file("clips"));
  ASSERT_TRUE(spec) << spec.error().message;
  ASSERT_EQ(spec->animation_files.size(), 2u);
  TempDir dir;
  const fs::path merged_file = dir.path() / "merged.x";
  anim::xfile::Model merged;
  ASSERT_TRUE(anim::xfile::merge_and_save(
      {spec->model, {}, {}}, file::scene_animation_files(*spec, {}), merged_file, merged));

  // The scene file, once with animation_files and once on the merged model.
  file::SceneSpec on_merged = *spec;
  on_merged.model = merged_file;
  on_merged.animation_files.clear();
  auto separate = file::prepare_scene(*spec);
  ASSERT_TRUE(separate) << separate.error().message;
  auto single = file::prepare_scene(on_merged);
  ASSERT_TRUE(single) << single.error().message;
  auto a = file::record_timeline(*separate, true);
  auto b = file::record_timeline(*single, true);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->frames.size(), 41u);
  expect_same_timelines(*a, *b);

  // A bare model with --anim wave.x --anim reach.x (its rate given): SEMANTICS 5.2, Reach on
  // track 0, for one period (3 s at 30 fps: 91 frames).
  file::SceneOverrides anim_flags;
  anim_flags.fps = 30.0;
  anim_flags.animation_files = {{kScenesDir / "clips" / "wave.x", {}, {}},
                                {kScenesDir / "clips" / "reach.x", 30.0, {}}};
  auto bare = file::prepare_model(kScenesDir / "clips" / "clips.x", anim_flags);
  ASSERT_TRUE(bare) << bare.error().message;
  file::SceneOverrides fps_only;
  fps_only.fps = 30.0;
  auto bare_merged = file::prepare_model(merged_file, fps_only);
  ASSERT_TRUE(bare_merged) << bare_merged.error().message;
  auto c = file::record_timeline(*bare, true);
  auto d = file::record_timeline(*bare_merged, true);
  ASSERT_TRUE(c && d);
  ASSERT_EQ(c->frames.size(), 91u);
  ASSERT_TRUE(c->frames[0].tracks[0].set);
  EXPECT_EQ(*c->frames[0].tracks[0].set, "Reach");
  expect_same_timelines(*c, *d);
}

// clips, by hand (the README): Wave turns the shoulder 45° and the elbow 90° about +Z at 1 s
// (frame 8) and back at 2 s; after the 2-3 s cross-fade Reach alone has them at −45°·f and
// −90°·f, f = (t − 2) / 3, holding f = 1 from 5 s (ONCE). The rates: reach.x has no
// AnimTicksPerSecond, so only the scene's 30 makes its 90 ticks last 3 s.
TEST(BundledScenes, ClipsWaveThenReach) {
  auto r = record("clips");
  ASSERT_TRUE(r);
  const auto& sets = r->scene.model.animation_sets;
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[0]->name(), "Rest");
  EXPECT_EQ(sets[1]->name(), "Wave");
  EXPECT_EQ(sets[2]->name(), "Reach");
  EXPECT_EQ(sets[2]->period_s(), 3.0);
  for (const auto& w : r->scene.model.warnings) ADD_FAILURE() << w.message;
  auto expect_angles = [&](long k, double shoulder, double elbow) {
    const file::FrameRecord& f = r->frame(k);
    EXPECT_NEAR(angle_about(output(f, "Shoulder").srt.rotation, 2), shoulder, 1e-9) << at_time(f);
    EXPECT_NEAR(angle_about(output(f, "Elbow").srt.rotation, 2), elbow, 1e-9) << at_time(f);
  };
  expect_angles(0, 0.0, 0.0);
  expect_angles(8, 45.0, 90.0);  // 1 s: Wave's middle key
  expect_angles(16, 0.0, 0.0);   // 2 s: Wave loops back; Reach starts at weight 0
  expect_angles(32, -45.0 * 2.0 / 3.0, -90.0 * 2.0 / 3.0);  // 4 s: Reach alone, f = 2/3
  expect_angles(40, -45.0, -90.0);                          // 5 s: Reach's end, held
}

}  // namespace
}  // namespace xanim::scenes::bundled
