// SPDX-License-Identifier: MIT
// Comparison helpers for the animation tests.
#pragma once

#include "anim/math.h"
#include "base/expected.h"

#include <gtest/gtest.h>

#include <cmath>

namespace xanim::anim::testing {

// SEMANTICS 6 for the factories and the frame hierarchy, which return Expected: the call failed
// with what D3DX reports as D3DERR_INVALIDCALL, named at the front of the message.
template <class T>
::testing::AssertionResult fails_with_invalid_call(const Expected<T>& result) {
  if (result.has_value()) return ::testing::AssertionFailure() << "succeeded";
  if (result.error().message.starts_with("invalid_call: ")) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "failed otherwise: " << result.error().message;
}

inline ::testing::AssertionResult vec_near(const Vec3& a, const Vec3& b, double tol) {
  const double d = glm::length(a - b);
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << a.x << ", " << a.y << ", " << a.z << ") vs ("
                                       << b.x << ", " << b.y << ", " << b.z << "), |d| = " << d;
}

// Equal as rotations: q and −q are the same rotation.
inline ::testing::AssertionResult rotation_near(const Quat& a, const Quat& b, double tol) {
  const double d = std::min(glm::length(glm::dvec4(a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w)),
                            glm::length(glm::dvec4(a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w)));
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "(x " << a.x << ", y " << a.y << ", z " << a.z << ", w " << a.w << ") vs (x " << b.x
         << ", y " << b.y << ", z " << b.z << ", w " << b.w << "), |d| = " << d;
}

inline ::testing::AssertionResult mat_near(const Mat4& a, const Mat4& b, double tol) {
  double worst = 0.0;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) worst = std::max(worst, std::abs(a[c][r] - b[c][r]));
  }
  if (worst <= tol) return ::testing::AssertionSuccess();
  auto failure = ::testing::AssertionFailure() << "max |d| = " << worst << "\n";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) failure << a[c][r] << (c < 3 ? " " : " | ");
    for (int c = 0; c < 4; ++c) failure << b[c][r] << " ";
    failure << "\n";
  }
  return failure;
}

// Rotation of `angle_rad` about a unit axis, in the GetSRT convention (math.h): the rotation the
// frame matrix applies.
inline Quat axis_angle(const Vec3& axis, double angle_rad) {
  return glm::angleAxis(angle_rad, glm::normalize(axis));
}

}  // namespace xanim::anim::testing
