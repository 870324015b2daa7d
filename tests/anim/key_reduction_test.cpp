// SPDX-License-Identifier: MIT
// Key reduction (anim/key_reduction.h, issue 28): the keys a world-space bound needs, measured
// as compression_error.h measures a compressed set, so `xanim compress --lossiness L` means what
// a scene's "compress" entry at L means.
#include "anim/key_reduction.h"

#include "anim/compression_error.h"
#include "anim_test_util.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

namespace xanim::anim {
namespace {

using testing::fails_with_invalid_call;

// Root → Arm → Hand, one unit apart along +X (the bind pose); model size H = 2.
FrameHierarchy chain() {
  FrameHierarchyBuilder b;
  const Mat4 one_x = glm::translate(Mat4(1.0), Vec3(1.0, 0.0, 0.0));
  const std::size_t root = b.add_frame(kNoFrame, "Root", Mat4(1.0));
  const std::size_t arm = b.add_frame(root, "Arm", one_x);
  b.add_frame(arm, "Hand", one_x);
  return *b.build();
}

Quat about_z(double radians) {
  return glm::angleAxis(radians, Vec3(0.0, 0.0, 1.0));
}

// 61 keys over 60 ticks (30/s): Root and Arm swing about Z (a sine of 0.4 rad), Hand's
// translation holds its bind offset, and Arm's scale pulses.
//   ticks   0 ......... 15 ......... 30 ......... 45 ......... 60
//   Root    0 ........ +0.4 ........ 0 ........ −0.4 ........ 0     (rad about Z)
//   Arm     0 .... +0.4 ... 0 ... −0.4 ... 0 ... +0.4 ... 0 ... −0.4 ... 0   (twice as fast)
std::shared_ptr<KeyframedAnimationSet> swing(std::span<const CallbackKey> callbacks = {}) {
  auto set = *KeyframedAnimationSet::create("Swing", 30.0, Playback::pingpong, 4, callbacks);
  std::vector<QuaternionKey> root, arm;
  std::vector<VectorKey> hand, pulse;
  for (int k = 0; k <= 60; ++k) {
    const double phase = 2.0 * std::numbers::pi * k / 60.0;
    root.push_back({double(k), about_z(0.4 * std::sin(phase))});
    arm.push_back({double(k), about_z(0.4 * std::sin(2.0 * phase))});
    hand.push_back({double(k), Vec3(1.0, 0.0, 0.0)});
    pulse.push_back({double(k), Vec3(1.0 + 0.05 * std::sin(phase))});
  }
  set->register_animation_srt_keys("Root", {}, root, {});
  set->register_animation_srt_keys("Arm", pulse, arm, {});
  set->register_animation_srt_keys("Hand", {}, {}, hand);
  return set;
}

std::size_t keys(const KeyframedAnimationSet& set) {
  std::size_t n = 0;
  for (std::size_t a = 0; a < set.animation_count(); ++a) {
    n += set.scale_key_count(a) + set.rotation_key_count(a) + set.translation_key_count(a);
  }
  return n;
}

// --- Invalid input first --------------------------------------------------------------------

TEST(KeyReduction, RefusesATargetOutOfRange) {
  const FrameHierarchy h = chain();
  const auto set = swing();
  EXPECT_TRUE(fails_with_invalid_call(reduce_keys(*set, CompressTarget::lossiness(1.5), &h)));
  EXPECT_TRUE(fails_with_invalid_call(reduce_keys(*set, CompressTarget::lossiness(-0.1), &h)));
  EXPECT_TRUE(fails_with_invalid_call(reduce_keys(*set, CompressTarget::error(-1.0), &h)));
  EXPECT_TRUE(
      fails_with_invalid_call(reduce_keys(*set, CompressTarget::error(std::nan(""), 0.0), &h)));
}

// --- The bound --------------------------------------------------------------------------------

TEST(KeyReduction, LossinessZeroKeepsEveryKey) {
  const FrameHierarchy h = chain();
  const auto set = swing();
  auto r = reduce_keys(*set, CompressTarget::lossiness(0.0), &h);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->target.bound, 0.0);
  EXPECT_EQ(r->keys_before, 61u * 4);
  EXPECT_EQ(r->keys_after, r->keys_before);
  EXPECT_EQ(r->bytes_before, 61u * (20 + 20 + 16 + 16));  // R, R, S, T keys of 4 + 20/16 bytes
  EXPECT_EQ(r->bytes_after, r->bytes_before);
  EXPECT_EQ(r->error.max, 0.0);
}

// Keys on a straight line carry nothing the first and last do not: any bound keeps those two.
//   ticks  0   10   20  ...  100
//   x      0    1    2  ...   10   (11 translation keys)          → keys 0 and 100
TEST(KeyReduction, KeysOnALineGoDownToTheEnds) {
  FrameHierarchyBuilder b;
  b.add_frame(kNoFrame, "Box", Mat4(1.0));
  const FrameHierarchy h = *b.build();
  auto set = *KeyframedAnimationSet::create("Line", 10.0, Playback::loop, 1);
  std::vector<VectorKey> line;
  for (int k = 0; k <= 10; ++k) line.push_back({10.0 * k, Vec3(k, 0.0, 0.0)});
  set->register_animation_srt_keys("Box", {}, {}, line);
  auto r = reduce_keys(*set, CompressTarget::error(1e-6), &h);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->set->translation_key_count(0), 2u);
  EXPECT_EQ(r->set->translation_keys(0)[0].time_ticks, 0.0);
  EXPECT_EQ(r->set->translation_keys(0)[1].time_ticks, 100.0);
  EXPECT_EQ(r->set->translation_keys(0)[1].value, Vec3(10.0, 0.0, 0.0));
  EXPECT_LE(r->error.max, 1e-6);
  EXPECT_EQ(r->set->period_s(), set->period_s());
}

