// SPDX-License-Identifier: MIT
// The tile loop: every sample of a tile's pixels, in packets of camera rays with their shadow
// and occlusion rays as packets too (PacketTracer), or with single rays, shaded over the
// packet's lanes (render/internal/lane_shading.h) and accumulated per pixel; render_tile is
// compiled three times, for x86-64-v4, v3 and the baseline. Also the single-ray re-trace of one
// pixel (trace_pixel) and the occlusion filter Embree calls for see-through meshes, which read
// the ray keys this file's occlusion queries hand over.
#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include "render/cryptomatte.h"
#include "render/internal/camera_rays.h"
#include "render/internal/lane_shading.h"
#include "render/internal/light_rays.h"
#include "render/internal/sample_lanes.h"
#include "render/internal/scene_internal.h"
#include "render/internal/tile_loop.h"
#include "render/renderer.h"
#include "render/sampling.h"

namespace xanim::render {
namespace {

// One camera sample with single rays throughout, left in lane 0 of `s`: the single-ray path,
// and what trace_pixel re-traces.
void trace_sample_single(const FrameContext& f, const glm::vec3& dir, const Hit& hit,
                         uint32_t pixel_key, uint32_t sample, Counters& c, SingleLane& s) {
  s.dir.set(0, dir);
  resolve_camera_ray(f, hit, pixel_key, sample, 0, c, s);
  prepare_lanes(f, &pixel_key, nullptr, sample, s);
  float key_visibility = 0.0f;
  if (s.key_ray[0]) {
    ++c.shadow;
    key_visibility = occluded1(f, s.p_off.at(0), s.key_dir.at(0), kInf,
                               shadow_ray_key(f, pixel_key, sample), s.time[0])
                         ? 0.0f
                         : 1.0f;
  }
  int open = 0;
  if (s.sky_rays[0]) {
    const uint32_t n = static_cast<uint32_t>(f.ao_samples);
    for (uint32_t j = 0; j < n; ++j) {
      glm::vec3 dir_j;
      if (!sky_ray_direction(f, s, 0, sample, j, dir_j)) continue;
      ++c.occlusion;
      if (!occluded1(f, s.p_off.at(0), dir_j, f.ao_distance,
                     sky_ray_key(f, pixel_key, sample * n + j), s.time[0])) {
        ++open;
      }
    }
  }
  shade_lanes(f, &key_visibility, &open, s);
}

// Per-tile state, on the stack: no heap traffic per pixel. Indexed y * kMaxTile + x.
// `cryptomatte` is the worker thread's accumulator, null when the Cryptomatte AOV is off.
struct TileAccum {
  // The colour, as planes: a packet row adds to consecutive pixels with vector adds.
  Vec3Array<kMaxTile * kMaxTile> rgb;
  alignas(64) float alpha[kMaxTile * kMaxTile];
  float depth[kMaxTile * kMaxTile];
  glm::vec3 normal[kMaxTile * kMaxTile];
  uint32_t id[kMaxTile * kMaxTile];
  // Per pixel, for every sample pass: its random-number key and its jitter pattern's keys.
  uint32_t pixel_key[kMaxTile * kMaxTile];
  sampling::Pattern2DKey jitter_key[kMaxTile * kMaxTile];
  // Motion blur only: the ray-time pattern's keys (time_key).
  sampling::Pattern1DKey time_key[kMaxTile * kMaxTile];
  // Adaptive sampling only (FrameContext::noise_threshold): the sums of the squares of each
  // pixel's samples, the samples it has taken, and whether it takes more (0 or 1).
  Vec3Array<kMaxTile * kMaxTile> sq_rgb;
  alignas(64) float sq_alpha[kMaxTile * kMaxTile];
  int32_t samples[kMaxTile * kMaxTile];
  int32_t active[kMaxTile * kMaxTile];
  CryptomatteAccumulator* cryptomatte = nullptr;
};

// RenderSettings::noise_threshold's test of a pixel after n >= 2 samples, whose colour sums are
// `sum` and the sums of their squares `sq`: the standard error of the mean from the samples'
// variance. Not the difference between the mean and the mean of the even-indexed half (Cycles'
// estimate): with a low-discrepancy sampler both halves are stratified alike, so a penumbra
// pixel's halves agree exactly (4 of 8 lit and 2 of the 4 even ones) and it would stop at the
// first pass. The variance is blind to stratification, so it overstates what is left with
// Sobol: conservative. A NaN anywhere keeps the pixel sampling.
inline bool pixel_converged(const glm::vec4& sum, const glm::vec4& sq, int n, float threshold) {
  const float inv_n = 1.0f / static_cast<float>(n);
  const glm::vec4 mean = sum * inv_n;
  // Unbiased variance over n, the mean's: (E[x^2] - E[x]^2) * n / (n - 1) / n.
  const glm::vec4 var =
      glm::max(sq * inv_n - mean * mean, glm::vec4(0.0f)) * (1.0f / static_cast<float>(n - 1));
  const float noise = std::sqrt(var.r) + std::sqrt(var.g) + std::sqrt(var.b) + std::sqrt(var.a);
  return noise < threshold * (1e-4f + std::sqrt(max0(mean.r + mean.g + mean.b)));
}

// Whether a pixel of `n` < spp samples (a round's end, renderer.h's adaptive_round_end) is quiet
// there, below the threshold. A pixel stops once its whole block is quiet.
inline bool adaptive_quiet(const FrameContext& f, const glm::vec4& sum, const glm::vec4& sq,
                           int n) {
  return pixel_converged(sum, sq, n, f.noise_threshold);
}

// The camera ray of one sample of the single-ray path at continuous pixel position `position`, its
// time already in s.time[0]: the frame's camera, or with camera motion the one at that time, whose
// eye and axis the lane then records.
glm::vec3 single_camera_ray(const FrameContext& f, const glm::vec2& position, SingleLane& s,
                            glm::vec3& org) {
  if (!f.camera_motion) {
    org = f.eye;
    return primary_direction(f, position.x, position.y);
  }
  const CameraView view = camera_at(f, s.time[0]);
  org = view.eye;
  s.eye.set(0, view.eye);
  s.forward.set(0, view.forward);
  return view_direction(f, view, position.x, position.y);
}

// Adds the AOVs of lane i of `s` to pixel `local` of the tile (its colour is added apart).
template <int N>
inline void accumulate_aovs(TileAccum& acc, int local, const SampleLanes<N>& s, int i, bool aovs) {
  if (s.kind[i] != SampleKind::surface) return;  // no object: no id, no depth
  // Box filter: every sample weighs 1, resolved with 1 / spp like the colour. Samples arrive
  // in sample order for each pixel (render_tile), which the accumulator's sums need.
  if (acc.cryptomatte != nullptr && s.cryptomatte_id_bits[i] != 0) {
    acc.cryptomatte->add(local, s.cryptomatte_id_bits[i], 1.0f);
  }
  if (aovs && s.depth[i] < acc.depth[local]) {
    acc.depth[local] = s.depth[i];
    acc.normal[local] = s.ns.at(i);
    acc.id[local] = s.id[i];
  }
}

// Sample `sample` of pixel (px, py), whose keys are `key`, `jitter` and `time` (pixel_key,
// jitter_key, time_key), with single rays, left in lane 0 of `s`; the camera ray's position and
// direction go to `position` and `dir`, its time to s.time[0]. The same calls a packet lane makes,
// one ray at a time: trace_pixel re-traces a pixel this way and matches what render writes with
// PacketMode::single bit for bit (renderer.h).
void trace_pixel_sample(const FrameContext& f, int px, int py, uint32_t key,
                        const sampling::Pattern2DKey& jitter, const sampling::Pattern1DKey& time,
                        uint32_t sample, Counters& c, SingleLane& s, glm::vec2& position,
                        glm::vec3& dir) {
  const glm::vec2 j = pixel_jitter(f, jitter, sample);
  position = glm::vec2(static_cast<float>(px) + j.x, static_cast<float>(py) + j.y);
  s.time[0] = sample_time(f, time, sample);
  glm::vec3 org;
  dir = single_camera_ray(f, position, s, org);
  ++c.primary;
  trace_sample_single(f, dir, intersect1(f, org, dir, 0.0f, s.time[0]), key, sample, c, s);
}

// Sample `sample` of every pixel of the tile with single rays (PacketMode::single, and CPUs whose
// Embree traces neither 8- nor 16-wide packets natively), added to `acc`. kAdaptive: only of the
// pixels still active, with the sums of squares too.
template <bool kAdaptive>
void trace_tile_single(const FrameContext& f, const TileRect& r, uint32_t sample, TileAccum& acc,
                       Counters& c, SingleLane& s) {
  for (int y = 0; y < r.h; ++y) {
    for (int x = 0; x < r.w; ++x) {
      const int i = y * kMaxTile + x;
      if constexpr (kAdaptive) {
        if (!acc.active[i]) continue;
      }
      glm::vec2 position;
      glm::vec3 dir;
      trace_pixel_sample(f, r.x0 + x, r.y0 + y, acc.pixel_key[i], acc.jitter_key[i],
                         acc.time_key[i], sample, c, s, position, dir);
      acc.rgb.x[i] += s.rgb.x[0];
      acc.rgb.y[i] += s.rgb.y[0];
      acc.rgb.z[i] += s.rgb.z[0];
      acc.alpha[i] += s.alpha[0];
      if constexpr (kAdaptive) {
        acc.sq_rgb.x[i] += s.rgb.x[0] * s.rgb.x[0];
        acc.sq_rgb.y[i] += s.rgb.y[0] * s.rgb.y[0];
        acc.sq_rgb.z[i] += s.rgb.z[0] * s.rgb.z[0];
        acc.sq_alpha[i] += s.alpha[0] * s.alpha[0];
      }
      accumulate_aovs(acc, i, s, 0, f.aovs);
    }
  }
}

// Traces a tile's samples in packets of N camera rays (Packet<N>::kW x kH pixels), with their
// shadow and occlusion rays as packets too. Made once per tile: what every sample pass of a
// packet shares (its pixels, their keys, the camera-ray packet's constant fields) is set up once,
// and the lanes' scratch is initialised once.
template <int N>
class PacketTracer {
 public:
  // `acc` holds the tile's pixel and jitter keys. Always inlined, like the rest of the tracer:
  // out of line, it is the baseline x86-64 copy (with light_pattern_keys, 4 % of a 1-spp
  // frame's render time).
  [[gnu::always_inline]] PacketTracer(const FrameContext& f, const TileRect& r,
                                      const TileAccum& acc)
      : f_(f), lanes_() {
    // COHERENT only for the camera rays: neighbouring pixels' rays cross the same BVH nodes, as the
    // Embree docs expect of primary rays; the shadow and occlusion packets keep the default
    // incoherent context (light_rays.h).
    rtcInitIntersectContext(&ctx_);
    ctx_.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int lane = 0; lane < N; ++lane) {
      // Every lane starts finite and empty (tfar = -inf), so a lane past the tile's edge is safe
      // even where Embree emulates the packet width and ignores `valid` (render-anchors §4).
      set_ray_lane(rh_.ray, lane, f.eye, glm::vec3(0.0f, 0.0f, 1.0f), -kInf);
      lanes_.key_dir.set(lane, f.key_dir);  // soft shadows overwrite it per sample
    }
    for (int by = 0; by < r.h; by += P::kH) {
      for (int bx = 0; bx < r.w; bx += P::kW) {
        PacketPixels& p = packets_[packet_count_++];
        for (int row = 0; row < P::kH; ++row) p.row_start[row] = (by + row) * kMaxTile + bx;
        for (int lane = 0; lane < N; ++lane) {
          const int x = bx + lane % P::kW, y = by + lane / P::kW;
          const bool active = x < r.w && y < r.h;
          p.valid[lane] = active ? -1 : 0;
          p.local[lane] = active ? y * kMaxTile + x : -1;
          p.keys[lane] = active ? acc.pixel_key[p.local[lane]] : 0u;
          p.x[lane] = static_cast<float>(r.x0 + x);
          p.y[lane] = static_cast<float>(r.y0 + y);
          // An inactive lane computes some pixel's jitter, unused.
          const sampling::Pattern2DKey& k = acc.jitter_key[active ? p.local[lane] : 0];
          p.jitter_keys.key[lane] = k.key;
          p.jitter_keys.x_key[lane] = k.x_key;
          p.jitter_keys.y_key[lane] = k.y_key;
          const sampling::Pattern1DKey& tk = acc.time_key[active ? p.local[lane] : 0];
          p.time_keys[lane] = tk.key;
          p.time_perm_keys[lane] = tk.perm_key;
        }
        for (int lane = N; lane < sampling::kLanes; ++lane) {
          p.jitter_keys.key[lane] = p.jitter_keys.x_key[lane] = p.jitter_keys.y_key[lane] = 0;
          p.time_keys[lane] = p.time_perm_keys[lane] = 0;
        }
        light_pattern_keys<N>(f, p.keys, p.light_keys);
      }
    }
  }
  PacketTracer(const PacketTracer&) = delete;
  PacketTracer& operator=(const PacketTracer&) = delete;

