// SPDX-License-Identifier: MIT
// Every worked example of the chapter ("Chapter Ten: Animation"), with the chapter's numbers.
// Where SEMANTICS.md overrides the chapter the test says so. (The mixer's weight and priority
// examples are in controller_test.cpp, the 10 s / 12 s callback example in
// controller_callbacks_test.cpp; they are repeated here in short so this file is the index.)
#include "anim/controller.h"
#include "anim/keyframed_set.h"

#include "tests/anim/anim_test_util.h"

#include <gtest/gtest.h>

namespace xanim::anim {
namespace {

using testing::constant_set;
using testing::Recorder;
using testing::Rig;
using testing::translated;
using testing::translation_set;
using testing::vec_near;

// chapter 10.2, figure 9.6: the ball's keys; at 8 s it is halfway between (40,0,0)@6 and
// (50,20,0)@10.
//   t:  0 ──────── 6 ──── 10 ──────── 20
//       (0,0,0)  (40,0,0) (50,20,0)  (100,0,0)
TEST(ChapterExamples, BallAtEightSeconds) {
  auto set = *KeyframedAnimationSet::create("ball", 1.0, Playback::once, 1);
  const VectorKey t[4] = {{0.0, Vec3(0, 0, 0)},
                          {6.0, Vec3(40, 0, 0)},
                          {10.0, Vec3(50, 20, 0)},
                          {20.0, Vec3(100, 0, 0)}};
  ASSERT_EQ(set->register_animation_srt_keys("Ball_Frame", {}, {}, t), D3dxStatus::ok);
  Srt srt;
  ASSERT_EQ(set->sample_srt(8.0, 0, &srt), D3dxStatus::ok);
  EXPECT_TRUE(vec_near(srt.translation, Vec3(45, 10, 0), 1e-12));
}

// chapter 10.1: a 15 s looping set at 18 s is 3 s in, at 31 s 1 s in.
TEST(ChapterExamples, FifteenSecondLoop) {
  EXPECT_DOUBLE_EQ(periodic_position(Playback::loop, 15.0, 18.0), 3.0);
  EXPECT_DOUBLE_EQ(periodic_position(Playback::loop, 15.0, 31.0), 1.0);
}

// chapter 10.1: 10 s and 30 s looping sets at 35 s are both 5 s in (the chapter's "4 seconds" for
// the second is a typo its own explanation corrects).
TEST(ChapterExamples, TenAndThirtySecondLoopsAtThirtyFive) {
  Rig rig;
  rig.play(0, translation_set("Ten", "box", Vec3(0.0), Vec3(1.0), 10.0));
  rig.play(1, translation_set("Thirty", "box", Vec3(0.0), Vec3(1.0), 30.0));
  ASSERT_EQ(rig.advance(35.0), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(rig->track_animation_set(0)->periodic_position_s(rig.position(0)), 5.0);
  EXPECT_DOUBLE_EQ(rig->track_animation_set(1)->periodic_position_s(rig.position(1)), 5.0);
}

// chapter 10.6.1: track time 155 s on a 50 s set → 5 s looping, 45 s ping-ponging.
TEST(ChapterExamples, OneFiftyFiveOnAFiftySecondSet) {
  EXPECT_DOUBLE_EQ(periodic_position(Playback::loop, 50.0, 155.0), 5.0);
  EXPECT_DOUBLE_EQ(periodic_position(Playback::pingpong, 50.0, 155.0), 45.0);
}

// chapter 10.6.3: a 25 s set at 30 s → 5 (loop), 25 (once, frozen at the end), 20 (ping-pong).
TEST(ChapterExamples, TwentyFiveSecondSetAtThirty) {
  EXPECT_DOUBLE_EQ(periodic_position(Playback::loop, 25.0, 30.0), 5.0);
  EXPECT_DOUBLE_EQ(periodic_position(Playback::once, 25.0, 30.0), 25.0);
  EXPECT_DOUBLE_EQ(periodic_position(Playback::pingpong, 25.0, 30.0), 20.0);
}

// chapter 10.6.1: keys at 50, 150 and 20 ticks → a period of 150 / tps.
TEST(ChapterExamples, PeriodFromTheLatestKey) {
  auto set = *KeyframedAnimationSet::create("s", 4800.0, Playback::loop, 1);
  const VectorKey s{50.0, Vec3(1.0)}, t{20.0, Vec3(0.0)};
  const QuaternionKey r{150.0, Quat(1, 0, 0, 0)};
  ASSERT_EQ(set->register_animation_srt_keys("a", {&s, 1}, {&r, 1}, {&t, 1}), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(set->period_s(), 150.0 / 4800.0);
}

// chapter 10.3.1: a last key at 67200 ticks at the default 4800 ticks/s → 14 s.
TEST(ChapterExamples, DefaultTicksPerSecond) {
  auto set = *KeyframedAnimationSet::create("s", 4800.0, Playback::loop, 1);
  const VectorKey t[2] = {{0.0, Vec3(0.0)}, {67200.0, Vec3(1.0)}};
  ASSERT_EQ(set->register_animation_srt_keys("a", {}, {}, t), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(set->period_s(), 14.0);
}

// chapter 10.6.3: "Anim1", 100 ticks/s, scale keys 5× at 0 and 10× at 2000 ticks → the second at 20
// s.
TEST(ChapterExamples, ManuallyPopulatedScaleKeys) {
  auto set = *KeyframedAnimationSet::create("Anim1", 100.0, Playback::loop, 1);
  const VectorKey s[2] = {{0.0, Vec3(5.0)}, {2000.0, Vec3(10.0)}};
  ASSERT_EQ(set->register_animation_srt_keys("MyFrame", s, {}, {}), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(set->period_s(), 20.0);
  Srt srt;
  ASSERT_EQ(set->sample_srt(10.0, 0, &srt), D3dxStatus::ok);
  EXPECT_TRUE(vec_near(srt.scale, Vec3(7.5), 1e-12));
}

// chapter 10.8.2: speed 0.25 → at 20 s of global time the track is at 5 s.
TEST(ChapterExamples, QuarterSpeed) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 100.0));
  ASSERT_EQ(rig->set_track_speed(0, 0.25), D3dxStatus::ok);
  ASSERT_EQ(rig.advance(20.0), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(rig.position(0), 5.0);
}

// chapter 10.7: a track disabled from 10 s to 20 s has 15 s of track time at 25 s.
TEST(ChapterExamples, DisabledTrackDoesNotAdvance) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 100.0));
  ASSERT_NE(rig->key_track_enable(0, false, 10.0), kNullEvent);
  ASSERT_NE(rig->key_track_enable(0, true, 20.0), kNullEvent);
  for (int i = 0; i < 25; ++i) ASSERT_EQ(rig.advance(1.0), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(rig->time_s(), 25.0);
  EXPECT_DOUBLE_EQ(rig.position(0), 15.0);
}

// chapter 10.7: a non-looping 20 s set, its track position keyed back to 0 at 20 s and at 100 s:
// 10 s into its second play at 30 s, finished by 41 s, replayed from 100 s to 120 s.
TEST(ChapterExamples, NonLoopingSetRestartedBySequencer) {
  Rig rig;
  auto set = translation_set("Once", "box", Vec3(0.0), Vec3(20, 0, 0), 20.0, Playback::once);
  rig.play(0, set);
  ASSERT_NE(rig->key_track_position(0, 0.0, 20.0), kNullEvent);
  ASSERT_NE(rig->key_track_position(0, 0.0, 100.0), kNullEvent);
  auto advance_to = [&](double t) { ASSERT_EQ(rig.advance(t - rig->time_s()), D3dxStatus::ok); };
  advance_to(30.0);
  EXPECT_DOUBLE_EQ(rig.position(0), 10.0);
  EXPECT_DOUBLE_EQ(set->periodic_position_s(rig.position(0)), 10.0);
  EXPECT_NEAR(rig.translation.x, 10.0, 1e-12);
  advance_to(40.0);
  EXPECT_NEAR(rig.translation.x, 20.0, 1e-12);
  advance_to(41.0);
  EXPECT_DOUBLE_EQ(rig.position(0), 21.0);
  EXPECT_DOUBLE_EQ(set->periodic_position_s(rig.position(0)), 20.0);  // finished, frozen
  advance_to(100.0);
  EXPECT_DOUBLE_EQ(rig.position(0), 0.0);
  advance_to(110.0);
  EXPECT_NEAR(rig.translation.x, 10.0, 1e-12);
  advance_to(120.0);
  EXPECT_NEAR(rig.translation.x, 20.0, 1e-12);
  advance_to(125.0);
  EXPECT_NEAR(rig.translation.x, 20.0, 1e-12);
}

// chapter 10.9: the space station and the 20 s ship flight. Ship track events: disable 20, enable
// 30, disable 70, enable 100, disable 160, enable 180; ResetTime when global time reaches 200.
//
//  global:  0    20   30        70       100            160   180   200=0  20
//  ship:    ▶▶▶▶▶ ■■■■ ▶▶▶▶▶▶▶▶▶▶ ■■■■■■■■ ▶▶▶▶▶▶▶▶▶▶▶▶▶▶ ■■■■■ ▶▶▶▶▶ ▶▶▶▶▶ ■
//  track:   0→20  20   20→60     60       60→120         120   120→140 0→20 (140 mod 20 = 0)
struct ShipCheck {
  double global;
  double position;
  bool enabled;
};

void run_space_ship_schedule(double dt) {
  Rig rig;
  rig.play(0, translation_set("Station", "station", Vec3(0.0), Vec3(0.0), 60.0));
  rig.play(1, translation_set("Ship", "box", Vec3(0.0), Vec3(0, 0, 1000), 20.0));
  const double times[] = {20, 30, 70, 100, 160, 180};
  for (int i = 0; i < 6; ++i) {
    ASSERT_NE(rig->key_track_enable(1, i % 2 == 1, times[i]), kNullEvent);
  }
  const ShipCheck checks[] = {
      {10, 10, true},  {20, 20, false},   {25, 20, false},   {30, 20, true},
      {50, 40, true},  {70, 60, false},   {85, 60, false},   {100, 60, true},
      {130, 90, true}, {160, 120, false}, {170, 120, false}, {190, 130, true},
  };
  double elapsed = 0.0;  // total time fed to AdvanceTime
  std::size_t next_check = 0;
  for (int cycle = 0; cycle < 2; ++cycle) {
    next_check = 0;
    const double cycle_start = elapsed;
    while (elapsed - cycle_start < 200.0 - 1e-9) {
      if (rig->time_s() >= 200.0) {
        ASSERT_EQ(rig->reset_time(), D3dxStatus::ok);
      }
      ASSERT_EQ(rig.advance(dt), D3dxStatus::ok);
      elapsed += dt;
      const double g = rig->time_s();
      while (next_check < std::size(checks) && std::abs(g - checks[next_check].global) < 1e-9) {
        const ShipCheck& c = checks[next_check];
        // The second cycle starts from 140 mod 20 = 0, so it repeats the first exactly.
        EXPECT_NEAR(rig.position(1), c.position, 1e-9) << "cycle " << cycle << " at " << c.global;
        EXPECT_EQ(rig.enabled(1), c.enabled) << "cycle " << cycle << " at " << c.global;
        ++next_check;
      }
    }
    EXPECT_EQ(next_check, std::size(checks)) << "cycle " << cycle;
    // At 200 the track has 140 s of play; ResetTime wraps it to 0, the global time to 0.
    EXPECT_NEAR(rig.position(1), 140.0, 1e-9);
    if (cycle == 0) {
      ASSERT_EQ(rig->reset_time(), D3dxStatus::ok);
      EXPECT_EQ(rig->time_s(), 0.0);
      EXPECT_NEAR(rig.position(1), 0.0, 1e-9);
      EXPECT_TRUE(rig.enabled(1));  // re-enabled at 180: "would actually play twice"
    }
  }
}

TEST(ChapterExamples, SpaceShipScheduleOneSecondSteps) {
  run_space_ship_schedule(1.0);
}
TEST(ChapterExamples, SpaceShipScheduleQuarterSecondSteps) {
  run_space_ship_schedule(0.25);
}

// chapter 10.10.2: callback keys at 10 and 12 s crossed by one 13 s step both fire (SEMANTICS 2.3).
TEST(ChapterExamples, CallbacksTenAndTwelveInOneStep) {
  Rig rig;
  int a = 0, b = 0;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 20.0, Playback::once,
                              {{10.0, &a}, {12.0, &b}}));
  Recorder r;
  ASSERT_EQ(rig.advance(13.0, &r), D3dxStatus::ok);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].global_time_s, 10.0);
  EXPECT_EQ(r.events[1].global_time_s, 12.0);
}