// A step (two keys at one time) stays a step, whatever the bound, and so does a key that a
// small bound needs.
//   ticks  0    10    20 20    30    40
//   x      0     1     2  7     8     9     → 0, 20, 20, 40 at a bound of 0.5; 10 and 30 go
TEST(KeyReduction, StepsStay) {
  FrameHierarchyBuilder b;
  b.add_frame(kNoFrame, "Box", Mat4(1.0));
  const FrameHierarchy h = *b.build();
  auto set = *KeyframedAnimationSet::create("Step", 10.0, Playback::loop, 1);
  const std::vector<VectorKey> keys{{0, Vec3(0.0)},        {10, Vec3(1.0, 0, 0)},
                                    {20, Vec3(2.0, 0, 0)}, {20, Vec3(7.0, 0, 0)},
                                    {30, Vec3(8.0, 0, 0)}, {40, Vec3(9.0, 0, 0)}};
  set->register_animation_srt_keys("Box", {}, {}, keys);
  auto r = reduce_keys(*set, CompressTarget::error(0.5), &h);
  ASSERT_TRUE(r) << r.error().message;
  std::vector<double> times;
  for (const VectorKey& k : r->set->translation_keys(0)) times.push_back(k.time_ticks);
  EXPECT_EQ(times, (std::vector<double>{0, 20, 20, 40}));
  EXPECT_LE(r->error.max, 0.5);
}

// The bound holds for the world pose, measured independently, at several bounds; more lossiness
// never costs keys over lossless, and the loosest bound drops most of them.
TEST(KeyReduction, TheWorldBoundHoldsAtEveryBound) {
  const FrameHierarchy h = chain();
  const auto set = swing();
  std::size_t previous = keys(*set);
  for (double lossiness : {0.05, 0.25, 0.4, 0.8, 1.0}) {
    SCOPED_TRACE(lossiness);
    auto r = reduce_keys(*set, CompressTarget::lossiness(lossiness), &h);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_DOUBLE_EQ(r->target.bound, lossiness_bound(lossiness, model_size(*set, &h)));
    ErrorMeasureOptions o;
    o.shell_distance = r->target.shell_distance;
    o.hierarchy = &h;
    auto measured = measure_error(*set, *r->set, o);
    ASSERT_TRUE(measured) << measured.error().message;
    EXPECT_LE(measured->max, r->target.bound);
    EXPECT_EQ(measured->max, r->error.max);
    EXPECT_LT(r->keys_after, r->keys_before);
    EXPECT_LE(r->keys_after, previous + previous / 10);  // about monotone (a search, not a proof)
    previous = r->keys_after;
  }
  auto loose = reduce_keys(*set, CompressTarget::lossiness(1.0), &h);
  ASSERT_TRUE(loose);
  EXPECT_LT(loose->keys_after * 3, loose->keys_before) << loose->keys_after;
}

