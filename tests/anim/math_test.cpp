// SPDX-License-Identifier: MIT
#include "anim/math.h"

#include "tests/anim/anim_test_util.h"

#include <gtest/gtest.h>

#include <array>
#include <numbers>

namespace xanim::anim {
namespace {

using testing::axis_angle;
using testing::mat_near;
using testing::rotation_near;
using testing::vec_near;

Vec3 apply(const Mat4& m, const Vec3& p) {
  return Vec3(m * glm::dvec4(p, 1.0));
}

// A D3DX translation matrix as 16 floats: identity with m41, m42, m43 = T.
TEST(D3dxLayout, TranslationLandsInLastColumn) {
  const std::array<float, 16> d3dx = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1};
  const Mat4 m = mat4_from_d3dx(d3dx);
  EXPECT_TRUE(vec_near(apply(m, Vec3(0.0)), Vec3(5, 6, 7), 0.0));
  std::array<float, 16> back{};
  mat4_to_d3dx(m, back);
  EXPECT_EQ(back, d3dx);
}

// D3DXMatrixRotationY(90°) in row-vector form has m13 = −sin, m31 = +sin: +X goes to −Z.
TEST(D3dxLayout, RotationMatchesD3dxMatrixRotationY) {
  const double s = std::sin(std::numbers::pi / 2), c = std::cos(std::numbers::pi / 2);
  const std::array<float, 16> d3dx = {float(c), 0, float(-s), 0, 0, 1, 0, 0,
                                      float(s), 0, float(c),  0, 0, 0, 0, 1};
  const Mat4 from_d3dx = mat4_from_d3dx(d3dx);
  Srt srt;
  srt.rotation =
      axis_angle(Vec3(0, 1, 0), std::numbers::pi / 2);  // D3DXQuaternionRotationAxis(Y, 90°)
  EXPECT_TRUE(mat_near(matrix_from_srt(srt), from_d3dx, 1e-7));
  EXPECT_TRUE(vec_near(apply(from_d3dx, Vec3(1, 0, 0)), Vec3(0, 0, -1), 1e-7));
}

// D3DXMatrixTransformation(S, R, T) = Scaling·Rotation·Translation: scale first, then rotate,
// then translate.
TEST(MatrixFromSrt, ScalesThenRotatesThenTranslates) {
  Srt srt;
  srt.scale = Vec3(2, 3, 4);
  srt.rotation = axis_angle(Vec3(0, 1, 0), std::numbers::pi / 2);
  srt.translation = Vec3(5, 6, 7);
  const Mat4 m = matrix_from_srt(srt);
  EXPECT_TRUE(vec_near(apply(m, Vec3(1, 0, 0)), Vec3(5, 6, 5), 1e-12));  // (2,0,0) → (0,0,−2)
  EXPECT_TRUE(vec_near(apply(m, Vec3(0, 1, 0)), Vec3(5, 9, 7), 1e-12));  // (0,3,0) unchanged
  EXPECT_TRUE(vec_near(apply(m, Vec3(0, 0, 1)), Vec3(9, 6, 7), 1e-12));  // (0,0,4) → (4,0,0)
}

// SEMANTICS 1.6: decomposition reproduces the matrix.
TEST(SrtFromMatrix, RoundTripsProperTransforms) {
  Srt srt;
  srt.scale = Vec3(1.5, 0.25, 3.0);
  srt.rotation = axis_angle(Vec3(1, 2, 3), 1.1);
  srt.translation = Vec3(-4, 5, 0.5);
  const Mat4 m = matrix_from_srt(srt);
  const Srt back = srt_from_matrix(m);
  EXPECT_TRUE(vec_near(back.scale, srt.scale, 1e-12));
  EXPECT_TRUE(rotation_near(back.rotation, srt.rotation, 1e-12));
  EXPECT_TRUE(vec_near(back.translation, srt.translation, 1e-12));
  EXPECT_TRUE(mat_near(matrix_from_srt(back), m, 1e-12));
}

// SEMANTICS 1.6: a negative determinant becomes one negative scale (s_x) and a proper rotation.
TEST(SrtFromMatrix, MirroredMatrixGetsNegativeScaleX) {
  Srt srt;
  srt.scale = Vec3(2, 1, -3);  // mirrored through z
  srt.rotation = axis_angle(Vec3(0, 1, 1), 0.7);
  srt.translation = Vec3(1, 2, 3);
  const Mat4 m = matrix_from_srt(srt);
  const Srt back = srt_from_matrix(m);
  EXPECT_LT(back.scale.x, 0.0);
  EXPECT_GT(back.scale.y, 0.0);
  EXPECT_GT(back.scale.z, 0.0);
  const glm::dmat3 r = glm::mat3_cast(back.rotation);
  EXPECT_NEAR(glm::determinant(r), 1.0, 1e-12);
  EXPECT_TRUE(mat_near(matrix_from_srt(back), m, 1e-12));
}

// The chapter's MatrixB/MatrixC (chapter 10.5): scale (−1, 1, −1) and 180° about Y are one matrix;
// the decomposition (positive determinant) calls it a rotation, as D3DX does.
TEST(SrtFromMatrix, ChapterAmbiguousKeyIsARotation) {
  const std::array<float, 16> b = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1};
  const Srt srt = srt_from_matrix(mat4_from_d3dx(b));
  EXPECT_TRUE(vec_near(srt.scale, Vec3(1, 1, 1), 1e-12));
  EXPECT_TRUE(rotation_near(srt.rotation, axis_angle(Vec3(0, 1, 0), std::numbers::pi), 1e-12));
}

