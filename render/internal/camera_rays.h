// SPDX-License-Identifier: MIT
// PRIVATE to render/: camera rays. A pixel's keys and sub-pixel jitter, the ray through a pixel
// position, single-ray intersection, the ground plane, and the Embree packet types (8 and 16
// wide) with the lane set-up every packet query shares.
//
// Only render/tile_loop.cpp includes this header (defining XANIM_RENDER_INTERNAL first); it
// refuses to compile anywhere else. Everything here has internal linkage (an unnamed namespace)
// on purpose: the compiler then inlines, clones and register-allocates it inside the three
// render_tile clones as if it were written in tile_loop.cpp, with tile_loop.cpp's compile options.
#pragma once

#ifndef XANIM_RENDER_INTERNAL
#error "render/internal/ headers are private to render/: include render/renderer.h instead"
#endif

#include <cmath>
#include <cstdint>
#include <numbers>

#include <embree3/rtcore.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "render/internal/scene_internal.h"
#include "render/internal/tile_loop.h"
#include "render/sampling.h"

namespace xanim::render {
namespace {

// An object intersection in the form both packet and single-ray paths produce.
struct Hit {
  float t = kInf;
  float u = 0.0f, v = 0.0f;
  glm::vec3 ng_object{0.0f};
  uint32_t prim = RTC_INVALID_GEOMETRY_ID;
  uint32_t instance = RTC_INVALID_GEOMETRY_ID;
  bool valid() const { return instance != RTC_INVALID_GEOMETRY_ID; }
};

// An Embree hit in the renderer's terms: which InstanceRecord, which triangle.
inline Hit make_hit(float t, float u, float v, const glm::vec3& ng_object, uint32_t prim,
                    uint32_t geom, uint32_t top) {
  Hit h;
  if (geom == RTC_INVALID_GEOMETRY_ID || top == RTC_INVALID_GEOMETRY_ID) return h;
  h.t = t;
  h.u = u;
  h.v = v;
  h.ng_object = ng_object;
  h.prim = prim;
  h.instance = instance_index(top, geom);
  return h;
}

Hit intersect1(const FrameContext& f, const glm::vec3& org, const glm::vec3& dir, float tnear,
               float time) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = org.x;
  rh.ray.org_y = org.y;
  rh.ray.org_z = org.z;
  rh.ray.tnear = tnear;
  rh.ray.dir_x = dir.x;
  rh.ray.dir_y = dir.y;
  rh.ray.dir_z = dir.z;
  rh.ray.time = time;
  rh.ray.tfar = kInf;
  rh.ray.mask = 0xffffffffu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(f.top, &ctx, &rh);
  return make_hit(rh.ray.tfar, rh.hit.u, rh.hit.v, glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z),
                  rh.hit.primID, rh.hit.geomID, rh.hit.instID[0]);
}

// Distance along the ray to the ground plane, or +inf when it is not hit from above.
float ground_distance(const FrameContext& f, const glm::vec3& org, const glm::vec3& dir) {
  if (f.ground.mode == GroundMode::none) return kInf;
  if (!(dir.y < 0.0f) || !(org.y > f.ground.height)) return kInf;
  return (f.ground.height - org.y) / dir.y;
}

// The camera ray through continuous pixel position (px, py).
glm::vec3 primary_direction(const FrameContext& f, float px, float py) {
  const float sx = (2.0f * px / static_cast<float>(f.width) - 1.0f) * f.tan_x;
  const float sy = (1.0f - 2.0f * py / static_cast<float>(f.height)) * f.tan_y;
  return glm::normalize(f.forward + sx * f.right + sy * f.up);
}

// The ray through continuous pixel position (px, py) of camera `v`, in primary_direction's
// operation order.
glm::vec3 view_direction(const FrameContext& f, const CameraView& v, float px, float py) {
  const float sx = (2.0f * px / static_cast<float>(f.width) - 1.0f) * v.tan_x;
  const float sy = (1.0f - 2.0f * py / static_cast<float>(f.height)) * v.tan_y;
  return glm::normalize(v.forward + sx * v.right + sy * v.up);
}

