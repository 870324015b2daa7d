// SPDX-License-Identifier: MIT
#include "render/framing.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace xanim::render {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double radians(double deg) {
  return deg * (std::numbers::pi / 180.0);
}

// tan of the half fields of view shrunk by the margin: a_x, a_y of the header comment.
glm::dvec2 slopes(float vertical_fov_deg, float aspect, float margin) {
  const double tan_y = std::tan(radians(vertical_fov_deg) * 0.5);
  const double tan_x = tan_y * static_cast<double>(aspect);
  const double grow = 1.0 + static_cast<double>(margin);
  return {tan_x / grow, tan_y / grow};
}

// The sphere framing (frame_sphere's distance) for subjects with no extent and for the case the
// fit cannot improve on; R = 0 counts as 1, as frame_sphere does.
OrbitFit sphere_fit(const Box& subject, float vertical_fov_deg, float aspect, float margin) {
  const Sphere s = subject.bounding_sphere();
  const double radius = s.radius > 0.0f ? s.radius : 1.0;
  const glm::dvec2 a = slopes(vertical_fov_deg, aspect, 0.0f);
  const double half_min = std::atan(std::min(a.x, a.y));
  return {s.center,
          static_cast<float>(radius * (1.0 + static_cast<double>(margin)) / std::sin(half_min))};
}

// The lower bound on D (for a given T) that one constraint n·T + a·D >= h sets.
struct Constraint {
  glm::dvec3 n;
  double a;
  double h;
  bool vertical;  // a top or bottom image edge
};

// The constraints of every non-empty view: the four image edges and the near distance.
std::vector<Constraint> constraints(std::span<const FitView> views, double near_room) {
  std::vector<Constraint> out;
  for (const FitView& v : views) {
    if (v.empty()) continue;
    for (int j = 0; j <= FitView::near_depth; ++j) {
      const double h = v.support[j] + (j == FitView::near_depth ? near_room : 0.0);
      out.push_back(
          {v.direction[j], v.slope[j], h, j == FitView::top_edge || j == FitView::bottom_edge});
    }
  }
  return out;
}

// For T = (axis.x, y, axis.z) and distance D: the heights y that satisfy every constraint, as
// [lo, hi] (lo > hi when none does).
glm::dvec2 feasible_heights(std::span<const Constraint> cs, const glm::dvec3& axis, double d,
                            bool vertical_only = false) {
  double lo = -kInf, hi = kInf;
  for (const Constraint& c : cs) {
    if (vertical_only && !c.vertical) continue;
    // n.y · y >= h − a·D − n.x·axis.x − n.z·axis.z
    const double rhs = c.h - c.a * d - c.n.x * axis.x - c.n.z * axis.z;
    if (std::abs(c.n.y) < 1e-12) {
      if (rhs > 0.0) return {kInf, -kInf};
    } else if (c.n.y > 0.0) {
      lo = std::max(lo, rhs / c.n.y);
    } else {
      hi = std::min(hi, rhs / c.n.y);
    }
  }
  return {lo, hi};
}

bool all_same_direction(std::span<const FitView> views) {
  const FitView* first = nullptr;
  for (const FitView& v : views) {
    if (v.empty()) continue;
    if (!first) {
      first = &v;
    } else if (v.forward != first->forward) {
      return false;
    }
  }
  return true;
}

}  // namespace

glm::dvec3 turntable_forward(double azimuth_deg, double elevation_deg) {
  const double az = radians(azimuth_deg);
  const double el = radians(elevation_deg);
  // The eye sits at (sin az · cos el, sin el, −cos az · cos el) from the target (turntable()).
  return {-std::sin(az) * std::cos(el), -std::sin(el), std::cos(az) * std::cos(el)};
}

bool FitView::empty() const {
  return !(support[near_depth] > -kInf);
}

void FitView::extend(const glm::dvec3& p) {
  for (int j = 0; j < kPlanes; ++j) support[j] = std::max(support[j], glm::dot(direction[j], p));
}

