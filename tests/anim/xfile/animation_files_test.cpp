// SPDX-License-Identifier: MIT
// Animation files (clips) added to a model (anim/xfile/animation_files.h, issue 13): every
// invalid input first (a missing file, a file that is not .X, a clashing set name, a bad rate),
// then the warnings (animations naming frames the model lacks, a defaulted 4800 rate, frames and
// meshes in a clip), then the order and binding (SEMANTICS 5.2: the last set on track 0) and
// `xanim merge`'s file, which loads back to exactly the model plus its clips.
#include "anim/xfile/animation_files.h"
#include "anim/xfile/loader.h"
#include "anim/xfile/writer.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace xanim::anim::xfile {
namespace {

namespace fs = std::filesystem;
using test_support::TempDir;

// Root → Arm (at y = 2), the model's own set Idle at 100 ticks/s.
constexpr const char* kModel = R"(xof 0303txt 0032
Frame Root {
  Frame Arm { FrameTransformMatrix { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,2,0,1;; } }
}
AnimTicksPerSecond { 100; }
AnimationSet Idle { Animation { { Arm } AnimationKey { 2; 2; 0;3; 0,2,0;;, 100;3; 0,2,0;;; } } }
)";

// A clip: Arm moves from x = 0 to x = 3 over 30 ticks at 30 ticks/s (1 s).
constexpr const char* kWalk = R"(xof 0303txt 0032
AnimTicksPerSecond { 30; }
AnimationSet Walk { Animation { { Arm } AnimationKey { 2; 2; 0;3; 0,2,0;;, 30;3; 3,2,0;;; } } }
)";

struct Files {
  TempDir dir;
  fs::path model = dir.write("model.x", kModel);
  fs::path walk = dir.write("walk.x", kWalk);
};

Model load_model(const Files& f) {
  auto m = load_file(f.model);
  EXPECT_TRUE(m) << to_string(m.error());
  return std::move(*m);
}

bool has_warning(const Model& m, WarningKind kind, const std::vector<std::string>& words) {
  return std::any_of(m.warnings.begin(), m.warnings.end(), [&](const Warning& w) {
    if (w.kind != kind) return false;
    for (const std::string& word : words) {
      if (w.message.find(word) == std::string::npos) return false;
    }
    return true;
  });
}

// The model is as loaded: one set, its own controller.
void expect_unchanged(const Model& m) {
  ASSERT_EQ(m.animation_sets.size(), 1u);
  EXPECT_EQ(m.animation_sets[0]->name(), "Idle");
  ASSERT_NE(m.controller, nullptr);
  EXPECT_EQ(m.controller->animation_set_count(), 1u);
}

// --- Errors: each names the file, and the model is left as it was ---------------------------

TEST(AnimationFiles, MissingFileIsAnErrorNamingIt) {
  Files f;
  Model m = load_model(f);
  const AnimationFile files[] = {{f.walk, {}, {}}, {f.dir / "gone.x", {}, {}}};
  auto added = add_animation_files(m, files);
  ASSERT_FALSE(added);
  EXPECT_NE(to_string(added.error()).find(f.dir / "gone.x"), std::string::npos)
      << to_string(added.error());
  expect_unchanged(m);  // walk.x, which loaded, was not kept either
}

TEST(AnimationFiles, FileThatIsNotDotXIsAnErrorNamingIt) {
  Files f;
  Model m = load_model(f);
  const fs::path png = f.dir.write("walk.png", "\x89PNG\r\n\x1a\n not an X file");
  const AnimationFile files[] = {{png, {}, {}}};
  auto added = add_animation_files(m, files);
  ASSERT_FALSE(added);
  EXPECT_NE(to_string(added.error()).find(png.string()), std::string::npos)
      << to_string(added.error());
  expect_unchanged(m);
}

