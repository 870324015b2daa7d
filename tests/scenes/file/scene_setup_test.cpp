// SPDX-License-Identifier: MIT
// A scene file applied to its model: sets, callbacks, tracks, events and the controller.
#include "scenes/file/scene_setup.h"

#include "scenes/file/timeline.h"
#include "tests/scenes/file/scene_file_test_util.h"

#include <gtest/gtest.h>

namespace xanim::scenes::file {
namespace {

using testing::kTwoSetModel;
using testing::TempDir;

xanim::Expected<PreparedScene> prepare(const TempDir& dir, const std::string& scene,
                                       const SceneOverrides& overrides = {}) {
  dir.write("model.x", kTwoSetModel);
  auto spec = load_scene_file(dir.write("scene.json", scene));
  if (!spec) return xanim::unexpected(spec.error());
  return prepare_scene(std::move(*spec), overrides);
}

std::string error_of(const TempDir& dir, const std::string& scene) {
  auto r = prepare(dir, scene);
  if (r) return "(prepared)";
  // Keep the message independent of the temporary folder's name.
  std::string m = to_string(r.error());
  const std::string prefix = (dir.path() / "scene.json").string();
  if (m.rfind(prefix, 0) == 0) m = "scene.json" + m.substr(prefix.size());
  return m;
}

// --- Invalid input first ----------------------------------------------------------------------

TEST(PrepareScene, NamesTheFieldThatDoesNotFitTheModel) {
  TempDir dir;
  const std::string missing = error_of(dir, R"({"model": "missing.x"})");
  EXPECT_EQ(missing.rfind("scene.json:1:11: model: ", 0), 0u) << missing;
  EXPECT_NE(missing.find("missing.x"), std::string::npos) << missing;
  EXPECT_EQ(error_of(dir, R"({"model": "model.x",
    "tracks": [{"track": 0, "set": "Run"}]})"),
            "scene.json:2:16: tracks[0].set: no animation set named \"Run\" (the model has: "
            "\"Slide\", \"Back\")");
  EXPECT_EQ(error_of(dir, R"({"model": "model.x", "tracks": [{"track": 2}]})"),
            "scene.json:1:33: tracks[0].track: track 2 does not exist: the controller has 2 "
            "tracks (raise controller.max_tracks)");
  EXPECT_EQ(error_of(dir, R"({"model": "model.x", "sets": {"Jog": {"playback": "once"}}})"),
            "scene.json:1:31: sets.Jog: no animation set named \"Jog\" (the model has: "
            "\"Slide\", \"Back\")");
  EXPECT_EQ(
      error_of(
          dir,
          R"({"model": "model.x", "sets": {"Part": {"from": "Nope", "start_s": 0, "end_s": 1}}})"),
      "scene.json:1:31: sets.Part.from: no animation set named \"Nope\" (the model has: "
      "\"Slide\", \"Back\")");
  EXPECT_EQ(
      error_of(
          dir,
          R"({"model": "model.x", "sets": {"Slide": {"from": "Back", "start_s": 0, "end_s": 1}}})"),
      "scene.json:1:31: sets.Slide: a set named \"Slide\" exists already");
  EXPECT_EQ(
      error_of(
          dir,
          R"({"model": "model.x", "sets": {"Part": {"from": "Back", "start_s": 0, "end_s": 99}}})")
          .substr(0, 34),
      "scene.json:1:31: sets.Part: split ");
  EXPECT_EQ(error_of(dir, R"({"model": "model.x", "callbacks": {"Walk": [{"time_s": 1}]}})"),
            "scene.json:1:45: callbacks.Walk[0]: no animation set named \"Walk\" (the model has: "
            "\"Slide\", \"Back\")");
  EXPECT_EQ(
      error_of(
          dir,
          R"({"model": "model.x", "events": [{"type": "enable", "track": 5, "enable": true, "start": 1}]})"),
      "scene.json:1:33: events[0].track: track 5 does not exist: the controller has 2 "
      "tracks (raise controller.max_tracks)");
  EXPECT_EQ(error_of(dir, R"({"model": "model.x", "controller": {"max_sets": 1}})"),
            "scene.json:1:36: controller: the model and the scene have 2 animation sets, more "
            "than max_sets (1)");
}

// The issue's example: an event over the controller's event capacity is an error naming it.
TEST(PrepareScene, EventOverCapacityIsAnError) {
  TempDir dir;
  std::string events;
  for (int i = 0; i < 31; ++i) {
    events += std::string(i ? "," : "") +
              R"({"type": "enable", "track": 0, "enable": true, "start": )" + std::to_string(i) +
              "}";
  }
  const std::string msg = error_of(dir, R"({"model": "model.x", "events": [)" + events + "]}");
  EXPECT_NE(msg.find("events[30]: over the controller's event capacity: it holds 30 events "
                     "(raise controller.max_events)"),
            std::string::npos)
      << msg;
  EXPECT_EQ(error_of(dir, R"({"model": "model.x", "controller": {"max_events": 31}, "events": [)" +
                              events + "]}"),
            "(prepared)");
}

// --- What a scene sets up --------------------------------------------------------------------

// Without "tracks" the controller is the file's (SEMANTICS 5.2).
TEST(PrepareScene, WithoutTracksKeepsTheFileController) {
  TempDir dir;
  auto r = prepare(dir, R"({"model": "model.x"})");
  ASSERT_TRUE(r) << to_string(r.error());
  anim::AnimationController& c = r->controller();
  EXPECT_EQ(c.maxima().tracks, 2u);
  EXPECT_EQ(c.maxima().events, 30u);
  EXPECT_EQ(c.track_animation_set(0)->name(), "Back");  // SEMANTICS 5.2: the last set
  EXPECT_EQ(r->first_frame, 0);
  EXPECT_EQ(r->last_frame, 300);  // 10 s at 30 fps
}

// SCENE-AND-TIMELINE.md "Scene file": with "tracks" every track starts from the defaults of
// SEMANTICS 3.1 before the scene's values are applied.
TEST(PrepareScene, TracksStartFromDefaultsThenApplyTheScene) {
  TempDir dir;
  auto r =
      prepare(dir, R"({"model": "model.x", "controller": {"max_tracks": 3, "priority_blend": 0.25},
    "sets": {"Slide": {"playback": "pingpong"}},
    "tracks": [{"track": 2, "set": "Slide", "enable": true, "weight": 0.5, "speed": 2, "position": 1, "priority": "high"}]})");
  ASSERT_TRUE(r) << to_string(r.error());
  anim::AnimationController& c = r->controller();
  EXPECT_EQ(c.track_animation_set(0), nullptr);  // the file's track 0 was reset
  anim::TrackDesc d;
  ASSERT_EQ(c.get_track_desc(0, &d), anim::D3dxStatus::ok);
  EXPECT_FALSE(d.enable);
  ASSERT_EQ(c.get_track_desc(2, &d), anim::D3dxStatus::ok);
  EXPECT_TRUE(d.enable);
  EXPECT_EQ(d.weight, 0.5);
  EXPECT_EQ(d.speed, 2.0);
  EXPECT_EQ(d.position_s, 1.0);
  EXPECT_EQ(d.priority, anim::Priority::high);
  EXPECT_EQ(c.priority_blend(), 0.25);
  auto set = std::dynamic_pointer_cast<anim::KeyframedAnimationSet>(c.track_animation_set(2));
  ASSERT_TRUE(set);
  EXPECT_EQ(set->playback(), anim::Playback::pingpong);
}

