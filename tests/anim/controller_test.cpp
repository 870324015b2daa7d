// SPDX-License-Identifier: MIT
// The controller's API contract and the mixer (SEMANTICS 3, 5, 6). The sequencer, callbacks and
// step independence have their own files.
#include "anim/controller.h"

#include "tests/anim/anim_test_util.h"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>

namespace xanim::anim {
namespace {

using testing::axis_angle;
using testing::constant_set;
using testing::fails_with_invalid_call;
using testing::Rig;
using testing::rotation_near;
using testing::translated;
using testing::translation_set;
using testing::vec_near;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// --- Invalid input first ----------------------------------------------------------------------
// SEMANTICS 6: every call that can fail returns a status (ok, invalid-call, not-found) and changes
// nothing when it fails; none of these throws.

// SEMANTICS 5.1: zero maxima are invalid.
TEST(ControllerCreate, RejectsZeroMaxima) {
  EXPECT_TRUE(fails_with_invalid_call(AnimationController::create({0, 1, 1, 1})));
  EXPECT_TRUE(fails_with_invalid_call(AnimationController::create({1, 0, 1, 1})));
  EXPECT_TRUE(fails_with_invalid_call(AnimationController::create({1, 1, 0, 1})));
  EXPECT_TRUE(fails_with_invalid_call(AnimationController::create({1, 1, 1, 0})));
  auto c = AnimationController::create({100, 101, 102, 103});
  ASSERT_TRUE(c);
  EXPECT_EQ((*c)->maxima().outputs, 100u);
  EXPECT_EQ((*c)->maxima().sets, 101u);
  EXPECT_EQ((*c)->maxima().tracks, 102u);
  EXPECT_EQ((*c)->maxima().events, 103u);
}

TEST(ControllerOutputs, RejectBadRegistrations) {
  auto c = *AnimationController::create({2, 1, 1, 1});
  Mat4 m(1.0);
  EXPECT_EQ(c->register_output("", {&m}), D3dxStatus::invalid_call);
  EXPECT_EQ(c->register_output("a", {}), D3dxStatus::invalid_call);  // nothing to write
  EXPECT_EQ(c->register_output("a", {&m}), D3dxStatus::ok);
  EXPECT_EQ(c->register_output("a", {&m}), D3dxStatus::invalid_call);  // duplicate
  EXPECT_EQ(c->register_output("b", {&m}), D3dxStatus::ok);
  EXPECT_EQ(c->register_output("c", {&m}), D3dxStatus::invalid_call);  // full
  EXPECT_EQ(c->unregister_output("zz"), D3dxStatus::not_found);
  EXPECT_EQ(c->unregister_output("a"), D3dxStatus::ok);
  EXPECT_EQ(c->output_count(), 1u);
  EXPECT_EQ(c->output_name(0), "b");
  EXPECT_EQ(c->output_name(5), "");
}

TEST(ControllerSets, RejectBadRegistrations) {
  auto c = *AnimationController::create({1, 2, 2, 1});
  auto a = translation_set("A", "box", Vec3(0.0), Vec3(1.0), 1.0);
  auto b = translation_set("B", "box", Vec3(0.0), Vec3(1.0), 1.0);
  auto d = translation_set("D", "box", Vec3(0.0), Vec3(1.0), 1.0);
  EXPECT_EQ(c->register_animation_set(nullptr), D3dxStatus::invalid_call);
  EXPECT_EQ(c->register_animation_set(a), D3dxStatus::ok);
  EXPECT_EQ(c->register_animation_set(a), D3dxStatus::invalid_call);  // already registered
  EXPECT_EQ(c->register_animation_set(b), D3dxStatus::ok);
  EXPECT_EQ(c->register_animation_set(d), D3dxStatus::invalid_call);  // full
  EXPECT_EQ(c->unregister_animation_set(d.get()), D3dxStatus::not_found);
  EXPECT_EQ(c->set_track_animation_set(0, d), D3dxStatus::invalid_call);  // not registered
  EXPECT_EQ(c->set_track_animation_set(0, 5), D3dxStatus::invalid_call);
  std::shared_ptr<AnimationSet> out;
  EXPECT_EQ(c->get_animation_set(2, &out), D3dxStatus::invalid_call);
  EXPECT_EQ(c->get_animation_set(0, nullptr), D3dxStatus::invalid_call);
  EXPECT_EQ(c->get_animation_set_by_name("nope", &out), D3dxStatus::not_found);
  EXPECT_EQ(c->animation_set(9), nullptr);
  EXPECT_EQ(c->animation_set_by_name("nope"), nullptr);
}

// chapter 10.7.2: unregistering shifts later sets down and removes the set from its tracks.
TEST(ControllerSets, UnregisterShiftsIndicesAndEmptiesTracks) {
  auto c = *AnimationController::create({1, 3, 2, 1});
  auto a = translation_set("A", "box", Vec3(0.0), Vec3(1.0), 1.0);
  auto b = translation_set("B", "box", Vec3(0.0), Vec3(1.0), 1.0);
  auto d = translation_set("D", "box", Vec3(0.0), Vec3(1.0), 1.0);
  for (auto& s : {a, b, d}) ASSERT_EQ(c->register_animation_set(s), D3dxStatus::ok);
  ASSERT_EQ(c->set_track_animation_set(1, b), D3dxStatus::ok);
  EXPECT_EQ(c->animation_set(1), b);
  ASSERT_EQ(c->unregister_animation_set(b.get()), D3dxStatus::ok);
  EXPECT_EQ(c->animation_set(1), d);
  EXPECT_EQ(c->animation_set_count(), 2u);
  EXPECT_EQ(c->track_animation_set(1), nullptr);
  std::shared_ptr<AnimationSet> out;
  EXPECT_EQ(c->get_animation_set_by_name("D", &out), D3dxStatus::ok);
  EXPECT_EQ(out, d);
}

TEST(ControllerTracks, RejectBadIndicesAndValues) {
  auto c = *AnimationController::create({1, 1, 2, 1});
  EXPECT_EQ(c->set_track_enable(2, true), D3dxStatus::invalid_call);
  EXPECT_EQ(c->set_track_weight(2, 1.0), D3dxStatus::invalid_call);
  EXPECT_EQ(c->set_track_weight(0, kNaN), D3dxStatus::invalid_call);
  EXPECT_EQ(c->set_track_speed(0, kInf), D3dxStatus::invalid_call);
  EXPECT_EQ(c->set_track_position(0, kNaN), D3dxStatus::invalid_call);
  EXPECT_EQ(c->set_track_priority(0, static_cast<Priority>(5)), D3dxStatus::invalid_call);
  EXPECT_EQ(c->set_track_animation_set(2, nullptr), D3dxStatus::invalid_call);
  TrackDesc d;
  EXPECT_EQ(c->get_track_desc(2, &d), D3dxStatus::invalid_call);
  EXPECT_EQ(c->get_track_desc(0, nullptr), D3dxStatus::invalid_call);
  d.speed = kNaN;
  EXPECT_EQ(c->set_track_desc(0, d), D3dxStatus::invalid_call);
  EXPECT_EQ(c->set_priority_blend(1.5), D3dxStatus::invalid_call);
  EXPECT_EQ(c->set_priority_blend(-0.1), D3dxStatus::invalid_call);
  EXPECT_EQ(c->set_priority_blend(kNaN), D3dxStatus::invalid_call);
  EXPECT_EQ(c->track_animation_set(7), nullptr);
}

// SEMANTICS 3.1: track and controller defaults.
TEST(ControllerTracks, Defaults) {
  auto c = *AnimationController::create({1, 1, 3, 1});
  for (std::size_t t = 0; t < 3; ++t) {
    TrackDesc d;
    ASSERT_EQ(c->get_track_desc(t, &d), D3dxStatus::ok);
    EXPECT_FALSE(d.enable);
    EXPECT_EQ(d.weight, 1.0);
    EXPECT_EQ(d.speed, 1.0);
    EXPECT_EQ(d.position_s, 0.0);
    EXPECT_EQ(d.priority, Priority::low);
    EXPECT_EQ(c->track_animation_set(t), nullptr);
  }
  EXPECT_EQ(c->priority_blend(), 0.5);
  EXPECT_EQ(c->time_s(), 0.0);
}

TEST(ControllerTracks, DescRoundTrips) {
  auto c = *AnimationController::create({1, 1, 1, 1});
  const TrackDesc in{Priority::high, 0.25, -2.0, 12.0, true};
  ASSERT_EQ(c->set_track_desc(0, in), D3dxStatus::ok);
  TrackDesc out;
  ASSERT_EQ(c->get_track_desc(0, &out), D3dxStatus::ok);
  EXPECT_EQ(out.priority, Priority::high);
  EXPECT_EQ(out.weight, 0.25);
  EXPECT_EQ(out.speed, -2.0);
  EXPECT_EQ(out.position_s, 12.0);
  EXPECT_TRUE(out.enable);
}

// SEMANTICS 4.1: negative (or non-finite) dt is invalid and changes nothing.
TEST(ControllerAdvanceTime, RejectsBadSteps) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 10.0));
  ASSERT_EQ(rig->advance_time(2.0), D3dxStatus::ok);
  for (double dt : {-1.0, -1e-300, kNaN, kInf, -kInf}) {
    EXPECT_EQ(rig->advance_time(dt), D3dxStatus::invalid_call) << dt;
  }
  EXPECT_EQ(rig->time_s(), 2.0);
  EXPECT_EQ(rig.position(0), 2.0);
  EXPECT_TRUE(vec_near(rig.translation, Vec3(2, 0, 0), 1e-12));
}