TEST(AnimationFiles, SetNameClashIsAnErrorNamingBothFiles) {
  Files f;
  Model m = load_model(f);
  // With the model's own set.
  const fs::path idle =
      f.dir.write("idle.x", "xof 0303txt 0032\nAnimationSet Idle { Animation { { Arm } } }\n");
  const AnimationFile with_model[] = {{idle, {}, {}}};
  auto clash = add_animation_files(m, with_model);
  ASSERT_FALSE(clash);
  EXPECT_NE(to_string(clash.error())
                .find(idle.string() + ": animation set 'Idle' is also in " + f.model.string()),
            std::string::npos)
      << to_string(clash.error());
  expect_unchanged(m);
  // Between two clips.
  const fs::path again = f.dir.write("again.x", kWalk);
  const AnimationFile two[] = {{f.walk, {}, {}}, {again, {}, {}}};
  auto twice = add_animation_files(m, two);
  ASSERT_FALSE(twice);
  EXPECT_NE(to_string(twice.error())
                .find(again.string() + ": animation set 'Walk' is also in " + f.walk.string()),
            std::string::npos)
      << to_string(twice.error());
  expect_unchanged(m);
}

TEST(AnimationFiles, BadRateAndWhereTheFileWasNamedComeFirst) {
  Files f;
  Model m = load_model(f);
  const AnimationFile zero[] = {{f.walk, 0.0, "scene.json:3:5: animation_files[0]"}};
  auto added = add_animation_files(m, zero);
  ASSERT_FALSE(added);
  EXPECT_TRUE(to_string(added.error())
                  .starts_with("scene.json:3:5: animation_files[0]: " + f.walk.string()))
      << to_string(added.error());
  const AnimationFile gone[] = {{f.dir / "gone.x", {}, "scene.json:4:5: animation_files[1]"}};
  auto missing = add_animation_files(m, gone);
  ASSERT_FALSE(missing);
  EXPECT_TRUE(to_string(missing.error()).starts_with("scene.json:4:5: animation_files[1]: "))
      << to_string(missing.error());
  expect_unchanged(m);
}

// --- Warnings, never errors -----------------------------------------------------------------

TEST(AnimationFiles, AnimationsNamingFramesTheModelLacksAreKeptListedAndReported) {
  Files f;
  Model m = load_model(f);
  const fs::path other = f.dir.write("other_rig.x", R"(xof 0303txt 0032
AnimTicksPerSecond { 30; }
AnimationSet Kick {
  Animation { { Arm } AnimationKey { 2; 1; 0;3; 0,2,0;;; } }
  Animation { { LeftLeg } AnimationKey { 2; 1; 0;3; 0,0,0;;; } }
}
)");
  const AnimationFile files[] = {{other, {}, {}}};
  auto added = add_animation_files(m, files);
  ASSERT_TRUE(added) << to_string(added.error());
  EXPECT_EQ(*added, 1u);
  ASSERT_EQ(m.animation_sets.size(), 2u);
  EXPECT_EQ(m.animation_set_sources[1].missing_targets, std::vector<std::string>{"LeftLeg"});
  EXPECT_EQ(m.animation_sets[1]->animation_count(), 2u);  // kept, drives no output
  // The clip's file and line, the animation and the model it was bound to.
  EXPECT_TRUE(has_warning(m, WarningKind::missing_animation_target,
                          {other.string() + ":", "'LeftLeg'", "of the model " + f.model.string()}));
  // Arm is the model's: no warning for it.
  EXPECT_FALSE(has_warning(m, WarningKind::missing_animation_target, {"'Arm'"}));
}

