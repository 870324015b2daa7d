// SPDX-License-Identifier: MIT
//
// Tight framing (render/framing.h). Every check projects the subject's points through the
// camera the fit gives (render::ndc_from_world, camera.h) and measures how far from the image
// centre they land, in units of the half image: 1 is the image edge, 1 / (1 + margin) the margin.
#include "render/framing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace xanim::render {
namespace {

constexpr int kWidth = 160, kHeight = 90;
constexpr float kAspect = static_cast<float>(kWidth) / static_cast<float>(kHeight);
constexpr float kFov = 40.0f;

struct Reach {
  double x = 0.0, y = 0.0;  // the largest |ndc − centre| / half, per image axis
  double lim() const { return std::max(x, y); }
  double min_depth = std::numeric_limits<double>::infinity();
};

Reach reach(const Camera& camera, const std::vector<glm::vec3>& points) {
  const glm::mat4 m = ndc_from_world(camera, kWidth, kHeight);
  Reach r;
  for (const glm::vec3& p : points) {
    const glm::vec4 q = m * glm::vec4(p, 1.0f);
    r.min_depth = std::min(r.min_depth, static_cast<double>(q.w));
    r.x = std::max(r.x, std::abs(q.x / q.w - 0.5) * 2.0);
    r.y = std::max(r.y, std::abs(q.y / q.w - 0.5) * 2.0);
  }
  return r;
}

std::vector<glm::vec3> box_corners(glm::vec3 lo, glm::vec3 hi) {
  std::vector<glm::vec3> out;
  for (int c = 0; c < 8; ++c) {
    out.emplace_back(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
  }
  return out;
}

Box box_of(const std::vector<glm::vec3>& points) {
  Box b;
  for (const glm::vec3& p : points) b.extend(p);
  return b;
}

FitView view_of(const glm::dvec3& forward, const std::vector<glm::vec3>& points,
                float margin = 0.1f, float fov = kFov) {
  FitView v = make_fit_view(forward, fov, kAspect, margin);
  for (const glm::vec3& p : points) v.extend(glm::dvec3(p));
  return v;
}

TEST(TightFraming, TurntableForwardMatchesTheTurntableCamera) {
  for (float az : {0.0f, 37.0f, 90.0f, 200.0f}) {
    for (float el : {-30.0f, 0.0f, 20.0f}) {
      const Camera c = turntable(Sphere{glm::vec3(1, 2, 3), 1.0f}, az, el, kFov, kAspect, 0.1f);
      const glm::dvec3 f = turntable_forward(az, el);
      const glm::dvec3 expected = glm::normalize(glm::dvec3(c.to - c.from));
      EXPECT_NEAR(glm::length(f - expected), 0.0, 1e-6) << az << " " << el;
    }
  }
}

// A still camera: the extent is centred, the limiting axis reaches exactly 1 / (1 + margin) on
// both sides, the other stays inside. An off-centre box in a wide image: the width limits.
TEST(TightFraming, StillCameraReachesTheMarginOnBothSidesOfTheLimitingAxis) {
  const std::vector<glm::vec3> pts = box_corners({3, -1, 5}, {9, 1, 6});
  for (float margin : {0.0f, 0.1f, 0.5f}) {
    const glm::dvec3 f = turntable_forward(0.0, 20.0);
    const FitView v = view_of(f, pts, margin);
    const OrbitFit fit = fit_orbit({&v, 1}, box_of(pts), kFov, kAspect, margin);
    const Reach r = reach(orbit_camera(fit, f, kFov), pts);
    EXPECT_NEAR(r.lim(), 1.0 / (1.0 + margin), 1e-5) << margin;
    EXPECT_NEAR(r.x, 1.0 / (1.0 + margin), 1e-5) << margin;  // 6 wide, 2 tall: the width limits
    EXPECT_LT(r.y, r.x);
  }
}

// Many views in one direction (a still camera over an animation) give the fit of their union.
TEST(TightFraming, StillViewsOfAMovingSubjectFitTheirUnion) {
  const glm::dvec3 f = turntable_forward(30.0, 10.0);
  std::vector<FitView> views;
  std::vector<glm::vec3> all;
  for (int k = 0; k < 5; ++k) {
    const std::vector<glm::vec3> pts =
        box_corners({-1.0f + k, 0, -1}, {0.0f + k, 1.0f + 0.5f * k, 0});
    views.push_back(view_of(f, pts));
    all.insert(all.end(), pts.begin(), pts.end());
  }
  const OrbitFit fit = fit_orbit(views, box_of(all), kFov, kAspect, 0.1f);
  const FitView one = view_of(f, all);
  const OrbitFit union_fit = fit_orbit({&one, 1}, box_of(all), kFov, kAspect, 0.1f);
  EXPECT_EQ(fit.distance, union_fit.distance);
  EXPECT_EQ(fit.target, union_fit.target);
  EXPECT_NEAR(reach(orbit_camera(fit, f, kFov), all).lim(), 1.0 / 1.1, 1e-5);
}

// A 360° turntable of an off-centre, asymmetric box: in no view does a corner leave the
// margin, and in one view at least a corner reaches it.
TEST(TightFraming, TurntableNeverLeavesTheImageAndReachesTheMarginOnce) {
  const std::vector<glm::vec3> pts = box_corners({2, 0, -1}, {5, 1.5f, 0});
  std::vector<FitView> views;
  std::vector<glm::dvec3> forwards;
  constexpr int kViews = 24;
  for (int k = 0; k < kViews; ++k) {
    forwards.push_back(turntable_forward(360.0 * k / kViews, 20.0));
    views.push_back(view_of(forwards.back(), pts));
  }
  const OrbitFit fit = fit_orbit(views, box_of(pts), kFov, kAspect, 0.1f);
  double largest = 0.0;
  for (const glm::dvec3& f : forwards) {
    const Reach r = reach(orbit_camera(fit, f, kFov), pts);
    EXPECT_LE(r.lim(), 1.0 / 1.1 + 1e-5);
    largest = std::max(largest, r.lim());
  }
  EXPECT_NEAR(largest, 1.0 / 1.1, 1e-4);
  // Tighter than the sphere around the box (what the camera did before).
  const Sphere s = box_of(pts).bounding_sphere();
  const Camera sphere_cam = turntable(s, 0.0f, 20.0f, kFov, kAspect, 0.1f);
  EXPECT_LT(fit.distance, glm::length(sphere_cam.to - sphere_cam.from));
}

// Degenerate subjects.
TEST(TightFraming, APointOrNothingIsFramedAsTheUnitSphere) {
  const glm::dvec3 f = turntable_forward(0.0, 0.0);
  const std::vector<glm::vec3> point{{1, 2, 3}};
  const FitView v = view_of(f, point);
  const OrbitFit fit = fit_orbit({&v, 1}, box_of(point), kFov, kAspect, 0.1f);
  const Camera sphere = frame_sphere(Sphere{glm::vec3(1, 2, 3), 0.0f}, kFov, kAspect, 0.1f);
  EXPECT_EQ(fit.target, glm::vec3(1, 2, 3));
  EXPECT_NEAR(fit.distance, glm::length(sphere.to - sphere.from), 1e-5);
  // No view saw anything (a model whose meshes are all hidden): the unit sphere at the origin.
  const FitView blind = make_fit_view(f, kFov, kAspect, 0.1f);
  const OrbitFit none = fit_orbit({&blind, 1}, Box{}, kFov, kAspect, 0.1f);
  EXPECT_EQ(none.target, glm::vec3(0.0f));
  EXPECT_NEAR(none.distance, fit.distance, 1e-5);
  const OrbitFit no_views = fit_orbit({}, Box{}, kFov, kAspect, 0.1f);
  EXPECT_EQ(no_views.distance, none.distance);
}

// A flat square lying in y = 0 seen edge-on (elevation 0): no height at all, the width frames it.
TEST(TightFraming, FlatSubjectSeenEdgeOnIsFramedByItsWidth) {
  const std::vector<glm::vec3> pts = box_corners({-1, 0, -1}, {1, 0, 1});
  const glm::dvec3 f = turntable_forward(0.0, 0.0);
  const FitView v = view_of(f, pts);
  const OrbitFit fit = fit_orbit({&v, 1}, box_of(pts), kFov, kAspect, 0.1f);
  ASSERT_TRUE(std::isfinite(fit.distance));
  const Reach r = reach(orbit_camera(fit, f, kFov), pts);
  EXPECT_NEAR(r.x, 1.0 / 1.1, 1e-5);
  EXPECT_NEAR(r.y, 0.0, 1e-6);
  // Turning around it: still finite, inside, reaching the margin.
  std::vector<FitView> views;
  for (int k = 0; k < 8; ++k) views.push_back(view_of(turntable_forward(45.0 * k, 0.0), pts));
  const OrbitFit turning = fit_orbit(views, box_of(pts), kFov, kAspect, 0.1f);
  double largest = 0.0;
  for (int k = 0; k < 8; ++k) {
    const Reach rk = reach(orbit_camera(turning, turntable_forward(45.0 * k, 0.0), kFov), pts);
    EXPECT_LE(rk.lim(), 1.0 / 1.1 + 1e-5);
    largest = std::max(largest, rk.lim());
  }
  EXPECT_NEAR(largest, 1.0 / 1.1, 1e-4);
}

// A segment seen end-on projects to a point: no extent can set the distance, so the near rule
// does (the nearest point kNearFraction · R in front of the eye), never the eye on the subject.
TEST(TightFraming, SegmentSeenEndOnKeepsTheNearDistance) {
  const std::vector<glm::vec3> pts{{0, 0, -2}, {0, 0, 2}};
  const glm::dvec3 f = turntable_forward(0.0, 0.0);  // +Z: along the segment
  const FitView v = view_of(f, pts);
  const OrbitFit fit = fit_orbit({&v, 1}, box_of(pts), kFov, kAspect, 0.1f);
  const Reach r = reach(orbit_camera(fit, f, kFov), pts);
  EXPECT_NEAR(r.min_depth, kNearFraction * 2.0, 1e-5);
  EXPECT_NEAR(r.lim(), 0.0, 1e-6);
}

// A very wide field of view would pull the eye into a wide box; the near rule keeps it out.
TEST(TightFraming, WideFieldOfViewKeepsTheEyeInFrontOfTheSubject) {
  const std::vector<glm::vec3> pts = box_corners({-4, -1, -1}, {4, 1, 1});
  const float fov = 170.0f;
  const glm::dvec3 f = turntable_forward(0.0, 0.0);
  const FitView v = view_of(f, pts, 0.1f, fov);
  const OrbitFit fit = fit_orbit({&v, 1}, box_of(pts), fov, kAspect, 0.1f);
  const Reach r = reach(orbit_camera(fit, f, fov), pts);
  const double radius = box_of(pts).bounding_sphere().radius;
  EXPECT_GE(r.min_depth, kNearFraction * radius - 1e-5);
  EXPECT_LE(r.lim(), 1.0 / 1.1 + 1e-5);
}

// Points given through a matrix give the same supports as the points mapped first.
TEST(TightFraming, TransformedExtendEqualsMappedPoints) {
  const std::vector<glm::vec3> object = box_corners({-1, -2, -3}, {1, 2, 3});
  glm::mat4 world_from_object(1.0f);
  world_from_object[0] = glm::vec4(0.0f, 2.0f, 0.0f, 0.0f);
  world_from_object[1] = glm::vec4(-1.0f, 0.0f, 0.0f, 0.0f);
  world_from_object[3] = glm::vec4(5.0f, 1.0f, -2.0f, 1.0f);
  FitView a = make_fit_view(turntable_forward(33.0, 15.0), kFov, kAspect, 0.1f);
  FitView b = a;
  a.extend(world_from_object, object);
  for (const glm::vec3& p : object) b.extend(glm::dvec3(world_from_object * glm::vec4(p, 1.0f)));
  for (int j = 0; j < FitView::kPlanes; ++j) EXPECT_NEAR(a.support[j], b.support[j], 1e-5) << j;
}

}  // namespace
}  // namespace xanim::render
