// SPDX-License-Identifier: MIT
//
// Math types of the animation system and their interop with D3DX conventions.
//
// Everything here is double precision: results must not depend on how time is cut into
// AdvanceTime steps to 1e-9 relative (SEMANTICS 4.2), which float cannot promise.
//
// Matrix convention. GLM matrices are column-vector (p' = M·p) and column-major. D3DX matrices
// are row-vector (p' = p·M) and row-major. The two layouts coincide in memory: the 16 floats of a
// D3DXMATRIX, read in order, are exactly the 16 elements of the equivalent GLM matrix in GLM's
// storage order (M_glm = M_d3dx transposed, stored column-major = M_d3dx stored row-major).
// So a D3DX product A·B (apply A, then B) is the GLM product B·A, and names read right to left:
// `world_from_local = world_from_parent * parent_from_local`.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <span>

namespace xanim::anim {

using Vec3 = glm::dvec3;
using Quat = glm::dquat;  // GLM constructor order is (w, x, y, z); storage is x, y, z, w
using Mat4 = glm::dmat4;

// A frame transform as scale, rotation, translation. `rotation` is in the convention GetSRT
// returns (SEMANTICS 1.5): the matrix built from it is D3DXMatrixRotationQuaternion(rotation).
struct Srt {
  Vec3 scale{1.0, 1.0, 1.0};
  Quat rotation{1.0, 0.0, 0.0, 0.0};
  Vec3 translation{0.0, 0.0, 0.0};
};

// D3DXMatrixTransformation(out, nullptr, nullptr, &S, nullptr, &R, &T): in D3DX row-vector form
// Scaling(S)·RotationQuaternion(R)·Translation(T); returned as the equivalent GLM matrix
// T·R·S. `srt.rotation` need not be normalised: like D3DXMatrixRotationQuaternion the
// quaternion is used as given.
inline Mat4 matrix_from_srt(const Srt& srt) {
  // The numbers and memory order of D3DXMatrixRotationQuaternion (= glm::mat3_cast), each
  // column scaled: written out because this runs once per output per advance.
  const Quat& q = srt.rotation;
  const double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  const Vec3& s = srt.scale;
  Mat4 m;
  m[0] =
      glm::dvec4(s.x * (1.0 - 2.0 * (yy + zz)), s.x * 2.0 * (xy + wz), s.x * 2.0 * (xz - wy), 0.0);
  m[1] =
      glm::dvec4(s.y * 2.0 * (xy - wz), s.y * (1.0 - 2.0 * (xx + zz)), s.y * 2.0 * (yz + wx), 0.0);
  m[2] =
      glm::dvec4(s.z * 2.0 * (xz + wy), s.z * 2.0 * (yz - wx), s.z * (1.0 - 2.0 * (xx + yy)), 0.0);
  m[3] = glm::dvec4(srt.translation, 1.0);
  return m;
}

// Decomposes a matrix made of scale, rotation and translation (SEMANTICS 1.6): translation is the
// D3DX row 3; s_i is the length of D3DX row i of the upper 3×3 (GLM column i); the rotation is
// those rows divided by s_i; when the determinant is negative s_x is negated (and row 0 with it)
// so that the rotation stays proper. matrix_from_srt(srt_from_matrix(m)) reproduces m to ~1e-12
// for any matrix of that form, mirrored ones included. A zero-length row gives scale 0 on that
// axis and takes the rotation from the remaining rows (identity when fewer than two remain).
Srt srt_from_matrix(const Mat4& m);

// D3DX interop: a D3DXMATRIX read as 16 floats (m11, m12, …, m44) ↔ the equivalent GLM matrix.
Mat4 mat4_from_d3dx(std::span<const float, 16> m);
void mat4_to_d3dx(const Mat4& m, std::span<float, 16> out);

// D3DXQUATERNION is stored x, y, z, w.
inline Quat quat_from_xyzw(double x, double y, double z, double w) {
  return Quat(w, x, y, z);
}

// sin(x) for x in [0, π/2] to within an ulp or two: the Taylor series to x²¹ (its remainder at
// π/2 is below 2e-18). Used by the slerps on the hot path, where std::sin is the largest cost;
// every interpolation angle there lies in [0, π/2] (shortest arc).
inline double sin_quarter_turn(double x) {
  // sin x = x − x³·p(x²), p evaluated by Estrin's scheme: the same sum as Horner's but with a
  // short dependency chain, which matters more than the operation count here.
  constexpr double kC0 = 1.0 / 6.0;                      //  1/3!
  constexpr double kC1 = -1.0 / 120.0;                   // −1/5!
  constexpr double kC2 = 1.0 / 5040.0;                   //  1/7!
  constexpr double kC3 = -1.0 / 362880.0;                // −1/9!
  constexpr double kC4 = 1.0 / 39916800.0;               //  1/11!
  constexpr double kC5 = -1.0 / 6227020800.0;            // −1/13!
  constexpr double kC6 = 1.0 / 1307674368000.0;          //  1/15!
  constexpr double kC7 = -1.0 / 355687428096000.0;       // −1/17!
  constexpr double kC8 = 1.0 / 121645100408832000.0;     //  1/19!
  constexpr double kC9 = -1.0 / 51090942171709440000.0;  // −1/21!
  const double y = x * x;
  const double y2 = y * y;
  const double y4 = y2 * y2;
  const double y8 = y4 * y4;
  const double p = ((kC0 + kC1 * y) + y2 * (kC2 + kC3 * y)) +
                   y4 * ((kC4 + kC5 * y) + y2 * (kC6 + kC7 * y)) + y8 * (kC8 + kC9 * y);
  return x - x * y * p;
}

// Two sin_quarter_turn at once in one SSE2 register: the slerps need their two weights
// sines together, and the polynomial is the longest dependency chain on the hot path.
using Double2 = double __attribute__((vector_size(16)));
inline Double2 sin_quarter_turn2(Double2 x) {
  const Double2 y = x * x;
  const Double2 y2 = y * y;
  const Double2 y4 = y2 * y2;
  const Double2 y8 = y4 * y4;
  auto c = [](double v) { return Double2{v, v}; };
  const Double2 p =
      ((c(1.0 / 6.0) + c(-1.0 / 120.0) * y) + y2 * (c(1.0 / 5040.0) + c(-1.0 / 362880.0) * y)) +
      y4 * ((c(1.0 / 39916800.0) + c(-1.0 / 6227020800.0) * y) +
            y2 * (c(1.0 / 1307674368000.0) + c(-1.0 / 355687428096000.0) * y)) +
      y8 * (c(1.0 / 121645100408832000.0) + c(-1.0 / 51090942171709440000.0) * y);
  return x - x * y * p;
}

// Below this distance between two quaternions (1 − |dot|) the linear blend differs from the arc
// by less than θ²/8 ≈ 2.5e-11 and acos loses precision; at or above 1 (non-unit inputs) the arc
// is undefined, as in D3DX.
inline constexpr double kSlerpLinearThreshold = 1e-10;

// Shortest-arc spherical interpolation as D3DXQuaternionSlerp: negates `b` when the 4-D dot
// product is negative, falls back to a linear blend when the inputs are (near) parallel, and does
// not normalise. s = 0 gives a exactly, s = 1 gives ±b exactly. s must lie in [0, 1].
inline Quat slerp_shortest(const Quat& a, const Quat& b, double s) {
  double cos_theta = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  double sign = 1.0;
  if (cos_theta < 0.0) {
    cos_theta = -cos_theta;
    sign = -1.0;
  }
  double wa = 1.0 - s;
  double wb = s;
  if (cos_theta < 1.0 - kSlerpLinearThreshold) {
    const double theta = std::acos(cos_theta);
    // sin θ from the same polynomial as the numerators, so their ratio stays exact at the ends.
    const double inv_sin = 1.0 / sin_quarter_turn(theta);
    const Double2 w = sin_quarter_turn2(Double2{(1.0 - s) * theta, s * theta});
    wa = w[0] * inv_sin;
    wb = w[1] * inv_sin;
  }
  wb *= sign;
  return Quat(wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z);
}

// What slerp_shortest decides for a pair (a, b) before it looks at s, for sets that sample one
// key pair many times and decide it once (KeyframedAnimationSet, CompressedAnimationSet): their
// slerps with it give slerp_shortest's numbers.
struct SlerpArc {
  double theta = 0.0;
  double inv_sin_theta = 0.0;  // 1 / sin_quarter_turn(theta), as slerp_shortest's inv_sin
  double sign = 1.0;           // −1: b is taken negated (the shorter arc)
  bool linear = true;          // (near) parallel inputs: a linear blend
};
inline SlerpArc prepare_slerp_arc(const Quat& a, const Quat& b) {
  SlerpArc arc;
  double cos_theta = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  if (cos_theta < 0.0) {
    cos_theta = -cos_theta;
    arc.sign = -1.0;
  }
  arc.linear = !(cos_theta < 1.0 - kSlerpLinearThreshold);
  if (!arc.linear) {
    arc.theta = std::acos(cos_theta);
    arc.inv_sin_theta = 1.0 / sin_quarter_turn(arc.theta);
  }
  return arc;
}

inline Vec3 lerp(const Vec3& a, const Vec3& b, double s) {
  return a + (b - a) * s;
}

}  // namespace xanim::anim
