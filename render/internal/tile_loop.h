// SPDX-License-Identifier: MIT
// PRIVATE to render/: what render/renderer.cpp (settings, frame set-up, the parallel loop over
// tiles) hands to render/tile_loop.cpp (the tracing and shading of a tile): the per-render
// constants, a tile, the ray counters, and the tile loop's two entry points. The hot code itself
// is in the other render/internal/ headers, which only tile_loop.cpp includes.
//
// Only those two files include this header (each defines XANIM_RENDER_INTERNAL first); it
// refuses to compile anywhere else.
#pragma once

#ifndef XANIM_RENDER_INTERNAL
#error "render/internal/ headers are private to render/: include render/renderer.h instead"
#endif

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/glm.hpp>

#include "render/cryptomatte.h"
#include "render/framebuffer.h"
#include "render/internal/scene_internal.h"
#include "render/renderer.h"

namespace xanim::render {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kMaxTile = 32;

// Sampling dimensions; each gets its own stratification key per pixel.
constexpr uint32_t kDimPixel = 1, kDimKeyLight = 2, kDimOcclusion = 3, kDimOpacity = 4,
                   kDimShadowOpacity = 5, kDimOcclusionOpacity = 6;

// Per-render constants shared read-only by all tiles.
struct FrameContext {
  const SceneData* scene = nullptr;
  RTCScene top = nullptr;
  int width = 0, height = 0, spp = 1;
  glm::vec3 eye, right, up, forward;
  float tan_x = 1.0f, tan_y = 1.0f;
  uint32_t frame_key = 0;
  glm::vec3 key_dir, key_t, key_b, key_radiance;
  float key_cos_max = 1.0f;
  glm::vec3 fill_dir, fill_radiance;
  glm::vec3 rim_dir, rim_radiance;
  glm::vec3 sky;
  int ao_samples = 0;
  float ao_distance = 1.0f;
  Ground ground;
  glm::vec4 background;
  int max_layers = 0;
  // Some mesh carries the transparent-occlusion filter: occlusion rays need their keys.
  bool see_through = false;
  float eps = 1e-4f;
  bool aovs = false;
};

struct Counters {
  uint64_t primary = 0, shadow = 0, occlusion = 0;
};

struct TileRect {
  int x0, y0, w, h;
};

// Renders tile `r` (at most kMaxTile x kMaxTile pixels) of the frame into `out` (already sized):
// every sample of every pixel, traced in packets of `packet_width` (16, 8, or 1 for single
// rays), resolved with 1 / spp. `cryptomatte` is the calling thread's accumulator, null when the
// Cryptomatte AOV is off. Adds the rays it traced to `c`. Returns whether every pixel of the tile
// came out finite. Compiled for x86-64-v4, v3 and the baseline, picked by the CPU at load time.
bool render_tile(const FrameContext& f, const TileRect& r, int packet_width,
                 CryptomatteAccumulator* cryptomatte, Framebuffer& out, Counters& c);

// Every sample of pixel (x, y), inside the image, re-traced with single rays exactly as
// render_tile computes them, in sample order (trace_pixel in render/renderer.h).
std::vector<SampleTrace> trace_pixel_samples(const FrameContext& f, int x, int y);

// Used by both files; internal linkage, like the rest of the hot code.
namespace {

// std::fmax(0.0f, v) without the library call GCC emits for fmaxf on baseline x86-64: the same
// value for every v, NaN included (0), up to the sign of a zero result, which no use here can
// tell (1 - x is never -0 when rounding to nearest, and a -0 specular term adds nothing).
inline float max0(float v) {
  return v > 0.0f ? v : 0.0f;
}

// Duff et al. 2017, "Building an Orthonormal Basis, Revisited": branch-free and continuous
// except at n.z = 0's sign change, where it stays orthonormal.
inline void orthonormal_basis(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float c = n.x * n.y * a;
  t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
  b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}

}  // namespace
}  // namespace xanim::render