// --- The mixer (SEMANTICS 3) --------------------------------------------------------------------

// The chapter: "if you have only one track and set its weight to 0.5, it will essentially have a
// weight of 1.0 anyway" (SEMANTICS 3.3: one contribution alone is used as is).
TEST(ControllerMixer, SingleTrackIsFullStrengthWhateverItsWeight) {
  Rig rig;
  rig.play(0, constant_set("A", "box", translated(100)), 0.5);
  ASSERT_EQ(rig->advance_time(0.1), D3dxStatus::ok);
  EXPECT_TRUE(vec_near(rig.translation, Vec3(100, 0, 0), 1e-12));
}

// SEMANTICS 3.3: +100 and −100 with weights 1 and 1 → 0; with 0.4 and 1 → −42.857 (the
// chapter's additive "−60" is overruled by its own normalisation rule).
TEST(ControllerMixer, SameGroupIsANormalisedWeightedAverage) {
  Rig rig;
  rig.play(0, constant_set("R", "box", translated(100)), 1.0);
  rig.play(1, constant_set("L", "box", translated(-100)), 1.0);
  ASSERT_EQ(rig->advance_time(0.1), D3dxStatus::ok);
  EXPECT_TRUE(vec_near(rig.translation, Vec3(0, 0, 0), 1e-12));
  ASSERT_EQ(rig->set_track_weight(0, 0.4), D3dxStatus::ok);
  ASSERT_EQ(rig->advance_time(0.1), D3dxStatus::ok);
  EXPECT_NEAR(rig.translation.x, (100 * 0.4 - 100 * 1.0) / 1.4, 1e-12);
  EXPECT_NEAR(rig.translation.x, -42.857142857142857, 1e-12);
}

