// SPDX-License-Identifier: MIT
#include "anim/keyframed_set.h"

#include "tests/anim/anim_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace xanim::anim {
namespace {

using testing::axis_angle;
using testing::fails_with_invalid_call;
using testing::rotation_near;
using testing::vec_near;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::shared_ptr<KeyframedAnimationSet> make_set(double tps = 1.0, Playback pb = Playback::loop,
                                                std::size_t capacity = 4,
                                                std::vector<CallbackKey> callbacks = {}) {
  auto set = KeyframedAnimationSet::create("set", tps, pb, capacity, callbacks);
  EXPECT_TRUE(set.has_value());
  return *set;
}

// --- Invalid input first ----------------------------------------------------------------------

TEST(KeyframedSetCreate, RejectsBadArguments) {
  EXPECT_TRUE(fails_with_invalid_call(KeyframedAnimationSet::create("a", 0.0, Playback::loop, 1)));
  EXPECT_TRUE(
      fails_with_invalid_call(KeyframedAnimationSet::create("a", -30.0, Playback::loop, 1)));
  EXPECT_TRUE(fails_with_invalid_call(KeyframedAnimationSet::create("a", kNaN, Playback::loop, 1)));
  EXPECT_TRUE(fails_with_invalid_call(KeyframedAnimationSet::create("a", kInf, Playback::loop, 1)));
  // d3dx-behaviour.md §1.3: NumAnimations == 0 is D3DERR_INVALIDCALL.
  EXPECT_TRUE(fails_with_invalid_call(KeyframedAnimationSet::create("a", 30.0, Playback::loop, 0)));
  EXPECT_TRUE(fails_with_invalid_call(
      KeyframedAnimationSet::create("a", 30.0, static_cast<Playback>(7), 1)));
  const CallbackKey nan_key{kNaN, nullptr};
  EXPECT_TRUE(fails_with_invalid_call(
      KeyframedAnimationSet::create("a", 30.0, Playback::loop, 1, {&nan_key, 1})));
  const CallbackKey negative_key{-1.0, nullptr};
  EXPECT_TRUE(fails_with_invalid_call(
      KeyframedAnimationSet::create("a", 30.0, Playback::loop, 1, {&negative_key, 1})));
}

TEST(KeyframedSetCreate, CapacityIsNotCount) {
  auto set = KeyframedAnimationSet::create("wine_bottle", 5.0, Playback::loop, 10);
  ASSERT_TRUE(set);
  EXPECT_EQ((*set)->name(), "wine_bottle");
  EXPECT_EQ((*set)->playback(), Playback::loop);
  EXPECT_EQ((*set)->ticks_per_second(), 5.0);
  EXPECT_EQ((*set)->max_animations(), 10u);
  EXPECT_EQ((*set)->animation_count(), 0u);
  EXPECT_EQ((*set)->period_s(), 0.0);  // SEMANTICS 1.2: no keys, P = 0
}

TEST(KeyframedSetRegisterAnimationSrtKeys, RejectsBadInput) {
  auto set = make_set(1.0, Playback::loop, 2);
  const VectorKey good{1.0, Vec3(1.0)};
  const VectorKey nan_time{kNaN, Vec3(1.0)};
  const VectorKey negative_time{-1.0, Vec3(1.0)};
  const VectorKey nan_value{1.0, Vec3(kNaN, 0, 0)};
  const QuaternionKey inf_rotation{1.0, Quat(kInf, 0, 0, 0)};
  EXPECT_EQ(set->register_animation_srt_keys("a", {&nan_time, 1}, {}, {}),
            D3dxStatus::invalid_call);
  EXPECT_EQ(set->register_animation_srt_keys("a", {}, {}, {&negative_time, 1}),
            D3dxStatus::invalid_call);
  EXPECT_EQ(set->register_animation_srt_keys("a", {&nan_value, 1}, {}, {}),
            D3dxStatus::invalid_call);
  EXPECT_EQ(set->register_animation_srt_keys("a", {}, {&inf_rotation, 1}, {}),
            D3dxStatus::invalid_call);
  EXPECT_EQ(set->animation_count(), 0u);

  std::size_t index = 99;
  EXPECT_EQ(set->register_animation_srt_keys("a", {&good, 1}, {}, {}, &index), D3dxStatus::ok);
  EXPECT_EQ(index, 0u);
  EXPECT_EQ(set->register_animation_srt_keys("a", {}, {}, {}),
            D3dxStatus::invalid_call);  // name taken
  EXPECT_EQ(set->register_animation_srt_keys("b", {}, {}, {}, &index), D3dxStatus::ok);
  EXPECT_EQ(index, 1u);
  EXPECT_EQ(set->register_animation_srt_keys("c", {}, {}, {}), D3dxStatus::invalid_call);  // full
  EXPECT_EQ(set->animation_count(), 2u);
}

TEST(KeyframedSetKeyAccess, RejectsBadIndices) {
  auto set = make_set();
  const VectorKey k[2] = {{0.0, Vec3(1.0)}, {10.0, Vec3(2.0)}};
  ASSERT_EQ(set->register_animation_srt_keys("a", k, {}, k), D3dxStatus::ok);

  EXPECT_EQ(set->scale_key_count(1), 0u);
  EXPECT_EQ(set->rotation_key_count(1), 0u);
  EXPECT_EQ(set->translation_key_count(1), 0u);
  VectorKey vk;
  QuaternionKey qk;
  EXPECT_EQ(set->get_scale_key(1, 0, &vk), D3dxStatus::invalid_call);
  EXPECT_EQ(set->get_scale_key(0, 2, &vk), D3dxStatus::invalid_call);
  EXPECT_EQ(set->get_scale_key(0, 0, nullptr), D3dxStatus::invalid_call);
  EXPECT_EQ(set->get_rotation_key(0, 0, &qk), D3dxStatus::invalid_call);  // no rotation keys
  EXPECT_EQ(set->get_translation_key(0, 5, &vk), D3dxStatus::invalid_call);
  std::vector<VectorKey> small(1);
  EXPECT_EQ(set->get_scale_keys(0, small), D3dxStatus::invalid_call);
  EXPECT_EQ(set->get_translation_keys(3, small), D3dxStatus::invalid_call);
  EXPECT_EQ(set->set_scale_key(0, 2, vk), D3dxStatus::invalid_call);
  EXPECT_EQ(set->set_rotation_key(0, 0, qk), D3dxStatus::invalid_call);
  EXPECT_EQ(set->unregister_scale_key(0, 2), D3dxStatus::invalid_call);
  EXPECT_EQ(set->unregister_rotation_key(0, 0), D3dxStatus::invalid_call);
  EXPECT_EQ(set->unregister_translation_key(1, 0), D3dxStatus::invalid_call);
  EXPECT_EQ(set->unregister_animation(1), D3dxStatus::invalid_call);
  std::string_view name;
  EXPECT_EQ(set->animation_name(1, &name), D3dxStatus::invalid_call);
  EXPECT_EQ(set->animation_name(0, nullptr), D3dxStatus::invalid_call);
  std::size_t index = 0;
  EXPECT_EQ(set->animation_index("nope", &index), D3dxStatus::not_found);
  Srt srt;
  EXPECT_EQ(set->sample_srt(0.0, 1, &srt), D3dxStatus::invalid_call);
  EXPECT_EQ(set->sample_srt(0.0, 0, nullptr), D3dxStatus::invalid_call);
  CallbackKey ck;
  EXPECT_EQ(set->get_callback_key(0, &ck), D3dxStatus::invalid_call);
  EXPECT_EQ(set->set_callback_key(0, ck), D3dxStatus::invalid_call);
}

// Set*Key changes values; a new time must stay between its neighbours (SEMANTICS 1.1).
TEST(KeyframedSetKeyAccess, SetKeyKeepsTheListSorted) {
  auto set = make_set();
  //  scale:  0 ---- 10 ---- 20   (ticks)
  const VectorKey k[3] = {{0.0, Vec3(1.0)}, {10.0, Vec3(2.0)}, {20.0, Vec3(3.0)}};
  ASSERT_EQ(set->register_animation_srt_keys("a", k, {}, {}), D3dxStatus::ok);
  EXPECT_EQ(set->set_scale_key(0, 1, {25.0, Vec3(9.0)}), D3dxStatus::invalid_call);
  EXPECT_EQ(set->set_scale_key(0, 1, {-1.0, Vec3(9.0)}), D3dxStatus::invalid_call);
  EXPECT_EQ(set->set_scale_key(0, 1, {5.0, Vec3(kNaN)}), D3dxStatus::invalid_call);
  EXPECT_EQ(set->set_scale_key(0, 1, {20.0, Vec3(9.0)}), D3dxStatus::ok);  // equal times are fine
  VectorKey got;
  ASSERT_EQ(set->get_scale_key(0, 1, &got), D3dxStatus::ok);
  EXPECT_EQ(got.time_ticks, 20.0);
  EXPECT_EQ(got.value, Vec3(9.0));
  // Keys are copies: changing `got` changes nothing.
  got.value = Vec3(100.0);
  ASSERT_EQ(set->get_scale_key(0, 1, &got), D3dxStatus::ok);
  EXPECT_EQ(got.value, Vec3(9.0));
}

TEST(KeyframedSetKeyAccess, UnregisterShiftsLaterKeysAndAnimations) {
  auto set = make_set();
  const VectorKey k[3] = {{0.0, Vec3(1.0)}, {10.0, Vec3(2.0)}, {20.0, Vec3(3.0)}};
  ASSERT_EQ(set->register_animation_srt_keys("a", {}, {}, k), D3dxStatus::ok);
  ASSERT_EQ(set->register_animation_srt_keys("b", k, {}, {}), D3dxStatus::ok);
  EXPECT_EQ(set->period_s(), 20.0);
  ASSERT_EQ(set->unregister_translation_key(0, 0), D3dxStatus::ok);
  EXPECT_EQ(set->translation_key_count(0), 2u);
  EXPECT_EQ(set->translation_keys(0)[0].time_ticks, 10.0);

  const std::uint64_t revision = set->layout_revision();
  ASSERT_EQ(set->unregister_animation(0), D3dxStatus::ok);
  EXPECT_NE(set->layout_revision(), revision);
  EXPECT_EQ(set->animation_count(), 1u);
  std::size_t index = 9;
  EXPECT_EQ(set->animation_index("b", &index), D3dxStatus::ok);
  EXPECT_EQ(index, 0u);
  // The period follows the keys that are left.
  ASSERT_EQ(set->unregister_scale_key(0, 2), D3dxStatus::ok);
  EXPECT_EQ(set->period_s(), 10.0);
}

TEST(KeyframedSetKeyAccess, GetAllKeysCopiesAndLeavesExtraEntries) {
  auto set = make_set();
  const QuaternionKey r[2] = {{0.0, Quat(1, 0, 0, 0)}, {5.0, Quat(0, 1, 0, 0)}};
  ASSERT_EQ(set->register_animation_srt_keys("a", {}, r, {}), D3dxStatus::ok);
  std::vector<QuaternionKey> out(3, QuaternionKey{-7.0, Quat(0, 0, 0, 0)});
  ASSERT_EQ(set->get_rotation_keys(0, out), D3dxStatus::ok);
  EXPECT_EQ(out[0].time_ticks, 0.0);
  EXPECT_EQ(out[1].time_ticks, 5.0);
  EXPECT_EQ(out[2].time_ticks, -7.0);  // untouched
}

// SEMANTICS 1.1: out-of-order keys are sorted, stably.
TEST(KeyframedSetRegisterAnimationSrtKeys, SortsKeysStably) {
  auto set = make_set();
  const VectorKey k[4] = {
      {30.0, Vec3(3.0)}, {10.0, Vec3(1.0)}, {20.0, Vec3(2.0)}, {10.0, Vec3(1.5)}};
  ASSERT_EQ(set->register_animation_srt_keys("a", {}, {}, k), D3dxStatus::ok);
  const auto keys = set->translation_keys(0);
  ASSERT_EQ(keys.size(), 4u);
  EXPECT_EQ(keys[0].value, Vec3(1.0));
  EXPECT_EQ(keys[1].value, Vec3(1.5));
  EXPECT_EQ(keys[2].value, Vec3(2.0));
  EXPECT_EQ(keys[3].value, Vec3(3.0));
}

// --- SEMANTICS 1.2: the period ---------------------------------------------------------------

// chapter 10.6.1: scale, rotation and translation keys at 50, 150 and 20 ticks → 150 / tps.
TEST(KeyframedSetPeriod, IsTheLatestKeyOfAnyChannel) {
  auto set = make_set(30.0);
  const VectorKey s{50.0, Vec3(1.0)};
  const QuaternionKey r{150.0, Quat(1, 0, 0, 0)};
  const VectorKey t{20.0, Vec3(0.0)};
  ASSERT_EQ(set->register_animation_srt_keys("a", {&s, 1}, {&r, 1}, {&t, 1}), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(set->period_s(), 150.0 / 30.0);
}

// SEMANTICS 2.1: callback keys count towards the period (the chapter's 20 s set with a callback
// at 25 s has a period of 25 s).
TEST(KeyframedSetPeriod, CountsCallbackKeys) {
  const CallbackKey cb{25.0, nullptr};
  auto set = make_set(1.0, Playback::loop, 1, {cb});
  const VectorKey t[2] = {{0.0, Vec3(0.0)}, {20.0, Vec3(1.0)}};
  ASSERT_EQ(set->register_animation_srt_keys("a", {}, {}, t), D3dxStatus::ok);
  EXPECT_EQ(set->period_s(), 25.0);
  ASSERT_EQ(set->set_callback_key(0, {5.0, nullptr}), D3dxStatus::ok);
  EXPECT_EQ(set->period_s(), 20.0);
}

// --- SEMANTICS 1.3: periodic positions -------------------------------------------------------

TEST(KeyframedSetPeriodicPosition, ZeroPeriodIsAlwaysZero) {
  for (Playback pb : {Playback::loop, Playback::once, Playback::pingpong}) {
    auto set = make_set(1.0, pb);
    EXPECT_EQ(set->periodic_position_s(0.0), 0.0);
    EXPECT_EQ(set->periodic_position_s(12.5), 0.0);
    EXPECT_EQ(set->periodic_position_s(-3.0), 0.0);
  }
}

// P = 1:   x:   -1.25 -1  -0.25  0  0.25  1   1.25  1.75  2   2.25
//  LOOP        0.75   0   0.75   0  0.25  0   0.25  0.75  0   0.25
//  ONCE        0      0   0      0  0.25  1   1     1     1   1
//  PINGPONG    0.75   1   0.25   0  0.25  1   0.75  0.25  0   0.25
TEST(KeyframedSetPeriodicPosition, FollowsTheFormulas) {
  const double xs[] = {-1.25, -1.0, -0.25, 0.0, 0.25, 1.0, 1.25, 1.75, 2.0, 2.25};
  const double loop[] = {0.75, 0.0, 0.75, 0.0, 0.25, 0.0, 0.25, 0.75, 0.0, 0.25};
  const double once[] = {0.0, 0.0, 0.0, 0.0, 0.25, 1.0, 1.0, 1.0, 1.0, 1.0};
  const double ping[] = {0.75, 1.0, 0.25, 0.0, 0.25, 1.0, 0.75, 0.25, 0.0, 0.25};
  for (std::size_t i = 0; i < std::size(xs); ++i) {
    EXPECT_DOUBLE_EQ(periodic_position(Playback::loop, 1.0, xs[i]), loop[i]) << xs[i];
    EXPECT_DOUBLE_EQ(periodic_position(Playback::once, 1.0, xs[i]), once[i]) << xs[i];
    EXPECT_DOUBLE_EQ(periodic_position(Playback::pingpong, 1.0, xs[i]), ping[i]) << xs[i];
  }
}

TEST(KeyframedSetPeriodicPosition, LoopStaysBelowThePeriod) {
  // x just below a multiple of P must not round up to P (which would show the first key).
  const double p = 0.1;
  for (int n = 1; n < 2000; ++n) {
    const double x = std::nextafter(n * p, 0.0);
    const double pp = periodic_position(Playback::loop, p, x);
    EXPECT_GE(pp, 0.0);
    EXPECT_LT(pp, p);
  }
}

TEST(KeyframedSetResetPosition, WrapsKeepingPeriodicPositionAndDirection) {
  // SEMANTICS 4.6: LOOP x mod P, PINGPONG x mod 2P, ONCE min(x, P).
  EXPECT_DOUBLE_EQ(reset_position(Playback::loop, 10.0, 35.0), 5.0);
  EXPECT_DOUBLE_EQ(reset_position(Playback::pingpong, 10.0, 35.0), 15.0);
  EXPECT_DOUBLE_EQ(reset_position(Playback::once, 10.0, 35.0), 10.0);
  EXPECT_DOUBLE_EQ(reset_position(Playback::once, 10.0, 4.0), 4.0);
  for (double x : {0.5, 7.0, 13.0, 26.0, 35.5}) {
    for (Playback pb : {Playback::loop, Playback::once, Playback::pingpong}) {
      const double wrapped = reset_position(pb, 10.0, x);
      EXPECT_DOUBLE_EQ(periodic_position(pb, 10.0, wrapped), periodic_position(pb, 10.0, x));
      // The same direction: a little later, both still agree.
      EXPECT_NEAR(periodic_position(pb, 10.0, wrapped + 0.25),
                  periodic_position(pb, 10.0, x + 0.25), 1e-12);
    }
  }
}

// --- SEMANTICS 1.4: sampling -----------------------------------------------------------------

TEST(KeyframedSetSampleSrt, EmptyChannelsAreIdentity) {
  auto set = make_set();
  ASSERT_EQ(set->register_animation_srt_keys("a", {}, {}, {}), D3dxStatus::ok);
  Srt srt;
  srt.scale = Vec3(7.0);
  ASSERT_EQ(set->sample_srt(3.0, 0, &srt), D3dxStatus::ok);
  EXPECT_EQ(srt.scale, Vec3(1.0));
  EXPECT_EQ(srt.rotation, Quat(1, 0, 0, 0));
  EXPECT_EQ(srt.translation, Vec3(0.0));
}

//  translation:  (1,0,0)@2 ------- (3,0,0)@6     ticks, tps = 2
//  sample at p (s):  0.5 → clamp first; 2 → 2 + (4−2)/4·… ; 10 → clamp last
TEST(KeyframedSetSampleSrt, ClampsOutsideAndLerpsInside) {
  auto set = make_set(2.0);
  const VectorKey t[2] = {{2.0, Vec3(1, 0, 0)}, {6.0, Vec3(3, 0, 0)}};
  ASSERT_EQ(set->register_animation_srt_keys("a", {}, {}, t), D3dxStatus::ok);
  Srt srt;
  ASSERT_EQ(set->sample_srt(0.5, 0, &srt), D3dxStatus::ok);  // tick 1
  EXPECT_EQ(srt.translation, Vec3(1, 0, 0));
  ASSERT_EQ(set->sample_srt(2.0, 0, &srt), D3dxStatus::ok);  // tick 4: halfway
  EXPECT_TRUE(vec_near(srt.translation, Vec3(2, 0, 0), 1e-15));
  ASSERT_EQ(set->sample_srt(10.0, 0, &srt), D3dxStatus::ok);
  EXPECT_EQ(srt.translation, Vec3(3, 0, 0));
}

//  scale:  1@0 ---- 2@10 | 5@10 ---- 6@20     two keys at tick 10: a step
TEST(KeyframedSetSampleSrt, EqualTimesStepToTheLaterKey) {
  auto set = make_set();
  const VectorKey s[4] = {
      {0.0, Vec3(1.0)}, {10.0, Vec3(2.0)}, {10.0, Vec3(5.0)}, {20.0, Vec3(6.0)}};
  ASSERT_EQ(set->register_animation_srt_keys("a", s, {}, {}), D3dxStatus::ok);
  Srt srt;
  ASSERT_EQ(set->sample_srt(std::nextafter(10.0, 0.0), 0, &srt), D3dxStatus::ok);
  EXPECT_NEAR(srt.scale.x, 2.0, 1e-12);
  ASSERT_EQ(set->sample_srt(10.0, 0, &srt), D3dxStatus::ok);
  EXPECT_EQ(srt.scale.x, 5.0);
  ASSERT_EQ(set->sample_srt(15.0, 0, &srt), D3dxStatus::ok);
  EXPECT_DOUBLE_EQ(srt.scale.x, 5.5);
}

// SEMANTICS 1.5: sample_srt returns the conjugate of the interpolated stored quaternion.
TEST(KeyframedSetSampleSrt, RotationIsTheConjugateOfTheStoredKey) {
  auto set = make_set();
  const Quat stored = axis_angle(Vec3(0, 1, 0), 0.5);
  const QuaternionKey r{0.0, stored};
  ASSERT_EQ(set->register_animation_srt_keys("a", {}, {&r, 1}, {}), D3dxStatus::ok);
  Srt srt;
  ASSERT_EQ(set->sample_srt(0.0, 0, &srt), D3dxStatus::ok);
  EXPECT_TRUE(rotation_near(srt.rotation, glm::conjugate(stored), 1e-15));
  // And the stored key reads back unchanged.
  QuaternionKey back;
  ASSERT_EQ(set->get_rotation_key(0, 0, &back), D3dxStatus::ok);
  EXPECT_EQ(back.value, stored);
}

//  rotation (stored):  identity@0 -------- conj(90° about Y)@4     sample at 1 = a quarter
TEST(KeyframedSetSampleSrt, SlerpsRotations) {
  auto set = make_set();
  const QuaternionKey r[2] = {
      {0.0, Quat(1, 0, 0, 0)},
      {4.0, glm::conjugate(axis_angle(Vec3(0, 1, 0), std::numbers::pi / 2))}};
  ASSERT_EQ(set->register_animation_srt_keys("a", {}, r, {}), D3dxStatus::ok);
  Srt srt;
  ASSERT_EQ(set->sample_srt(1.0, 0, &srt), D3dxStatus::ok);
  EXPECT_TRUE(rotation_near(srt.rotation, axis_angle(Vec3(0, 1, 0), std::numbers::pi / 8), 1e-12));
}

// Binary search answers like the chapter's linear scan on random key lists.
TEST(KeyframedSetSampleSrt, MatchesALinearScan) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> value(-10.0, 10.0);
  auto set = make_set(1.0, Playback::loop, 1);
  std::vector<VectorKey> keys;
  double t = 0.0;
  for (int i = 0; i < 100; ++i) {
    t += (i % 7 == 3) ? 0.0 : std::uniform_real_distribution<double>(0.1, 3.0)(rng);
    keys.push_back({t, Vec3(value(rng), value(rng), value(rng))});
  }
  ASSERT_EQ(set->register_animation_srt_keys("a", {}, {}, keys), D3dxStatus::ok);
  for (int i = 0; i < 2000; ++i) {
    const double p = std::uniform_real_distribution<double>(-1.0, t + 1.0)(rng);
    Vec3 expect;
    if (p <= keys.front().time_ticks) {
      expect = keys.front().value;
    } else if (p >= keys.back().time_ticks) {
      expect = keys.back().value;
    } else {
      std::size_t j = 0;
      while (keys[j + 1].time_ticks <= p) ++j;  // the last key with time ≤ p
      const double s = (p - keys[j].time_ticks) / (keys[j + 1].time_ticks - keys[j].time_ticks);
      expect = keys[j].value + (keys[j + 1].value - keys[j].value) * s;
    }
    Srt srt;
    ASSERT_EQ(set->sample_srt(p, 0, &srt), D3dxStatus::ok);
    EXPECT_TRUE(vec_near(srt.translation, expect, 1e-12)) << "p = " << p;
  }
}

// --- SEMANTICS 2.2: GetCallback ------------------------------------------------------------------

int payload_a = 1, payload_b = 2, payload_c = 3;

// LOOP, P = 10 s, keys at 2 and 7 s:
//   track:  0    2         7   10   12        17   20
//           |----a---------b----|----a---------b----|
TEST(KeyframedSetNextCallback, LoopWrapsAndReturnsTrackPositions) {
  auto set = make_set(1.0, Playback::loop, 1, {{7.0, &payload_b}, {2.0, &payload_a}});
  const VectorKey t{10.0, Vec3(0.0)};
  ASSERT_EQ(set->register_animation_srt_keys("x", {}, {}, {&t, 1}), D3dxStatus::ok);
  double pos = 0.0;
  void* data = nullptr;
  ASSERT_EQ(set->next_callback(0.0, CallbackSearch::none, &pos, &data), D3dxStatus::ok);
  EXPECT_EQ(pos, 2.0);
  EXPECT_EQ(data, &payload_a);
  ASSERT_EQ(set->next_callback(2.0, CallbackSearch::none, &pos, &data), D3dxStatus::ok);
  EXPECT_EQ(pos, 2.0);  // included
  ASSERT_EQ(set->next_callback(2.0, CallbackSearch::excluding_initial_position, &pos, &data),
            D3dxStatus::ok);
  EXPECT_EQ(pos, 7.0);
  EXPECT_EQ(data, &payload_b);
  ASSERT_EQ(set->next_callback(8.0, CallbackSearch::none, &pos, &data), D3dxStatus::ok);
  EXPECT_EQ(pos, 12.0);  // wrapped into the second loop
  // The chapter's example: period 10, position 55, key at 8 → 58.
  ASSERT_EQ(set->set_callback_key(0, {8.0, &payload_b}), D3dxStatus::ok);  // keys 8 and 2
  ASSERT_EQ(set->next_callback(55.0, CallbackSearch::none, &pos, &data), D3dxStatus::ok);
  EXPECT_EQ(pos, 58.0);
  // Backwards.
  ASSERT_EQ(set->next_callback(11.0, CallbackSearch::behind_initial_position, &pos, &data),
            D3dxStatus::ok);
  EXPECT_EQ(pos, 8.0);
  ASSERT_EQ(
      set->next_callback(
          8.0, CallbackSearch::behind_initial_position | CallbackSearch::excluding_initial_position,
          &pos, &data),
      D3dxStatus::ok);
  EXPECT_EQ(pos, 2.0);
  ASSERT_EQ(set->next_callback(-3.0, CallbackSearch::behind_initial_position, &pos, &data),
            D3dxStatus::ok);
  EXPECT_EQ(pos, -8.0);  // negative track positions wrap too
}

// ONCE does not wrap: keys at 10 and 12 s (the chapter's non-looping example).
TEST(KeyframedSetNextCallback, OnceDoesNotWrap) {
  auto set = make_set(1.0, Playback::once, 1, {{10.0, &payload_a}, {12.0, &payload_b}});
  double pos = 0.0;
  ASSERT_EQ(set->next_callback(10.0, CallbackSearch::excluding_initial_position, &pos, nullptr),
            D3dxStatus::ok);
  EXPECT_EQ(pos, 12.0);
  EXPECT_EQ(set->next_callback(12.0, CallbackSearch::excluding_initial_position, &pos, nullptr),
            D3dxStatus::not_found);
  EXPECT_EQ(set->next_callback(13.0, CallbackSearch::none, &pos, nullptr), D3dxStatus::not_found);
  ASSERT_EQ(set->next_callback(30.0, CallbackSearch::behind_initial_position, &pos, nullptr),
            D3dxStatus::ok);
  EXPECT_EQ(pos, 12.0);
}

// PINGPONG, P = 10, keys at 0, 3 and 10:
//   track:  0  3      10      17   20  23      30
//           a  b      c       b    a   b       c      (the ends occur once per reflection)
TEST(KeyframedSetNextCallback, PingPongFollowsTheDirectionOfTravel) {
  auto set = make_set(1.0, Playback::pingpong, 1,
                      {{0.0, &payload_a}, {3.0, &payload_b}, {10.0, &payload_c}});
  std::vector<double> seen;
  std::vector<void*> data;
  double pos = -1e-9;
  void* d = nullptr;
  CallbackSearch flags = CallbackSearch::none;
  for (int i = 0; i < 8; ++i) {
    ASSERT_EQ(set->next_callback(pos, flags, &pos, &d), D3dxStatus::ok);
    seen.push_back(pos);
    data.push_back(d);
    flags = CallbackSearch::excluding_initial_position;
  }
  const std::vector<double> expect_pos = {0, 3, 10, 17, 20, 23, 30, 37};
  const std::vector<void*> expect_data = {&payload_a, &payload_b, &payload_c, &payload_b,
                                          &payload_a, &payload_b, &payload_c, &payload_b};
  EXPECT_EQ(seen, expect_pos);
  EXPECT_EQ(data, expect_data);
}

TEST(KeyframedSetNextCallback, NoKeysIsNotFound) {
  auto set = make_set();
  EXPECT_EQ(set->next_callback(0.0, CallbackSearch::none, nullptr, nullptr), D3dxStatus::not_found);
  EXPECT_EQ(set->next_callback(kNaN, CallbackSearch::none, nullptr, nullptr),
            D3dxStatus::invalid_call);
}

// Two keys at the same tick are two occurrences, told apart by their ordinal.
TEST(KeyframedSetNextCallbackOccurrence, SeparatesKeysAtTheSameTime) {
  auto set = make_set(1.0, Playback::loop, 1, {{4.0, &payload_a}, {4.0, &payload_b}});
  ASSERT_EQ(set->register_animation_srt_keys("x", {}, {}, {}), D3dxStatus::ok);
  CallbackOccurrence first, second, third;
  ASSERT_EQ(
      set->next_callback_occurrence(CallbackCursor::before_all_at(4.0), Direction::forward, &first),
      D3dxStatus::ok);
  ASSERT_EQ(
      set->next_callback_occurrence({first.position_s, first.ordinal}, Direction::forward, &second),
      D3dxStatus::ok);
  EXPECT_EQ(first.position_s, 4.0);
  EXPECT_EQ(second.position_s, 4.0);
  EXPECT_EQ(first.payload, &payload_a);
  EXPECT_EQ(second.payload, &payload_b);
  ASSERT_EQ(set->next_callback_occurrence({second.position_s, second.ordinal}, Direction::forward,
                                          &third),
            D3dxStatus::ok);
  EXPECT_EQ(third.position_s, 8.0);  // P = 4: the next loop
  // And backwards from the second, the first.
  CallbackOccurrence back;
  ASSERT_EQ(set->next_callback_occurrence({second.position_s, second.ordinal}, Direction::backward,
                                          &back),
            D3dxStatus::ok);
  EXPECT_EQ(back.payload, &payload_a);
}

}  // namespace
}  // namespace xanim::anim
