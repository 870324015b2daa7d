// SPDX-License-Identifier: MIT
// PRIVATE to render/: the camera samples of a packet as structure of arrays (SampleLanes), the
// layout the lane loops of render/internal/lane_shading.h read and write, and the single-ray
// path's one-lane case of it.
//
// Only render/tile_loop.cpp includes this header (defining XANIM_RENDER_INTERNAL first); it
// refuses to compile anywhere else. Everything here has internal linkage (an unnamed namespace)
// on purpose: the compiler then inlines, clones and register-allocates it inside the three
// render_tile clones as if it were written in tile_loop.cpp, with tile_loop.cpp's compile options.
#pragma once

#ifndef XANIM_RENDER_INTERNAL
#error "render/internal/ headers are private to render/: include render/renderer.h instead"
#endif

#include <cstdint>

#include <glm/glm.hpp>

#include "render/framebuffer.h"
#include "render/internal/tile_loop.h"

namespace xanim::render {
namespace {

// What a camera sample ends on. 32 bits wide, like every per-lane flag below, so that the lane
// loops mixing it with floats vectorise.
enum class SampleKind : int32_t { background, surface, ground };

// Three floats per index (a packet's lane, a tile's pixel), as three arrays.
template <int N>
struct Vec3Array {
  alignas(64) float x[N];
  alignas(64) float y[N];
  alignas(64) float z[N];
  glm::vec3 at(int i) const { return glm::vec3(x[i], y[i], z[i]); }
  void set(int i, const glm::vec3& v) {
    x[i] = v.x;
    y[i] = v.y;
    z[i] = v.z;
  }
};

// The camera samples of a packet (N = 1 on the single-ray path), from their first hit to their
// colour, as structure of arrays: lane i of every member belongs to sample i.
//
// What needs memory look-ups (instance, mesh, material, vertex normals) is gathered one lane at
// a time (resolve_camera_ray); what is arithmetic (normalising and orienting the normals, the
// light rays' set-up, the lighting itself) runs over all lanes in loops the compiler vectorises
// (16 lanes wide in the AVX-512 clone of render_tile). Those loops compute every lane and keep
// what the lane's kind needs: cheaper than a branch per lane. The other lanes compute from stale
// inputs, always defined (the struct is value-initialised once per tile), and whatever they
// give, NaN included, is discarded. Each loop follows the operation order of the glm
// expression it replaces, so a sample's value does not depend on the packet width.
//
// Flags are 0 or 1 in 32-bit integers.
template <int N>
struct SampleLanes {
  // Set per lane with the camera ray, before resolve_camera_ray: its time (0 without motion),
  // and, with camera motion only (FrameContext::camera_motion), its camera's eye and forward
  // axis (else the frame's, f.eye and f.forward, hold for every lane).
  alignas(64) float time[N];
  Vec3Array<N> eye, forward;
  // Set per lane by resolve_camera_ray.
  SampleKind kind[N];
  Vec3Array<N> dir;        // the camera ray, unit length
  alignas(64) float t[N];  // surface or ground: distance along the camera ray
  // Surface: the world-space geometric normal and interpolated shading normal, not normalised
  // (the shading normal is 0 when the mesh has none).
  Vec3Array<N> ng_world, ns_world;
  Vec3Array<N> albedo, emissive;
  Vec3Array<N> specular;  // 0 where specular_on is 0
  alignas(64) float power[N];
  int32_t specular_on[N];  // a Blinn-Phong highlight: power > 0 and a specular colour
  uint32_t id[N], cryptomatte_id_bits[N];
  // Set by prepare_lanes.
  Vec3Array<N> p_off;          // the shading point moved off the surface: every light ray's origin
  Vec3Array<N> ng, ns;         // viewer-facing geometric normal; shading normal (ground: up)
  alignas(64) float depth[N];  // surface: view-axis depth
  int32_t key_lit[N];          // the key light's term applies, weighted by its visibility...
  int32_t key_ray[N];          // ...which a shadow ray along key_dir decides (else it is 0)
  int32_t sky_rays[N];         // the sky term's visibility is ao_samples occlusion rays' verdict
  Vec3Array<N> key_dir;        // the shadow ray's direction (soft shadows: a point of the disc)
  Vec3Array<N> sky_t, sky_b;   // sky_rays: tangents around ns for the occlusion rays
  uint32_t sky_key[N];         // sky_rays, a single lane's (a packet's: LightPatternKeys)
  // Set by shade_lanes.
  Vec3Array<N> rgb;
  alignas(64) float alpha[N];
};

struct SampleValue {
  glm::vec4 rgba{0.0f};
  float depth = kInf;  // view-axis depth, object hits only
  glm::vec3 normal{0.0f};
  uint32_t id = kNoInstanceId;
  uint32_t cryptomatte_id_bits = 0;  // 0: no named object
};

// Lane i's whole value: its colour and the AOVs of what it ends on.
template <int N>
SampleValue lane_value(const SampleLanes<N>& s, int i) {
  SampleValue v;
  v.rgba = glm::vec4(s.rgb.at(i), s.alpha[i]);
  if (s.kind[i] == SampleKind::surface) {
    v.depth = s.depth[i];
    v.normal = s.ns.at(i);
    v.id = s.id[i];
    v.cryptomatte_id_bits = s.cryptomatte_id_bits[i];
  }
  return v;
}

// Lanes of one sample: the single-ray path's scratch, set up once per tile or traced pixel.
struct SingleLane : SampleLanes<1> {
  explicit SingleLane(const FrameContext& f) : SampleLanes<1>() { key_dir.set(0, f.key_dir); }
};

}  // namespace
}  // namespace xanim::render
