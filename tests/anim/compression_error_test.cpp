// SPDX-License-Identifier: MIT
// The error measure of compressed sets (anim/compression_error.h) against analytic answers: the
// compressor trusts it to say where the bound holds, so it is tested on its own first.
#include "anim/compression_error.h"

#include "anim_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace xanim::anim {
namespace {

using testing::axis_angle;
using testing::fails_with_invalid_call;

// 1 tick per second. Keys of animation "bone" at 0, 4 and 12 ticks:
//   T: 0 ──── 4 ──────── 12
std::shared_ptr<KeyframedAnimationSet> three_key_set(const Vec3& offset = Vec3(0.0),
                                                     double angle = 0.0) {
  auto set = KeyframedAnimationSet::create("clip", 1.0, Playback::loop, 4);
  EXPECT_TRUE(set);
  const VectorKey t[3] = {
      {0.0, Vec3(0.0) + offset}, {4.0, Vec3(1, 0, 0) + offset}, {12.0, Vec3(1, 2, 0) + offset}};
  // Stored convention: the conjugate of the rotation GetSRT returns.
  const QuaternionKey r[1] = {{0.0, glm::conjugate(axis_angle(Vec3(0, 0, 1), angle))}};
  EXPECT_EQ((*set)->register_animation_srt_keys("bone", {}, r, t), D3dxStatus::ok);
  return *set;
}

// root "bone" with one child "tip" one unit along x.
FrameHierarchy bone_and_tip() {
  FrameHierarchyBuilder b;
  const std::size_t root = b.add_frame(kNoFrame, "bone", Mat4(1.0));
  b.add_frame(root, "tip", glm::translate(Mat4(1.0), Vec3(1, 0, 0)));
  auto h = b.build();
  EXPECT_TRUE(h);
  return std::move(*h);
}

TEST(CompressionError, RefusesAShellDistanceThatIsNotPositiveOrSubdivisionsBelowOne) {
  auto set = three_key_set();
  ErrorMeasureOptions o;
  o.shell_distance = 0.0;
  EXPECT_TRUE(fails_with_invalid_call(measure_error(*set, *set, o)));
  o.shell_distance = std::nan("");
  EXPECT_TRUE(fails_with_invalid_call(measure_error(*set, *set, o)));
  o.shell_distance = 1.0;
  o.subdivisions = 0;
  EXPECT_TRUE(fails_with_invalid_call(measure_error(*set, *set, o)));
}

TEST(CompressionError, RefusesACandidateWithoutAnAnimationOfTheOriginal) {
  auto set = three_key_set();
  auto other = KeyframedAnimationSet::create("other", 1.0, Playback::loop, 1);
  ASSERT_TRUE(other);
  auto r = measure_error(*set, **other, ErrorMeasureOptions{});
  ASSERT_TRUE(fails_with_invalid_call(r));
  EXPECT_NE(r.error().message.find("\"bone\""), std::string::npos) << r.error().message;
}

TEST(CompressionError, GridIsEveryKeyTimeAndThreeBetweenEachTwo) {
  // keys 0, 4, 12 → 0 1 2 3 4 6 8 10 12
  auto set = three_key_set();
  EXPECT_EQ(error_grid_s(*set, 4), (std::vector<double>{0, 1, 2, 3, 4, 6, 8, 10, 12}));
  EXPECT_EQ(error_grid_s(*set, 1), (std::vector<double>{0, 4, 12}));
}

TEST(CompressionError, IsZeroForTheSameSet) {
  auto set = three_key_set();
  auto r = measure_error(*set, *set, ErrorMeasureOptions{});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->max, 0.0);
  EXPECT_EQ(r->p99, 0.0);
}

