// SPDX-License-Identifier: MIT
// Overlays: lines and dots in world space drawn over a traced frame (a skeleton, a wireframe),
// after the renderer, as a pass of their own. render/ knows nothing of bones or meshes here:
// the caller hands over world-space segments and points (the pipeline makes them from the posed
// frames: joint positions, posed triangles' edges).
//
// Each layer is drawn with analytic anti-aliasing: a pixel's coverage by a segment is
//   clamp(width / 2 + 0.5 - d, 0, 1)
// with d the distance from the pixel centre to the projected segment (a dot: to its centre, with
// the radius for width / 2), the largest coverage of any of the layer's segments and dots that
// passes the depth test at that pixel. The layer's colour is then composited over the frame's
// premultiplied RGBA with that coverage (rgb = c·cov + rgb·(1 − cov), a = cov + a·(1 − cov)). So
// a pixel is a pure function of the frame, the camera, the layer and the pixel: the order of the
// segments, the thread count and the tile size change nothing.
//
// Depth test: a segment's point at a pixel is the point of the segment nearest the pixel centre
// in the image, its view-axis depth z interpolated perspective-correctly (1/z is linear along the
// projected segment). It is drawn there when
//   z <= surface + bias + bias_px · footprint(z)
// with `surface` the frame's view-axis depth at that pixel (Framebuffer::depth: the nearest
// object surface any sample hit, +inf where none), footprint(z) the world size of a pixel at
// depth z (z · 2·tan(fov/2) / height). Wireframe edges lie on the surfaces they outline, so they
// need a bias to survive their own surface; bones run inside the body and are hidden by it
// unless drawn without the test (x-ray). Segments are clipped at the near distance kOverlayNear
// in front of the eye; what lies behind the eye is not drawn.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "base/expected.h"
#include "render/camera.h"
#include "render/framebuffer.h"

namespace xanim::render {

// Segments and dots closer to the eye than this (world units, along the view axis) are clipped.
inline constexpr float kOverlayNear = 1e-4f;

struct OverlaySegment {
  glm::vec3 a{0.0f}, b{0.0f};  // world space
};

struct OverlayLayer {
  std::vector<OverlaySegment> segments;
  std::vector<glm::vec3> dots;  // world-space centres
  glm::vec3 color{1.0f};        // linear RGB, >= 0
  float line_width_px = 1.0f;   // > 0, of the segments
  float dot_radius_px = 2.0f;   // > 0, of the dots
  bool depth_test = true;       // false: drawn over everything (x-ray)
  float depth_bias = 0.0f;      // world units, >= 0
  float depth_bias_px = 0.0f;   // pixel footprints at the segment's depth, >= 0
};

// Draws `layer` over `frame` as `camera` sees it (the camera the frame was traced with). With
// depth_test, frame.depth must hold the frame's view-axis depth (RenderSettings::aov_depth).
// Non-finite points are skipped. Errors: a frame without pixels, a depth-tested layer on a frame
// without depth, or layer values out of range; the frame is unchanged then.
Expected<void> draw_overlay(Framebuffer& frame, const Camera& camera, const OverlayLayer& layer);

}  // namespace xanim::render
