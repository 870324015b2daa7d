// SPDX-License-Identifier: MIT
// PRIVATE to render/: the light rays, the key light's shadow rays and the sky's ambient-occlusion
// rays. Their directions and pass-or-block keys, the hand-over of those keys to Embree's
// occlusion filter (transparent_occlusion_filter, render/tile_loop.cpp), and occlusion queries
// one by one (occluded1) or as packets over a packet's lanes (OcclusionPacket).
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

#include "render/internal/camera_rays.h"
#include "render/internal/sample_lanes.h"
#include "render/internal/tile_loop.h"
#include "render/sampling.h"

namespace xanim::render {
namespace {

// The pass-or-block keys of the occlusion rays this thread is tracing, indexed by ray id (0 for
// a single ray, the lane for a packet), read by transparent_occlusion_filter; null outside
// occlusion queries. Embree runs a query and its filter calls on the calling thread, so a
// thread-local reaches the filter without extending Embree's context (whose `filter` field
// Embree reserves for context filters: setting it on a scene without
// RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION trips an assert in Debian's build). Anyone tracing
// Scene::embree_scene() directly leaves it null and sees every surface as opaque.
thread_local const uint32_t* occlusion_ray_keys = nullptr;

class ScopedOcclusionKeys {
 public:
  explicit ScopedOcclusionKeys(const uint32_t* keys) : saved_(occlusion_ray_keys) {
    occlusion_ray_keys = keys;
  }
  ~ScopedOcclusionKeys() { occlusion_ray_keys = saved_; }
  ScopedOcclusionKeys(const ScopedOcclusionKeys&) = delete;
  ScopedOcclusionKeys& operator=(const ScopedOcclusionKeys&) = delete;