  // Sample `sample` of every pixel of the tile, added to `acc`. kAdaptive: only of the pixels
  // still active (acc.active), the others' lanes masked, with the sums of squares too.
  template <bool kAdaptive>
  [[gnu::always_inline]] void trace(uint32_t sample, TileAccum& acc, Counters& c);

 private:
  using P = Packet<N>;
  // The pixels of one packet: lane i is pixel (x[i], y[i]), tile index local[i], pixel key
  // keys[i]; lanes past the tile's edge are not valid.
  struct PacketPixels {
    alignas(64) int valid[N];
    int local[N];
    uint32_t keys[N];
    alignas(64) float x[N];
    alignas(64) float y[N];
    sampling::Pattern2DLanes jitter_keys;
    // Motion blur only: the lanes' ray-time pattern keys (time_key), padded to kLanes.
    uint32_t time_keys[sampling::kLanes], time_perm_keys[sampling::kLanes];
    LightPatternKeys light_keys;  // the lanes' key-light and sky patterns
    int row_start[P::kH];         // the tile index of each packet row's first pixel
  };
  static constexpr int kMaxPackets = (kMaxTile / P::kW) * (kMaxTile / P::kH);

  // Motion blur: the time of sample `sample` in every lane of packet `p` (camera, shadow and AO
  // rays alike), and with camera motion each lane's camera ray from its camera at that time
  // through its jittered pixel position (jitter_x, jitter_y by lane), replacing the frame
  // camera's ray set up before.
  void set_motion(const PacketPixels& p, uint32_t sample, const float* jitter_x,
                  const float* jitter_y) {
    const FrameContext& f = f_;
    SampleLanes<N>& s = lanes_;
    alignas(64) float u[sampling::kLanes];
    sampling::pattern_1d_lanes(f.sampler, sample, static_cast<uint32_t>(f.spp), p.time_keys,
                               p.time_perm_keys, u);
    for (int lane = 0; lane < N; ++lane) {
      s.time[lane] = f.time_open + f.time_span * u[lane];
      rh_.ray.time[lane] = s.time[lane];
    }
    occlusion_.set_times(s.time);
    if (!f.camera_motion) return;
    for (int lane = 0; lane < N; ++lane) {
      const CameraView view = camera_at(f, s.time[lane]);
      const glm::vec3 dir =
          view_direction(f, view, p.x[lane] + jitter_x[lane], p.y[lane] + jitter_y[lane]);
      s.dir.set(lane, dir);
      s.eye.set(lane, view.eye);
      s.forward.set(lane, view.forward);
      rh_.ray.org_x[lane] = view.eye.x;
      rh_.ray.org_y[lane] = view.eye.y;
      rh_.ray.org_z[lane] = view.eye.z;
      rh_.ray.dir_x[lane] = dir.x;
      rh_.ray.dir_y[lane] = dir.y;
      rh_.ray.dir_z[lane] = dir.z;
    }
  }