// SEMANTICS 3.3, incremental form with three tracks: weights 1, 2, 1 on 0, 10, 40 → 15.
TEST(ControllerMixer, ThreeContributionsAverageInTrackOrder) {
  Rig rig;
  rig.play(0, constant_set("A", "box", translated(0)), 1.0);
  rig.play(1, constant_set("B", "box", translated(10)), 2.0);
  rig.play(2, constant_set("C", "box", translated(40)), 1.0);
  ASSERT_EQ(rig->advance_time(0.1), D3dxStatus::ok);
  EXPECT_NEAR(rig.translation.x, (0 * 1 + 10 * 2 + 40 * 1) / 4.0, 1e-12);
}

// SEMANTICS 3.4: priority blend 0.25 / 0.5 / 0.75 with +100 HIGH and −100 LOW → 50 / 0 / −50.
TEST(ControllerMixer, PriorityBlendIsTheShareOfTheLowGroup) {
  Rig rig;
  rig.play(0, constant_set("H", "box", translated(100)), 1.0, Priority::high);
  rig.play(1, constant_set("L", "box", translated(-100)), 1.0, Priority::low);
  const double blends[] = {0.25, 0.5, 0.75};
  const double expect[] = {50.0, 0.0, -50.0};
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(rig->set_priority_blend(blends[i]), D3dxStatus::ok);
    ASSERT_EQ(rig->advance_time(0.1), D3dxStatus::ok);
    EXPECT_NEAR(rig.translation.x, expect[i], 1e-12) << blends[i];
  }
}

// SEMANTICS 3.4: a group alone is used fully, whatever the blend.
TEST(ControllerMixer, LoneGroupIgnoresTheBlend) {
  Rig rig;
  rig.play(0, constant_set("H", "box", translated(100)), 1.0, Priority::high);
  ASSERT_EQ(rig->set_priority_blend(1.0), D3dxStatus::ok);
  ASSERT_EQ(rig->advance_time(0.1), D3dxStatus::ok);
  EXPECT_NEAR(rig.translation.x, 100.0, 1e-12);
}

