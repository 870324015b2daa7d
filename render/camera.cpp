// SPDX-License-Identifier: MIT
#include "render/camera.h"

#include <cassert>
#include <cmath>
#include <numbers>
#include <string>

namespace xanim::render {
namespace {

float radians(float deg) {
  return deg * (std::numbers::pi_v<float> / 180.0f);
}

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

struct Basis {
  glm::vec3 right, up, forward;
};

Basis make_basis(const Camera& camera) {
  Basis b;
  b.forward = glm::normalize(camera.to - camera.from);
  // cross(up, forward) is +X for up = +Y and forward = +Z: in a left-handed world this is the
  // viewer's right, so no sign flip is needed relative to the usual right-handed formula.
  b.right = glm::normalize(glm::cross(camera.up, b.forward));
  b.up = glm::cross(b.forward, b.right);
  return b;
}

}  // namespace

Expected<void> validate_camera(const Camera& camera) {
  if (!finite(camera.from) || !finite(camera.to) || !finite(camera.up)) {
    return unexpected("camera: from/to/up must be finite");
  }
  const glm::vec3 view = camera.to - camera.from;
  const float view_len = glm::length(view);
  if (!(view_len > 0.0f)) return unexpected("camera: from and to are the same point");
  const float up_len = glm::length(camera.up);
  if (!(up_len > 0.0f)) return unexpected("camera: up is zero");
  const float sin_angle = glm::length(glm::cross(view / view_len, camera.up / up_len));
  if (!(sin_angle > 1e-4f)) return unexpected("camera: up is parallel to the view direction");
  if (!(camera.vertical_fov_deg > 0.0f && camera.vertical_fov_deg <= 179.0f)) {
    return unexpected("camera: vertical_fov_deg " + std::to_string(camera.vertical_fov_deg) +
                      " outside (0, 179]");
  }
  return ok();
}

glm::mat4 camera_from_world(const Camera& camera) {
  assert(ValidateCamera(camera).has_value());
  const Basis b = make_basis(camera);
  glm::mat4 m(1.0f);
  // Rows of the rotation are the camera axes; glm indexes [column][row].
  for (int c = 0; c < 3; ++c) {
    m[c][0] = b.right[c];
    m[c][1] = b.up[c];
    m[c][2] = b.forward[c];
  }
  m[3][0] = -glm::dot(b.right, camera.from);
  m[3][1] = -glm::dot(b.up, camera.from);
  m[3][2] = -glm::dot(b.forward, camera.from);
  return m;
}

glm::mat4 ndc_from_world(const Camera& camera, int width, int height) {
  assert(width > 0 && height > 0);
  const float tan_y = std::tan(radians(camera.vertical_fov_deg) * 0.5f);
  const float tan_x = tan_y * static_cast<float>(width) / static_cast<float>(height);
  // Homogeneous form of ndc = (0.5 + 0.5 x / (z tan_x), 0.5 - 0.5 y / (z tan_y)) with w = z.
  glm::mat4 ndc_from_camera(0.0f);
  ndc_from_camera[0][0] = 0.5f / tan_x;
  ndc_from_camera[2][0] = 0.5f;
  ndc_from_camera[1][1] = -0.5f / tan_y;
  ndc_from_camera[2][1] = 0.5f;
  ndc_from_camera[3][2] = 1.0f;
  ndc_from_camera[2][3] = 1.0f;
  return ndc_from_camera * camera_from_world(camera);
}

std::optional<glm::vec2> project_to_pixel(const Camera& camera, int width, int height,
                                          const glm::vec3& world_point) {
  const glm::vec4 p = ndc_from_world(camera, width, height) * glm::vec4(world_point, 1.0f);
  if (!(p.w > 0.0f)) return std::nullopt;
  return glm::vec2(p.x / p.w * static_cast<float>(width), p.y / p.w * static_cast<float>(height));
}

Camera frame_sphere(const Sphere& sphere, float vertical_fov_deg, float aspect, float margin,
                    const glm::vec3& view_dir) {
  assert(aspect > 0.0f && margin >= 0.0f && vertical_fov_deg > 0.0f);
  const float radius = sphere.radius > 0.0f ? sphere.radius : 1.0f;
  const float half_y = radians(vertical_fov_deg) * 0.5f;
  const float half_x = std::atan(std::tan(half_y) * aspect);
  const float half_min = std::fmin(half_y, half_x);
  // The sphere's silhouette cone has half-angle asin(r / d); it must fit inside the narrower
  // half field of view.
  const float distance = radius * (1.0f + margin) / std::sin(half_min);
  Camera camera;
  camera.vertical_fov_deg = vertical_fov_deg;
  camera.to = sphere.center;
  camera.from = sphere.center - glm::normalize(view_dir) * distance;
  camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
  if (glm::length(glm::cross(glm::normalize(view_dir), camera.up)) < 1e-3f) {
    // Looking straight down or up: any horizontal up keeps the camera well defined.
    camera.up = glm::vec3(0.0f, 0.0f, 1.0f);
  }
  return camera;
}

Camera turntable(const Sphere& sphere, float azimuth_deg, float elevation_deg,
                 float vertical_fov_deg, float aspect, float margin) {
  assert(elevation_deg > -89.0f && elevation_deg < 89.0f);
  const float az = radians(azimuth_deg);
  const float el = radians(elevation_deg);
  const glm::vec3 eye_dir(std::sin(az) * std::cos(el), std::sin(el), -std::cos(az) * std::cos(el));
  return frame_sphere(sphere, vertical_fov_deg, aspect, margin, -eye_dir);
}

float turntable_azimuth(int frame, int frames_per_turn, float start_deg) {
  assert(frames_per_turn > 0);
  // Reduce the frame first so long sequences do not lose precision in the float product.
  const int in_turn = ((frame % frames_per_turn) + frames_per_turn) % frames_per_turn;
  return start_deg + 360.0f * static_cast<float>(in_turn) / static_cast<float>(frames_per_turn);
}

}  // namespace xanim::render