  const FrameContext& f_;
  RTCIntersectContext ctx_;
  alignas(64) typename P::RayHit rh_;
  SampleLanes<N> lanes_;
  Vec3Array<N> sky_dir_{};  // the packet's occlusion rays of one round
  OcclusionPacket<N> occlusion_;
  PacketPixels packets_[kMaxPackets];
  int packet_count_ = 0;
};

template <int N>
template <bool kAdaptive>
[[gnu::always_inline]] inline void PacketTracer<N>::trace(uint32_t sample, TileAccum& acc,
                                                          Counters& c) {
  const FrameContext& f = f_;
  SampleLanes<N>& s = lanes_;
  const float width = static_cast<float>(f.width), height = static_cast<float>(f.height);
  static_assert(N <= sampling::kLanes);
  alignas(64) float jitter_x[sampling::kLanes], jitter_y[sampling::kLanes];
  for (int packet = 0; packet < packet_count_; ++packet) {
    const PacketPixels& p = packets_[packet];
    const int* valid = p.valid;
    // Adaptive: the lanes of pixels that stopped are masked like those past the tile's edge (tfar
    // -inf below, finite ray, valid 0: render-anchors §4), and a packet of stopped pixels only is
    // skipped.
    alignas(64) int active_lanes[N];
    if constexpr (kAdaptive) {
      int any = 0;
      for (int lane = 0; lane < N; ++lane) {
        active_lanes[lane] = p.valid[lane] && acc.active[p.local[lane]] ? -1 : 0;
        any |= active_lanes[lane];
      }
      if (!any) continue;
      valid = active_lanes;
    }
    const int* local = p.local;
    const uint32_t* keys = p.keys;
    sampling::pattern_2d_lanes(f.sampler, sample, static_cast<uint32_t>(f.spp), p.jitter_keys,
                               jitter_x, jitter_y);
    // The camera rays of the whole packet at once, in the operation order of
    // primary_direction (so a lane's ray is bit for bit the single-ray path's): a loop over
    // lanes the compiler vectorises, with no per-ray divide or square root latency chain.
    for (int lane = 0; lane < N; ++lane) {
      const float px = p.x[lane] + jitter_x[lane], py = p.y[lane] + jitter_y[lane];
      const float sx = (2.0f * px / width - 1.0f) * f.tan_x;
      const float sy = (1.0f - 2.0f * py / height) * f.tan_y;
      const float dx = f.forward.x + sx * f.right.x + sy * f.up.x;
      const float dy = f.forward.y + sx * f.right.y + sy * f.up.y;
      const float dz = f.forward.z + sx * f.right.z + sy * f.up.z;
      const float inv_len = 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
      s.dir.x[lane] = rh_.ray.dir_x[lane] = dx * inv_len;
      s.dir.y[lane] = rh_.ray.dir_y[lane] = dy * inv_len;
      s.dir.z[lane] = rh_.ray.dir_z[lane] = dz * inv_len;
      // tfar is rewritten every sample because Embree shortens it to the hit distance; geomID and
      // instID are reset because a miss leaves them as the last hit wrote them.
      rh_.ray.tfar[lane] = valid[lane] ? kInf : -kInf;
      rh_.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
      rh_.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
    }
    if (f.motion) set_motion(p, sample, jitter_x, jitter_y);
    P::intersect(valid, f.top, &ctx_, &rh_);

    uint64_t camera_rays = 0;  // a local: ++c.primary went through memory for every lane
    for (int lane = 0; lane < N; ++lane) {
      if (!valid[lane]) {
        s.kind[lane] = SampleKind::background;
        continue;
      }
      ++camera_rays;
      const Hit hit =
          make_hit(rh_.ray.tfar[lane], rh_.hit.u[lane], rh_.hit.v[lane],
                   glm::vec3(rh_.hit.Ng_x[lane], rh_.hit.Ng_y[lane], rh_.hit.Ng_z[lane]),
                   rh_.hit.primID[lane], rh_.hit.geomID[lane], rh_.hit.instID[0][lane]);
      resolve_camera_ray(f, hit, keys[lane], sample, lane, c, s);
    }
    c.primary += camera_rays;
    prepare_lanes(f, keys, &p.light_keys, sample, s);

    // The key light's shadow rays of the whole packet in one occlusion packet: the lanes that ask
    // for one get a ray, the rest stay empty intervals.
    occlusion_.fill(s.key_ray, s.p_off, s.key_dir, kInf);
    if (f.see_through) {
      for (int lane = 0; lane < N; ++lane) {
        if (s.key_ray[lane]) occlusion_.set_key(lane, shadow_ray_key(f, keys[lane], sample));
      }
    }
    c.shadow += static_cast<uint64_t>(occlusion_.count());
    occlusion_.trace(f);
    alignas(64) float key_visibility[N];
    int32_t any_sky = 0;
    for (int lane = 0; lane < N; ++lane) {
      key_visibility[lane] = s.key_ray[lane] && !occlusion_.blocked(lane) ? 1.0f : 0.0f;
      any_sky |= s.sky_rays[lane];
    }

    // A packet has one ray per lane, so a sample's ao_samples occlusion rays take as many
    // rounds: round j traces ray j of every lane.
    alignas(64) int open[N] = {};
    if (any_sky) {
      const uint32_t n = static_cast<uint32_t>(f.ao_samples);
      for (uint32_t j = 0; j < n; ++j) {
        alignas(64) int32_t ask[N];
        sky_ray_directions(f, s, p.light_keys.sky, sample, j, ask, sky_dir_);
        occlusion_.fill(ask, s.p_off, sky_dir_, f.ao_distance);
        if (f.see_through) {
          for (int lane = 0; lane < N; ++lane) {
            if (ask[lane]) occlusion_.set_key(lane, sky_ray_key(f, keys[lane], sample * n + j));
          }
        }
        c.occlusion += static_cast<uint64_t>(occlusion_.count());
        occlusion_.trace(f);
        for (int lane = 0; lane < N; ++lane) {
          // Only lanes given a ray this round were traced; the others keep their count.
          if (occlusion_.asked(lane) && !occlusion_.blocked(lane)) ++open[lane];
        }
      }
    }
    shade_lanes(f, key_visibility, open, s);
    if constexpr (kAdaptive) {
      // Masked lanes must not add: their pixels keep their sums.
      for (int row = 0; row < P::kH; ++row) {
        const int first = p.row_start[row];
        for (int k = 0; k < P::kW; ++k) {
          const int lane = row * P::kW + k;
          if (!valid[lane]) continue;
          acc.rgb.x[first + k] += s.rgb.x[lane];
          acc.rgb.y[first + k] += s.rgb.y[lane];
          acc.rgb.z[first + k] += s.rgb.z[lane];
          acc.alpha[first + k] += s.alpha[lane];
          acc.sq_rgb.x[first + k] += s.rgb.x[lane] * s.rgb.x[lane];
          acc.sq_rgb.y[first + k] += s.rgb.y[lane] * s.rgb.y[lane];
          acc.sq_rgb.z[first + k] += s.rgb.z[lane] * s.rgb.z[lane];
          acc.sq_alpha[first + k] += s.alpha[lane] * s.alpha[lane];
        }
      }
    } else {
      // The colours a packet row (kW consecutive pixels) at a time, in vector adds. Lanes past the
      // tile's edge add to pixels outside it (but inside TileAccum, cleared by render_tile), which
      // are never read.
      for (int row = 0; row < P::kH; ++row) {
        const int first = p.row_start[row];
        for (int k = 0; k < P::kW; ++k) {
          acc.rgb.x[first + k] += s.rgb.x[row * P::kW + k];
          acc.rgb.y[first + k] += s.rgb.y[row * P::kW + k];
          acc.rgb.z[first + k] += s.rgb.z[row * P::kW + k];
          acc.alpha[first + k] += s.alpha[row * P::kW + k];
        }
      }
    }
    if (acc.cryptomatte != nullptr || f.aovs) {
      for (int lane = 0; lane < N; ++lane) {
        if (valid[lane]) accumulate_aovs(acc, local[lane], s, lane, f.aovs);
      }
    }
  }
}

// Sets flush-to-zero / denormals-are-zero for the tile and restores the caller's mode, so
// every tile computes in the same floating-point mode whichever thread runs it.
class ScopedFtzDaz {
 public:
  ScopedFtzDaz() : saved_(_mm_getcsr()) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
  ~ScopedFtzDaz() { _mm_setcsr(saved_); }
  ScopedFtzDaz(const ScopedFtzDaz&) = delete;
  ScopedFtzDaz& operator=(const ScopedFtzDaz&) = delete;