TEST(AnimationFiles, ClipWithoutAnimTicksPerSecondIsWarnedNamingTheFile) {
  Files f;
  // 90 ticks at D3DX's 4800 (chapter 10.8.5's default): 18.75 ms.
  const fs::path bare = f.dir.write("reach.x",
                                    "xof 0303txt 0032\nAnimationSet Reach { Animation { { Arm } "
                                    "AnimationKey { 2; 2; 0;3; 0,2,0;;, 90;3; 0,2,0;;; } } }\n");
  {
    Model m = load_model(f);
    const AnimationFile files[] = {{bare, {}, {}}};
    ASSERT_TRUE(add_animation_files(m, files));
    EXPECT_EQ(m.animation_sets[1]->ticks_per_second(), kDefaultTicksPerSecond);
    EXPECT_TRUE(m.animation_set_sources[1].ticks_per_second_defaulted);
    EXPECT_TRUE(has_warning(
        m, WarningKind::ticks_per_second,
        {bare.string() + ": no AnimTicksPerSecond", "'Reach'", "4800", "90 ticks last 0.01875 s"}));
    // Every way to give the rate is named: this file's (--anim FILE@T), every set's
    // (--ticks-per-second), a scene file's and merge's (issue 29).
    EXPECT_TRUE(has_warning(m, WarningKind::ticks_per_second,
                            {"--anim " + bare.string() + "@T", "--ticks-per-second T",
                             "animation_files[i].ticks_per_second",
                             "xanim merge --ticks-per-second " + bare.string() + "=T"}));
    EXPECT_TRUE(is_important(WarningKind::ticks_per_second));
  }
  {  // The entry's own rate: 3 s, no warning.
    Model m = load_model(f);
    const AnimationFile files[] = {{bare, 30.0, {}}};
    ASSERT_TRUE(add_animation_files(m, files));
    EXPECT_EQ(m.animation_sets[1]->ticks_per_second(), 30.0);
    EXPECT_EQ(m.animation_sets[1]->period_s(), 3.0);
    EXPECT_TRUE(m.animation_set_sources[1].ticks_per_second_overridden);
    EXPECT_FALSE(has_warning(m, WarningKind::ticks_per_second, {}));
  }
  {  // A scene file's "ticks_per_second" (LoadOptions::default_ticks_per_second): no warning.
    Model m = load_model(f);
    LoadOptions load;
    load.default_ticks_per_second = 60.0;
    const AnimationFile files[] = {{bare, {}, {}}};
    ASSERT_TRUE(add_animation_files(m, files, load));
    EXPECT_EQ(m.animation_sets[1]->ticks_per_second(), 60.0);
    EXPECT_FALSE(has_warning(m, WarningKind::ticks_per_second, {}));
  }
}

TEST(AnimationFiles, ClipWithFramesAndMeshesContributesOnlyItsSets) {
  Files f;
  Model m = load_model(f);
  const fs::path full = f.dir.write("full.x", R"(xof 0303txt 0032
Frame Root { Frame Arm { Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;; } } }
AnimTicksPerSecond { 30; }
AnimationSet Wave { Animation { { Arm } AnimationKey { 2; 1; 0;3; 0,2,0;;; } } }
)");
  const AnimationFile files[] = {{full, {}, {}}};
  ASSERT_TRUE(add_animation_files(m, files));
  EXPECT_EQ(m.hierarchy.size(), 2u);  // Root and Arm, the model's
  EXPECT_TRUE(m.meshes.empty());
  ASSERT_EQ(m.animation_sets.size(), 2u);
  EXPECT_TRUE(has_warning(
      m, WarningKind::ignored_object,
      {full.string() + ": ", "2 frames and 1 meshes are ignored", "only its animation sets"}));
}

// --- Issue 29: a file that binds nothing, the summary per file, FILE@TPS ---------------------

