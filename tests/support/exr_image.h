// SPDX-License-Identifier: MIT
// EXRs read back with OpenEXR itself (not with the renderer's reader), for the tests of what
// the pipeline and the CLI write: pixels, Z and id channels, attributes.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace xanim::test_support {

struct ExrImage {
  int width = 0, height = 0;
  std::vector<std::array<float, 4>> rgba;
  std::vector<float> z;      // empty unless the file has Z
  std::vector<uint32_t> id;  // empty unless the file has id
  std::vector<std::string> channels;
  std::map<std::string, std::string> attributes;  // string/int/double ones, as text
  bool has_world_to_camera = false;
  bool has_world_to_ndc = false;
};

// Reads an EXR's data window; nullopt, with OpenEXR's message in `error` when given, if it
// cannot.
std::optional<ExrImage> read_exr(const std::filesystem::path& path, std::string* error = nullptr);

double coverage(const ExrImage& image);  // sum of alpha
// Alpha-weighted mean of the pixel centres (x, y), in pixels from the top-left; (-1, -1) when
// the image has no alpha.
glm::dvec2 alpha_centroid(const ExrImage& image);

}  // namespace xanim::test_support