 private:
  unsigned int saved_;
};

}  // namespace

// Compiled three times, picked at load time by the CPU (GCC's target_clones): for x86-64-v4
// (AVX-512) and v3 (AVX2) the lane loops of the packet tracer, inlined here, vectorise 16 and 8
// lanes wide. The values are the same on every CPU: floating-point contraction is off
// (the top-level CMakeLists.txt), and vector divides and square roots round like scalar ones.
//
// Returns whether every pixel of the tile came out finite.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) bool render_tile(
    const FrameContext& f, const TileRect& r, int packet_width, CryptomatteAccumulator* cryptomatte,
    Framebuffer& out, Counters& c) {
  ScopedFtzDaz fp_mode;
  TileAccum acc;
  acc.cryptomatte = cryptomatte;
  if (cryptomatte != nullptr) cryptomatte->clear((r.h - 1) * kMaxTile + r.w);
  // The colour of whole rows, up to a multiple of every packet height: packets reaching past the
  // tile's edge add there.
  constexpr int kTallestPacket = Packet<16>::kH;
  static_assert(kTallestPacket % Packet<8>::kH == 0 && kMaxTile % kTallestPacket == 0);
  // The colour planes are cleared by whole packet rows while depth, normal and id are cleared per
  // pixel: the colour adds are unmasked vector adds that also reach the padding, the AOVs are
  // written only for valid lanes.
  const int rows = (r.h + kTallestPacket - 1) / kTallestPacket * kTallestPacket;
  for (int i = 0; i < rows * kMaxTile; ++i) {
    acc.rgb.x[i] = acc.rgb.y[i] = acc.rgb.z[i] = acc.alpha[i] = 0.0f;
  }
  for (int y = 0; y < r.h; ++y) {
    for (int x = 0; x < r.w; ++x) {
      const int i = y * kMaxTile + x;
      acc.depth[i] = kInf;
      acc.normal[i] = glm::vec3(0.0f);
      acc.id[i] = kNoInstanceId;
      acc.pixel_key[i] = pixel_key(f, r.x0 + x, r.y0 + y);
      acc.jitter_key[i] = jitter_key(f, acc.pixel_key[i]);
      if (f.motion) acc.time_key[i] = time_key(f, acc.pixel_key[i]);
    }
  }
  // Samples outermost keeps each packet on one coherent sub-pixel pattern, and adds every
  // pixel's samples in index order: the sum does not depend on the packet layout.
  const bool adaptive = f.noise_threshold > 0.0f;
  if (!adaptive) {
    const uint32_t spp = static_cast<uint32_t>(f.spp);
    if (packet_width == 16) {
      PacketTracer<16> tracer(f, r, acc);
      for (uint32_t sample = 0; sample < spp; ++sample) tracer.trace<false>(sample, acc, c);
    } else if (packet_width == 8) {
      PacketTracer<8> tracer(f, r, acc);
      for (uint32_t sample = 0; sample < spp; ++sample) tracer.trace<false>(sample, acc, c);
    } else {
      SingleLane lane(f);
      for (uint32_t sample = 0; sample < spp; ++sample) {
        trace_tile_single<false>(f, r, sample, acc, c, lane);
      }
    }
  } else {
    // Adaptive sampling in rounds, each pixel deciding after each round from its own samples
    // only (adaptive_stop): which tile it is in, and which pixels share its packets, never
    // change its decisions or its value. Within a round, samples stay outermost, so each
    // pixel still adds its samples in index order.
    for (int y = 0; y < r.h; ++y) {
      for (int x = 0; x < r.w; ++x) {
        const int i = y * kMaxTile + x;
        acc.sq_rgb.x[i] = acc.sq_rgb.y[i] = acc.sq_rgb.z[i] = acc.sq_alpha[i] = 0.0f;
        acc.samples[i] = 0;
        acc.active[i] = 1;
      }
    }
    std::optional<PacketTracer<16>> tracer16;
    std::optional<PacketTracer<8>> tracer8;
    std::optional<SingleLane> lane;
    if (packet_width == 16) {
      tracer16.emplace(f, r, acc);
    } else if (packet_width == 8) {
      tracer8.emplace(f, r, acc);
    } else {
      lane.emplace(f);
    }
    for (int done = 0; done < f.spp;) {
      const int end = adaptive_round_end(f.spp, done);
      for (uint32_t sample = static_cast<uint32_t>(done); sample < static_cast<uint32_t>(end);
           ++sample) {
        if (tracer16) {
          tracer16->trace<true>(sample, acc, c);
        } else if (tracer8) {
          tracer8->trace<true>(sample, acc, c);
        } else {
          trace_tile_single<true>(f, r, sample, acc, c, *lane);
        }
      }
      for (int y = 0; y < r.h; ++y) {
        for (int x = 0; x < r.w; ++x) {
          const int i = y * kMaxTile + x;
          if (!acc.active[i]) continue;
          acc.samples[i] = end;
          const glm::vec4 sum(acc.rgb.x[i], acc.rgb.y[i], acc.rgb.z[i], acc.alpha[i]);
          const glm::vec4 sq(acc.sq_rgb.x[i], acc.sq_rgb.y[i], acc.sq_rgb.z[i], acc.sq_alpha[i]);
          acc.active[i] = end < f.spp && !adaptive_quiet(f, sum, sq, end) ? 1 : 0;
        }
      }
      // A block's pixels go on together while any of them is noisy (so they always have the same
      // count). The tile starts at a multiple of the block size (tile_size is one), so these are
      // the image's aligned blocks, whichever tile holds them.
      int32_t any = 0;
      for (int by = 0; by < r.h; by += kAdaptiveBlock) {
        for (int bx = 0; bx < r.w; bx += kAdaptiveBlock) {
          const int h = std::min(kAdaptiveBlock, r.h - by), w = std::min(kAdaptiveBlock, r.w - bx);
          int32_t noisy = 0;
          for (int y = by; y < by + h; ++y) {
            for (int x = bx; x < bx + w; ++x) noisy |= acc.active[y * kMaxTile + x];
          }
          for (int y = by; y < by + h; ++y) {
            for (int x = bx; x < bx + w; ++x) acc.active[y * kMaxTile + x] = noisy;
          }
          any |= noisy;
        }
      }
      if (!any) break;
      done = end;
    }
  }
  // A box filter: the mean of the samples, each weighing 1 (the Cryptomatte coverage resolves with
  // the same 1 / spp, or 1 / the pixel's samples when adaptive).
  const float inv_spp = 1.0f / static_cast<float>(f.spp);
  bool finite = true;
  for (int y = 0; y < r.h; ++y) {
    for (int x = 0; x < r.w; ++x) {
      const int i = y * kMaxTile + x;
      const size_t o = static_cast<size_t>(r.y0 + y) * f.width + (r.x0 + x);
      const float inv_n = adaptive ? 1.0f / static_cast<float>(acc.samples[i]) : inv_spp;
      const glm::vec4 rgba =
          glm::vec4(acc.rgb.x[i], acc.rgb.y[i], acc.rgb.z[i], acc.alpha[i]) * inv_n;
      out.rgba[o] = rgba;
      // Finite: |v| <= the largest float, false for inf and NaN; comparisons, not isfinite calls,
      // so that the loop stays branch-free.
      const glm::vec4 magnitude = glm::abs(rgba);
      constexpr float kMax = std::numeric_limits<float>::max();
      finite &= (magnitude.r <= kMax) & (magnitude.g <= kMax) & (magnitude.b <= kMax) &
                (magnitude.a <= kMax);
      if (!out.depth.empty()) out.depth[o] = acc.depth[i];
      if (!out.normal.empty()) out.normal[o] = acc.normal[i];
      if (!out.id.empty()) out.id[o] = acc.id[i];
      if (!out.spp.empty()) {
        out.spp[o] = adaptive ? static_cast<float>(acc.samples[i]) : static_cast<float>(f.spp);
      }
      if (cryptomatte != nullptr) out.cryptomatte.pixels[o] = cryptomatte->resolve(i, inv_n);
    }
  }
  return finite;
}