// A clip none of whose animations names a model frame is another rig's: an input error that
// names the file, what it names, the model's frames and --allow-unbound; with allow_unbound it is
// added, its sets drive nothing, and a warning says so.
TEST(AnimationFiles, AFileInWhichNothingBindsIsAnErrorUnlessAllowed) {
  Files f;
  const fs::path legs = f.dir.write("legs.x", R"(xof 0303txt 0032
AnimTicksPerSecond { 30; }
AnimationSet Kick {
  Animation { { LeftLeg } AnimationKey { 2; 1; 0;3; 0,0,0;;; } }
  Animation { { RightLeg } AnimationKey { 2; 1; 0;3; 0,0,0;;; } }
}
)");
  {
    Model m = load_model(f);
    const AnimationFile files[] = {{legs, {}, {}}};
    auto added = add_animation_files(m, files);
    ASSERT_FALSE(added);
    EXPECT_EQ(added.error().kind, ErrorKind::input);
    for (const std::string& word :
         {legs.string() + ": none of its 2 animations names a frame of " + f.model.string(),
          std::string("'LeftLeg'"), std::string("'Arm'"), std::string("--allow-unbound")}) {
      EXPECT_NE(to_string(added.error()).find(word), std::string::npos) << to_string(added.error());
    }
    expect_unchanged(m);
  }
  {
    Model m = load_model(f);
    AnimationFile allowed{legs, {}, {}};
    allowed.allow_unbound = true;
    auto added = add_animation_files(m, std::span(&allowed, 1));
    ASSERT_TRUE(added) << to_string(added.error());
    EXPECT_EQ(*added, 1u);
    EXPECT_TRUE(has_warning(m, WarningKind::unbound_animation_file,
                            {legs.string() + ": none of its 2 animations", "--allow-unbound"}));
    EXPECT_TRUE(is_important(WarningKind::unbound_animation_file));
  }
  {  // A file with no animation at all binds nothing either.
    Model m = load_model(f);
    const fs::path empty = f.dir.write("empty.x", "xof 0303txt 0032\nFrame Lonely {}\n");
    const AnimationFile files[] = {{empty, {}, {}}};
    auto added = add_animation_files(m, files);
    ASSERT_FALSE(added);
    EXPECT_NE(to_string(added.error()).find(empty.string() + ": it holds no animation"),
              std::string::npos)
        << to_string(added.error());
  }
}

// Model::animation_files: one summary per file, in order, and its line (what `render` prints
// first and `info` lists).
TEST(AnimationFiles, EachFileIsSummarised) {
  Files f;
  Model m = load_model(f);
  const fs::path other = f.dir.write("other_rig.x", R"(xof 0303txt 0032
AnimTicksPerSecond { 30; }
AnimationSet Kick {
  Animation { { Arm } AnimationKey { 2; 2; 0;3; 0,2,0;;, 30;3; 1,2,0;;; } }
  Animation { { LeftLeg } AnimationKey { 2; 1; 0;3; 0,0,0;;; } AnimationKey { 1; 1; 0;3; 1,1,1;;; } }
}
)");
  const AnimationFile files[] = {{f.walk, {}, {}}, {other, {}, {}}};
  ASSERT_TRUE(add_animation_files(m, files));
  ASSERT_EQ(m.animation_files.size(), 2u);
  const AnimationFileSummary& walk = m.animation_files[0];
  EXPECT_EQ(walk.file, f.walk.string());
  EXPECT_EQ(walk.sets, 1u);
  EXPECT_EQ(walk.animations, 1u);
  EXPECT_EQ(walk.bound, 1u);
  EXPECT_EQ(walk.keys, 2u);
  EXPECT_EQ(walk.unbound_keys, 0u);
  EXPECT_EQ(summary_line(walk, m.source_name),
            f.walk.string() + ": 1 of 1 animations bind to " + f.model.string() +
                "'s frames; 0 of 2 keys drive nothing");
  const AnimationFileSummary& kick = m.animation_files[1];
  EXPECT_EQ(kick.animations, 2u);
  EXPECT_EQ(kick.bound, 1u);
  EXPECT_EQ(kick.keys, 4u);
  EXPECT_EQ(kick.unbound_keys, 2u);
  EXPECT_EQ(kick.unbound, std::vector<std::string>{"LeftLeg"});
  EXPECT_EQ(summary_line(kick, m.source_name),
            other.string() + ": 1 of 2 animations bind to " + f.model.string() +
                "'s frames; 2 of 4 keys drive nothing (LeftLeg names no frame)");
}