// chapter Lab 10.2 in a scene: the split set samples like its source shifted by start_s.
TEST(PrepareScene, SplitsASetFromARange) {
  TempDir dir;
  auto r = prepare(dir, R"({"model": "model.x",
    "sets": {"Middle": {"from": "Slide", "start_s": 2, "end_s": 6}},
    "tracks": [{"track": 0, "set": "Middle", "enable": true}]})");
  ASSERT_TRUE(r) << to_string(r.error());
  auto middle = r->controller().track_animation_set(0);
  ASSERT_TRUE(middle);
  EXPECT_DOUBLE_EQ(middle->period_s(), 4.0);
  std::size_t a = 0;
  ASSERT_EQ(middle->animation_index("Box", &a), anim::D3dxStatus::ok);
  anim::Srt srt;
  ASSERT_EQ(middle->sample_srt(1.0, a, &srt), anim::D3dxStatus::ok);
  EXPECT_NEAR(srt.translation.x, 30.0, 1e-9);  // Slide at 3 s
}

// Scene callbacks fire with their labels; "ticks" and "time_s" both place keys.
TEST(PrepareScene, CallbackKeysCarryLabels) {
  TempDir dir;
  auto r = prepare(dir, R"({"model": "model.x",
    "callbacks": {"Back": [{"time_s": 2.5, "label": "clank"}, {"ticks": 30, "label": "thud"}]},
    "timeline": {"fps": 2, "frames": "0-8"}})");
  ASSERT_TRUE(r) << to_string(r.error());
  auto tl = record_timeline(*r, false);
  ASSERT_TRUE(tl) << to_string(tl.error());
  std::vector<std::pair<long, std::string>> fired;
  for (const FrameRecord& f : tl->frames) {
    for (const CallbackRecord& c : f.callbacks) fired.push_back({f.frame, c.label.value_or("?")});
  }
  ASSERT_EQ(fired.size(), 2u);
  EXPECT_EQ(fired[0], (std::pair<long, std::string>{5, "clank"}));  // 2.5 s is frame 5 at 2 fps
  EXPECT_EQ(fired[1], (std::pair<long, std::string>{6, "thud"}));   // 30 ticks at 10/s = 3 s
}

