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
#include <numbers>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "render/cryptomatte.h"
#include "render/framebuffer.h"
#include "render/internal/scene_internal.h"
#include "render/renderer.h"

namespace xanim::render {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kMaxTile = 32;

// Sampling dimensions; each gets its own stratification key per pixel.
constexpr uint32_t kDimPixel = 1, kDimKeyLight = 2, kDimOcclusion = 3, kDimOpacity = 4,
                   kDimShadowOpacity = 5, kDimOcclusionOpacity = 6, kDimTime = 7;

// One camera time step of a camera-blurred render: the eye, the orientation (world_from_camera's
// rotation) and the field of view, interpolated per sample
// (camera_at, camera_rays.h).
struct CameraStep {
  glm::vec3 eye;
  glm::quat orientation;
  float vertical_fov_deg;
};

// The camera of one sample: the frame's (FrameContext) or, with camera motion, the one at the
// sample's time.
struct CameraView {
  glm::vec3 eye, right, up, forward;
  float tan_x, tan_y;
};

// Per-render constants shared read-only by all tiles.
struct FrameContext {
  const SceneData* scene = nullptr;
  RTCScene top = nullptr;
  int width = 0, height = 0, spp = 1;
  glm::vec3 eye, right, up, forward;
  float tan_x = 1.0f, tan_y = 1.0f;
  uint32_t frame_key = 0;
  // Which pattern every sampled dimension draws from (RenderSettings::sampler).
  sampling::Sampler sampler = sampling::Sampler::sobol;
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
  // Motion blur: something has more than one time step (the scene or the cameras), so each
  // sample draws its ray time, time_open + time_span * u (kDimTime). Else every ray is at time 0
  // and nothing of it is computed.
  bool motion = false;
  float time_open = 0.0f, time_span = 0.0f;
  // Camera motion: more than one camera step; each sample then sees through camera_at(time), and
  // eye/right/up/forward/tan_x/tan_y above are step 0's (unused by the samples).
  bool camera_motion = false;
  std::vector<CameraStep> cameras;
  float aspect = 1.0f;  // width / height
  // Adaptive sampling (RenderSettings::noise_threshold): off at 0.
  float noise_threshold = 0.0f;
};

struct Counters {
  uint64_t primary = 0, shadow = 0, occlusion = 0;
};

struct TileRect {
  int x0, y0, w, h;
};

// Renders tile `r` (at most kMaxTile x kMaxTile pixels) of the frame into `out` (already sized):
// every sample of every pixel, traced in packets of `packet_width` (16, 8, or 1 for single
// rays), resolved with 1 / spp; with a noise threshold, in rounds that each pixel leaves once its
// noise is below it, resolved with 1 / (its samples). `cryptomatte` is the calling thread's
// accumulator, null when the Cryptomatte AOV is off. Adds the rays it traced to `c`. Returns
// whether every pixel of the tile came out finite. Compiled for x86-64-v4, v3 and the baseline,
// picked by the CPU at load time.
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

// The camera a sample at ray time `time` sees through, with camera motion (f.camera_motion):
// between its two neighbouring camera steps, the eye moved linearly, the orientation by slerp and
// the field of view linearly.
inline CameraView camera_at(const FrameContext& f, float time) {
  const TimeSegment seg = time_segment(time, static_cast<unsigned>(f.cameras.size()));
  const CameraStep& a = f.cameras[seg.k];
  const CameraStep& b = f.cameras[seg.k + 1];
  CameraView v;
  v.eye = a.eye + (b.eye - a.eye) * seg.fraction;
  const glm::mat3 basis = glm::mat3_cast(glm::slerp(a.orientation, b.orientation, seg.fraction));
  v.right = basis[0];
  v.up = basis[1];
  v.forward = basis[2];
  const float fov = a.vertical_fov_deg + (b.vertical_fov_deg - a.vertical_fov_deg) * seg.fraction;
  v.tan_y = std::tan(fov * (std::numbers::pi_v<float> / 180.0f) * 0.5f);
  v.tan_x = v.tan_y * f.aspect;
  return v;
}

}  // namespace
}  // namespace xanim::render