std::vector<SampleTrace> trace_pixel_samples(const FrameContext& f, int x, int y) {
  std::vector<SampleTrace> samples;
  samples.reserve(static_cast<size_t>(f.spp));
  ScopedFtzDaz fp_mode;  // the same floating-point mode as a render tile
  Counters c;
  SingleLane lane(f);
  // With a noise threshold, the same sums and stops as render_tile's: the pixel's block stops
  // when all its pixels are quiet, so the block's other pixels are traced here too, in step.
  const bool adaptive = f.noise_threshold > 0.0f;
  int x0 = x, y0 = y, x1 = x + 1, y1 = y + 1;
  if (adaptive) {
    x0 = x - x % kAdaptiveBlock;
    y0 = y - y % kAdaptiveBlock;
    x1 = std::min(x0 + kAdaptiveBlock, f.width);
    y1 = std::min(y0 + kAdaptiveBlock, f.height);
  }
  constexpr int kMax = kAdaptiveBlock * kAdaptiveBlock;
  glm::vec4 sum[kMax], sq[kMax];
  uint32_t keys[kMax];
  sampling::Pattern2DKey jitters[kMax];
  sampling::Pattern1DKey times[kMax];
  for (int qy = y0; qy < y1; ++qy) {
    for (int qx = x0; qx < x1; ++qx) {
      const int k = (qy - y0) * (x1 - x0) + (qx - x0);
      sum[k] = sq[k] = glm::vec4(0.0f);
      keys[k] = pixel_key(f, qx, qy);
      jitters[k] = jitter_key(f, keys[k]);
      times[k] = time_key(f, keys[k]);
    }
  }
  int round_end = adaptive ? adaptive_round_end(f.spp, 0) : f.spp;
  for (int i = 0; i < f.spp; ++i) {
    if (i == round_end) {
      bool quiet = true;
      for (int k = 0; k < (x1 - x0) * (y1 - y0); ++k) quiet &= adaptive_quiet(f, sum[k], sq[k], i);
      if (quiet) break;
      round_end = adaptive_round_end(f.spp, i);
    }
    const uint32_t sample = static_cast<uint32_t>(i);
    for (int qy = y0; qy < y1; ++qy) {
      for (int qx = x0; qx < x1; ++qx) {
        const int k = (qy - y0) * (x1 - x0) + (qx - x0);
        glm::vec2 position;
        glm::vec3 dir;
        trace_pixel_sample(f, qx, qy, keys[k], jitters[k], times[k], sample, c, lane, position,
                           dir);
        const SampleValue v = lane_value(lane, 0);
        sum[k] += v.rgba;
        sq[k] += v.rgba * v.rgba;
        if (qx == x && qy == y) {
          samples.push_back(SampleTrace{position, dir, v.rgba, v.depth, v.id, v.cryptomatte_id_bits,
                                        lane.time[0]});
        }
      }
    }
  }
  return samples;
}

