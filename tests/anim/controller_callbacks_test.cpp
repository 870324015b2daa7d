// SPDX-License-Identifier: MIT
// Callback keys fired by AdvanceTime (SEMANTICS 2.3, SEMANTICS 2.4).
#include "anim/controller.h"

#include "tests/anim/anim_test_util.h"

#include <gtest/gtest.h>

#include <vector>

namespace xanim::anim {
namespace {

using testing::Recorder;
using testing::Rig;
using testing::translation_set;

int cue_a = 1, cue_b = 2, cue_c = 3;

std::vector<double> times(const Recorder& r) {
  std::vector<double> out;
  for (const auto& e : r.events) out.push_back(e.global_time_s);
  return out;
}
std::vector<double> positions(const Recorder& r) {
  std::vector<double> out;
  for (const auto& e : r.events) out.push_back(e.position_s);
  return out;
}

// SEMANTICS 2.3: keys at 10 and 12 s of a non-looping set crossed by one 13 s step both fire,
// in order, with their exact times (D3DX would fire one and lag).
TEST(ControllerCallbacks, OneBigStepFiresEveryKeyInOrder) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 20.0, Playback::once,
                              {{12.0, &cue_b}, {10.0, &cue_a}}));
  Recorder r;
  ASSERT_EQ(rig->advance_time(13.0, &r), D3dxStatus::ok);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].payload, &cue_a);
  EXPECT_EQ(r.events[1].payload, &cue_b);
  EXPECT_EQ(times(r), (std::vector<double>{10.0, 12.0}));
  EXPECT_EQ(r.events[0].track, 0u);
  EXPECT_EQ(r.events[0].set, rig->animation_set(0).get());
}

// SEMANTICS 2.3: a first advance fires a key at 0; then (x0, x1] per advance — a key exactly at
// the end of a step fires in that step and not again.
TEST(ControllerCallbacks, HalfOpenIntervalsAndKeyAtZero) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 10.0, Playback::loop,
                              {{0.0, &cue_a}, {5.0, &cue_b}}));
  Recorder r;
  ASSERT_EQ(rig->advance_time(5.0, &r), D3dxStatus::ok);
  EXPECT_EQ(positions(r), (std::vector<double>{0.0, 5.0}));
  r.events.clear();
  ASSERT_EQ(rig->advance_time(0.0, &r), D3dxStatus::ok);
  EXPECT_TRUE(r.events.empty());
  ASSERT_EQ(rig->advance_time(5.0, &r), D3dxStatus::ok);  // the loop wraps at 10: key 0 again
  EXPECT_EQ(positions(r), (std::vector<double>{10.0}));
}

// SEMANTICS 2.3: several loops in one advance fire every key once per loop.
TEST(ControllerCallbacks, SeveralLoopsInOneAdvance) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 4.0, Playback::loop,
                              {{1.0, &cue_a}, {3.0, &cue_b}}));
  Recorder r;
  ASSERT_EQ(rig->advance_time(10.0, &r), D3dxStatus::ok);
  EXPECT_EQ(positions(r), (std::vector<double>{1, 3, 5, 7, 9}));
}

// Speed scales the global time at which track positions are reached.
TEST(ControllerCallbacks, GlobalTimesFollowTheSpeed) {
  Rig rig;
  rig.play(
      0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 10.0, Playback::loop, {{2.0, &cue_a}}));
  ASSERT_EQ(rig->set_track_speed(0, 4.0), D3dxStatus::ok);
  Recorder r;
  ASSERT_EQ(rig->advance_time(3.0, &r), D3dxStatus::ok);  // positions 2, 12 at times 0.5, 3
  EXPECT_EQ(positions(r), (std::vector<double>{2.0, 12.0}));
  EXPECT_EQ(times(r), (std::vector<double>{0.5, 3.0}));
}

// Negative speed: keys in [x1, x0), in the order they are met.
TEST(ControllerCallbacks, BackwardsPlayFiresInReverse) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 10.0, Playback::loop,
                              {{2.0, &cue_a}, {6.0, &cue_b}}));
  ASSERT_EQ(rig->set_track_position(0, 6.0), D3dxStatus::ok);
  ASSERT_EQ(rig->set_track_speed(0, -1.0), D3dxStatus::ok);
  Recorder r;
  ASSERT_EQ(rig->advance_time(5.0, &r), D3dxStatus::ok);  // 6 (jump: fires) → 1
  EXPECT_EQ(positions(r), (std::vector<double>{6.0, 2.0}));
  r.events.clear();
  ASSERT_EQ(rig->advance_time(5.0, &r), D3dxStatus::ok);  // 1 → −4: wraps to the previous loop
  EXPECT_EQ(positions(r), (std::vector<double>{-4.0}));
  EXPECT_EQ(r.events[0].payload, &cue_b);
}