// chapter 10.8.5: ResetTime at 35 s on a 10 s looping set → track position 5, global time 0.
TEST(ChapterExamples, ResetTimeAtThirtyFive) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(1.0), 10.0));
  ASSERT_EQ(rig.advance(35.0), D3dxStatus::ok);
  ASSERT_EQ(rig->reset_time(), D3dxStatus::ok);
  EXPECT_EQ(rig->time_s(), 0.0);
  EXPECT_DOUBLE_EQ(rig.position(0), 5.0);
}

// chapter 10.8.2 / chapter 10.8.3: +100 and −100, weights 1 and 1 → 0; 0.4 and 1 → −42.857
// (SEMANTICS 3.3 overrides the chapter's additive −60); priority blend 0.25 / 0.5 / 0.75 → 50 / 0 /
// −50; a single track of weight 0.5 → full strength.
TEST(ChapterExamples, MixerExamples) {
  {
    Rig rig;
    rig.play(0, constant_set("R", "box", translated(100)), 1.0);
    rig.play(1, constant_set("L", "box", translated(-100)), 1.0);
    ASSERT_EQ(rig.advance(0.0), D3dxStatus::ok);
    EXPECT_NEAR(rig.translation.x, 0.0, 1e-12);
    ASSERT_EQ(rig->set_track_weight(0, 0.4), D3dxStatus::ok);
    ASSERT_EQ(rig.advance(0.0), D3dxStatus::ok);
    EXPECT_NEAR(rig.translation.x, -42.857142857, 1e-9);
  }
  {
    Rig rig;
    rig.play(0, constant_set("H", "box", translated(100)), 1.0, Priority::high);
    rig.play(1, constant_set("L", "box", translated(-100)), 1.0, Priority::low);
    for (auto [blend, expect] : {std::pair{0.25, 50.0}, {0.5, 0.0}, {0.75, -50.0}}) {
      ASSERT_EQ(rig->set_priority_blend(blend), D3dxStatus::ok);
      ASSERT_EQ(rig.advance(0.0), D3dxStatus::ok);
      EXPECT_NEAR(rig.translation.x, expect, 1e-12);
    }
  }
  {
    Rig rig;
    rig.play(0, constant_set("A", "box", translated(100)), 0.5);
    ASSERT_EQ(rig.advance(0.0), D3dxStatus::ok);
    EXPECT_NEAR(rig.translation.x, 100.0, 1e-12);
  }
}

}  // namespace
}  // namespace xanim::anim
