// SPDX-License-Identifier: MIT
#include "render/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>

namespace xanim::render {
namespace {

// floor(v) within [0, last]; v may be huge or infinite (a point projected from near the eye).
int first_index(float v, int last) {
  return static_cast<int>(std::clamp(std::floor(v), 0.0f, static_cast<float>(last)));
}
int last_index(float v, int last) {
  return static_cast<int>(std::clamp(std::ceil(v), -1.0f, static_cast<float>(last)));
}

bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A point in camera space projected: continuous pixel coordinates and view-axis depth.
struct Projected {
  glm::vec2 pixel;
  float z;
};

struct Projection {
  glm::mat4 camera_from_world;
  float fx = 0, fy = 0, cx = 0, cy = 0;
  float footprint_per_z = 0;  // world size of a pixel at depth 1

  Projection(const Camera& camera, int width, int height) {
    camera_from_world = render::camera_from_world(camera);
    const float tan_y = std::tan(glm::radians(camera.vertical_fov_deg) * 0.5f);
    const float tan_x = tan_y * static_cast<float>(width) / static_cast<float>(height);
    // ndc_from_world's projection (camera.h) in pixels.
    fx = 0.5f * static_cast<float>(width) / tan_x;
    fy = -0.5f * static_cast<float>(height) / tan_y;
    cx = 0.5f * static_cast<float>(width);
    cy = 0.5f * static_cast<float>(height);
    footprint_per_z = 2.0f * tan_y / static_cast<float>(height);
  }
  glm::vec3 to_camera(const glm::vec3& world) const {
    return glm::vec3(camera_from_world * glm::vec4(world, 1.0f));
  }
  Projected project(const glm::vec3& c) const {
    return {{cx + fx * c.x / c.z, cy + fy * c.y / c.z}, c.z};
  }
};

// The per-pixel coverage of one layer and the test each candidate pixel must pass.
class Coverage {
 public:
  Coverage(const Framebuffer& frame, const OverlayLayer& layer, const Projection& projection)
      : frame_(frame),
        layer_(layer),
        projection_(projection),
        cover_(static_cast<std::size_t>(frame.width) * frame.height, 0.0f) {}

  // Coverage `c` at pixel (x, y) by a point at view-axis depth z.
  void add(int x, int y, float c, float z) {
    if (c <= 0.0f) return;
    const std::size_t i = static_cast<std::size_t>(y) * frame_.width + x;
    if (layer_.depth_test) {
      const float surface = frame_.depth[i];
      const float slack =
          layer_.depth_bias + layer_.depth_bias_px * projection_.footprint_per_z * z;
      if (!(z <= surface + slack)) return;  // +inf surfaces pass any finite z
    }
    cover_[i] = std::max(cover_[i], std::min(c, 1.0f));
  }

  void segment(const Projected& p0, const Projected& p1, float half_width) {
    const float reach = half_width + 0.5f;  // beyond it a pixel centre gets no coverage
    const glm::vec2 d = p1.pixel - p0.pixel;
    const float length2 = glm::dot(d, d);
    const float y_lo = std::min(p0.pixel.y, p1.pixel.y) - reach;
    const float y_hi = std::max(p0.pixel.y, p1.pixel.y) + reach;
    const int row_first = first_index(y_lo - 0.5f, frame_.height - 1);
    const int row_last = last_index(y_hi - 0.5f, frame_.height - 1);
    for (int y = row_first; y <= row_last; ++y) {
      const float yc = static_cast<float>(y) + 0.5f;
      // The columns whose centres can be within `reach` of the segment on this row.
      float x_lo = std::min(p0.pixel.x, p1.pixel.x) - reach;
      float x_hi = std::max(p0.pixel.x, p1.pixel.x) + reach;
      if (std::fabs(d.y) > 1e-6f) {
        const float s0 = std::clamp((yc - reach - p0.pixel.y) / d.y, 0.0f, 1.0f);
        const float s1 = std::clamp((yc + reach - p0.pixel.y) / d.y, 0.0f, 1.0f);
        const float xa = p0.pixel.x + d.x * s0, xb = p0.pixel.x + d.x * s1;
        // The band of a slanted line is wider than `reach` along a row.
        const float widen = reach * std::sqrt(length2) / std::fabs(d.y);
        x_lo = std::max(x_lo, std::min(xa, xb) - widen);
        x_hi = std::min(x_hi, std::max(xa, xb) + widen);
      }
      const int col_first = first_index(x_lo - 0.5f, frame_.width - 1);
      const int col_last = last_index(x_hi - 0.5f, frame_.width - 1);
      for (int x = col_first; x <= col_last; ++x) {
        const glm::vec2 c(static_cast<float>(x) + 0.5f, yc);
        const float s =
            length2 > 0.0f ? std::clamp(glm::dot(c - p0.pixel, d) / length2, 0.0f, 1.0f) : 0.0f;
        const float distance = glm::length(c - (p0.pixel + s * d));
        // 1/z is linear in the image along the projected segment.
        const float z = 1.0f / ((1.0f - s) / p0.z + s / p1.z);
        add(x, y, half_width + 0.5f - distance, z);
      }
    }
  }