void FitView::extend(const glm::mat4& world_from_object, std::span<const glm::vec3> positions) {
  // n·(M p + t) = (Mᵀ n)·p + n·t: the directions go to object space once, not every point to
  // world space.
  const glm::dmat3 linear = glm::dmat3(glm::dmat4(world_from_object));
  const glm::dvec3 t(world_from_object[3]);
  std::array<glm::dvec3, kPlanes> object_dir;
  std::array<double, kPlanes> best;
  for (int j = 0; j < kPlanes; ++j) {
    object_dir[j] = glm::transpose(linear) * direction[j];
    best[j] = -kInf;
  }
  for (const glm::vec3& p : positions) {
    const glm::dvec3 q(p);
    for (int j = 0; j < kPlanes; ++j) best[j] = std::max(best[j], glm::dot(object_dir[j], q));
  }
  if (positions.empty()) return;
  for (int j = 0; j < kPlanes; ++j) {
    support[j] = std::max(support[j], best[j] + glm::dot(direction[j], t));
  }
}

FitView make_fit_view(const glm::dvec3& forward, float vertical_fov_deg, float aspect,
                      float margin) {
  assert(aspect > 0.0f && margin >= 0.0f && vertical_fov_deg > 0.0f);
  FitView v;
  v.forward = glm::normalize(forward);
  // camera.h's make_basis, in double.
  v.right = glm::normalize(glm::cross(glm::dvec3(0.0, 1.0, 0.0), v.forward));
  v.up = glm::cross(v.forward, v.right);
  const glm::dvec2 a = slopes(vertical_fov_deg, aspect, margin);
  v.direction[FitView::right_edge] = v.right - a.x * v.forward;
  v.direction[FitView::left_edge] = -v.right - a.x * v.forward;
  v.direction[FitView::top_edge] = v.up - a.y * v.forward;
  v.direction[FitView::bottom_edge] = -v.up - a.y * v.forward;
  v.direction[FitView::near_depth] = -v.forward;
  v.direction[FitView::far_depth] = v.forward;
  v.slope = {a.x, a.x, a.y, a.y, 1.0, 0.0};
  v.support.fill(-kInf);
  return v;
}

