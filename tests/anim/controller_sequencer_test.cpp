// SPDX-License-Identifier: MIT
// The sequencer: keyed events, ramps and their exact timing (SEMANTICS 4.3, SEMANTICS 4.4,
// SEMANTICS 4.5, SEMANTICS 4.6).
#include "anim/controller.h"

#include "tests/anim/anim_test_util.h"

#include <gtest/gtest.h>

#include <limits>

namespace xanim::anim {
namespace {

using testing::constant_set;
using testing::Rig;
using testing::translated;
using testing::translation_set;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TrackDesc desc(Rig& rig, std::size_t track) {
  TrackDesc d;
  EXPECT_EQ(rig->get_track_desc(track, &d), D3dxStatus::ok);
  return d;
}

// --- Invalid input first ----------------------------------------------------------------------

TEST(ControllerSequencerKeying, RejectsBadEvents) {
  Rig rig({1, 1, 2, 30});
  EXPECT_EQ(rig->key_track_speed(2, 1.0, 0.0, 1.0, Transition::linear), kNullEvent);
  EXPECT_EQ(rig->key_track_weight(0, kNaN, 0.0, 1.0, Transition::linear), kNullEvent);
  EXPECT_EQ(rig->key_track_weight(0, 1.0, kNaN, 1.0, Transition::linear), kNullEvent);
  EXPECT_EQ(rig->key_track_speed(0, 1.0, 0.0, -1.0, Transition::linear), kNullEvent);
  EXPECT_EQ(rig->key_track_speed(0, 1.0, 0.0, 1.0, static_cast<Transition>(9)), kNullEvent);
  EXPECT_EQ(rig->key_track_position(5, 1.0, 0.0), kNullEvent);
  EXPECT_EQ(rig->key_track_enable(5, true, 0.0), kNullEvent);
  EXPECT_EQ(rig->key_priority_blend(1.5, 0.0, 1.0, Transition::linear), kNullEvent);
  EXPECT_EQ(rig->key_priority_blend(-0.5, 0.0, 1.0, Transition::linear), kNullEvent);
  EXPECT_EQ(rig->event_count(), 0u);
  EXPECT_EQ(rig->unkey_event(kNullEvent), D3dxStatus::not_found);
  EXPECT_EQ(rig->unkey_event(12345), D3dxStatus::not_found);
  EXPECT_EQ(rig->unkey_all_track_events(2), D3dxStatus::invalid_call);
  EXPECT_EQ(rig->validate_event(777), D3dxStatus::not_found);
  EventDesc d;
  EXPECT_EQ(rig->get_event_desc(777, &d), D3dxStatus::not_found);
  EXPECT_EQ(rig->current_track_event(9, EventType::track_speed), kNullEvent);
  EXPECT_EQ(rig->upcoming_track_event(9, kNullEvent), kNullEvent);
}

// The example: a 31st event on a 30-event controller gets a null handle.
TEST(ControllerSequencerKeying, ThirtyFirstEventOnThirtySlotsIsNull) {
  Rig rig({1, 1, 2, 30});
  for (int i = 0; i < 30; ++i) ASSERT_NE(rig->key_track_enable(0, true, 5.0), kNullEvent) << i;
  EXPECT_EQ(rig->key_track_enable(0, true, 5.0), kNullEvent);
  EXPECT_EQ(rig->event_count(), 30u);
}

// SEMANTICS 4.5: handles are never reused, completed events keep their slot until unkeyed.
TEST(ControllerSequencerKeying, HandlesAreNeverReusedAndCompletedEventsKeepTheirSlot) {
  Rig rig({1, 1, 1, 2});
  const EventHandle a = rig->key_track_enable(0, true, 1.0);
  const EventHandle b = rig->key_track_enable(0, false, 2.0);
  ASSERT_NE(a, kNullEvent);
  ASSERT_NE(b, kNullEvent);
  EXPECT_NE(a, b);
  ASSERT_EQ(rig->advance_time(5.0), D3dxStatus::ok);
  EXPECT_EQ(rig->validate_event(a), D3dxStatus::invalid_call);  // completed
  EXPECT_EQ(rig->key_track_enable(0, true, 9.0), kNullEvent);   // still full
  ASSERT_EQ(rig->unkey_event(a), D3dxStatus::ok);
  EXPECT_EQ(rig->validate_event(a), D3dxStatus::not_found);
  const EventHandle c = rig->key_track_enable(0, true, 9.0);
  ASSERT_NE(c, kNullEvent);
  EXPECT_NE(c, a);
  EXPECT_NE(c, b);
}

// --- Instantaneous events -----------------------------------------------------------------------

// SEMANTICS 4.3: an event keyed "now" (start = current global time) takes effect in the next
// advance, at its exact start.
TEST(ControllerSequencerEvents, KeyedNowTakesEffectInTheNextAdvance) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 10.0));
  ASSERT_EQ(rig->advance_time(2.0), D3dxStatus::ok);
  ASSERT_NE(rig->key_track_position(0, 7.0, rig->time_s()), kNullEvent);
  EXPECT_EQ(rig.position(0), 2.0);  // not yet
  ASSERT_EQ(rig->advance_time(1.0), D3dxStatus::ok);
  EXPECT_EQ(rig.position(0), 8.0);  // jumped to 7 at 2 s, then 1 s
}

