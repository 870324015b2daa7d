// SPDX-License-Identifier: MIT
// Poses mixed into caller-owned spans (AnimationController::pose_outputs): the mixer as a pure
// function of the controller's state, with RegisterAnimationOutput's pointers as an adapter on
// top (SEMANTICS 3.3, SEMANTICS 3.4, SEMANTICS 3.5). That the span equals what the pointers receive
// after every advance is checked in every chapter example (Rig::advance, chapter_examples_test.cpp)
// and every step-independence scenario (Run::advance, controller_step_independence_test.cpp); this
// file holds the contract's edges and the clone that poses apart from its original (SEMANTICS 5.3).
#include "anim/controller.h"
#include "anim/keyframed_set.h"

#include "tests/anim/anim_test_util.h"

#include <gtest/gtest.h>

#include <limits>
#include <span>
#include <vector>

namespace xanim::anim {
namespace {

using testing::constant_set;
using testing::Rig;
using testing::translated;
using testing::translation_set;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Srt sentinel() {
  Srt s;
  s.translation = Vec3(kNaN);
  return s;
}

TEST(ControllerPoseOutputs, RefusesASpanShorterThanTheOutputsAndWritesNothing) {
  Rig rig;  // output "box"
  Vec3 other(0.0);
  ASSERT_EQ(rig->register_output("other", {nullptr, nullptr, nullptr, &other}), D3dxStatus::ok);
  rig.play(0, constant_set("A", "box", translated(7)));
  ASSERT_EQ(rig->advance_time(0.0), D3dxStatus::ok);
  Srt srt[1] = {sentinel()};
  Mat4 m[1] = {Mat4(2.0)};
  EXPECT_EQ(rig->pose_outputs(std::span<Srt>(srt)), D3dxStatus::invalid_call);
  EXPECT_EQ(rig->pose_outputs(std::span<Mat4>(m)), D3dxStatus::invalid_call);
  EXPECT_TRUE(std::isnan(srt[0].translation.x));
  EXPECT_EQ(m[0], Mat4(2.0));
  EXPECT_EQ(rig->pose_outputs(std::span<Srt>()), D3dxStatus::invalid_call);
}

TEST(ControllerPoseOutputs, AControllerWithoutOutputsPosesAnEmptySpan) {
  auto c = AnimationController::create({1, 1, 1, 1});
  ASSERT_TRUE(c);
  EXPECT_EQ((*c)->pose_outputs(std::span<Srt>()), D3dxStatus::ok);
}

// SEMANTICS 3.4: an output no enabled track (of weight > 0) animates is left as the caller filled
// it, in the span as in the registered targets; entries past output_count() are never touched.
TEST(ControllerPoseOutputs, LeavesUndrivenOutputsAndEntriesPastTheOutputsAsTheyWere) {
  Rig rig;
  Vec3 other(0.0);
  ASSERT_EQ(rig->register_output("other", {nullptr, nullptr, nullptr, &other}), D3dxStatus::ok);
  rig.play(0, constant_set("A", "box", translated(7)));
  std::vector<Srt> out(3, sentinel());
  ASSERT_EQ(rig->pose_outputs(std::span<Srt>(out)), D3dxStatus::ok);
  EXPECT_EQ(out[0].translation.x, 7.0);
  EXPECT_TRUE(std::isnan(out[1].translation.x));  // "other": no set animates it
  EXPECT_TRUE(std::isnan(out[2].translation.x));  // past output_count()
  ASSERT_EQ(rig->set_track_weight(0, 0.0), D3dxStatus::ok);
  out[0] = sentinel();
  ASSERT_EQ(rig->pose_outputs(std::span<Srt>(out)), D3dxStatus::ok);
  EXPECT_TRUE(std::isnan(out[0].translation.x));  // weight 0 contributes nothing
}

// A pure function of the state: a setter shows in the next pose at once, while the registered
// targets keep what the last advance wrote (SEMANTICS 3.5: they are written by AdvanceTime only).
// Posing changes no state. chapter 10.8.2's weights: +100 and −100 at 1 and 1 → 0; 0.4 and 1 →
// −42.857 (SEMANTICS 3.3).
TEST(ControllerPoseOutputs, IsAPureFunctionOfTheStateAndWritesNoRegisteredTarget) {
  Rig rig;
  rig.play(0, constant_set("R", "box", translated(100)), 1.0);
  rig.play(1, constant_set("L", "box", translated(-100)), 1.0);
  ASSERT_EQ(rig->advance_time(2.0), D3dxStatus::ok);
  EXPECT_NEAR(rig.translation.x, 0.0, 1e-12);
  ASSERT_EQ(rig->set_track_weight(0, 0.4), D3dxStatus::ok);
  Srt out[1] = {sentinel()};
  ASSERT_EQ(rig->pose_outputs(std::span<Srt>(out)), D3dxStatus::ok);
  EXPECT_NEAR(out[0].translation.x, -42.857142857, 1e-9);
  EXPECT_NEAR(rig.translation.x, 0.0, 1e-12);  // the pointers still hold the last advance
  Srt again[1] = {sentinel()};
  ASSERT_EQ(rig->pose_outputs(std::span<Srt>(again)), D3dxStatus::ok);
  EXPECT_EQ(again[0].translation, out[0].translation);
  EXPECT_EQ(rig->time_s(), 2.0);
  EXPECT_EQ(rig.position(0), 2.0);
  ASSERT_EQ(rig->advance_time(0.0), D3dxStatus::ok);
  EXPECT_EQ(rig.translation, out[0].translation);
}

// Each output's matrix is matrix_from_srt of its mix, as OutputTargets::parent_from_local gets.
TEST(ControllerPoseOutputs, MatricesAreTheMatrixOfEachMix) {
  Rig rig;
  Srt srt;
  srt.scale = Vec3(2.0, 1.0, 0.5);
  srt.rotation = testing::axis_angle(Vec3(0, 0, 1), 0.3);
  srt.translation = Vec3(1, 2, 3);
  rig.play(0, constant_set("A", "box", srt));
  Mat4 m[1] = {Mat4(0.0)};
  Srt s[1];
  ASSERT_EQ(rig->pose_outputs(std::span<Mat4>(m)), D3dxStatus::ok);
  ASSERT_EQ(rig->pose_outputs(std::span<Srt>(s)), D3dxStatus::ok);
  EXPECT_EQ(m[0], matrix_from_srt(s[0]));
  EXPECT_TRUE(testing::mat_near(m[0], matrix_from_srt(srt), 1e-12));
}

// With its targets cleared a controller keeps its outputs (names, bindings, the mix) but
// advance_time writes through no pointer.
TEST(ControllerClearOutputTargets, AdvanceWritesNothingAndThePoseGoesOn) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 10.0));
  ASSERT_EQ(rig->advance_time(2.0), D3dxStatus::ok);
  ASSERT_EQ(rig.translation.x, 2.0);
  rig->clear_output_targets();
  EXPECT_EQ(rig->output_count(), 1u);
  EXPECT_EQ(rig->output_name(0), "box");
  ASSERT_EQ(rig->advance_time(3.0), D3dxStatus::ok);
  EXPECT_EQ(rig.translation.x, 2.0);
  EXPECT_EQ(rig.matrix, matrix_from_srt(translated(2.0)));
  Srt out[1] = {sentinel()};
  ASSERT_EQ(rig->pose_outputs(std::span<Srt>(out)), D3dxStatus::ok);
  EXPECT_NEAR(out[0].translation.x, 5.0, 1e-12);
}