// "ticks_per_second" applies only where the file gave none.
TEST(PrepareScene, TicksPerSecondOnlyWhereTheFileHasNone) {
  TempDir dir;
  auto r = prepare(dir, R"({"model": "model.x", "ticks_per_second": 1})");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_DOUBLE_EQ(r->controller().track_animation_set(0)->period_s(), 10.0);  // file says 10/s
}

// "animation_files" (issue 13): the clip's sets follow the file's, bound by frame name; every
// error names the scene file, line, column and field, then the clip.
constexpr const char* kLidClip = R"(xof 0303txt 0032
AnimationSet Open { Animation { { Lid } AnimationKey { 1; 2; 0; 3; 1,1,1;;, 20; 3; 2,2,2;;; } } }
)";

TEST(PrepareScene, AnimationFileErrorsNameTheSceneFieldAndTheClip) {
  TempDir dir;
  EXPECT_EQ(error_of(dir, R"({"model": "model.x",
  "animation_files": [{ "file": "gone.x" }]})"),
            "scene.json:2:23: animation_files[0]: " + (dir.path() / "gone.x").string() +
                ": cannot open: No such file or directory");
  dir.write("notes.x", "these are not the clips you are looking for");
  const std::string not_x = error_of(dir, R"({"model": "model.x",
  "animation_files": [{ "file": "notes.x" }]})");
  EXPECT_TRUE(not_x.starts_with(
      "scene.json:2:23: animation_files[0]: " + (dir.path() / "notes.x").string() + ": "))
      << not_x;
  dir.write("slide.x", "xof 0303txt 0032\nAnimationSet Slide { }\n");
  EXPECT_EQ(error_of(dir, R"({"model": "model.x",
  "animation_files": [{ "file": "slide.x" }]})"),
            "scene.json:2:23: animation_files[0]: " + (dir.path() / "slide.x").string() +
                ": animation set 'Slide' is also in " + (dir.path() / "model.x").string() +
                "; set names must be unique");
}

