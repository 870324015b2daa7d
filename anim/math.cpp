// SPDX-License-Identifier: MIT
#include "anim/math.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace xanim::anim {

Mat4 matrix_from_srt(const Srt& srt) {
  // glm::mat3_cast writes the same numbers, in the same memory order, as
  // D3DXMatrixRotationQuaternion (see the layout note in math.h), so the GLM equivalent of the
  // D3DX product S·R·T is T·R·S: column i is the rotation's column i times s_i.
  const glm::dmat3 r = glm::mat3_cast(srt.rotation);
  Mat4 m(1.0);
  for (int i = 0; i < 3; ++i) m[i] = glm::dvec4(r[i] * srt.scale[i], 0.0);
  m[3] = glm::dvec4(srt.translation, 1.0);
  return m;
}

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

Quat slerp_shortest(const Quat& a, const Quat& b, double s) {
  double cos_theta = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  Quat end = b;
  if (cos_theta < 0.0) {
    cos_theta = -cos_theta;
    end = -b;
  }
  double wa = 1.0 - s;
  double wb = s;
  // Below this distance the linear blend differs from the arc by less than θ²/8 ≈ 2.5e-11, and
  // acos loses precision; at or above 1 (non-unit inputs) the arc is undefined, as in D3DX.
  if (cos_theta < 1.0 - 1e-10) {
    const double theta = std::acos(cos_theta);
    const double sin_theta = std::sin(theta);
    wa = std::sin((1.0 - s) * theta) / sin_theta;
    wb = std::sin(s * theta) / sin_theta;
  }
  return Quat(wa * a.w + wb * end.w, wa * a.x + wb * end.x, wa * a.y + wb * end.y,
              wa * a.z + wb * end.z);
}

}  // namespace xanim::anim