// parse_animation_file_argument: only a trailing '@' and a number is a rate; a trailing '@' ends
// a name that itself ends in '@' and digits.
TEST(AnimationFiles, ATrailingAtAndANumberIsTheFilesRate) {
  struct Case {
    const char* text;
    const char* path;
    std::optional<double> tps;
  };
  for (const Case& c : {Case{"walk.x@30", "walk.x", 30.0}, Case{"walk.x@29.97", "walk.x", 29.97},
                        Case{"clips/walk.x", "clips/walk.x", std::nullopt},
                        Case{"a@b.x", "a@b.x", std::nullopt},
                        Case{"clip@2x.x", "clip@2x.x", std::nullopt},
                        Case{"walk.x@1.2.3", "walk.x@1.2.3", std::nullopt},
                        Case{"walk.x@", "walk.x", std::nullopt},
                        Case{"walk@30@", "walk@30", std::nullopt},
                        Case{"walk@30@@", "walk@30@", std::nullopt},
                        Case{"a@b@24", "a@b", 24.0}}) {
    SCOPED_TRACE(c.text);
    auto parsed = parse_animation_file_argument(c.text);
    ASSERT_TRUE(parsed) << to_string(parsed.error());
    EXPECT_EQ(parsed->path, fs::path(c.path));
    EXPECT_EQ(parsed->ticks_per_second, c.tps);
    EXPECT_EQ(parsed->argument, c.text);
  }
  for (const char* bad : {"walk.x@0", "walk.x@0.0", "@30"}) {
    SCOPED_TRACE(bad);
    auto parsed = parse_animation_file_argument(bad);
    ASSERT_FALSE(parsed);
    EXPECT_EQ(parsed.error().kind, ErrorKind::usage);
    EXPECT_NE(to_string(parsed.error()).find(bad), std::string::npos) << to_string(parsed.error());
  }
}

// Files whose names hold '@' stay usable, and a name read as FILE@TPS by mistake says how to
// name the file as it is.
TEST(AnimationFiles, FilesNamedWithAnAtAreUsable) {
  Files f;
  const fs::path at_digits = f.dir.write("walk@30", kWalk);
  const fs::path at_name = f.dir.write("a@b.x", kWalk);
  {
    Model m = load_model(f);
    const std::vector<std::string> args = {at_name.string(), at_digits.string() + "@"};
    std::vector<AnimationFile> files = animation_files(args);
    // Both are the same clip (one set name): add them one at a time.
    ASSERT_TRUE(add_animation_files(m, std::span(files.data(), 1)));
    EXPECT_EQ(m.animation_set_sources[1].file, at_name.string());
  }
  {
    Model m = load_model(f);
    const std::vector<std::string> args = {at_digits.string() + "@"};
    auto added = add_animation_files(m, animation_files(args));
    ASSERT_TRUE(added) << to_string(added.error());
    EXPECT_EQ(m.animation_set_sources[1].file, at_digits.string());
    EXPECT_EQ(m.animation_sets[1]->ticks_per_second(), 30.0);  // its own AnimTicksPerSecond
  }
  {
    Model m = load_model(f);
    const std::vector<std::string> args = {at_digits.string()};  // read as "walk" at 30
    auto added = add_animation_files(m, animation_files(args));
    ASSERT_FALSE(added);
    EXPECT_NE(to_string(added.error()).find(f.dir / "walk"), std::string::npos);
    EXPECT_NE(to_string(added.error()).find("write '" + at_digits.string() + "@'"),
              std::string::npos)
        << to_string(added.error());
  }
  {  // The rate replaces the file's own, and animation_files carries allow_unbound.
    Model m = load_model(f);
    const std::vector<std::string> args = {f.walk.string() + "@60"};
    std::vector<AnimationFile> files = animation_files(args, true);
    EXPECT_TRUE(files[0].allow_unbound);
    ASSERT_TRUE(add_animation_files(m, files));
    EXPECT_EQ(m.animation_sets[1]->ticks_per_second(), 60.0);
    EXPECT_EQ(m.animation_sets[1]->period_s(), 0.5);
  }
}