TEST(PrepareScene, AnimationFilesAddSetsWithTheirRates) {
  TempDir dir;
  dir.write("lid.x", kLidClip);
  // No AnimTicksPerSecond in lid.x: the entry's 10/s makes its 20 ticks 2 s; the scene's own
  // "ticks_per_second" (4) would make them 5 s, D3DX's 4800 4.2 ms.
  auto r = prepare(dir, R"({"model": "model.x", "ticks_per_second": 4,
    "animation_files": [{ "file": "lid.x", "ticks_per_second": 10 }]})");
  ASSERT_TRUE(r) << to_string(r.error());
  ASSERT_EQ(r->model.animation_sets.size(), 3u);
  EXPECT_EQ(r->model.animation_sets[2]->name(), "Open");
  EXPECT_EQ(r->model.animation_sets[2]->period_s(), 2.0);
  // SEMANTICS 5.2 unchanged: without "tracks" the last set (the clip's) plays on track 0.
  EXPECT_EQ(r->controller().track_animation_set(0)->name(), "Open");
  auto fallback = prepare(dir, R"({"model": "model.x", "ticks_per_second": 4,
    "animation_files": [{ "file": "lid.x" }]})");
  ASSERT_TRUE(fallback) << to_string(fallback.error());
  EXPECT_EQ(fallback->model.animation_sets[2]->period_s(), 5.0);
  for (const auto& w : fallback->model.warnings)
    EXPECT_EQ(w.message.find("4800"), std::string::npos);
}

// A verb's input (prepare_input): a name ending in ".json" is a scene file, set up as the file
// says; anything else is a bare model with its own controller. A scene file's errors are its own.
TEST(PrepareInput, ASceneFileByItsNameElseAModel) {
  TempDir dir;
  dir.write("model.x", kTwoSetModel);
  dir.write("s.json", R"({"model": "model.x", "tracks": [{"track": 0, "set": "Slide"}]})");
  auto scene = prepare_input(dir.path() / "s.json");
  ASSERT_TRUE(scene) << to_string(scene.error());
  EXPECT_EQ(scene->spec.file, dir.path() / "s.json");
  EXPECT_EQ(scene->controller().track_animation_set(0)->name(), "Slide");
  auto model = prepare_input(dir.path() / "model.x");
  ASSERT_TRUE(model) << to_string(model.error());
  EXPECT_EQ(model->spec.file, dir.path() / "model.x");
  EXPECT_EQ(model->spec.model, dir.path() / "model.x");
  // The same overrides reach both (a scene with "tracks" refuses --set: a usage error).
  SceneOverrides set;
  set.set = "Back";
  EXPECT_EQ(prepare_input(dir.path() / "model.x", set)->controller().track_animation_set(0)->name(),
            "Back");
  auto refused = prepare_input(dir.path() / "s.json", set);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::usage);
  auto missing = prepare_input(dir.path() / "none.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().kind, ErrorKind::input);
  EXPECT_NE(to_string(missing.error()).find("none.json"), std::string::npos);
}