  void composite(Framebuffer& frame) const {
    const glm::vec3 c = layer_.color;
    for (std::size_t i = 0; i < cover_.size(); ++i) {
      const float a = cover_[i];
      if (a <= 0.0f) continue;
      glm::vec4& p = frame.rgba[i];
      p = glm::vec4(c * a + glm::vec3(p) * (1.0f - a), a + p.a * (1.0f - a));
    }
  }

 private:
  const Framebuffer& frame_;
  const OverlayLayer& layer_;
  const Projection& projection_;
  std::vector<float> cover_;
};

Expected<void> check_layer(const Framebuffer& frame, const OverlayLayer& layer) {
  const std::size_t pixels = static_cast<std::size_t>(frame.width) * frame.height;
  if (frame.width <= 0 || frame.height <= 0 || frame.rgba.size() != pixels) {
    return unexpected("overlay: the frame has no pixels, or not width x height of them");
  }
  if (layer.depth_test && frame.depth.size() != pixels) {
    return unexpected("overlay: a depth-tested layer needs the frame's depth (aov_depth)");
  }
  if (!finite3(layer.color) || glm::any(glm::lessThan(layer.color, glm::vec3(0.0f)))) {
    return unexpected("overlay: the colour must be finite and >= 0");
  }
  if (!(layer.line_width_px > 0.0f && std::isfinite(layer.line_width_px)) ||
      !(layer.dot_radius_px > 0.0f && std::isfinite(layer.dot_radius_px))) {
    return unexpected("overlay: line width and dot radius must be > 0");
  }
  if (!(layer.depth_bias >= 0.0f && std::isfinite(layer.depth_bias)) ||
      !(layer.depth_bias_px >= 0.0f && std::isfinite(layer.depth_bias_px))) {
    return unexpected("overlay: depth biases must be >= 0");
  }
  return ok();
}

}  // namespace

Expected<void> draw_overlay(Framebuffer& frame, const Camera& camera, const OverlayLayer& layer) {
  if (auto checked = check_layer(frame, layer); !checked) return checked;
  if (auto valid = validate_camera(camera); !valid) {
    return unexpected(valid.error().with_context("overlay"));
  }
  const Projection projection(camera, frame.width, frame.height);
  Coverage coverage(frame, layer, projection);
  const float half_width = 0.5f * layer.line_width_px;
  for (const OverlaySegment& s : layer.segments) {
    if (!finite3(s.a) || !finite3(s.b)) continue;
    glm::vec3 a = projection.to_camera(s.a), b = projection.to_camera(s.b);
    if (a.z < kOverlayNear && b.z < kOverlayNear) continue;
    // Clipped at the near distance, so every drawn point is in front of the eye.
    if (a.z < kOverlayNear) a = a + (b - a) * ((kOverlayNear - a.z) / (b.z - a.z));
    if (b.z < kOverlayNear) b = b + (a - b) * ((kOverlayNear - b.z) / (a.z - b.z));
    coverage.segment(projection.project(a), projection.project(b), half_width);
  }
  for (const glm::vec3& dot : layer.dots) {
    if (!finite3(dot)) continue;
    const glm::vec3 c = projection.to_camera(dot);
    if (c.z < kOverlayNear) continue;
    const Projected p = projection.project(c);
    // A dot is a segment of no length: the same coverage rule with the radius.
    coverage.segment(p, p, layer.dot_radius_px);
  }
  coverage.composite(frame);
  return ok();
}

}  // namespace xanim::render
