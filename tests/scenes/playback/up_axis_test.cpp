// SPDX-License-Identifier: MIT
//
// The up axis (scenes/playback/up_axis.h): names, and the six rotations — each proper (det +1, no
// mirroring in the left-handed world), each taking its axis to world +Y, +Z being the SDK's
// D3DXMatrixRotationX(−90°).
#include "scenes/playback/up_axis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace xanim::scenes::playback {
namespace {

anim::Vec3 apply(const anim::Mat4& m, anim::Vec3 p) {
  return anim::Vec3(m * glm::dvec4(p, 1.0));
}

TEST(UpAxis, ParsesTheSixNamesAndNothingElse) {
  struct Case {
    const char* text;
    UpAxis axis;
  };
  for (const Case& c :
       {Case{"+Y", UpAxis::pos_y}, Case{"-Y", UpAxis::neg_y}, Case{"+Z", UpAxis::pos_z},
        Case{"-z", UpAxis::neg_z}, Case{"+x", UpAxis::pos_x}, Case{"-X", UpAxis::neg_x}}) {
    ASSERT_TRUE(parse_up_axis(c.text).has_value()) << c.text;
    EXPECT_EQ(*parse_up_axis(c.text), c.axis) << c.text;
  }
  for (const char* bad : {"", "Y", "Z", "+W", "++", "+Y ", " +Y", "up", "+YY", "*Z"}) {
    EXPECT_FALSE(parse_up_axis(bad).has_value()) << '"' << bad << '"';
  }
  for (UpAxis a :
       {UpAxis::pos_y, UpAxis::neg_y, UpAxis::pos_z, UpAxis::neg_z, UpAxis::pos_x, UpAxis::neg_x}) {
    EXPECT_EQ(parse_up_axis(up_axis_name(a)), a);
  }
}

TEST(UpAxis, EachRotationIsProperAndTakesItsAxisUp) {
  struct Case {
    UpAxis axis;
    anim::Vec3 model_up;
  };
  for (const Case& c : {Case{UpAxis::pos_y, {0, 1, 0}}, Case{UpAxis::neg_y, {0, -1, 0}},
                        Case{UpAxis::pos_z, {0, 0, 1}}, Case{UpAxis::neg_z, {0, 0, -1}},
                        Case{UpAxis::pos_x, {1, 0, 0}}, Case{UpAxis::neg_x, {-1, 0, 0}}}) {
    const anim::Mat4 m = world_from_model(c.axis);
    EXPECT_EQ(glm::determinant(glm::dmat3(m)), 1.0) << up_axis_name(c.axis);
    // Orthonormal: its transpose is its inverse.
    EXPECT_EQ(glm::transpose(glm::dmat3(m)) * glm::dmat3(m), glm::dmat3(1.0));
    EXPECT_EQ(apply(m, c.model_up), anim::Vec3(0, 1, 0)) << up_axis_name(c.axis);
    EXPECT_EQ(m[3], glm::dvec4(0, 0, 0, 1));  // no translation
  }
  EXPECT_EQ(world_from_model(UpAxis::pos_y), anim::Mat4(1.0));
}

// D3DXMatrixRotationX(θ) in row-vector form: y' = y cos θ − z sin θ, z' = y sin θ + z cos θ; at
// θ = −90°: (x, y, z) → (x, z, −y). So the model's −Y (a 3ds Max model's front) faces world +Z.
TEST(UpAxis, PlusZIsTheSdkTurn) {
  const anim::Mat4 m = world_from_model(UpAxis::pos_z);
  EXPECT_EQ(apply(m, {1, 2, 3}), anim::Vec3(1, 3, -2));
  EXPECT_EQ(apply(m, {0, -1, 0}), anim::Vec3(0, 0, 1));
}

// The lying-model criterion (up_axis.h): one other axis more than 1.5 times the up axis's length,
// not both.
//   extent (x, y, z)    up    →
//   (1, 1, 4)           +Y    +Z, 4x          a Z-up export read as Y-up
//   (163, 266, 506)     +Y    +Z, 1.9x        tiny_4anim.x (Z-up) read as Y-up
//   (163, 506, 266)     +Y    none            tiny.x (Y-up)
//   (1, 1, 1.5)         +Y    none            exactly 1.5 times: not more
//   (1, 4, 1)           +Z    +Y, 4x          a Y-up model read as Z-up
//   (1, 4, 1)           -Y    none            the sign does not matter, the length does
//   (4, 1, 3)           +Y    none            flat: an aircraft, a floor (both others long)
//   (2, 0, 2)           +Y    none            flat, and thin
//   (2, 0, 0)           +Y    +X, inf         a line along X
//   (0, 0, 0)           +Y    none            a point
TEST(UpAxis, LyingAxisIsTheOneAxisOverOneAndAHalfTimesTheUpAxis) {
  auto lying = lying_axis({1, 1, 4}, UpAxis::pos_y);
  ASSERT_TRUE(lying);
  EXPECT_EQ(lying->suggested, UpAxis::pos_z);
  EXPECT_EQ(lying->ratio, 4.0);
  lying = lying_axis({163, 266, 506}, UpAxis::pos_y);
  ASSERT_TRUE(lying);
  EXPECT_EQ(lying->suggested, UpAxis::pos_z);
  EXPECT_NEAR(lying->ratio, 1.9, 0.01);
  EXPECT_FALSE(lying_axis({163, 506, 266}, UpAxis::pos_y));
  EXPECT_FALSE(lying_axis({1, 1, 1.5}, UpAxis::pos_y));
  lying = lying_axis({1, 4, 1}, UpAxis::pos_z);
  ASSERT_TRUE(lying);
  EXPECT_EQ(lying->suggested, UpAxis::pos_y);
  EXPECT_FALSE(lying_axis({1, 4, 1}, UpAxis::neg_y));
  EXPECT_FALSE(lying_axis({4, 1, 3}, UpAxis::pos_y));
  EXPECT_FALSE(lying_axis({2, 0, 2}, UpAxis::pos_y));
  lying = lying_axis({2, 0, 0}, UpAxis::pos_y);
  ASSERT_TRUE(lying);
  EXPECT_EQ(lying->suggested, UpAxis::pos_x);
  EXPECT_TRUE(std::isinf(lying->ratio));
  EXPECT_FALSE(lying_axis({0, 0, 0}, UpAxis::pos_y));
  EXPECT_FALSE(lying_axis({1, std::nan(""), 4}, UpAxis::pos_y));
  EXPECT_FALSE(lying_axis({-1, 1, 4}, UpAxis::pos_y));
}

TEST(UpAxis, LyingAxisHintNamesTheAxisInUseAndTheFlag) {
  EXPECT_EQ(lying_axis_hint({UpAxis::pos_z, 4.0}, UpAxis::pos_y),
            "the bind pose is 4x longer along Z than along the up axis in use, +Y: if the model "
            "lies on its side, turn it upright with --up-axis +Z (a scene file: \"up_axis\": "
            "\"+Z\"; -Z if it then stands on its head)");
  EXPECT_EQ(
      lying_axis_hint({UpAxis::pos_x, std::numeric_limits<double>::infinity()}, UpAxis::neg_z),
      "the bind pose is flat along the up axis in use, -Z, and extends along X: if the "
      "model lies on its side, turn it upright with --up-axis +X (a scene file: "
      "\"up_axis\": \"+X\"; -X if it then stands on its head)");
}

}  // namespace
}  // namespace xanim::scenes::playback