// --set (select_set): the set alone on track 0; an unnamed set is selected as `info` prints it,
// "(unnamed)", or as ""; an unknown name lists the sets the way info does.
//   model.x + an unnamed set:  Slide (10 s), Back (10 s), (unnamed) (2 s: Lid 1 → 2 over 20 ticks)
TEST(SelectSet, PutsTheSetAloneOnTrackZeroAndTakesTheUnnamedSetAsInfoPrintsIt) {
  TempDir dir;
  std::string text = kTwoSetModel;
  text +=
      "AnimationSet {\n  Animation {\n    { Lid }\n"
      "    AnimationKey { 1; 2; 0; 3; 1.0, 1.0, 1.0;;, 20; 3; 2.0, 2.0, 2.0;;; }\n  }\n}\n";
  dir.write("model.x", text);
  auto r = prepare_model(dir.path() / "model.x");
  ASSERT_TRUE(r) << to_string(r.error());
  ASSERT_EQ(r->model.animation_sets.size(), 3u);
  ASSERT_TRUE(select_set(r->model, "Slide"));
  anim::AnimationController& c = r->controller();
  EXPECT_EQ(c.track_animation_set(0)->name(), "Slide");
  for (std::size_t t = 1; t < c.maxima().tracks; ++t) EXPECT_EQ(c.track_animation_set(t), nullptr);
  for (const std::string name : {"(unnamed)", ""}) {
    SCOPED_TRACE("--set '" + name + "'");
    ASSERT_TRUE(select_set(r->model, name));
    ASSERT_NE(c.track_animation_set(0), nullptr);
    EXPECT_EQ(c.track_animation_set(0)->name(), "");
    EXPECT_EQ(c.track_animation_set(0)->period_s(), 2.0);
    EXPECT_EQ(longest_enabled_period(c), 2.0);
  }
  auto unknown = select_set(r->model, "Run");
  ASSERT_FALSE(unknown);
  EXPECT_EQ(to_string(unknown.error()),
            (dir.path() / "model.x").string() +
                ": no animation set named \"Run\" (the model has: \"Slide\", \"Back\", (unnamed))");
  // Without an unnamed set, "(unnamed)" is just an unknown name.
  auto two = prepare(dir, R"({"model": "model.x"})");
  ASSERT_TRUE(two) << to_string(two.error());
  auto none = select_set(two->model, "(unnamed)");
  ASSERT_FALSE(none);
  EXPECT_NE(to_string(none.error()).find("no animation set named \"(unnamed)\""), std::string::npos)
      << to_string(none.error());
}

// A scene's animation file none of whose animations names a model frame is an input error
// naming the field (issue 29), unless the command line's --allow-unbound (SceneOverrides) allows
// it: then it is added, and the warnings name the clip and its unbound animation.
TEST(PrepareScene, AnimationFileNamingNoFrameOfTheModelNeedsAllowUnbound) {
  TempDir dir;
  const auto clip =
      dir.write("arm.x",
                "xof 0303txt 0032\nAnimTicksPerSecond { 10; }\nAnimationSet Wave { Animation { "
                "{ Arm } AnimationKey { 2; 1; 0; 3; 0,0,0;;; } } }\n");
  const std::string scene = R"({"model": "model.x", "animation_files": [{ "file": "arm.x" }]})";
  const std::string refused = error_of(dir, scene);
  EXPECT_TRUE(refused.starts_with("scene.json:1:42: animation_files[0]: " + clip.string() +
                                  ": none of its 1 animations names a frame"))
      << refused;
  EXPECT_NE(refused.find("--allow-unbound"), std::string::npos) << refused;
  SceneOverrides allow;
  allow.allow_unbound = true;
  auto r = prepare(dir, scene, allow);
  ASSERT_TRUE(r) << to_string(r.error());
  ASSERT_EQ(r->model.warnings.size(), r->animation_file_warnings_begin + 2);
  const std::string& w = r->model.warnings[r->animation_file_warnings_begin].message;
  EXPECT_TRUE(w.starts_with(clip.string() + ":")) << w;
  EXPECT_NE(w.find("'Arm'"), std::string::npos) << w;
  EXPECT_EQ(r->model.warnings.back().kind, anim::xfile::WarningKind::unbound_animation_file);
  EXPECT_EQ(r->model.animation_set_sources[2].missing_targets, std::vector<std::string>{"Arm"});
}

// --- The command line's overrides (issue 29: a flag wins, or is refused naming the field) -----

// --set against a scene whose "tracks" script every track: a usage error at "tracks" (2:3),
// listing what the tracks play. A scene without tracks takes it (below).
TEST(SceneOverrides, SetIsRefusedAgainstTheScenesTracks) {
  TempDir dir;
  SceneOverrides set;
  set.set = "Slide";
  auto r = prepare(dir, R"({"model": "model.x",
  "tracks": [{"track": 0, "set": "Back"}, {"track": 1, "weight": 0.5}]})",
                   set);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::usage);
  EXPECT_EQ(to_string(r.error()), (dir.path() / "scene.json").string() +
                                      ":2:3: tracks: --set Slide conflicts with the scene's tracks "
                                      "(track 0 plays \"Back\"); drop --set or edit the tracks");
  // Tracks that put no set anywhere still script the mixer.
  r = prepare(dir, R"({"model": "model.x", "tracks": [{"track": 1, "enable": false}]})", set);
  ASSERT_FALSE(r);
  EXPECT_NE(to_string(r.error()).find("(they put no set on any track)"), std::string::npos)
      << to_string(r.error());
}

