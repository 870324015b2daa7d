// SPDX-License-Identifier: MIT
// The pixels of one rendered frame and its optional AOVs.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace xanim::render {

// The id AOV value of pixels that show no instance.
inline constexpr uint32_t kNoInstanceId = 0xffffffffu;

// One rendered frame. Pixels are row-major from the top-left, index y * width + x.
struct Framebuffer {
  int width = 0;
  int height = 0;
  // Premultiplied linear RGBA; alpha is coverage (over the background).
  std::vector<glm::vec4> rgba;
  // AOVs, empty unless requested. They describe the nearest object surface any of the
  // pixel's samples hit (the ground plane is not an object):
  //   depth:  distance from the eye along the ray (world units), +inf where no object.
  //   normal: world-space unit shading normal, turned towards the eye; 0 where no object.
  //   id:     the instance's caller-supplied id; kNoInstanceId where no object.
  std::vector<float> depth;
  std::vector<glm::vec3> normal;
  std::vector<uint32_t> id;
};

}  // namespace xanim::render