// The shared corpus (skipped without it): each animated export as an animation file of its own
// model with the sets taken out. The summary counts what the file holds; an animation binds
// exactly when the model has a frame of its name; the rate warning comes exactly for a file
// without AnimTicksPerSecond, naming both ways to give one. No file's numbers are assumed.
TEST(AnimationFiles, CorpusExportsAsTheirOwnModelsClips) {
  XANIM_REQUIRE_CORPUS();
  TempDir dir;
  for (const char* name :
       {"dxsdk/tiny.x", "assimp/anim_test.x", "assimp/Testwuson.X", "assimp/BCN_Epileptic.X"}) {
    SCOPED_TRACE(name);
    const fs::path source = test::corpus_dir() / name;
    auto full = load_file(source);
    ASSERT_TRUE(full) << to_string(full.error());
    // The model alone: its sets taken out, written beside nothing else.
    full->animation_sets.clear();
    full->animation_set_sources.clear();
    ASSERT_TRUE(rebuild_controller(*full));
    const fs::path model_only = dir.path() / (fs::path(name).stem().string() + "_model.x");
    ASSERT_TRUE(save_text_file(*full, model_only));
    auto m = load_file(model_only);
    ASSERT_TRUE(m) << to_string(m.error());
    auto clip = load_file(source);
    ASSERT_TRUE(clip);
    std::size_t animations = 0, bound = 0, keys = 0, unbound_keys = 0;
    bool defaulted = false;
    for (std::size_t s = 0; s < clip->animation_sets.size(); ++s) {
      const KeyframedAnimationSet& set = *clip->animation_sets[s];
      defaulted = defaulted || clip->animation_set_sources[s].ticks_per_second_defaulted;
      for (std::size_t a = 0; a < set.animation_count(); ++a) {
        std::string_view target;
        set.animation_name(a, &target);
        const std::size_t k =
            set.scale_key_count(a) + set.rotation_key_count(a) + set.translation_key_count(a);
        ++animations;
        keys += k;
        if (m->hierarchy.find(target) != kNoFrame) {
          ++bound;
        } else {
          unbound_keys += k;
        }
      }
    }
    const AnimationFile files[] = {{source, {}, {}}};
    auto added = add_animation_files(*m, files);
    ASSERT_EQ(added.has_value(), bound > 0) << (added ? "" : to_string(added.error()));
    if (!added) continue;
    ASSERT_EQ(m->animation_files.size(), 1u);
    const AnimationFileSummary& sum = m->animation_files[0];
    EXPECT_EQ(sum.animations, animations);
    EXPECT_EQ(sum.bound, bound);
    EXPECT_EQ(sum.keys, keys);
    EXPECT_EQ(sum.unbound_keys, unbound_keys);
    EXPECT_EQ(has_warning(*m, WarningKind::ticks_per_second,
                          {"no AnimTicksPerSecond", "@T", "--ticks-per-second"}),
              defaulted);
  }
}