TEST(SrtFromMatrix, FlattenedAxisKeepsTheOtherTwo) {
  Srt srt;
  srt.scale = Vec3(2, 0, 5);
  srt.rotation = axis_angle(Vec3(1, 0, 0), 0.4);
  const Mat4 m = matrix_from_srt(srt);
  const Srt back = srt_from_matrix(m);
  EXPECT_TRUE(vec_near(back.scale, srt.scale, 1e-12));
  EXPECT_TRUE(mat_near(matrix_from_srt(back), m, 1e-12));
}

TEST(SrtFromMatrix, AllZeroMatrixIsZeroScaleNoRotation) {
  Mat4 m(0.0);
  m[3][3] = 1.0;
  const Srt back = srt_from_matrix(m);
  EXPECT_TRUE(vec_near(back.scale, Vec3(0.0), 0.0));
  EXPECT_TRUE(rotation_near(back.rotation, Quat(1, 0, 0, 0), 0.0));
}

// d3dx-behaviour.md §3: identity → 90° about Y at 0.25 is (0, 0.195090, 0, 0.980785) for a
// true slerp (a normalised lerp would give 0.187366).
TEST(SlerpShortest, IsTheArcNotTheChord) {
  const Quat q =
      slerp_shortest(Quat(1, 0, 0, 0), axis_angle(Vec3(0, 1, 0), std::numbers::pi / 2), 0.25);
  EXPECT_NEAR(q.y, 0.195090, 1e-6);
  EXPECT_NEAR(q.w, 0.980785, 1e-6);
}

TEST(SlerpShortest, TakesTheShorterArc) {
  const Quat a = axis_angle(Vec3(0, 0, 1), 0.2);
  const Quat b = -axis_angle(Vec3(0, 0, 1), 0.6);  // same rotation as +, opposite hemisphere
  EXPECT_TRUE(rotation_near(slerp_shortest(a, b, 0.5), axis_angle(Vec3(0, 0, 1), 0.4), 1e-12));
}

TEST(SlerpShortest, EndsAreExact) {
  const Quat a = axis_angle(Vec3(1, 1, 0), 0.3);
  const Quat b = axis_angle(Vec3(0, 1, 1), 2.0);
  const Quat q0 = slerp_shortest(a, b, 0.0);
  const Quat q1 = slerp_shortest(a, b, 1.0);
  EXPECT_EQ(q0, a);
  EXPECT_TRUE(rotation_near(q1, b, 1e-15));
}

// D3DXQuaternionSlerp blends linearly when the inputs are parallel (Wine's math test uses
// non-unit inputs with a 4-D dot product above 1).
TEST(SlerpShortest, ParallelInputsBlendLinearly) {
  const Quat a(10, 1, 2, 4);  // (w, x, y, z)
  const Quat b(7, -3, 4, -5);
  const Quat q = slerp_shortest(a, b, 0.3);
  EXPECT_NEAR(q.x, 0.7 * 1 + 0.3 * -3, 1e-12);
  EXPECT_NEAR(q.w, 0.7 * 10 + 0.3 * 7, 1e-12);
}

}  // namespace
}  // namespace xanim::anim