TEST(ControllerSequencerEvents, EnableAndPositionApplyAtTheirExactTimes) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(100, 0, 0), 100.0));
  ASSERT_NE(rig->key_track_enable(0, false, 2.5), kNullEvent);
  ASSERT_NE(rig->key_track_enable(0, true, 4.0), kNullEvent);
  ASSERT_NE(rig->key_track_position(0, 50.0, 6.25), kNullEvent);
  ASSERT_EQ(rig->advance_time(10.0), D3dxStatus::ok);  // one step across all three
  // 0–2.5 plays, 2.5–4 frozen, 4–6.25 plays (2.5 + 2.25 = 4.75), jump to 50, 6.25–10 plays.
  EXPECT_DOUBLE_EQ(rig.position(0), 50.0 + 3.75);
}

// --- Ramps --------------------------------------------------------------------------------------

//  speed:  1 ──────┐ 2 s  linear ramp to 3 over 2 s   ┌───── 3
//                  └──────────────────────────────────┘ 4 s
//  position(5) = 2·1 + ∫₂⁴ (1 + 2s) dt + 1·3 = 2 + 4 + 3 = 9
TEST(ControllerSequencerRamps, SpeedRampIsIntegratedExactly) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(100, 0, 0), 100.0));
  ASSERT_NE(rig->key_track_speed(0, 3.0, 2.0, 2.0, Transition::linear), kNullEvent);
  ASSERT_EQ(rig->advance_time(3.0), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(rig.position(0), 2.0 + 1.0 + 0.5);  // ∫₂³ (1 + 2s) dt = 1 + 0.5
  EXPECT_DOUBLE_EQ(desc(rig, 0).speed, 2.0);
  ASSERT_EQ(rig->advance_time(2.0), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(rig.position(0), 9.0);
  EXPECT_EQ(desc(rig, 0).speed, 3.0);  // exactly b after the ramp
}

// EASEINEASEOUT: value = a + (b − a)(3s² − 2s³); ∫₀^½ (3s² − 2s³) ds = 1/8 − 1/32 = 3/32.
TEST(ControllerSequencerRamps, EaseInEaseOutSpeedRamp) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(100, 0, 0), 100.0));
  ASSERT_NE(rig->key_track_speed(0, 3.0, 2.0, 2.0, Transition::ease_in_ease_out), kNullEvent);
  ASSERT_EQ(rig->advance_time(3.0), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(rig.position(0), 2.0 + 1.0 + 2.0 * 2.0 * (3.0 / 32.0));
  EXPECT_DOUBLE_EQ(desc(rig, 0).speed, 1.0 + 2.0 * 0.5);
  ASSERT_EQ(rig->advance_time(2.0), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(rig.position(0), 9.0);  // both shapes integrate to the same area
}

TEST(ControllerSequencerRamps, WeightRampValues) {
  Rig rig;
  rig.play(0, constant_set("A", "box", translated(1)));
  ASSERT_NE(rig->key_track_weight(0, 0.0, 1.0, 4.0, Transition::ease_in_ease_out), kNullEvent);
  const double times[] = {1.0, 1.0, 1.0, 1.0};  // advance to 2, 3, 4, 5
  const double s_values[] = {0.25, 0.5, 0.75, 1.0};
  ASSERT_EQ(rig->advance_time(1.0), D3dxStatus::ok);
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(rig->advance_time(times[i]), D3dxStatus::ok);
    const double s = s_values[i];
    EXPECT_NEAR(desc(rig, 0).weight, 1.0 - (3 * s * s - 2 * s * s * s), 1e-15) << s;
  }
  EXPECT_EQ(desc(rig, 0).weight, 0.0);
}