TEST(CompressionError, ATranslationOffsetIsItsLengthAtEveryFrameBelow) {
  auto original = three_key_set();
  auto moved = three_key_set(Vec3(0.3, 0.0, 0.4));  // |offset| = 0.5
  const FrameHierarchy h = bone_and_tip();
  ErrorMeasureOptions o;
  o.shell_distance = 0.1;
  o.hierarchy = &h;
  auto r = measure_error(*original, *moved, o);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->outputs.size(), 2u);
  EXPECT_EQ(r->outputs[0].name, "bone");
  EXPECT_TRUE(r->outputs[0].animated);
  EXPECT_FALSE(r->outputs[1].animated);
  EXPECT_NEAR(r->outputs[0].max, 0.5, 1e-12);
  EXPECT_NEAR(r->outputs[1].max, 0.5, 1e-12);  // the child moves with its parent
  EXPECT_NEAR(r->max, 0.5, 1e-12);
  ASSERT_EQ(r->errors.size(), 2u);
  ASSERT_EQ(r->errors[1].size(), r->times_s.size());
  for (double e : r->errors[1]) EXPECT_NEAR(e, 0.5, 1e-12);
}

TEST(CompressionError, ARotationAtTheRootIsTheChordAtTheFurthestVertex) {
  // Root turned by θ about z: the root's vertices at ±s move by the chord 2 s sin(θ/2); the
  // tip's, at 1 ± s from the root's joint, by at most 2 (1 + s) sin(θ/2).
  const double theta = 0.01;
  const double s = 0.1;
  auto original = three_key_set();
  auto turned = three_key_set(Vec3(0.0), theta);
  const FrameHierarchy h = bone_and_tip();
  ErrorMeasureOptions o;
  o.shell_distance = s;
  o.hierarchy = &h;
  auto r = measure_error(*original, *turned, o);
  ASSERT_TRUE(r);
  const double chord = 2.0 * std::sin(theta / 2.0);
  EXPECT_NEAR(r->outputs[0].max, chord * s, 1e-12);
  EXPECT_NEAR(r->outputs[1].max, chord * (1.0 + s), 1e-12);
  EXPECT_EQ(r->max_output, 1u);
  // Without the hierarchy only the animation's local transform counts.
  o.hierarchy = nullptr;
  auto local = measure_error(*original, *turned, o);
  ASSERT_TRUE(local);
  ASSERT_EQ(local->outputs.size(), 1u);
  EXPECT_NEAR(local->max, chord * s, 1e-12);
}

TEST(CompressionError, MaxTimeAndPercentileFollowTheSeries) {
  // Original T: 0 → (1,0,0) at 4 → (1,2,0) at 12. Candidate: the same but its last key is
  // (1,2,1): the error grows linearly from 0 at 4 to 1 at 12.
  auto original = three_key_set();
  auto candidate = KeyframedAnimationSet::create("clip", 1.0, Playback::loop, 1);
  ASSERT_TRUE(candidate);
  const VectorKey t[3] = {{0.0, Vec3(0.0)}, {4.0, Vec3(1, 0, 0)}, {12.0, Vec3(1, 2, 1)}};
  ASSERT_EQ((*candidate)->register_animation_srt_keys("bone", {}, {}, t), D3dxStatus::ok);
  ErrorMeasureOptions o;
  o.shell_distance = 0.01;
  auto r = measure_error(*original, **candidate, o);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->max, 1.0, 1e-12);
  EXPECT_EQ(r->max_time_s, 12.0);
  // Grid errors: 0 0 0 0 0 .25 .5 .75 1 — the 99th percentile by nearest rank is the largest.
  EXPECT_NEAR(r->p99, 1.0, 1e-12);
  EXPECT_NEAR(r->errors[0][6], 0.5, 1e-12);
}

TEST(CompressionError, ModelSizeIsTheLargestBindPoseExtent) {
  auto set = three_key_set();
  const FrameHierarchy h = bone_and_tip();
  EXPECT_DOUBLE_EQ(model_size(*set, &h), 1.0);
  // Without a hierarchy: the box around the origin and every translation key (1, 2, 0).
  EXPECT_DOUBLE_EQ(model_size(*set, nullptr), 2.0);
  EXPECT_DOUBLE_EQ(default_precision(180.0), 0.01);
  EXPECT_DOUBLE_EQ(default_shell_distance(180.0), 3.0);
}

}  // namespace
}  // namespace xanim::anim
