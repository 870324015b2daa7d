// SPDX-License-Identifier: MIT
//
// Image side of the golden tests' analytic checks, through OpenImageIO: reading a rendered EXR
// (RGBA, the id AOV, the worldToNDC matrix), projecting, id masks. Comparing frames with their
// references and the report's PNGs are render/image_compare.h's, shared with `xanim check`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "base/expected.h"
#include "tests/golden/golden_cases.h"

namespace xanim::golden {

struct ExrFrame {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;   // premultiplied linear, 4 per pixel, row-major from the top-left
  std::vector<uint32_t> id;  // empty when the file has no id channel
  std::optional<glm::mat4> ndc_from_world;  // the file's worldToNDC (column-vector form)
};

// Fills `out` with the frame, or fails with a message naming the file.
Expected<void> read_exr(const std::string& path, ExrFrame& out);

// Pixel coordinates (top-left corner (0, 0), pixel centres at +0.5) of a world point through
// the frame's worldToNDC.
glm::dvec2 project(const glm::mat4& ndc_from_world, int width, int height, const glm::dvec3& p);

struct Mask {
  long pixels = 0;
  glm::dvec2 centroid{0.0};  // mean of the pixel centres; only when pixels > 0
};
// The pixels whose id is `id`.
Mask id_mask(const ExrFrame& frame, uint32_t id);

double coverage(const ExrFrame& frame);  // mean alpha

}  // namespace xanim::golden