float surface_opacity(const MeshRecord& mesh, uint32_t prim, float u, float v) {
  const ShadeMaterial& sm = mesh.materials[mesh.triangle_materials[prim]];
  if (!sm.material.alpha_blend) return 1.0f;
  return sm.material.diffuse.a * surface_tint(mesh, sm, prim, u, v).a;
}

// Shadow and AO rays treat a surface of opacity a as blocking with probability a: one random
// number per (ray key, instance, triangle), compared with the opacity at the hit. Keying on the
// triangle rather than on a call counter matters: Embree may call the filter more than once for
// the same triangle (spatial-split BVHs reference a triangle from several leaves) and in any
// order, and every call must reach the same verdict; the product of pass chances along the ray
// is then the expected transmission, whatever the traversal order or thread count.
void transparent_occlusion_filter(const RTCFilterFunctionNArguments* args) {
  if (occlusion_ray_keys == nullptr) return;
  const auto* mesh = static_cast<const MeshRecord*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const uint32_t prim = RTCHitN_primID(args->hit, args->N, i);
    const float opacity = surface_opacity(*mesh, prim, RTCHitN_u(args->hit, args->N, i),
                                          RTCHitN_v(args->hit, args->N, i));
    // An opaque hit keeps valid = -1: it blocks the ray, which is how an occlusion query ends
    // early.
    if (opacity >= 1.0f) continue;
    // The ray's id is its lane in the traced packet (0 for a single ray): the index of its key.
    const uint32_t key = occlusion_ray_keys[RTCRayN_id(args->ray, args->N, i)];
    const uint32_t instance = instance_index(RTCHitN_instID(args->hit, args->N, i, 0),
                                             RTCHitN_geomID(args->hit, args->N, i));
    if (sampling::to_unit_float(sampling::hash(key, instance, prim)) >= opacity) args->valid[i] = 0;
  }
}

}  // namespace xanim::render