// Without a hierarchy (the SDK passes NULL) each animation's local transform is bounded.
TEST(KeyReduction, WithoutAHierarchyEachLocalTransformIsBounded) {
  const auto set = swing();
  auto r = reduce_keys(*set, CompressTarget::error(0.01, 0.1));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->target.bound, 0.01);
  EXPECT_EQ(r->target.shell_distance, 0.1);
  ErrorMeasureOptions o;
  o.shell_distance = 0.1;
  auto measured = measure_error(*set, *r->set, o);
  ASSERT_TRUE(measured) << measured.error().message;
  EXPECT_LE(measured->max, 0.01);
  EXPECT_LT(r->keys_after, r->keys_before);
}

// An animation that names no frame drives nothing the world measure sees; it is still held to
// the bound locally rather than emptied.
TEST(KeyReduction, AnAnimationOfNoFrameIsBoundedLocally) {
  const FrameHierarchy h = chain();
  auto set = swing();
  std::vector<QuaternionKey> ghost;
  for (int k = 0; k <= 60; ++k) ghost.push_back({double(k), about_z(std::sin(k / 9.0))});
  set->register_animation_srt_keys("Ghost", {}, ghost, {});
  auto r = reduce_keys(*set, CompressTarget::lossiness(0.4), &h);
  ASSERT_TRUE(r) << r.error().message;
  ErrorMeasureOptions local;
  local.shell_distance = r->target.shell_distance;
  auto measured = measure_error(*set, *r->set, local);
  ASSERT_TRUE(measured) << measured.error().message;
  for (const OutputError& o : measured->outputs) {
    if (o.name == "Ghost") {
      EXPECT_LE(o.max, r->target.bound);
    }
  }
  EXPECT_GT(r->set->rotation_key_count(3), 2u);
}

// What the set is besides its keys is the original's.
TEST(KeyReduction, NameRatePlaybackCallbacksAndPeriodCarryOver) {
  const FrameHierarchy h = chain();
  int payload = 0;
  const CallbackKey callbacks[] = {{15.0, &payload}, {45.0, nullptr}};
  const auto set = swing(callbacks);
  auto r = reduce_keys(*set, CompressTarget::lossiness(0.8), &h);
  ASSERT_TRUE(r) << r.error().message;
  const KeyframedAnimationSet& out = *r->set;
  EXPECT_EQ(out.name(), "Swing");
  EXPECT_EQ(out.ticks_per_second(), 30.0);
  EXPECT_EQ(out.playback(), Playback::pingpong);
  EXPECT_EQ(out.period_s(), set->period_s());
  ASSERT_EQ(out.callback_key_count(), 2u);
  CallbackKey first;
  out.get_callback_key(0, &first);
  EXPECT_EQ(first.time_ticks, 15.0);
  EXPECT_EQ(first.payload, &payload);
  ASSERT_EQ(out.animation_count(), 3u);
  std::string_view name;
  out.animation_name(2, &name);
  EXPECT_EQ(name, "Hand");
  // Kept keys are the original's, bit for bit: Hand's constant offset keeps its ends.
  ASSERT_EQ(out.translation_key_count(2), 2u);
  EXPECT_EQ(out.translation_keys(2)[1].value, Vec3(1.0, 0.0, 0.0));
  EXPECT_EQ(out.translation_keys(2)[1].time_ticks, 60.0);
}

}  // namespace
}  // namespace xanim::anim