// SEMANTICS 4.3: d = 0 sets b at start.
TEST(ControllerSequencerRamps, ZeroDurationSetsTheValueAtStart) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(100, 0, 0), 100.0));
  ASSERT_NE(rig->key_track_speed(0, 4.0, 1.0, 0.0, Transition::linear), kNullEvent);
  ASSERT_EQ(rig->advance_time(2.0), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(rig.position(0), 1.0 + 4.0);
}

// SEMANTICS 4.3: a ramp's start value is the property's value when the ramp begins, not when it
// was keyed.
TEST(ControllerSequencerRamps, StartValueIsTakenWhenTheRampBegins) {
  Rig rig;
  rig.play(0, constant_set("A", "box", translated(1)));
  ASSERT_NE(rig->key_track_weight(0, 0.0, 5.0, 1.0, Transition::linear), kNullEvent);
  ASSERT_EQ(rig->advance_time(2.0), D3dxStatus::ok);
  ASSERT_EQ(rig->set_track_weight(0, 0.5), D3dxStatus::ok);
  ASSERT_EQ(rig->advance_time(3.5), D3dxStatus::ok);  // to 5.5 s: halfway from 0.5 to 0
  EXPECT_DOUBLE_EQ(desc(rig, 0).weight, 0.25);
}

// SEMANTICS 4.3: a ramp keyed with a start in the past keeps its start and duration and takes
// its start value at the beginning of the advance that processes it.
TEST(ControllerSequencerRamps, RampKeyedInThePastIsPartlyDone) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(100, 0, 0), 100.0));
  ASSERT_EQ(rig->advance_time(10.0), D3dxStatus::ok);
  // speed 1 → 3 over [8, 12], processed at 10 with start value 1: at 10 it is already
  // 1 + 2·0.5 = 2, and over [10, 12] the position grows by ∫ (1 + 2s) with s from ½ to 1.
  ASSERT_NE(rig->key_track_speed(0, 3.0, 8.0, 4.0, Transition::linear), kNullEvent);
  ASSERT_EQ(rig->advance_time(2.0), D3dxStatus::ok);
  const double area = 1.0 * 2.0 + 2.0 * 4.0 * (0.5 * 1.0 - 0.5 * 0.25);
  EXPECT_DOUBLE_EQ(rig.position(0), 10.0 + area);
}

// SEMANTICS 4.4: a later-starting ramp of the same (track, type) takes over from the value it
// finds; ties go to the later keyed.
TEST(ControllerSequencerRamps, LaterRampTakesOver) {
  Rig rig;
  rig.play(0, constant_set("A", "box", translated(1)));
  const EventHandle first = rig->key_track_weight(0, 0.0, 0.0, 10.0, Transition::linear);
  const EventHandle second = rig->key_track_weight(0, 1.0, 5.0, 5.0, Transition::linear);
  ASSERT_EQ(rig->advance_time(4.0), D3dxStatus::ok);
  EXPECT_EQ(rig->current_track_event(0, EventType::track_weight), first);
  ASSERT_EQ(rig->advance_time(3.5), D3dxStatus::ok);  // 7.5: second ramp from 0.5 (at 5) to 1
  EXPECT_EQ(rig->current_track_event(0, EventType::track_weight), second);
  EXPECT_EQ(rig->validate_event(first), D3dxStatus::invalid_call);
  EXPECT_DOUBLE_EQ(desc(rig, 0).weight, 0.5 + 0.5 * 0.5);

  const EventHandle a = rig->key_track_weight(0, 0.2, 20.0, 0.0, Transition::linear);
  const EventHandle b = rig->key_track_weight(0, 0.9, 20.0, 0.0, Transition::linear);
  ASSERT_NE(a, kNullEvent);
  ASSERT_NE(b, kNullEvent);
  ASSERT_EQ(rig->advance_time(20.0), D3dxStatus::ok);
  EXPECT_EQ(desc(rig, 0).weight, 0.9);
}