 private:
  const uint32_t* saved_;
};

// `key` drives the pass-or-block choices at partly transparent surfaces (one random number per
// ray and surface, see transparent_occlusion_filter). `time`: the camera ray's (render/renderer.h).
bool occluded1(const FrameContext& f, const glm::vec3& org, const glm::vec3& dir, float tfar,
               uint32_t key, float time) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  // Opaque scenes skip the hand-over entirely (no filter would read it).
  const ScopedOcclusionKeys scoped_keys(f.see_through ? &key : nullptr);
  RTCRay ray;
  ray.org_x = org.x;
  ray.org_y = org.y;
  ray.org_z = org.z;
  ray.tnear = 0.0f;
  ray.dir_x = dir.x;
  ray.dir_y = dir.y;
  ray.dir_z = dir.z;
  ray.time = time;
  ray.tfar = tfar;
  ray.mask = 0xffffffffu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(f.top, &ctx, &ray);
  // Embree marks an occluded ray by setting tfar to -inf.
  return ray.tfar < 0.0f;
}

// The cosine and sine of 2 pi y, a disc point's angle: sampling::unit_circle with the Sobol
// sampler; libm's with the stratified one, whose images are then those of xanim before issue
// 25, bit for bit.
inline sampling::UnitCircle disc_angle(const FrameContext& f, float y) {
  if (f.sampler == sampling::Sampler::sobol) return sampling::unit_circle(y);
  const float phi = 2.0f * std::numbers::pi_v<float> * y;
  return sampling::UnitCircle{std::cos(phi), std::sin(phi)};
}

// The key light's shadow-ray direction for this sample: the light's centre for hard shadows,
// else a sampled point of its disc (the frame's sampler).
// (key_disc_direction maps the pattern's point onto the disc.)
inline glm::vec3 key_disc_direction(const FrameContext& f, sampling::Sample2D s) {
  const float cos_theta = 1.0f - s.x * (1.0f - f.key_cos_max);
  const float sin_theta = std::sqrt(max0(1.0f - cos_theta * cos_theta));
  const sampling::UnitCircle a = disc_angle(f, s.y);
  return cos_theta * f.key_dir + sin_theta * (a.cos * f.key_t + a.sin * f.key_b);
}
glm::vec3 key_ray_direction(const FrameContext& f, uint32_t pixel_key, uint32_t sample) {
  if (!(f.key_cos_max < 1.0f)) return f.key_dir;
  return key_disc_direction(
      f, sampling::pattern_2d(
             f.sampler, sample, static_cast<uint32_t>(f.spp),
             sampling::pattern_2d_key(f.sampler, sampling::hash(pixel_key, kDimKeyLight))));
}

// The pattern keys of sampling::pattern_2d_lanes for the frame's sampler and the N patterns `keys`
// (lanes N to kLanes padded with key 0, whose points nobody reads).
template <int N>
[[gnu::always_inline]] inline void pattern_lane_keys(const FrameContext& f, const uint32_t* keys,
                                                     sampling::Pattern2DLanes& out) {
  static_assert(N <= sampling::kLanes);
  for (int l = 0; l < sampling::kLanes; ++l) {
    const sampling::Pattern2DKey k = sampling::pattern_2d_key(f.sampler, l < N ? keys[l] : 0u);
    out.key[l] = k.key;
    out.x_key[l] = k.x_key;
    out.y_key[l] = k.y_key;
  }
}

// disc_angle of ys[l] for the lanes `want` asks for: with the Sobol sampler every lane's, in one
// vectorised loop; with the stratified one libm's, one lane at a time, and 1 and 0 for the
// lanes not asked.
template <int N>
[[gnu::always_inline]] inline void disc_angles(const FrameContext& f, const float* ys,
                                               const int32_t* want, float* cosines, float* sines) {
  if (f.sampler == sampling::Sampler::sobol) {
    for (int l = 0; l < N; ++l) {
      const sampling::UnitCircle a = sampling::unit_circle(ys[l]);
      cosines[l] = a.cos;
      sines[l] = a.sin;
    }
    return;
  }
  for (int l = 0; l < N; ++l) {
    cosines[l] = 1.0f;
    sines[l] = 0.0f;
  }
  for (int l = 0; l < N; ++l) {
    if (!want[l]) continue;
    const float phi = 2.0f * std::numbers::pi_v<float> * ys[l];
    cosines[l] = std::cos(phi);
    sines[l] = std::sin(phi);
  }
}

// The key light's and the sky's pattern keys of a packet's pixels (pattern_lane_keys of the
// dimension keys kDimKeyLight and kDimOcclusion). They depend on the pixel only, so a packet
// tracer makes them once per tile: hashed again every sample (three hashes of each lane's key
// for Sobol), they were a tenth of a spaceport frame's CPU.
struct LightPatternKeys {
  sampling::Pattern2DLanes key_light, sky;
};
template <int N>
[[gnu::always_inline]] inline void light_pattern_keys(const FrameContext& f,
                                                      const uint32_t* pixel_keys,
                                                      LightPatternKeys& out) {
  uint32_t key_light[N], sky[N];
  for (int l = 0; l < N; ++l) {
    key_light[l] = sampling::hash(pixel_keys[l], kDimKeyLight);
    sky[l] = sampling::hash(pixel_keys[l], kDimOcclusion);
  }
  pattern_lane_keys<N>(f, key_light, out.key_light);
  pattern_lane_keys<N>(f, sky, out.sky);
}

// key_ray_direction for the N lanes of a packet, set for the lanes `want` asks for (the others
// keep theirs), bit for bit: each lane's pattern point drawn over all lanes at once
// (pattern_2d_lanes of the lanes' keys `lane_keys`, LightPatternKeys::key_light; one lane at a
// time, the draws were a fifth of tiny.x's CPU time), then the disc's sines and cosines
// (disc_angles), then key_disc_direction's arithmetic over all lanes in its operation order.
// Soft shadows only (f.key_cos_max < 1).
template <int N>
[[gnu::always_inline]] inline void key_ray_directions(const FrameContext& f,
                                                      const sampling::Pattern2DLanes& lane_keys,
                                                      uint32_t sample, const int32_t* want,
                                                      Vec3Array<N>& dir) {
  alignas(64) float xs[sampling::kLanes], ys[sampling::kLanes];
  sampling::pattern_2d_lanes(f.sampler, sample, static_cast<uint32_t>(f.spp), lane_keys, xs, ys);
  alignas(64) float cosines[N], sines[N];
  disc_angles<N>(f, ys, want, cosines, sines);
  const glm::vec3 kd = f.key_dir, kt = f.key_t, kb = f.key_b;
  for (int l = 0; l < N; ++l) {
    const float cos_theta = 1.0f - xs[l] * (1.0f - f.key_cos_max);
    const float sin_theta = std::sqrt(max0(1.0f - cos_theta * cos_theta));
    const float c = cosines[l], sn = sines[l];
    const float x = cos_theta * kd.x + sin_theta * (c * kt.x + sn * kb.x);
    const float y = cos_theta * kd.y + sin_theta * (c * kt.y + sn * kb.y);
    const float z = cos_theta * kd.z + sin_theta * (c * kt.z + sn * kb.z);
    dir.x[l] = want[l] ? x : dir.x[l];
    dir.y[l] = want[l] ? y : dir.y[l];
    dir.z[l] = want[l] ? z : dir.z[l];
  }
}

// The pass-or-block keys of a sample's shadow ray and of its occlusion ray `ray` (0 in opaque
// scenes, whose filter never reads them).
inline uint32_t shadow_ray_key(const FrameContext& f, uint32_t pixel_key, uint32_t sample) {
  return f.see_through ? sampling::hash(pixel_key, sample, kDimShadowOpacity) : 0u;
}
inline uint32_t sky_ray_key(const FrameContext& f, uint32_t pixel_key, uint32_t ray) {
  return f.see_through ? sampling::hash(pixel_key, ray, kDimOcclusionOpacity) : 0u;
}

// Occlusion ray j of lane i's sky term (cosine-distributed around ns): false when the direction
// is closed without tracing (into the surface, or the ground nearer than ao_distance). A stratified
// point of the unit disc lifted onto the hemisphere (Malley's method) is cosine-distributed, so
// the plain fraction of open rays estimates the cosine-weighted sky visibility that the sky term
// multiplies in, with no weight per ray.
// (sky_disc_direction lifts the pattern's point u; sky_ray_directions below does all of it for
// every lane of a packet at once.)
template <int N>
bool sky_disc_direction(const FrameContext& f, const SampleLanes<N>& s, int i, sampling::Sample2D u,
                        glm::vec3& dir) {
  const float r = std::sqrt(u.x);
  const sampling::UnitCircle a = disc_angle(f, u.y);
  dir = r * a.cos * s.sky_t.at(i) + r * a.sin * s.sky_b.at(i) +
        std::sqrt(max0(1.0f - u.x)) * s.ns.at(i);
  // A shading normal tilted away from the geometric one can send rays into the surface.
  if (glm::dot(dir, s.ng.at(i)) <= 0.0f) return false;
  return !(ground_distance(f, s.p_off.at(i), dir) < f.ao_distance);
}
template <int N>
bool sky_ray_direction(const FrameContext& f, const SampleLanes<N>& s, int i, uint32_t sample,
                       uint32_t j, glm::vec3& dir) {
  const uint32_t n = static_cast<uint32_t>(f.ao_samples);
  const uint32_t total = n * static_cast<uint32_t>(f.spp);
  return sky_disc_direction(f, s, i,
                            sampling::pattern_2d(f.sampler, sample * n + j, total,
                                                 sampling::pattern_2d_key(f.sampler, s.sky_key[i])),
                            dir);
}
// Occlusion ray j of every lane of a packet that has sky rays, bit for bit sky_ray_direction:
// the lanes' points drawn at once from their pattern keys (LightPatternKeys::sky),
// the sines and cosines (disc_angles), the rest over all lanes in sky_disc_direction's operation
// order. ask[l] says whether lane l traces its ray (it has sky rays and the direction is open).
template <int N>
[[gnu::always_inline]] inline void sky_ray_directions(const FrameContext& f,
                                                      const SampleLanes<N>& s,
                                                      const sampling::Pattern2DLanes& keys,
                                                      uint32_t sample, uint32_t j, int32_t* ask,
                                                      Vec3Array<N>& dir) {
  const uint32_t n = static_cast<uint32_t>(f.ao_samples);
  alignas(64) float ux[sampling::kLanes], uy[sampling::kLanes];
  sampling::pattern_2d_lanes(f.sampler, sample * n + j, n * static_cast<uint32_t>(f.spp), keys, ux,
                             uy);
  alignas(64) float cosines[N], sines[N];
  disc_angles<N>(f, uy, s.sky_rays, cosines, sines);
  const bool ground = f.ground.mode != GroundMode::none;
  for (int l = 0; l < N; ++l) {
    const float r = std::sqrt(ux[l]);
    const float a = r * cosines[l], b = r * sines[l], c = std::sqrt(max0(1.0f - ux[l]));
    const float x = (a * s.sky_t.x[l] + b * s.sky_b.x[l]) + c * s.ns.x[l];
    const float y = (a * s.sky_t.y[l] + b * s.sky_b.y[l]) + c * s.ns.y[l];
    const float z = (a * s.sky_t.z[l] + b * s.sky_b.z[l]) + c * s.ns.z[l];
    dir.x[l] = x;
    dir.y[l] = y;
    dir.z[l] = z;
    const bool above = (x * s.ng.x[l] + y * s.ng.y[l]) + z * s.ng.z[l] > 0.0f;
    // ground_distance, over the lanes.
    const float org_y = s.p_off.y[l];
    const bool hits_ground = ground & (y < 0.0f) & (org_y > f.ground.height);
    const float t_ground = hits_ground ? (f.ground.height - org_y) / y : kInf;
    ask[l] = s.sky_rays[l] & above & !(t_ground < f.ao_distance);
  }
}

// Occlusion queries gathered over a packet's samples: each lane that asks gets its ray; lanes
// that do not ask stay empty. Fewer than kPacketOcclusionMin rays go one by one, which is
// cheaper than a packet traversal for a few live lanes (the verdicts agree up to the same rare
// grazing rounding as packet and single camera rays).
constexpr int kPacketOcclusionMin = 3;

template <int N>
class OcclusionPacket {
 public:
  // The Embree packet is filled in place. Only the origin, direction and tfar of a lane change
  // between queries (Embree writes nothing else of an occlusion ray); the other fields are set
  // here once, and every lane without a ray is an empty interval with finite data.
  OcclusionPacket() {
    for (int lane = 0; lane < N; ++lane) {
      valid_[lane] = 0;
      keys_[lane] = 0;
      set_ray_lane(ray_, lane, glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 1.0f), -kInf);
    }
  }
  // Empties every lane.
  void clear() {
    for (int lane = 0; lane < N; ++lane) {
      valid_[lane] = 0;
      ray_.tfar[lane] = -kInf;
    }
    count_ = 0;
  }
  // Gives `lane` a ray from `org` along `dir` over [0, tfar], with pass-or-block key `key`.
  void add(int lane, const glm::vec3& org, const glm::vec3& dir, float tfar, uint32_t key) {
    valid_[lane] = -1;
    set_ray_segment(ray_, lane, org, dir, tfar);
    keys_[lane] = key;
    ++count_;
  }
  // Gives every lane whose `ask` is 1 a ray from org along dir over [0, tfar], and empties the
  // others, in one vectorised pass; the asking lanes' keys are then set with set_key (read only
  // in see-through scenes).
  void fill(const int32_t* ask, const Vec3Array<N>& org, const Vec3Array<N>& dir, float tfar) {
    int count = 0;
    for (int lane = 0; lane < N; ++lane) {
      valid_[lane] = ask[lane] ? -1 : 0;
      set_ray_segment(ray_, lane, org.at(lane), dir.at(lane), ask[lane] ? tfar : -kInf);
      count += ask[lane];
    }
    count_ = count;
  }
  void set_key(int lane, uint32_t key) { keys_[lane] = key; }
  // Motion blur: every lane's ray time (its camera ray's), kept until the next call (Embree writes
  // no ray's time, and clear() and fill() leave it).
  void set_times(const float* time) {
    for (int lane = 0; lane < N; ++lane) ray_.time[lane] = time[lane];
  }
  int count() const { return count_; }
  // Traces the lanes given a ray since the last clear() or fill().
  void trace(const FrameContext& f) {
    if (count_ == 0) return;
    if (count_ < kPacketOcclusionMin) {
      for (int lane = 0; lane < N; ++lane) {
        if (!valid_[lane]) continue;
        if (occluded1(f, glm::vec3(ray_.org_x[lane], ray_.org_y[lane], ray_.org_z[lane]),
                      glm::vec3(ray_.dir_x[lane], ray_.dir_y[lane], ray_.dir_z[lane]),
                      ray_.tfar[lane], keys_[lane], ray_.time[lane])) {
          ray_.tfar[lane] = -kInf;  // as Embree marks an occluded ray
        }
      }
      return;
    }
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);  // incoherent: secondary rays
    const ScopedOcclusionKeys scoped_keys(f.see_through ? keys_ : nullptr);
    Packet<N>::occluded(valid_, f.top, &ctx, &ray_);
  }
  // After trace(), for a lane given a ray: whether something blocks it.
  bool blocked(int lane) const { return ray_.tfar[lane] < 0.0f; }
  // Whether `lane` was given a ray since the last clear() or fill().
  bool asked(int lane) const { return valid_[lane] != 0; }

 private:
  alignas(64) typename Packet<N>::Ray ray_;
  alignas(64) int valid_[N];
  int count_ = 0;
  uint32_t keys_[N];  // indexed by lane, which is the ray id the filter reads
};

}  // namespace
}  // namespace xanim::render
