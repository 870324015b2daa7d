// SPDX-License-Identifier: MIT
//
// Tight framing: where the automatic (turntable) camera stands so that the posed subject fills
// the image up to the margin, fitted to the geometry itself rather than to a sphere around it.
//
// The turntable camera of view k looks along forward f_k (turntable_forward: the view's azimuth
// and elevation) at one target T from one distance D, the same for every view: eye = T − D·f_k,
// up +Y, so camera.h's basis is right r_k = normalize(Y × f_k), up u_k = f_k × r_k. A world point
// p has camera coordinates
//   x = r_k·(p − T),   y = u_k·(p − T),   z = f_k·(p − T) + D,
// and lies inside the image shrunk by the margin iff |x| ≤ a_x·z and |y| ≤ a_y·z, where
// a = tan(half field of view) / (1 + margin). Each of those four inequalities is linear in p:
//   n·p ≤ n·T + a·D,   n = ±r_k − a_x·f_k  or  ±u_k − a_y·f_k,
// so a point set P_k meets it iff its support h = max over p in P_k of n·p does. A view is thus
// fully described by four supports (plus two along ∓f_k, for the nearest and farthest depth),
// whatever the number of points; and since a triangle is the convex hull of its corners, a
// mesh's vertices give exactly the mesh's supports.
//
// fit_orbit picks the smallest D (the largest image of the subject) for which every view's
// subject is inside (so in every view the subject stays inside the image, and in the limiting
// view it reaches the margin at the limiting edge), and T:
// - all views looking the same way (a still camera): T is free in the image plane, so the fit
//   is exact and closed-form: per image axis, the subject's extent is centred and the tighter
//   axis sets D (the subject then spans exactly 1/(1 + margin) of the limiting image dimension).
//   T's depth is the middle of the subject's depth range.
// - views in several directions (a turntable): T and D are shared by all views. For an orbit
//   axis (T's x, z) the smallest D that fits is found by bisection (T's height then is the
//   middle of the heights that fit); a compass search from the centre of the subject's box
//   moves the axis to where that D is smallest (a convex function of the axis; the search
//   stops at a resolution of 1e-4 · R and is never worse than the box centre). The subject
//   reaches the margin in the limiting view at one edge at least.
// Either way the nearest subject point stays at least kNearFraction · R in front of the eye
// (R: the subject box's bounding radius), so a very wide field of view cannot put the eye on
// the surface. A subject with no extent (empty, a single point: R = 0) is framed as the unit
// sphere around it, as frame_sphere does. Deterministic: the same views give the same bits.
#pragma once

#include <array>
#include <span>

#include <glm/glm.hpp>

#include "render/camera.h"
#include "render/scene.h"

namespace xanim::render {

// The nearest subject point stays this fraction of the subject's bounding radius in front of
// the eye.
inline constexpr double kNearFraction = 0.05;

// The unit viewing direction of a turntable camera at `azimuth_deg` (0: from −Z, looking +Z; 90:
// from +X) and `elevation_deg` (in (−89, 89); positive looks down), as turntable() uses it.
glm::dvec3 turntable_forward(double azimuth_deg, double elevation_deg);

// One view of the subject and the subject's supports along its six directions.
struct FitView {
  enum Plane : int { right_edge = 0, left_edge, top_edge, bottom_edge, near_depth, far_depth };
  static constexpr int kPlanes = 6;
  glm::dvec3 forward{0.0, 0.0, 1.0};                   // unit
  glm::dvec3 right{1.0, 0.0, 0.0}, up{0.0, 1.0, 0.0};  // camera.h's basis for `forward`
  // n_j and a_j of the header comment for the four image edges; near_depth is −forward (a = 1) and
  // far_depth +forward (not a constraint: it only places T's depth).
  std::array<glm::dvec3, kPlanes> direction{};
  std::array<double, kPlanes> slope{};
  // max over the subject of direction[j]·p; −infinity while the view has seen no point.
  std::array<double, kPlanes> support{};

  bool empty() const;
  void extend(const glm::dvec3& world_point);
  // Extends by every point of `positions` mapped by the affine `world_from_object`.
  void extend(const glm::mat4& world_from_object, std::span<const glm::vec3> positions);
};

// A view along `forward` (unit, not vertical) for the field of view and margin (>= 0);
// aspect = width / height > 0; vertical_fov_deg in (0, 179].
FitView make_fit_view(const glm::dvec3& forward, float vertical_fov_deg, float aspect,
                      float margin);

// Where the orbit stands: eye = target − distance · forward for each view's forward.
struct OrbitFit {
  glm::vec3 target{0.0f};
  float distance = 1.0f;  // > 0
};

// The fit described above. `subject` is the box of every point the views saw (the union over
// the views; it sets R and, for a turntable, the orbit's axis). Views that saw nothing are
// ignored; with none left the subject box's sphere is framed (the unit sphere for an empty box).
OrbitFit fit_orbit(std::span<const FitView> views, const Box& subject, float vertical_fov_deg,
                   float aspect, float margin);

// The camera of one view of the orbit: from target − distance · forward to target, up +Y.
Camera orbit_camera(const OrbitFit& fit, const glm::dvec3& forward, float vertical_fov_deg);

}  // namespace xanim::render