// The root of every random number of pixel (x, y) in this frame, each dimension hashed from it
// with its own kDim constant: a pixel's samples depend on (seed, frame, x, y) only, never on the
// tile, the thread or the packet that traces them.
inline uint32_t pixel_key(const FrameContext& f, int x, int y) {
  return sampling::hash(f.frame_key, static_cast<uint32_t>(x), static_cast<uint32_t>(y));
}

// The pixel-position pattern's keys under the frame's sampler.
inline sampling::Pattern2DKey jitter_key(const FrameContext& f, uint32_t pixel_key) {
  return sampling::pattern_2d_key(f.sampler, sampling::hash(pixel_key, kDimPixel));
}

inline glm::vec2 pixel_jitter(const FrameContext& f, const sampling::Pattern2DKey& key,
                              uint32_t sample) {
  const sampling::Sample2D s =
      sampling::pattern_2d(f.sampler, sample, static_cast<uint32_t>(f.spp), key);
  return glm::vec2(s.x, s.y);
}

// The ray-time pattern of a pixel: a dimension of its own, so that a sample's time is independent
// of its position in the pixel, its light and its occlusion rays.
inline sampling::Pattern1DKey time_key(const FrameContext& f, uint32_t pixel_key) {
  return sampling::pattern_1d_key(f.sampler, sampling::hash(pixel_key, kDimTime));
}

// Sample `sample`'s ray time: 0 without motion (nothing drawn), else a sampled point of the
// shutter's time range.
inline float sample_time(const FrameContext& f, const sampling::Pattern1DKey& key,
                         uint32_t sample) {
  if (!f.motion) return 0.0f;
  return f.time_open +
         f.time_span * sampling::pattern_1d(f.sampler, sample, static_cast<uint32_t>(f.spp), key);
}

// The Embree packet types by width, and the pixel block a packet of camera rays covers: 4x2 or
// 4x4, as square as the width allows, since rays of neighbouring pixels cross mostly the same
// BVH nodes and a square block keeps them closest (the packet is traced as coherent).
template <int N>
struct Packet;
template <>
struct Packet<8> {
  using RayHit = RTCRayHit8;
  using Ray = RTCRay8;
  static constexpr int kW = 4, kH = 2;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect8(valid, s, c, r);
  }
  static void occluded(const int* valid, RTCScene s, RTCIntersectContext* c, Ray* r) {
    rtcOccluded8(valid, s, c, r);
  }
};
template <>
struct Packet<16> {
  using RayHit = RTCRayHit16;
  using Ray = RTCRay16;
  static constexpr int kW = 4, kH = 4;
  static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RayHit* r) {
    rtcIntersect16(valid, s, c, r);
  }
  static void occluded(const int* valid, RTCScene s, RTCIntersectContext* c, Ray* r) {
    rtcOccluded16(valid, s, c, r);
  }
};

// One lane of an Embree packet: a ray from `org` along `dir` over [0, tfar], its id the lane.
// A lane that carries no ray gets tfar = -inf (an empty interval) and finite data: emulated
// packet widths ignore `valid = 0` and treat tnear <= tfar as live (render-anchors §4).
// set_ray_segment: only the origin, direction and tfar, the fields that change between queries.
template <typename RayN>
inline void set_ray_segment(RayN& ray, int lane, const glm::vec3& org, const glm::vec3& dir,
                            float tfar) {
  ray.org_x[lane] = org.x;
  ray.org_y[lane] = org.y;
  ray.org_z[lane] = org.z;
  ray.dir_x[lane] = dir.x;
  ray.dir_y[lane] = dir.y;
  ray.dir_z[lane] = dir.z;
  ray.tfar[lane] = tfar;
}
template <typename RayN>
inline void set_ray_lane(RayN& ray, int lane, const glm::vec3& org, const glm::vec3& dir,
                         float tfar) {
  set_ray_segment(ray, lane, org, dir, tfar);
  ray.tnear[lane] = 0.0f;
  ray.time[lane] = 0.0f;
  ray.mask[lane] = 0xffffffffu;
  ray.id[lane] = static_cast<unsigned>(lane);
  ray.flags[lane] = 0;
}

}  // namespace
}  // namespace xanim::render