// GetCurrentTrackEvent: start ≤ T < start + d, of that type; position/enable are never current.
TEST(ControllerSequencerRamps, CurrentEventIsTheRunningRamp) {
  Rig rig;
  rig.play(0, constant_set("A", "box", translated(1)));
  const EventHandle speed = rig->key_track_speed(0, 2.0, 1.0, 2.0, Transition::linear);
  ASSERT_NE(rig->key_track_enable(0, true, 1.0), kNullEvent);
  EXPECT_EQ(rig->current_track_event(0, EventType::track_speed), kNullEvent);
  ASSERT_EQ(rig->advance_time(1.0), D3dxStatus::ok);  // T = 1 = start: running
  EXPECT_EQ(rig->current_track_event(0, EventType::track_speed), speed);
  EXPECT_EQ(rig->current_track_event(0, EventType::track_weight), kNullEvent);
  EXPECT_EQ(rig->current_track_event(0, EventType::track_enable), kNullEvent);
  EXPECT_EQ(rig->current_track_event(0, EventType::priority_blend), kNullEvent);
  EXPECT_EQ(rig->validate_event(speed), D3dxStatus::ok);
  EventDesc d;
  ASSERT_EQ(rig->get_event_desc(speed, &d), D3dxStatus::ok);
  EXPECT_EQ(d.state, EventState::running);
  EXPECT_EQ(d.type, EventType::track_speed);
  EXPECT_EQ(d.value, 2.0);
  EXPECT_EQ(d.start_s, 1.0);
  EXPECT_EQ(d.duration_s, 2.0);
  ASSERT_EQ(rig->advance_time(2.0), D3dxStatus::ok);  // T = 3 = end: completed
  EXPECT_EQ(rig->current_track_event(0, EventType::track_speed), kNullEvent);
  EXPECT_EQ(rig->validate_event(speed), D3dxStatus::invalid_call);
}

TEST(ControllerSequencerRamps, PriorityBlendRamp) {
  Rig rig;
  rig.play(0, constant_set("H", "box", translated(100)), 1.0, Priority::high);
  rig.play(1, constant_set("L", "box", translated(-100)), 1.0, Priority::low);
  ASSERT_EQ(rig->set_priority_blend(0.0), D3dxStatus::ok);
  const EventHandle h = rig->key_priority_blend(1.0, 0.0, 4.0, Transition::linear);
  ASSERT_NE(h, kNullEvent);
  ASSERT_EQ(rig->advance_time(1.0), D3dxStatus::ok);
  EXPECT_EQ(rig->current_priority_blend(), h);
  EXPECT_DOUBLE_EQ(rig->priority_blend(), 0.25);
  EXPECT_NEAR(rig.translation.x, 50.0, 1e-12);
  ASSERT_EQ(rig->advance_time(3.0), D3dxStatus::ok);
  EXPECT_EQ(rig->priority_blend(), 1.0);
  EXPECT_NEAR(rig.translation.x, -100.0, 1e-12);
  EXPECT_EQ(rig->current_priority_blend(), kNullEvent);
}

