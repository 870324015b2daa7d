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
Mat4 matrix_from_srt(const Srt& srt);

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
inline Quat quat_from_xyzw(double x, double y, double z, double w) { return Quat(w, x, y, z); }

// Shortest-arc spherical interpolation as D3DXQuaternionSlerp: negates `b` when the 4-D dot
// product is negative, falls back to a linear blend when the inputs are (near) parallel, and does
// not normalise. s = 0 gives a exactly, s = 1 gives ±b exactly.
Quat slerp_shortest(const Quat& a, const Quat& b, double s);

inline Vec3 lerp(const Vec3& a, const Vec3& b, double s) { return a + (b - a) * s; }

}  // namespace xanim::anim
