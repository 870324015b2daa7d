// SPDX-License-Identifier: MIT
#include "anim/math.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace xanim::anim {

Srt srt_from_matrix(const Mat4& m) {
  Srt out;
  out.translation = Vec3(m[3]);
  Vec3 axis[3] = {Vec3(m[0]), Vec3(m[1]), Vec3(m[2])};
  const double det = glm::dot(axis[0], glm::cross(axis[1], axis[2]));
  bool zero[3];
  int zero_count = 0;
  for (int i = 0; i < 3; ++i) {
    out.scale[i] = glm::length(axis[i]);
    zero[i] = !(out.scale[i] > 0.0);
    zero_count += zero[i] ? 1 : 0;
  }
  // SEMANTICS 1.6: a mirrored matrix (negative determinant: dxsdk/tiny.x's matrix keys have them)
  // is no positive scale times a proper rotation, and quat_cast of an improper matrix is not a
  // rotation. The mirror goes into s_x (row 0 is divided by the negative length below, which flips
  // it), leaving a proper rotation that rebuilds the matrix.
  if (det < 0.0) out.scale.x = -out.scale.x;
  for (int i = 0; i < 3; ++i) {
    if (!zero[i]) axis[i] /= out.scale[i];
  }
  if (zero_count >= 2) {
    // Not enough directions left to define a rotation: report the scale and no rotation.
    out.rotation = Quat(1.0, 0.0, 0.0, 0.0);
    return out;
  }
  if (zero_count == 1) {
    // A flattened axis has no direction of its own; complete the proper rotation from the other
    // two (r0 = r1 × r2 and cyclic).
    if (zero[0]) axis[0] = glm::normalize(glm::cross(axis[1], axis[2]));
    if (zero[1]) axis[1] = glm::normalize(glm::cross(axis[2], axis[0]));
    if (zero[2]) axis[2] = glm::normalize(glm::cross(axis[0], axis[1]));
  }
  out.rotation = glm::quat_cast(glm::dmat3(axis[0], axis[1], axis[2]));
  return out;
}

Mat4 mat4_from_d3dx(std::span<const float, 16> m) {
  Mat4 out;
  double* dst = &out[0][0];
  for (int i = 0; i < 16; ++i) dst[i] = m[i];
  return out;
}

void mat4_to_d3dx(const Mat4& m, std::span<float, 16> out) {
  const double* src = &m[0][0];
  for (int i = 0; i < 16; ++i) out[i] = static_cast<float>(src[i]);
}

}  // namespace xanim::anim