// SEMANTICS 5.3: a clone copies the outputs with their targets, so a clone that plays ahead
// writes into its original's storage (the control below) unless it poses into a span of its own.
//   original: 0 ── 2 s          (translation 0 → 10 over 10 s: x = 2)
//   clone:    0 ── 2 ──── 5 s   (x = 5, into its own span)
TEST(ControllerClonePose, AClonePosingIntoASpanLeavesTheOriginalsOutputsUntouched) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 10.0));
  ASSERT_EQ(rig->advance_time(2.0), D3dxStatus::ok);
  const Mat4 matrix_at_2 = rig.matrix;
  {
    auto clone = rig->clone(rig->maxima());
    ASSERT_TRUE(clone);
    (*clone)->clear_output_targets();
    ASSERT_EQ((*clone)->advance_time(3.0), D3dxStatus::ok);
    Srt out[1] = {sentinel()};
    ASSERT_EQ((*clone)->pose_outputs(std::span<Srt>(out)), D3dxStatus::ok);
    EXPECT_NEAR(out[0].translation.x, 5.0, 1e-12);
    EXPECT_EQ(rig.translation.x, 2.0);
    EXPECT_EQ(rig.matrix, matrix_at_2);
    EXPECT_EQ(rig->time_s(), 2.0);
    Srt original[1] = {sentinel()};
    ASSERT_EQ(rig->pose_outputs(std::span<Srt>(original)), D3dxStatus::ok);
    EXPECT_EQ(original[0].translation.x, 2.0);
  }
  {  // Control: the clone as D3DX makes it writes through the copied pointers.
    auto clone = rig->clone(rig->maxima());
    ASSERT_TRUE(clone);
    ASSERT_EQ((*clone)->advance_time(3.0), D3dxStatus::ok);
    EXPECT_NEAR(rig.translation.x, 5.0, 1e-12);
  }
}