// Unkeying a running ramp leaves the property where the ramp had taken it.
TEST(ControllerSequencerRamps, UnkeyingARunningRampFreezesItsValue) {
  Rig rig;
  rig.play(0, constant_set("A", "box", translated(1)));
  const EventHandle h = rig->key_track_weight(0, 0.0, 0.0, 4.0, Transition::linear);
  ASSERT_EQ(rig->advance_time(1.0), D3dxStatus::ok);
  ASSERT_EQ(rig->unkey_event(h), D3dxStatus::ok);
  ASSERT_EQ(rig->advance_time(1.0), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(desc(rig, 0).weight, 0.75);
}

// --- Queries
// --------------------------------------------------------------------------------------

// SEMANTICS 4.5: upcoming events by start time, then keying order.
TEST(ControllerSequencerQueries, UpcomingEventsIterateInScheduleOrder) {
  Rig rig({1, 1, 2, 30});
  const EventHandle e300 = rig->key_track_enable(0, true, 300.0);
  const EventHandle other = rig->key_track_enable(1, false, 200.0);
  const EventHandle e100 = rig->key_track_enable(0, true, 100.0);
  const EventHandle e100b = rig->key_track_speed(0, 2.0, 100.0, 1.0, Transition::linear);
  const EventHandle blend = rig->key_priority_blend(0.2, 50.0, 1.0, Transition::linear);
  EXPECT_EQ(rig->upcoming_track_event(0, kNullEvent), e100);
  EXPECT_EQ(rig->upcoming_track_event(0, e100), e100b);
  EXPECT_EQ(rig->upcoming_track_event(0, e100b), e300);
  EXPECT_EQ(rig->upcoming_track_event(0, e300), kNullEvent);
  EXPECT_EQ(rig->upcoming_track_event(1, kNullEvent), other);
  EXPECT_EQ(rig->upcoming_track_event(1, e100), kNullEvent);  // not this track's
  EXPECT_EQ(rig->upcoming_priority_blend(kNullEvent), blend);
  EXPECT_EQ(rig->upcoming_priority_blend(blend), kNullEvent);
  EXPECT_EQ(rig->upcoming_track_event(0, blend), kNullEvent);

  ASSERT_EQ(rig->advance_time(150.0), D3dxStatus::ok);
  EXPECT_EQ(rig->upcoming_track_event(0, kNullEvent), e300);

  // UnkeyAllTrackEvents removes only that track's events; UnkeyAllPriorityBlends the blends.
  ASSERT_EQ(rig->unkey_all_track_events(0), D3dxStatus::ok);
  EXPECT_EQ(rig->validate_event(e300), D3dxStatus::not_found);
  EXPECT_EQ(rig->validate_event(other), D3dxStatus::ok);
  EXPECT_NE(rig->validate_event(blend), D3dxStatus::not_found);
  ASSERT_EQ(rig->unkey_all_priority_blends(), D3dxStatus::ok);
  EXPECT_EQ(rig->validate_event(blend), D3dxStatus::not_found);
  EXPECT_EQ(rig->event_count(), 1u);
  EXPECT_EQ(rig->event_handle(0), other);
  EXPECT_EQ(rig->event_handle(1), kNullEvent);
}

// --- ResetTime (SEMANTICS 4.6)
// ---------------------------------------------------------------------

// The chapter: a 10 s looping set reset at 35 s → track position 5, global time 0.
TEST(ControllerSequencerResetTime, WrapsTracksAndRearmsEvents) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 10.0));
  const EventHandle h = rig->key_track_speed(0, 1.0, 20.0, 0.0, Transition::linear);
  ASSERT_EQ(rig->advance_time(35.0), D3dxStatus::ok);
  EXPECT_EQ(rig->validate_event(h), D3dxStatus::invalid_call);
  ASSERT_EQ(rig->reset_time(), D3dxStatus::ok);
  EXPECT_EQ(rig->time_s(), 0.0);
  EXPECT_DOUBLE_EQ(rig.position(0), 5.0);
  EXPECT_EQ(rig->validate_event(h), D3dxStatus::ok);  // pending again
  EventDesc d;
  ASSERT_EQ(rig->get_event_desc(h, &d), D3dxStatus::ok);
  EXPECT_EQ(d.state, EventState::pending);
  EXPECT_EQ(d.start_s, 20.0);  // same start, in the new timeframe
}

TEST(ControllerSequencerResetTime, PingPongKeepsItsDirection) {
  Rig rig;
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 10.0, Playback::pingpong));
  ASSERT_EQ(rig->advance_time(35.0), D3dxStatus::ok);  // periodic 5, going back
  ASSERT_EQ(rig->reset_time(), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(rig.position(0), 15.0);
  ASSERT_EQ(rig->advance_time(1.0), D3dxStatus::ok);
  EXPECT_NEAR(rig.translation.x, 4.0, 1e-12);  // still moving back
}

}  // namespace
}  // namespace xanim::anim