// Another model's clip (the corpus again): anim_test.x's animations on BCN_Epileptic's frames bind
// only where the names agree; when none does, it takes --allow-unbound.
TEST(AnimationFiles, CorpusClipOfAnotherModelNeedsAllowUnboundWhenNothingBinds) {
  XANIM_REQUIRE_CORPUS();
  auto model = load_file(test::corpus_dir() / "assimp" / "BCN_Epileptic.X");
  ASSERT_TRUE(model);
  const fs::path clip_path = test::corpus_dir() / "assimp" / "anim_test.x";
  auto clip = load_file(clip_path);
  ASSERT_TRUE(clip);
  bool any = false;
  for (const auto& set : clip->animation_sets) {
    for (std::size_t a = 0; a < set->animation_count(); ++a) {
      std::string_view target;
      set->animation_name(a, &target);
      any = any || model->hierarchy.find(target) != kNoFrame;
    }
  }
  AnimationFile file{clip_path, {}, {}};
  auto added = add_animation_files(*model, std::span(&file, 1));
  ASSERT_EQ(added.has_value(), any);
  if (any) return;
  EXPECT_NE(to_string(added.error()).find("--allow-unbound"), std::string::npos);
  file.allow_unbound = true;
  ASSERT_TRUE(add_animation_files(*model, std::span(&file, 1)));
  EXPECT_TRUE(has_warning(*model, WarningKind::unbound_animation_file, {clip_path.string()}));
}

// --- Order and binding ----------------------------------------------------------------------

TEST(AnimationFiles, SetsFollowTheModelsInOrderAndTheLastPlaysOnTrackZero) {
  Files f;
  Model m = load_model(f);
  const fs::path run =
      f.dir.write("run.x",
                  "xof 0303txt 0032\nAnimTicksPerSecond { 10; }\nAnimationSet Run { Animation { "
                  "{ Arm } AnimationKey { 2; 2; 0;3; 0,2,0;;, 10;3; 0,5,0;;; } } }\n");
  const AnimationFile files[] = {{f.walk, {}, {}}, {run, {}, {}}};
  auto added = add_animation_files(m, files);
  ASSERT_TRUE(added) << to_string(added.error());
  EXPECT_EQ(*added, 2u);
  ASSERT_EQ(m.animation_sets.size(), 3u);
  EXPECT_EQ(m.animation_sets[0]->name(), "Idle");
  EXPECT_EQ(m.animation_sets[1]->name(), "Walk");
  EXPECT_EQ(m.animation_sets[2]->name(), "Run");
  EXPECT_EQ(m.animation_set_sources[0].file, "");
  EXPECT_EQ(m.animation_set_sources[1].file, f.walk.string());
  EXPECT_EQ(m.animation_set_sources[2].file, run.string());
  // SEMANTICS 5.2: the controller holds every set (its capacity grew) and plays the last one.
  ASSERT_NE(m.controller, nullptr);
  EXPECT_EQ(m.controller->animation_set_count(), 3u);
  EXPECT_EQ(m.controller->maxima().sets, 3u);
  ASSERT_NE(m.controller->track_animation_set(0), nullptr);
  EXPECT_EQ(m.controller->track_animation_set(0)->name(), "Run");
  // Bound by frame name: Run's Arm goes (0,2,0) → (0,5,0) over 1 s; at 0.5 s y = 3.5.
  m.controller->advance_time(0.5, nullptr);
  const std::size_t arm = m.hierarchy.find("Arm");
  EXPECT_EQ(m.hierarchy.parent_from_local(arm)[3], Mat4(1.0)[3] + glm::dvec4(0, 3.5, 0, 0));
}

// --- merge ----------------------------------------------------------------------------------