// copy_state_from: the refusals first (nothing changes), then a clone that plays ahead of its
// original and is brought back to the original's state poses exactly as the original, through
// a weight ramp running in both, and may play ahead again.
//   original: 0 ── 1 s ──────── 2 s
//   clone:    0 ── 1 ── 1.7 s                  (ahead: x = 1.7)
//             copy at 1 s ─ 1.5 s              (x = 1.5 with the ramp of 1 → 0.5 at 1..2 s)
//             copy at 2 s                      (bit for bit the original's pose)
TEST(ControllerCopyState, RefusesOtherTablesThenRestartsAClone) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 10.0));
  rig.play(1, translation_set("B", "box", Vec3(0.0), Vec3(0, 10, 0), 10.0));
  ASSERT_NE(rig->key_track_weight(1, 0.0, 1.0, 1.0, Transition::linear), kNullEvent);
  {  // Other maxima, another output table, other sets: invalid_call, nothing changed.
    auto wider = rig->clone({8, 8, 4, 30});
    ASSERT_TRUE(wider);
    EXPECT_EQ((*wider)->copy_state_from(*rig), D3dxStatus::invalid_call);
    Rig other;
    EXPECT_EQ(other->copy_state_from(*rig), D3dxStatus::invalid_call);
    auto fewer_sets = rig->clone(rig->maxima());
    ASSERT_TRUE(fewer_sets);
    ASSERT_EQ((*fewer_sets)->unregister_animation_set(rig->animation_set(1).get()), D3dxStatus::ok);
    ASSERT_EQ((*fewer_sets)->advance_time(0.5), D3dxStatus::ok);
    EXPECT_EQ((*fewer_sets)->copy_state_from(*rig), D3dxStatus::invalid_call);
    EXPECT_EQ((*fewer_sets)->time_s(), 0.5);
  }
  auto made = rig->clone(rig->maxima());
  ASSERT_TRUE(made);
  AnimationController& clone = **made;
  clone.clear_output_targets();
  ASSERT_EQ(rig->advance_time(1.0), D3dxStatus::ok);
  ASSERT_EQ(clone.advance_time(1.7), D3dxStatus::ok);
  ASSERT_EQ(clone.copy_state_from(*rig), D3dxStatus::ok);
  EXPECT_EQ(clone.time_s(), 1.0);
  ASSERT_EQ(clone.advance_time(0.5), D3dxStatus::ok);
  Srt ahead[1] = {sentinel()};
  ASSERT_EQ(clone.pose_outputs(std::span<Srt>(ahead)), D3dxStatus::ok);
  // Track 0 weight 1 at x = 1.5; track 1 weight 0.5 (mid-ramp) at y = 1.5: the normalised mix.
  EXPECT_NEAR(ahead[0].translation.x, 1.5 / 1.5, 1e-12);
  EXPECT_NEAR(ahead[0].translation.y, 0.75 / 1.5, 1e-12);
  EXPECT_EQ(rig.translation.x, 0.5);  // the original's storage is its own (x = 1 · 1 / 2 at 1 s)
  ASSERT_EQ(rig->advance_time(1.0), D3dxStatus::ok);
  ASSERT_EQ(clone.copy_state_from(*rig), D3dxStatus::ok);
  ASSERT_EQ(clone.advance_time(0.0), D3dxStatus::ok);
  Srt copied[1] = {sentinel()}, original[1] = {sentinel()};
  ASSERT_EQ(clone.pose_outputs(std::span<Srt>(copied)), D3dxStatus::ok);
  ASSERT_EQ(rig->pose_outputs(std::span<Srt>(original)), D3dxStatus::ok);
  EXPECT_EQ(copied[0].translation, original[0].translation);
  EXPECT_EQ(clone.validate_event(rig->event_handle(0)), D3dxStatus::invalid_call);  // completed
}

// A handler may pose (a query): it sees the pose of the advance that calls it (SEMANTICS 2.4:
// callbacks come after the pose has been written).
TEST(ControllerPoseOutputs, AHandlerMayPoseAndSeesThePoseOfItsAdvance) {
  Rig rig;
  int cue = 0;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 10.0, Playback::loop,
                              {{1.0, &cue}}));
  struct Poser final : CallbackHandler {
    AnimationController* controller = nullptr;
    Srt seen = sentinel();
    D3dxStatus status = D3dxStatus::invalid_call;
    void handle_callback(const CallbackEvent&) override {
      status = controller->pose_outputs(std::span<Srt>(&seen, 1));
    }
  } poser;
  poser.controller = rig.controller.get();
  ASSERT_EQ(rig->advance_time(3.0, &poser), D3dxStatus::ok);
  EXPECT_EQ(poser.status, D3dxStatus::ok);
  EXPECT_EQ(poser.seen.translation, rig.translation);
  EXPECT_NEAR(poser.seen.translation.x, 3.0, 1e-12);
}

}  // namespace
}  // namespace xanim::anim
