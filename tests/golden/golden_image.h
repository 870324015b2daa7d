// SPDX-License-Identifier: MIT
//
// Image side of the golden tests, through OpenImageIO: reading a rendered EXR (RGBA, the id
// AOV, the worldToNDC matrix), comparing two frames with idiff-style thresholds, and writing
// the report's PNGs.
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

struct Comparison {
  double max_error = 0.0;    // largest |new − ref| over R, G, B, A
  int max_x = 0, max_y = 0;  // where
  long failed_pixels = 0;    // pixels with a channel over thresholds.fail
  double failed_percent = 0.0;
  bool pass = false;
};
// RGBA of two frames of the same size (the caller checks the size).
Comparison compare(const ExrFrame& fresh, const ExrFrame& ref, const Thresholds& thresholds);

// The report's PNGs (8-bit sRGB over a checkerboard, so alpha reads). `diff` writes
// |a − b| × 16 of the RGBA values, opaque.
Expected<void> write_display_png(const std::string& path, const ExrFrame& frame);
Expected<void> write_diff_png(const std::string& path, const ExrFrame& a, const ExrFrame& b);

}  // namespace xanim::golden