void expect_same_sets(const Model& a, const Model& b) {
  ASSERT_EQ(a.animation_sets.size(), b.animation_sets.size());
  for (std::size_t s = 0; s < a.animation_sets.size(); ++s) {
    const KeyframedAnimationSet& x = *a.animation_sets[s];
    const KeyframedAnimationSet& y = *b.animation_sets[s];
    SCOPED_TRACE(std::string(x.name()));
    EXPECT_EQ(x.name(), y.name());
    EXPECT_EQ(x.ticks_per_second(), y.ticks_per_second());
    EXPECT_EQ(x.period_ticks(), y.period_ticks());
    ASSERT_EQ(x.animation_count(), y.animation_count());
    for (std::size_t i = 0; i < x.animation_count(); ++i) {
      std::string_view nx, ny;
      x.animation_name(i, &nx);
      y.animation_name(i, &ny);
      EXPECT_EQ(nx, ny);
      auto same = [](auto kx, auto ky) {
        if (kx.size() != ky.size()) return false;
        for (std::size_t k = 0; k < kx.size(); ++k) {
          if (kx[k].time_ticks != ky[k].time_ticks || kx[k].value != ky[k].value) return false;
        }
        return true;
      };
      EXPECT_TRUE(same(x.scale_keys(i), y.scale_keys(i))) << nx;
      EXPECT_TRUE(same(x.rotation_keys(i), y.rotation_keys(i))) << nx;
      EXPECT_TRUE(same(x.translation_keys(i), y.translation_keys(i))) << nx;
    }
  }
}

TEST(AnimationFiles, MergedFileLoadsBackAsTheModelWithItsClips) {
  const fs::path dir = fs::path(XANIM_BUNDLED_DIR) / "clips";
  TempDir out;
  const AnimationFile clips[] = {{dir / "wave.x", {}, {}}, {dir / "reach.x", 30.0, {}}};
  Model merged;
  auto bytes = merge_and_save({dir / "clips.x", {}, {}}, clips, out / "merged.x", merged);
  ASSERT_TRUE(bytes) << to_string(bytes.error());
  EXPECT_EQ(*bytes, fs::file_size(out / "merged.x"));

  auto separate = load_file(dir / "clips.x");
  ASSERT_TRUE(separate);
  ASSERT_TRUE(add_animation_files(*separate, clips));
  auto back = load_file(out / "merged.x");
  ASSERT_TRUE(back) << to_string(back.error());
  // Frames (names, parents, matrices), meshes and sets exactly.
  ASSERT_EQ(back->hierarchy.size(), separate->hierarchy.size());
  for (std::size_t i = 0; i < back->hierarchy.size(); ++i) {
    EXPECT_EQ(back->hierarchy.name(i), separate->hierarchy.name(i));
    EXPECT_EQ(back->hierarchy.parent(i), separate->hierarchy.parent(i));
    EXPECT_EQ(back->file_parent_from_local[i], separate->file_parent_from_local[i]);
  }
  ASSERT_EQ(back->meshes.size(), separate->meshes.size());
  for (std::size_t i = 0; i < back->meshes.size(); ++i) {
    test::expect_same_mesh_data(back->meshes[i], separate->meshes[i]);
  }
  EXPECT_EQ(back->materials, separate->materials);
  expect_same_sets(*back, *separate);
  ASSERT_EQ(back->animation_sets.size(), 3u);
  EXPECT_EQ(back->animation_sets[2]->period_s(), 3.0);  // Reach: 90 ticks at 30/s
  // Writing the loaded merge again gives the same bytes.
  auto again = save_text_file(*back, out / "again.x");
  ASSERT_TRUE(again);
  EXPECT_EQ(test::read_bytes(out / "again.x"), test::read_bytes(out / "merged.x"));
}

TEST(AnimationFiles, MergeErrorsSayWhichSide) {
  Files f;
  Model merged;
  const AnimationFile gone[] = {{f.dir / "gone.x", {}, {}}};
  auto input = merge_and_save({f.model, {}, {}}, gone, f.dir / "out.x", merged);
  ASSERT_FALSE(input);
  EXPECT_EQ(input.error().kind, ErrorKind::input);
  EXPECT_FALSE(fs::exists(f.dir / "out.x"));
  const AnimationFile walk[] = {{f.walk, {}, {}}};
  auto output = merge_and_save({f.model, {}, {}}, walk, f.dir / "no/such/out.x", merged);
  ASSERT_FALSE(output);
  EXPECT_EQ(output.error().kind, ErrorKind::output);
}

}  // namespace
}  // namespace xanim::anim::xfile