// Without tracks, --set goes alone on track 0 after the scene's set-up: a set the scene splits
// off can be chosen, and the scene's callback keys come with it.
TEST(SceneOverrides, SetReplacesTheFileControllerAfterTheScenesSetUp) {
  TempDir dir;
  SceneOverrides set;
  set.set = "Part";
  auto r = prepare(dir, R"({"model": "model.x",
    "sets": {"Part": {"from": "Slide", "start_s": 2, "end_s": 4}},
    "callbacks": {"Part": [{"time_s": 1, "label": "mid"}]}})",
                   set);
  ASSERT_TRUE(r) << to_string(r.error());
  anim::AnimationController& c = r->controller();
  EXPECT_EQ(c.track_animation_set(0)->name(), "Part");
  EXPECT_EQ(c.track_animation_set(1), nullptr);
  EXPECT_EQ(r->last_frame, 60);  // the default range follows the set that plays: 2 s at 30 fps
  auto timeline = record_timeline(*r, false);
  ASSERT_TRUE(timeline) << to_string(timeline.error());
  ASSERT_EQ(timeline->frames[30].callbacks.size(), 1u);
  EXPECT_EQ(timeline->frames[30].callbacks[0].label, "mid");
  // An unknown set is the model's error, naming the file.
  set.set = "Jog";
  r = prepare(dir, R"({"model": "model.x"})", set);
  ASSERT_FALSE(r);
  EXPECT_NE(to_string(r.error()).find("no animation set named \"Jog\""), std::string::npos);
}

// fps, start and frames replace the scene's timeline in the frame loop the scene sets up.
TEST(SceneOverrides, TimelineOverridesWin) {
  TempDir dir;
  SceneOverrides o;
  o.fps = 10;
  o.start_s = 0.5;
  o.first_frame = 2;
  o.last_frame = 4;
  auto r = prepare(dir, R"({"model": "model.x",
    "timeline": {"fps": 24, "start": 3, "frames": "0-9"}})",
                   o);
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(r->loop.fps, 10.0);
  EXPECT_EQ(r->loop.start_s, 0.5);
  EXPECT_EQ(r->first_frame, 2);
  EXPECT_EQ(r->last_frame, 4);
}

// The command line's ticks per second replaces every set's rate, an animation file's own
// "ticks_per_second" included (it used to win); the command line's own files keep theirs.
TEST(SceneOverrides, TicksPerSecondReplacesTheAnimationFilesRates) {
  TempDir dir;
  dir.write("lid.x", kLidClip);
  const std::string scene = R"({"model": "model.x",
    "animation_files": [{ "file": "lid.x", "ticks_per_second": 10 }]})";
  SceneOverrides o;
  o.ticks_per_second = 40;
  auto r = prepare(dir, scene, o);
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(r->model.animation_sets[2]->period_s(), 0.5);  // 20 ticks at 40/s
  EXPECT_EQ(r->model.animation_sets[0]->period_s(), 2.5);  // the model's 100 ticks too
  auto spec = load_scene_file(dir.path() / "scene.json");
  ASSERT_TRUE(spec);
  o.animation_files.push_back({dir.path() / "lid2.x", 5.0, ""});
  const auto files = scene_animation_files(*spec, o);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_FALSE(files[0].ticks_per_second.has_value());
  EXPECT_EQ(files[1].ticks_per_second, 5.0);
  EXPECT_EQ(scene_animation_files(*spec, {})[0].ticks_per_second, 10.0);
}

}  // namespace
}  // namespace xanim::scenes::file