// SEMANTICS 3.2: weight ≤ 0 contributes nothing; disabled tracks contribute nothing.
TEST(ControllerMixer, NonPositiveWeightsAndDisabledTracksDropOut) {
  Rig rig;
  rig.play(0, constant_set("A", "box", translated(100)), 1.0);
  rig.play(1, constant_set("B", "box", translated(-100)), 0.0);
  rig.play(2, constant_set("C", "box", translated(50)), -1.0);
  rig.play(3, constant_set("D", "box", translated(7)), 1.0);
  ASSERT_EQ(rig->set_track_enable(3, false), D3dxStatus::ok);
  ASSERT_EQ(rig->advance_time(0.1), D3dxStatus::ok);
  EXPECT_NEAR(rig.translation.x, 100.0, 1e-12);
}

// SEMANTICS 3.4: an output with no contribution is left as it was.
TEST(ControllerMixer, OutputWithoutContributionIsUntouched) {
  Rig rig;
  rig.play(0, constant_set("A", "elsewhere", translated(100)), 1.0);
  rig.matrix[3][0] = 42.0;
  ASSERT_EQ(rig->advance_time(0.1), D3dxStatus::ok);
  EXPECT_EQ(rig.matrix[3][0], 42.0);
}

// Rotation blending: identity and 90° about Y at 0.75 / 0.25 give 22.5°.
TEST(ControllerMixer, RotationsBlendOnTheArc) {
  Rig rig;
  Srt turned;
  turned.rotation = axis_angle(Vec3(0, 1, 0), std::numbers::pi / 2);
  rig.play(0, constant_set("Id", "box", Srt{}), 0.75);
  rig.play(1, constant_set("Turn", "box", turned), 0.25);
  ASSERT_EQ(rig->advance_time(0.1), D3dxStatus::ok);
  EXPECT_TRUE(rotation_near(rig.rotation, axis_angle(Vec3(0, 1, 0), std::numbers::pi / 8), 1e-12));
  Srt expect;
  expect.rotation = rig.rotation;
  EXPECT_TRUE(testing::mat_near(rig.matrix, matrix_from_srt(expect), 1e-12));
}

// SEMANTICS 3.5: outputs are rewritten absolutely, never accumulated; partial targets work.
TEST(ControllerMixer, RewritesOutputsAbsolutelyAndPartially) {
  auto c = *AnimationController::create({2, 1, 1, 1});
  Quat rotation_only(0, 0, 0, 0);
  Mat4 matrix(1.0);
  ASSERT_EQ(c->register_output("box", {&matrix}), D3dxStatus::ok);
  ASSERT_EQ(c->register_output("lid", {nullptr, nullptr, &rotation_only, nullptr}), D3dxStatus::ok);
  auto set = *KeyframedAnimationSet::create("S", 1.0, Playback::loop, 2);
  const VectorKey t[2] = {{0.0, Vec3(0.0)}, {10.0, Vec3(10, 0, 0)}};
  const QuaternionKey r{0.0, glm::conjugate(axis_angle(Vec3(1, 0, 0), 0.3))};
  ASSERT_EQ(set->register_animation_srt_keys("box", {}, {}, t), D3dxStatus::ok);
  ASSERT_EQ(set->register_animation_srt_keys("lid", {}, {&r, 1}, {}), D3dxStatus::ok);
  ASSERT_EQ(c->register_animation_set(set), D3dxStatus::ok);
  ASSERT_EQ(c->set_track_animation_set(0, set), D3dxStatus::ok);
  ASSERT_EQ(c->set_track_enable(0, true), D3dxStatus::ok);
  for (int i = 1; i <= 3; ++i) {
    ASSERT_EQ(c->advance_time(1.0), D3dxStatus::ok);
    EXPECT_NEAR(matrix[3][0], double(i), 1e-12);
  }
  EXPECT_TRUE(rotation_near(rotation_only, axis_angle(Vec3(1, 0, 0), 0.3), 1e-12));
}

