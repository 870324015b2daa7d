// SPDX-License-Identifier: MIT
// The pixels of one rendered frame and its optional AOVs.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "render/cryptomatte.h"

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
  // pixel's samples hit (nearest in view-axis depth; the ground plane is not an object):
  //   depth:  view-axis depth (world units): the distance from the eye to the surface point
  //           measured along the camera's forward axis, i.e. its camera-space z, not the
  //           distance along the ray (a plane facing the camera at distance d has depth d in
  //           every pixel, corners included); +inf where no object.
  //   normal: world-space unit shading normal, turned towards the eye; 0 where no object.
  //   id:     the instance's caller-supplied id; kNoInstanceId where no object.
  std::vector<float> depth;
  std::vector<glm::vec3> normal;
  std::vector<uint32_t> id;
  // The samples each pixel took (RenderSettings::aov_spp): with a noise threshold one of the
  // round ends of adaptive_round_end (render/renderer.h), from min(spp, 4) to spp, else spp
  // everywhere; as float for the EXR's "spp" channel.
  std::vector<float> spp;
  // Cryptomatte ranks (render/cryptomatte.h) of every pixel, over all its samples: the
  // coverage of each named instance (Scene::set_cryptomatte_id). Empty (0 x 0) unless
  // requested.
  CryptomatteImage cryptomatte;
};

}  // namespace xanim::render
