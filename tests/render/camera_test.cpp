// SPDX-License-Identifier: MIT
#include "render/camera.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace xanim::render {
namespace {

TEST(CameraValidity, RejectsDegenerateCameras) {
  EXPECT_TRUE(validate_camera(Camera{}).has_value());
  Camera c;
  c.to = c.from;
  EXPECT_NE(validate_camera(c).error().message.find("same point"), std::string::npos);
  c = Camera{};
  c.up = glm::vec3(0.0f);
  EXPECT_FALSE(validate_camera(c).has_value());
  c.up = glm::vec3(0.0f, 0.0f, 2.0f);  // parallel to the view direction
  EXPECT_NE(validate_camera(c).error().message.find("parallel"), std::string::npos);
  c = Camera{};
  c.from.x = NAN;
  EXPECT_FALSE(validate_camera(c).has_value());
  for (float fov : {0.0f, -10.0f, 180.0f, NAN}) {
    c = Camera{};
    c.vertical_fov_deg = fov;
    EXPECT_FALSE(validate_camera(c).has_value()) << fov;
  }
}

TEST(CameraProjection, DefaultFrontCameraIsLeftHandedYUp) {
  const Camera c;  // at -Z looking at the origin
  const glm::vec2 right = *project_to_pixel(c, 100, 50, glm::vec3(1, 0, 0));
  const glm::vec2 up = *project_to_pixel(c, 100, 50, glm::vec3(0, 1, 0));
  const glm::vec2 centre = *project_to_pixel(c, 100, 50, glm::vec3(0, 0, 0));
  EXPECT_NEAR(centre.x, 50.0f, 1e-4f);
  EXPECT_NEAR(centre.y, 25.0f, 1e-4f);
  EXPECT_GT(right.x, 50.0f);
  EXPECT_NEAR(right.y, 25.0f, 1e-4f);
  EXPECT_LT(up.y, 25.0f);
  // Behind the eye: no projection.
  EXPECT_FALSE(project_to_pixel(c, 100, 50, glm::vec3(0, 0, -10)).has_value());
  // Camera space: +Z is forward, so the origin is at depth 5.
  const glm::vec4 p = camera_from_world(c) * glm::vec4(0, 0, 0, 1);
  EXPECT_NEAR(p.z, 5.0f, 1e-5f);
}

TEST(CameraProjection, NdcCornersMatchTheFieldOfView) {
  Camera c;
  c.vertical_fov_deg = 90.0f;  // tan = 1
  const glm::mat4 ndc_from_world = render::ndc_from_world(c, 200, 100);
  // At depth 5 the top edge is y = 5 and the right edge x = 10 (aspect 2).
  const glm::vec4 top_right = ndc_from_world * glm::vec4(10, 5, 0, 1);
  EXPECT_NEAR(top_right.x / top_right.w, 1.0f, 1e-5f);
  EXPECT_NEAR(top_right.y / top_right.w, 0.0f, 1e-5f);
  const glm::vec4 bottom_left = ndc_from_world * glm::vec4(-10, -5, 0, 1);
  EXPECT_NEAR(bottom_left.x / bottom_left.w, 0.0f, 1e-5f);
  EXPECT_NEAR(bottom_left.y / bottom_left.w, 1.0f, 1e-5f);
  EXPECT_NEAR(bottom_left.z / bottom_left.w, 1.0f / 5.0f, 1e-6f);
}

TEST(CameraFraming, FrameSphereFitsTheNarrowerFieldWithMargin) {
  const Sphere s{glm::vec3(1, 2, 3), 2.0f};
  for (float aspect : {0.5f, 1.0f, 16.0f / 9.0f}) {
    const Camera c = frame_sphere(s, 40.0f, aspect, 0.1f);
    ASSERT_TRUE(validate_camera(c).has_value());
    EXPECT_EQ(c.to, s.center);
    EXPECT_LT(c.from.z, s.center.z);  // front camera
    const float half_y = 20.0f * std::numbers::pi_v<float> / 180.0f;
    const float half_min = std::fmin(half_y, std::atan(std::tan(half_y) * aspect));
    EXPECT_NEAR(glm::length(c.from - s.center), 2.2f / std::sin(half_min), 1e-4f);
    // Every silhouette point of the sphere projects inside the image.
    const int h = 100, w = static_cast<int>(std::lround(100 * aspect));
    for (int k = 0; k < 16; ++k) {
      const float a = 2.0f * std::numbers::pi_v<float> * k / 16.0f;
      const glm::vec3 p = s.center + 2.0f * glm::vec3(std::cos(a), std::sin(a), 0.0f);
      const glm::vec2 px = *project_to_pixel(c, w, h, p);
      EXPECT_GE(px.x, 0.0f);
      EXPECT_LE(px.x, static_cast<float>(w));
      EXPECT_GE(px.y, 0.0f);
      EXPECT_LE(px.y, static_cast<float>(h));
    }
  }
}

TEST(CameraFraming, TurntableOrbitsAroundY) {
  const Sphere s{glm::vec3(0, 1, 0), 1.0f};
  const Camera front = turntable(s, 0.0f, 0.0f, 40.0f, 1.0f, 0.0f);
  EXPECT_NEAR(front.from.x, 0.0f, 1e-4f);
  EXPECT_LT(front.from.z, 0.0f);
  EXPECT_NEAR(front.from.y, 1.0f, 1e-4f);
  const Camera side = turntable(s, 90.0f, 0.0f, 40.0f, 1.0f, 0.0f);
  EXPECT_GT(side.from.x, 1.0f);
  EXPECT_NEAR(side.from.z, 0.0f, 1e-4f);
  const Camera high = turntable(s, 0.0f, 30.0f, 40.0f, 1.0f, 0.0f);
  EXPECT_GT(high.from.y, 1.0f);
  EXPECT_NEAR(glm::length(high.from - s.center), glm::length(front.from - s.center), 1e-4f);
  EXPECT_TRUE(validate_camera(high).has_value());

  EXPECT_FLOAT_EQ(turntable_azimuth(0, 48), 0.0f);
  EXPECT_FLOAT_EQ(turntable_azimuth(12, 48), 90.0f);
  EXPECT_FLOAT_EQ(turntable_azimuth(48, 48), 0.0f);
  EXPECT_FLOAT_EQ(turntable_azimuth(-12, 48, 10.0f), 280.0f);
}

}  // namespace
}  // namespace xanim::render