// Editing a registered set's animations re-resolves which animation drives which output.
TEST(ControllerMixer, FollowsAnimationsUnregisteredFromARegisteredSet) {
  auto c = *AnimationController::create({2, 1, 1, 1});
  Vec3 a(0.0), b(0.0);
  ASSERT_EQ(c->register_output("a", {nullptr, nullptr, nullptr, &a}), D3dxStatus::ok);
  ASSERT_EQ(c->register_output("b", {nullptr, nullptr, nullptr, &b}), D3dxStatus::ok);
  auto set = *KeyframedAnimationSet::create("S", 1.0, Playback::loop, 2);
  const VectorKey ta{0.0, Vec3(1, 0, 0)}, tb{0.0, Vec3(2, 0, 0)};
  ASSERT_EQ(set->register_animation_srt_keys("a", {}, {}, {&ta, 1}), D3dxStatus::ok);
  ASSERT_EQ(set->register_animation_srt_keys("b", {}, {}, {&tb, 1}), D3dxStatus::ok);
  ASSERT_EQ(c->register_animation_set(set), D3dxStatus::ok);
  ASSERT_EQ(c->set_track_animation_set(0, set), D3dxStatus::ok);
  ASSERT_EQ(c->set_track_enable(0, true), D3dxStatus::ok);
  ASSERT_EQ(c->advance_time(0.0), D3dxStatus::ok);
  EXPECT_EQ(a.x, 1.0);
  EXPECT_EQ(b.x, 2.0);
  ASSERT_EQ(set->unregister_animation(0), D3dxStatus::ok);  // "b" is now index 0
  a = b = Vec3(0.0);
  ASSERT_EQ(c->advance_time(0.0), D3dxStatus::ok);
  EXPECT_EQ(a.x, 0.0);
  EXPECT_EQ(b.x, 2.0);
}

// --- Cloning (SEMANTICS 5.3) --------------------------------------------------------------------

TEST(ControllerClone, RejectsMaximaBelowUse) {
  Rig rig({2, 2, 3, 4});
  auto set = translation_set("A", "box", Vec3(0.0), Vec3(1.0), 1.0);
  rig.play(2, set);
  ASSERT_NE(rig->key_track_enable(0, false, 5.0), kNullEvent);
  ASSERT_NE(rig->key_track_enable(0, true, 6.0), kNullEvent);
  EXPECT_TRUE(fails_with_invalid_call(rig->clone({0, 2, 3, 4})));
  EXPECT_TRUE(fails_with_invalid_call(rig->clone({2, 2, 2, 4})));  // track 2 holds a set
  EXPECT_TRUE(fails_with_invalid_call(rig->clone({2, 2, 3, 1})));  // 2 events registered
  auto ok = rig->clone({1, 1, 3, 2});                              // exactly what is in use
  EXPECT_TRUE(ok);
}

TEST(ControllerClone, CopiesStateAndSharesSets) {
  Rig rig({4, 4, 2, 8});
  auto set = translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 10.0);
  rig.play(1, set, 0.5, Priority::high);
  ASSERT_EQ(rig->set_priority_blend(0.3), D3dxStatus::ok);
  ASSERT_EQ(rig->advance_time(3.0), D3dxStatus::ok);
  const EventHandle h = rig->key_track_speed(1, 2.0, 4.0, 0.0, Transition::linear);
  ASSERT_NE(h, kNullEvent);

  auto cloned = rig->clone({8, 8, 4, 16});
  ASSERT_TRUE(cloned);
  AnimationController& c = **cloned;
  EXPECT_EQ(c.maxima().tracks, 4u);
  EXPECT_EQ(c.time_s(), 3.0);
  EXPECT_EQ(c.priority_blend(), 0.3);
  EXPECT_EQ(c.track_animation_set(1), set);  // the same object
  TrackDesc d;
  ASSERT_EQ(c.get_track_desc(1, &d), D3dxStatus::ok);
  EXPECT_EQ(d.position_s, 3.0);
  EXPECT_EQ(d.weight, 0.5);
  EXPECT_EQ(d.priority, Priority::high);
  EXPECT_EQ(c.validate_event(h), D3dxStatus::ok);  // same handle
  EXPECT_EQ(c.output_count(), 1u);

  // Both controllers advance independently; an edit of the shared set shows in both.
  ASSERT_EQ(c.advance_time(2.0), D3dxStatus::ok);  // speed 2 from 4 s: 3 + 1 + 2 = 6
  ASSERT_EQ(c.get_track_desc(1, &d), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(d.position_s, 6.0);
  EXPECT_EQ(rig.position(1), 3.0);
  ASSERT_EQ(set->set_translation_key(0, 1, {10.0, Vec3(20, 0, 0)}), D3dxStatus::ok);
  ASSERT_EQ(rig->advance_time(0.0), D3dxStatus::ok);
  EXPECT_NEAR(rig.translation.x, 6.0, 1e-12);  // outputs are shared too: 3 s of 20 over 10 s
}

}  // namespace
}  // namespace xanim::anim