// A speed ramp that reverses direction: the turning point fires once.
TEST(ControllerCallbacks, SpeedRampThroughZeroTurnsAround) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 100.0, Playback::loop,
                              {{1.0, &cue_a}, {1.5, &cue_b}, {0.5, &cue_c}}));
  // speed 1 → −1 linearly over [0, 4]: position = t − t²/4, peaking at 1 when t = 2, back to 0
  // at 4.
  ASSERT_NE(rig->key_track_speed(0, -1.0, 0.0, 4.0, Transition::linear), kNullEvent);
  Recorder r;
  ASSERT_EQ(rig->advance_time(4.0, &r), D3dxStatus::ok);
  EXPECT_NEAR(rig.position(0), 0.0, 1e-12);
  ASSERT_EQ(r.events.size(), 3u);  // 0.5 up, 1 at the top, 0.5 down; never 1.5
  EXPECT_EQ(r.events[0].payload, &cue_c);
  EXPECT_EQ(r.events[1].payload, &cue_a);
  EXPECT_EQ(r.events[2].payload, &cue_c);
  // t − t²/4 = 0.5 → t = 2 ∓ √2.
  EXPECT_NEAR(r.events[0].global_time_s, 2.0 - std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r.events[1].global_time_s, 2.0, 1e-6);
  EXPECT_NEAR(r.events[2].global_time_s, 2.0 + std::sqrt(2.0), 1e-9);
}

// SEMANTICS 2.3: after a jump a key exactly at the new position fires once.
TEST(ControllerCallbacks, JumpsFireTheKeyAtTheNewPosition) {
  Rig rig;
  rig.play(
      0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 10.0, Playback::loop, {{3.0, &cue_a}}));
  Recorder r;
  ASSERT_EQ(rig->advance_time(4.0, &r), D3dxStatus::ok);
  ASSERT_EQ(r.events.size(), 1u);
  r.events.clear();
  ASSERT_EQ(rig->set_track_position(0, 3.0), D3dxStatus::ok);
  ASSERT_EQ(rig->advance_time(0.0, &r), D3dxStatus::ok);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].global_time_s, 4.0);
  r.events.clear();
  ASSERT_EQ(rig->advance_time(1.0, &r), D3dxStatus::ok);
  EXPECT_TRUE(r.events.empty());  // not twice
  // The same by a sequencer event, mid-step.
  ASSERT_NE(rig->key_track_position(0, 3.0, 6.5), kNullEvent);
  ASSERT_EQ(rig->advance_time(2.0, &r), D3dxStatus::ok);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].global_time_s, 6.5);
  EXPECT_EQ(r.events[0].position_s, 3.0);
}

// SEMANTICS 4.6: ResetTime is not a jump — a key at the wrapped position does not fire again.
TEST(ControllerCallbacks, ResetTimeIsNotAJump) {
  Rig rig;
  rig.play(
      0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 10.0, Playback::loop, {{5.0, &cue_a}}));
  Recorder r;
  ASSERT_EQ(rig->advance_time(15.0, &r), D3dxStatus::ok);
  EXPECT_EQ(positions(r), (std::vector<double>{5.0, 15.0}));
  r.events.clear();
  ASSERT_EQ(rig->reset_time(), D3dxStatus::ok);  // position 15 → 5
  ASSERT_EQ(rig->advance_time(1.0, &r), D3dxStatus::ok);
  EXPECT_TRUE(r.events.empty());
}

// Two tracks: callbacks are merged by global time, ties by track.
TEST(ControllerCallbacks, TracksAreMergedInTimeOrder) {
  Rig rig;
  rig.play(
      0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 10.0, Playback::loop, {{3.0, &cue_a}}));
  rig.play(1, translation_set("B", "box", Vec3(0.0), Vec3(1.0), 10.0, Playback::loop,
                              {{2.0, &cue_b}, {3.0, &cue_c}}));
  Recorder r;
  ASSERT_EQ(rig->advance_time(4.0, &r), D3dxStatus::ok);
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[0].payload, &cue_b);
  EXPECT_EQ(r.events[1].payload, &cue_a);  // t = 3 on track 0 before track 1
  EXPECT_EQ(r.events[1].track, 0u);
  EXPECT_EQ(r.events[2].payload, &cue_c);
}

// Two keys at the same tick both fire.
TEST(ControllerCallbacks, KeysAtTheSameTimeBothFire) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 10.0, Playback::loop,
                              {{4.0, &cue_a}, {4.0, &cue_b}}));
  Recorder r;
  ASSERT_EQ(rig->advance_time(4.0, &r), D3dxStatus::ok);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].payload, &cue_a);
  EXPECT_EQ(r.events[1].payload, &cue_b);
}

// SEMANTICS 2.4: callbacks are delivered after the pose is written; controller state may be read
// and track setters used, but advancing from inside a callback is refused.
struct Reentrant final : CallbackHandler {
  AnimationController* c = nullptr;
  const Vec3* translation = nullptr;
  double seen_x = -1.0;
  D3dxStatus nested = D3dxStatus::ok;
  void handle_callback(const CallbackEvent&) override {
    seen_x = translation->x;
    nested = c->advance_time(1.0);
    EXPECT_EQ(c->set_track_speed(0, 2.0), D3dxStatus::ok);
  }
};

TEST(ControllerCallbacks, DeliveredAfterThePoseAndGuardedAgainstReentry) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 10.0, Playback::loop,
                              {{2.0, &cue_a}}));
  Reentrant h;
  h.c = rig.controller.get();
  h.translation = &rig.translation;
  ASSERT_EQ(rig->advance_time(6.0, &h), D3dxStatus::ok);
  EXPECT_NEAR(h.seen_x, 6.0, 1e-12);  // the pose at the end of the advance
  EXPECT_EQ(h.nested, D3dxStatus::invalid_call);
  EXPECT_EQ(rig->time_s(), 6.0);
  ASSERT_EQ(rig->advance_time(1.0), D3dxStatus::ok);  // the handler's speed change took effect
  EXPECT_DOUBLE_EQ(rig.position(0), 8.0);
}

}  // namespace
}  // namespace xanim::anim