OrbitFit fit_orbit(std::span<const FitView> views, const Box& subject, float vertical_fov_deg,
                   float aspect, float margin) {
  const OrbitFit fallback = sphere_fit(subject, vertical_fov_deg, aspect, margin);
  const double radius = subject.empty() ? 0.0 : subject.bounding_sphere().radius;
  const bool any =
      std::any_of(views.begin(), views.end(), [](const FitView& v) { return !v.empty(); });
  if (!(radius > 0.0) || !std::isfinite(radius) || !any) return fallback;
  const double near_room = kNearFraction * radius;

  if (all_same_direction(views)) {
    // T = t_r·r + t_u·u + t_f·f and D' = D − t_f: the edge pair along r needs
    //   h_right <= t_r + a_x·D'  and  h_left <= −t_r + a_x·D',
    // which some t_r meets iff a_x·D' >= (h_right + h_left) / 2, with t_r = (h_right − h_left) / 2
    // the centred choice for any such D'. The same along u; the near plane needs
    // D' >= h_near + near_room.
    FitView s =
        *std::find_if(views.begin(), views.end(), [](const FitView& v) { return !v.empty(); });
    for (const FitView& v : views) {
      if (v.empty()) continue;
      for (int j = 0; j < FitView::kPlanes; ++j)
        s.support[j] = std::max(s.support[j], v.support[j]);
    }
    const auto& h = s.support;
    const double d_x =
        (h[FitView::right_edge] + h[FitView::left_edge]) / (2.0 * s.slope[FitView::right_edge]);
    const double d_y =
        (h[FitView::top_edge] + h[FitView::bottom_edge]) / (2.0 * s.slope[FitView::top_edge]);
    const double d_prime = std::max({d_x, d_y, h[FitView::near_depth] + near_room});
    const double t_r = (h[FitView::right_edge] - h[FitView::left_edge]) * 0.5;
    const double t_u = (h[FitView::top_edge] - h[FitView::bottom_edge]) * 0.5;
    const double t_f = (h[FitView::far_depth] - h[FitView::near_depth]) * 0.5;  // the middle depth
    const glm::dvec3 target = t_r * s.right + t_u * s.up + t_f * s.forward;
    const double distance = d_prime + t_f;  // >= half the depth range + near_room > 0
    if (!std::isfinite(distance) || !(distance > 0.0) || !std::isfinite(glm::length(target))) {
      return fallback;
    }
    return {glm::vec3(target), static_cast<float>(distance)};
  }

  // A turntable: T = (x, y, z) with one D for every view. For a given axis (x, z) and D the
  // fitting heights y are an interval; it only grows with D (every constraint's D coefficient
  // is positive), so the smallest D with a non-empty interval, D*(x, z), is found by
  // bisection. D*(x, z) is convex (a linear programme's optimum over the remaining variables),
  // so a compass search from the box centre, with steps halving down to 1e-4 · R, finds the axis
  // that minimises it. Every step is a fixed sequence of float operations: deterministic.
  const std::vector<Constraint> cs = constraints(views, near_room);
  const glm::dvec2 a = slopes(vertical_fov_deg, aspect, margin);
  // The sphere fit's distance fits at the box centre (every point is inside the box's sphere).
  const double sphere_d =
      std::max(radius / std::sin(std::atan(std::min(a.x, a.y))), radius + near_room) * 1.01;
  auto fits = [&](const glm::dvec3& axis, double d) {
    const glm::dvec2 y = feasible_heights(cs, axis, d);
    return y.x <= y.y;
  };
  // D*(axis); infinity when even a far camera does not fit (an axis far outside the subject).
  auto best_distance = [&](const glm::dvec3& axis) {
    double hi = sphere_d;
    for (int i = 0; i < 8 && !fits(axis, hi); ++i) hi *= 2.0;
    if (!fits(axis, hi)) return kInf;
    double lo = 0.0;
    for (int i = 0; i < 64 && hi - lo > 1e-10 * hi; ++i) {
      const double mid = 0.5 * (lo + hi);
      (fits(axis, mid) ? hi : lo) = mid;
    }
    return hi;
  };
  glm::dvec3 axis((subject.lo + subject.hi) * 0.5f);
  double d = best_distance(axis);
  if (!std::isfinite(d)) return fallback;  // not expected: the sphere fit fits
  static constexpr std::array<glm::dvec2, 8> kSteps{{{1, 0},
                                                     {-1, 0},
                                                     {0, 1},
                                                     {0, -1},
                                                     {0.7071067811865476, 0.7071067811865476},
                                                     {-0.7071067811865476, -0.7071067811865476},
                                                     {0.7071067811865476, -0.7071067811865476},
                                                     {-0.7071067811865476, 0.7071067811865476}}};
  for (double step = 0.5 * radius; step > 1e-4 * radius;) {
    bool moved = false;
    for (const glm::dvec2& s : kSteps) {
      const glm::dvec3 trial(axis.x + step * s.x, axis.y, axis.z + step * s.y);
      const double trial_d = best_distance(trial);
      // Only a clear improvement moves, so rounding noise never walks the axis around.
      if (trial_d < d * (1.0 - 1e-9)) {
        axis = trial;
        d = trial_d;
        moved = true;
        break;
      }
    }
    if (!moved) step *= 0.5;
  }
  // T's height: where the top and bottom edges alone would fit the closest (the subject centred
  // vertically over the shot, as a still camera centres it), within the heights that fit.
  double v_lo = 0.0, v_hi = d;
  for (int i = 0; i < 64 && v_hi - v_lo > 1e-10 * v_hi; ++i) {
    const double mid = 0.5 * (v_lo + v_hi);
    const glm::dvec2 y = feasible_heights(cs, axis, mid, /*vertical_only=*/true);
    (y.x <= y.y ? v_hi : v_lo) = mid;
  }
  const glm::dvec2 centred = feasible_heights(cs, axis, v_hi, /*vertical_only=*/true);
  const glm::dvec2 heights = feasible_heights(cs, axis, d);
  const double y_fit = std::clamp(0.5 * (centred.x + centred.y), heights.x, heights.y);
  return {
      glm::vec3(static_cast<float>(axis.x), static_cast<float>(y_fit), static_cast<float>(axis.z)),
      static_cast<float>(d)};
}

Camera orbit_camera(const OrbitFit& fit, const glm::dvec3& forward, float vertical_fov_deg) {
  Camera camera;
  camera.vertical_fov_deg = vertical_fov_deg;
  camera.to = fit.target;
  camera.from = glm::vec3(glm::dvec3(fit.target) - static_cast<double>(fit.distance) * forward);
  camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
  return camera;
}

}  // namespace xanim::render
