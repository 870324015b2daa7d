// SPDX-License-Identifier: MIT
// Pinhole perspective camera and framing helpers.
//
// World space is D3D's left-handed space with +Y up. Camera space is left-handed too and is the
// OpenEXR/RenderMan camera space: origin at the eye, +X right, +Y up, +Z the viewing direction
// (objects in front have z > 0). Image space: pixel (0,0) is the top-left pixel, x grows right,
// y grows down, pixel centres sit at +0.5. So with the default camera (at -Z looking at +Z, up
// +Y) a point at +X lands in the right half of the image and a point at +Y in the top half.
//
// All matrices are GLM column-vector matrices (p' = M * p), named after the spaces they map:
// `camera_from_world` takes world points to camera space.
#pragma once

#include <optional>

#include <glm/glm.hpp>

#include "base/expected.h"

namespace xanim::render {

struct Camera {
  glm::vec3 from{0.0f, 0.0f, -5.0f};  // eye position, world space
  glm::vec3 to{0.0f, 0.0f, 0.0f};     // a point the eye looks at; must differ from `from`
  glm::vec3 up{0.0f, 1.0f, 0.0f};     // must not be parallel to to - from
  // Full vertical field of view in degrees, in (0, 179]. The horizontal field follows from the
  // image aspect ratio (width / height).
  float vertical_fov_deg = 40.0f;
};

struct Sphere {
  glm::vec3 center{0.0f};
  float radius = 1.0f;  // >= 0
};

// Checks finiteness, from != to, up not parallel to the view direction, and the fov range.
Expected<void> validate_camera(const Camera& camera);

// World to camera space (rigid, right/up/forward rows). Precondition: ValidateCamera is ok.
glm::mat4 camera_from_world(const Camera& camera);

// OpenEXR's worldToNDC as a column-vector matrix: multiply a homogeneous world point, divide by
// w and drop z to get NDC, where (0,0) is the top-left and (1,1) the bottom-right corner of the
// image. After the divide, z is 1 / camera depth. width, height > 0.
glm::mat4 ndc_from_world(const Camera& camera, int width, int height);

// Continuous pixel coordinates of a world point (the top-left corner of the image is (0,0),
// pixel centres at +0.5), or nullopt when the point is not in front of the camera.
std::optional<glm::vec2> project_to_pixel(const Camera& camera, int width, int height,
                                          const glm::vec3& world_point);

// A camera looking along `view_dir` (default +Z, i.e. from the front) at the sphere's centre,
// far enough away that the sphere grown by `margin` (a fraction of the radius, >= 0) fits
// inside both the vertical and the horizontal field of view. aspect = width / height > 0.
// A zero-radius sphere is treated as radius 1.
Camera frame_sphere(const Sphere& sphere, float vertical_fov_deg, float aspect, float margin,
                    const glm::vec3& view_dir = {0.0f, 0.0f, 1.0f});

// A camera orbiting the sphere's centre around the world +Y axis at the FrameSphere distance.
// azimuth 0 puts the camera at -Z (the front camera), 90 at +X, 180 at +Z. elevation in degrees,
// in (-89, 89); positive is above the centre, looking down. Lights attached to the camera (see
// renderer.h) orbit with it.
Camera turntable(const Sphere& sphere, float azimuth_deg, float elevation_deg,
                 float vertical_fov_deg, float aspect, float margin);

// The azimuth in degrees of frame `frame` of a turntable that makes one full turn every
// `frames_per_turn` frames (> 0), starting at `start_deg`. Frames past one turn keep turning.
float turntable_azimuth(int frame, int frames_per_turn, float start_deg = 0.0f);

}  // namespace xanim::render
