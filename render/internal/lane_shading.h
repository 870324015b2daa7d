// SPDX-License-Identifier: MIT
// PRIVATE to render/: a packet's samples from their first hit to their colour, over SampleLanes
// (render/internal/sample_lanes.h). resolve_camera_ray follows each lane's camera ray through
// transparent surfaces and gathers what it ends on, one lane at a time; prepare_lanes and
// shade_lanes do the arithmetic over all lanes in loops the compiler vectorises inside each
// render_tile clone (16 lanes wide with AVX-512, 8 with AVX2).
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
#include <vector>

#include <glm/glm.hpp>

#include "render/internal/camera_rays.h"
#include "render/internal/light_rays.h"
#include "render/internal/sample_lanes.h"
#include "render/internal/scene_internal.h"
#include "render/internal/tile_loop.h"
#include "render/sampling.h"

namespace xanim::render {
namespace {

bool is_black(const glm::vec3& v) {
  return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f;
}

// surface_tint's texture look-up and vertex-colour interpolation, out of line: surface_tint is
// inlined into the camera-ray loop and calls it only for meshes with a texture or vertex colours.
glm::vec4 interpolated_tint(const MeshRecord& mesh, const ShadeMaterial& sm, uint32_t prim, float u,
                            float v) {
  const glm::uvec3 tri = mesh.triangles[prim];
  const float w = 1.0f - u - v;
  glm::vec4 tint(1.0f);
  if (sm.texture) {
    glm::vec2 uv(0.0f);
    if (!mesh.uvs.empty()) uv = w * mesh.uvs[tri.x] + u * mesh.uvs[tri.y] + v * mesh.uvs[tri.z];
    tint = sm.texture->sample(uv);
  }
  if (!mesh.colors.empty()) {
    // Written relative to the first corner so that equal corner values come out exactly (an
    // opaque mesh stays exactly opaque, 1 - u - v + u + v need not be 1 in floats).
    const glm::vec4& c0 = mesh.colors[tri.x];
    tint *= c0 + u * (mesh.colors[tri.y] - c0) + v * (mesh.colors[tri.z] - c0);
  }
  return tint;
}

// Texture x vertex colour at barycentrics (u, v) of triangle `prim`. White, without a call, when
// the mesh has neither: the common case on the camera-ray path.
inline glm::vec4 surface_tint(const MeshRecord& mesh, const ShadeMaterial& sm, uint32_t prim,
                              float u, float v) {
  if (!sm.texture && mesh.colors.empty()) return glm::vec4(1.0f);
  return interpolated_tint(mesh, sm, prim, u, v);
}

// Lane i ends on `hit`, on instance `inst`, a surface of material `sm` whose texture x vertex
// colour there is `tint`: gathers what prepare_lanes and shade_lanes need of it.
template <int N>
[[gnu::always_inline]] inline void gather_surface(const InstanceRecord& inst, const Hit& hit,
                                                  const ShadeMaterial& sm, const glm::vec4& tint,
                                                  int i, SampleLanes<N>& s) {
  const MeshRecord& mesh = *inst.mesh;
  // Normals transform with the inverse transpose, which keeps their outward sense under
  // mirroring. Embree reports the geometric normal in the space it traced: object space for an
  // instanced mesh, world space for a fixed one; skinned data is in world space too, and its
  // world_from_object_normals stays the identity. A moving instance is shaded in its pose at the
  // ray's time.
  glm::mat3 moving_normals;
  const glm::mat3* normal_matrix = &inst.world_from_object_normals;
  if (!inst.skinned && inst.steps > 1) {
    moving_normals = normals_at(inst, s.time[i]);
    normal_matrix = &moving_normals;
  }
  s.ng_world.set(i, inst.fixed ? hit.ng_object : *normal_matrix * hit.ng_object);
  const std::vector<glm::vec3>& normals = inst.skinned ? inst.posed_normals : mesh.normals;
  glm::vec3 ns_world(0.0f);
  if (!normals.empty()) {
    const glm::uvec3 tri = mesh.triangles[hit.prim];
    const float w0 = 1.0f - hit.u - hit.v;
    if (inst.skinned && inst.steps > 1) {
      // A deforming mesh's normals at the ray's time, interpolated between its posed steps as
      // Embree interpolates the vertices.
      const TimeSegment seg = time_segment(s.time[i], inst.steps);
      const size_t count = mesh.positions.size();
      const glm::vec3* n0 = normals.data() + seg.k * count;
      const glm::vec3* n1 = n0 + count;
      const auto at = [&](uint32_t v) { return n0[v] + (n1[v] - n0[v]) * seg.fraction; };
      ns_world = w0 * at(tri.x) + hit.u * at(tri.y) + hit.v * at(tri.z);
    } else {
      const glm::vec3 n = w0 * normals[tri.x] + hit.u * normals[tri.y] + hit.v * normals[tri.z];
      ns_world = inst.skinned ? n : *normal_matrix * n;
    }
  }
  s.ns_world.set(i, ns_world);
  const Material& m = sm.material;
  s.kind[i] = SampleKind::surface;
  s.t[i] = hit.t;
  s.albedo.set(i, glm::vec3(m.diffuse) * glm::vec3(tint));
  s.emissive.set(i, m.emissive);
  const bool highlight = m.power > 0.0f && !is_black(m.specular);
  s.specular_on[i] = highlight ? 1 : 0;
  s.specular.set(i, highlight ? m.specular : glm::vec3(0.0f));
  s.power[i] = m.power;
  s.id[i] = inst.user_id;
  s.cryptomatte_id_bits[i] = inst.cryptomatte_id_bits;
}

// Whether a camera ray passes a surface of `opacity` < 1 at transparent layer `layer`. Out of
// line: inlined, GCC hoists the hash of (pixel, sample) out of the layer loop and computes it for
// every sample, opaque ones included (measured: ~40 cycles a sample).
[[gnu::noinline]] bool passes_through(uint32_t pixel_key, uint32_t sample, int layer,
                                      float opacity) {
  const float xi = sampling::to_unit_float(
      // The layer is part of the key: each transparent surface a ray meets draws its own number, so
      // two layers of opacity 0.5 pass a quarter of the samples, not half.
      sampling::hash(pixel_key, sample, kDimOpacity, static_cast<uint32_t>(layer)));
  return xi >= opacity;
}

// Follows lane i's camera ray (s.dir) from its first object hit (or miss) through
// stochastically skipped transparent surfaces to what the sample ends on, and gathers that.
template <int N>
[[gnu::always_inline]] inline void resolve_camera_ray(const FrameContext& f, const Hit& first,
                                                      uint32_t pixel_key, uint32_t sample, int i,
                                                      Counters& c, SampleLanes<N>& s) {
  const glm::vec3 org = f.camera_motion ? s.eye.at(i) : f.eye;
  const glm::vec3 dir = s.dir.at(i);
  const float t_ground = ground_distance(f, org, dir);
  // `first` by reference and then through a pointer, never copied: a copy reads it back wide
  // right after make_hit's narrow stores, a store-forwarding stall per sample (measured: a
  // tenth of a render's samples by value, a fifth of render_tile's as a local copy).
  const Hit* current = &first;
  Hit behind;  // the hit past a transparent layer
  // Partly transparent surfaces passed so far (fully transparent ones are not counted).
  for (int layer = 0;;) {
    const Hit& hit = *current;
    if (hit.valid() && hit.t < t_ground) {
      const InstanceRecord& inst = f.scene->instances[hit.instance];
      const MeshRecord& mesh = *inst.mesh;
      const ShadeMaterial& sm = mesh.materials[mesh.triangle_materials[hit.prim]];
      const glm::vec4 tint = surface_tint(mesh, sm, hit.prim, hit.u, hit.v);
      // Alpha is opacity only where the material blends (render/mesh.h: D3D9's default is not).
      const float opacity = sm.material.alpha_blend ? sm.material.diffuse.a * tint.a : 1.0f;
      if (opacity < 1.0f) {
        // A fully transparent surface adds nothing to the sample: it is always passed and not
        // counted against the limit, which bounds what partly transparent ones cost.
        const bool clear = opacity <= 0.0f;
        if (clear || (layer < f.max_layers && passes_through(pixel_key, sample, layer, opacity))) {
          layer += clear ? 0 : 1;
          // Continue the same ray past this surface; the same eye origin keeps the
          // distances comparable to the first segment.
          ++c.primary;
          behind = intersect1(f, org, dir, hit.t + f.eps, s.time[i]);
          current = &behind;
          continue;
        }
      }
      gather_surface(inst, hit, sm, tint, i, s);
      return;
    }
    if (t_ground < kInf) {
      s.kind[i] = SampleKind::ground;
      s.t[i] = t_ground;
      return;
    }
    s.kind[i] = SampleKind::background;
    return;
  }
}

// Everything but the lighting, for every lane resolved by resolve_camera_ray: normals, the
// shading point, depth, and which light rays each sample needs. `pixel_keys` by lane; a packet
// (N > 1) passes its pixels' light pattern keys too (light_pattern_keys), a single lane nullptr
// (it draws its own, key_ray_direction and sky_ray_direction).
template <int N>
[[gnu::always_inline]] inline void prepare_lanes(const FrameContext& f, const uint32_t* pixel_keys,
                                                 const LightPatternKeys* light_keys,
                                                 uint32_t sample, SampleLanes<N>& s) {
  const bool key_on = !is_black(f.key_radiance);
  const bool sky_on = !is_black(f.sky) && f.ao_samples > 0;
  // Frame constants in locals: read through `f` they could alias the lanes' stores.
  const glm::vec3 kd = f.key_dir, eye = f.eye, forward = f.forward;
  const float eps = f.eps;
  for (int i = 0; i < N; ++i) {
    // ng = glm::normalize(ng_world), turned towards the camera.
    float gx = s.ng_world.x[i], gy = s.ng_world.y[i], gz = s.ng_world.z[i];
    const float inv_len = 1.0f / std::sqrt(gx * gx + gy * gy + gz * gz);
    gx *= inv_len;
    gy *= inv_len;
    gz *= inv_len;
    const float dx = s.dir.x[i], dy = s.dir.y[i], dz = s.dir.z[i];
    // Shaded two-sided: .X exporters disagree on winding and handedness (xfile-format.md §10, the
    // inverted back-face culling reports), so a face seen from behind is lit as its front rather
    // than left black.
    const bool facing_away = gx * dx + gy * dy + gz * dz > 0.0f;
    gx = facing_away ? -gx : gx;
    gy = facing_away ? -gy : gy;
    gz = facing_away ? -gz : gz;
    // ns = ns_world / its length, on ng's side; ng where that length is 0 or not finite.
    const float wx = s.ns_world.x[i], wy = s.ns_world.y[i], wz = s.ns_world.z[i];
    const float len = std::sqrt(wx * wx + wy * wy + wz * wz);
    const bool usable = len > 0.0f && len < kInf;
    float nx = wx / len, ny = wy / len, nz = wz / len;
    const bool behind = nx * gx + ny * gy + nz * gz < 0.0f;
    nx = usable ? (behind ? -nx : nx) : gx;
    ny = usable ? (behind ? -ny : ny) : gy;
    nz = usable ? (behind ? -nz : nz) : gz;
    s.ng.x[i] = gx;
    s.ng.y[i] = gy;
    s.ng.z[i] = gz;
    s.ns.x[i] = nx;
    s.ns.y[i] = ny;
    s.ns.z[i] = nz;
    const float t = s.t[i];
    // Light rays start off the surface along ng, not ns: ns may be tilted into the surface, and an
    // origin on the wrong side would find the surface itself and shadow every sample.
    s.p_off.x[i] = (eye.x + t * dx) + gx * eps;
    s.p_off.y[i] = (eye.y + t * dy) + gy * eps;
    s.p_off.z[i] = (eye.z + t * dz) + gz * eps;
    // View-axis depth, what compositors expect of Z: dir is unit length, so t * cos(angle to
    // the forward axis) is the hit's camera-space z (the same for every pixel of a facing plane).
    s.depth[i] = t * (dx * forward.x + dy * forward.y + dz * forward.z);
    const bool surface = s.kind[i] == SampleKind::surface;
    const bool key_lit = surface & key_on & (nx * kd.x + ny * kd.y + nz * kd.z > 0.0f);
    s.key_lit[i] = key_lit;
    // A light below the geometric surface is blocked by the surface itself: no ray. (With hard
    // shadows the ray goes to the light's centre; soft ones are decided again below.)
    s.key_ray[i] = key_lit & (gx * kd.x + gy * kd.y + gz * kd.z > 0.0f);
    s.sky_rays[i] = surface & sky_on;
  }
  // Camera motion: each lane's ray left its own camera's eye, and its depth is along that
  // camera's axis; a second pass, so that the loop above stays the static camera's.
  if (f.camera_motion) {
    for (int i = 0; i < N; ++i) {
      const float t = s.t[i];
      const glm::vec3 d = s.dir.at(i);
      s.p_off.set(i, (s.eye.at(i) + t * d) + s.ng.at(i) * eps);
      s.depth[i] = t * glm::dot(d, s.forward.at(i));
    }
  }
  // The ground: lit from above, sky-occluded only where it is visible. Its lanes overwrite what
  // the vector pass computed for them, in a scalar pass that packets without ground skip.
  const glm::vec3 up(0.0f, 1.0f, 0.0f);
  int32_t any_ground = 0;
  for (int i = 0; i < N; ++i) any_ground |= s.kind[i] == SampleKind::ground;
  for (int i = 0; any_ground && i < N; ++i) {
    if (s.kind[i] != SampleKind::ground) continue;
    const glm::vec3 ground_eye = f.camera_motion ? s.eye.at(i) : f.eye;
    s.p_off.set(i, (ground_eye + s.t[i] * s.dir.at(i)) + up * f.eps);
    s.ng.set(i, up);
    s.ns.set(i, up);
    s.key_lit[i] = kd.y > 0.0f && key_on;
    s.key_ray[i] = s.key_lit[i] && glm::dot(up, kd) > 0.0f;
    s.sky_rays[i] = f.ground.mode == GroundMode::visible && sky_on;
  }
  // Soft shadows: a point of the light's disc per sample, drawn and mapped over all lanes at
  // once (key_ray_directions). A single lane (trace_pixel) draws its own.
  if (f.key_cos_max < 1.0f) {
    int32_t any_lit = 0;
    for (int i = 0; i < N; ++i) any_lit |= s.key_lit[i];
    if constexpr (N > 1) {
      if (any_lit) key_ray_directions<N>(f, light_keys->key_light, sample, s.key_lit, s.key_dir);
    } else if (any_lit) {
      s.key_dir.set(0, key_ray_direction(f, pixel_keys[0], sample));
    }
    for (int i = 0; any_lit && i < N; ++i) {
      if (s.key_lit[i]) s.key_ray[i] = glm::dot(s.ng.at(i), s.key_dir.at(i)) > 0.0f;
    }
  }
  if (sky_on) {
    // A packet's occlusion-ray points are drawn from its LightPatternKeys::sky.
    if constexpr (N == 1) s.sky_key[0] = sampling::hash(pixel_keys[0], kDimOcclusion);
    for (int i = 0; i < N; ++i) {
      if (!s.sky_rays[i]) continue;
      glm::vec3 t, b;
      orthonormal_basis(s.ns.at(i), t, b);
      s.sky_t.set(i, t);
      s.sky_b.set(i, b);
    }
  }
}

// The Blinn-Phong factor pow(max(0, ns . h), power) of light `l` seen from `view`.
inline float highlight(const glm::vec3& ns, const glm::vec3& view, const glm::vec3& l,
                       float power) {
  const glm::vec3 h = glm::normalize(l + view);
  return std::pow(max0(glm::dot(ns, h)), power);
}

// Each lane's colour (rgb, alpha) from what prepare_lanes set, the key light's visibility
// (0 or 1) and the number of its occlusion rays that reached the sky (of ao_samples), both by
// lane. A surface gets emission, each directional light's Lambert (and Blinn-Phong) term where
// the light is above both normals, and the sky's ambient term.
template <int N>
[[gnu::always_inline]] inline void shade_lanes(const FrameContext& f, const float* key_visibility,
                                               const int* sky_open, SampleLanes<N>& s) {
  const bool fill_on = !is_black(f.fill_radiance), rim_on = !is_black(f.rim_radiance);
  const bool sky_on = !is_black(f.sky);
  const glm::vec3 kd = f.key_dir, fd = f.fill_dir, rd = f.rim_dir;
  const float ao_samples = static_cast<float>(f.ao_samples);  // 0 only where sky_rays is 0
  // std::pow does not vectorise: the highlights, where a lane has one and its light counts,
  // are computed first, one lane at a time.
  alignas(64) float key_spec[N], fill_spec[N], rim_spec[N];
  int32_t any_highlight = 0;
  for (int i = 0; i < N; ++i) {
    key_spec[i] = fill_spec[i] = rim_spec[i] = 0.0f;
    any_highlight |= (s.kind[i] == SampleKind::surface) & (s.specular_on[i] != 0);
  }
  for (int i = 0; any_highlight && i < N; ++i) {
    if (s.kind[i] != SampleKind::surface || !s.specular_on[i]) continue;
    const glm::vec3 ns = s.ns.at(i), ng = s.ng.at(i), view = -s.dir.at(i);
    const float power = s.power[i];
    if (s.key_lit[i] && key_visibility[i] > 0.0f && glm::dot(ns, kd) > 0.0f) {
      key_spec[i] = highlight(ns, view, kd, power);
    }
    if (fill_on && glm::dot(ng, fd) > 0.0f && glm::dot(ns, fd) > 0.0f) {
      fill_spec[i] = highlight(ns, view, fd, power);
    }
    if (rim_on && glm::dot(ng, rd) > 0.0f && glm::dot(ns, rd) > 0.0f) {
      rim_spec[i] = highlight(ns, view, rd, power);
    }
  }
  // Frame constants in locals: read through `f` they could alias the lanes' stores.
  const glm::vec3 key_radiance = f.key_radiance, fill_radiance = f.fill_radiance,
                  rim_radiance = f.rim_radiance, sky = f.sky;
  // A light's term is ((albedo * ns.l) + specular * highlight) * radiance where ns.l > 0 (and,
  // but for the key light, ng.l > 0). One loop per term, added in the order of the scalar
  // formula: small loops vectorise where one large loop did not. The conditions combine with &
  // rather than &&, so that the loops have no branch.
  for (int i = 0; i < N; ++i) {
    const float ndl = s.ns.x[i] * kd.x + s.ns.y[i] * kd.y + s.ns.z[i] * kd.z;
    const float kv = key_visibility[i];
    const bool on = (s.key_lit[i] != 0) & (kv > 0.0f) & (ndl > 0.0f);
    const float r = kv * ((s.albedo.x[i] * ndl + s.specular.x[i] * key_spec[i]) * key_radiance.x);
    const float g = kv * ((s.albedo.y[i] * ndl + s.specular.y[i] * key_spec[i]) * key_radiance.y);
    const float b = kv * ((s.albedo.z[i] * ndl + s.specular.z[i] * key_spec[i]) * key_radiance.z);
    s.rgb.x[i] = s.emissive.x[i] + (on ? r : 0.0f);
    s.rgb.y[i] = s.emissive.y[i] + (on ? g : 0.0f);
    s.rgb.z[i] = s.emissive.z[i] + (on ? b : 0.0f);
  }
  // Always inlined: out of line, it is the baseline x86-64 copy (render_tile's clones,
  // tile_loop.cpp).
  const auto add_light = [&s](const glm::vec3& l, const glm::vec3& radiance, const float* spec)
      __attribute__((always_inline)) {
    for (int i = 0; i < N; ++i) {
      const float ndl = s.ns.x[i] * l.x + s.ns.y[i] * l.y + s.ns.z[i] * l.z;
      const float ngl = s.ng.x[i] * l.x + s.ng.y[i] * l.y + s.ng.z[i] * l.z;
      const bool on = (ngl > 0.0f) & (ndl > 0.0f);
      const float r = (s.albedo.x[i] * ndl + s.specular.x[i] * spec[i]) * radiance.x;
      const float g = (s.albedo.y[i] * ndl + s.specular.y[i] * spec[i]) * radiance.y;
      const float b = (s.albedo.z[i] * ndl + s.specular.z[i] * spec[i]) * radiance.z;
      s.rgb.x[i] += on ? r : 0.0f;
      s.rgb.y[i] += on ? g : 0.0f;
      s.rgb.z[i] += on ? b : 0.0f;
    }
  };
  if (fill_on) add_light(fd, fill_radiance, fill_spec);
  if (rim_on) add_light(rd, rim_radiance, rim_spec);
  if (sky_on) {
    for (int i = 0; i < N; ++i) {
      // A lane that traced no sky rays (no AO asked) sees the whole sky: the sky term is then
      // plain ambient, not zero.
      const float visibility =
          s.sky_rays[i] != 0 ? static_cast<float>(sky_open[i]) / ao_samples : 1.0f;
      s.rgb.x[i] += (sky.x * s.albedo.x[i]) * visibility;
      s.rgb.y[i] += (sky.y * s.albedo.y[i]) * visibility;
      s.rgb.z[i] += (sky.z * s.albedo.z[i]) * visibility;
    }
  }
  // The background's colour, the ground's, and each lane's pick among them and the surface's,
  // as selects in vector passes: lanes written one by one after the vector stores would stall
  // the wide loads that accumulate them (store forwarding).
  const glm::vec4 background = f.background;
  int32_t any_ground = 0;
  for (int i = 0; i < N; ++i) any_ground |= s.kind[i] == SampleKind::ground;
  if (!any_ground) {
    for (int i = 0; i < N; ++i) {
      const bool surface = s.kind[i] == SampleKind::surface;
      s.rgb.x[i] = surface ? s.rgb.x[i] : background.r;
      s.rgb.y[i] = surface ? s.rgb.y[i] : background.g;
      s.rgb.z[i] = surface ? s.rgb.z[i] : background.b;
      s.alpha[i] = surface ? 1.0f : background.a;
    }
    return;
  }
  // The ground is a shadow catcher (black of alpha shadow over the background) or lit like a
  // surface of normal +Y. The key light's terms are multiplied by key_lit (0 or 1) rather than
  // selected with it: selected, GCC loads key_visibility under a mask and gives up vectorising.
  // 1 * x is x, and 0 * x the 0 of the scalar formula, for the finite x here.
  alignas(64) float ground_r[N], ground_g[N], ground_b[N], ground_a[N];
  if (f.ground.mode == GroundMode::shadow_catcher) {
    const float shadow_opacity = f.ground.shadow_opacity;
    for (int i = 0; i < N; ++i) {
      const float shadow =
          static_cast<float>(s.key_lit[i]) * ((1.0f - key_visibility[i]) * shadow_opacity);
      ground_r[i] = 0.0f + (1.0f - shadow) * background.r;
      ground_g[i] = 0.0f + (1.0f - shadow) * background.g;
      ground_b[i] = 0.0f + (1.0f - shadow) * background.b;
      ground_a[i] = shadow + (1.0f - shadow) * background.a;
    }
  } else {
    const glm::vec3 albedo = f.ground.albedo;
    // The unshadowed terms, 0 where the light is below the horizon or off: adding 0 is what the
    // scalar formula's skipped addition leaves.
    const glm::vec3 fill = fd.y > 0.0f ? fill_radiance * fd.y : glm::vec3(0.0f);
    const glm::vec3 rim = rd.y > 0.0f ? rim_radiance * rd.y : glm::vec3(0.0f);
    const glm::vec3 open_sky = sky_on ? sky : glm::vec3(0.0f);
    for (int i = 0; i < N; ++i) {
      const float key_lit = static_cast<float>(s.key_lit[i]);
      const float kv = key_visibility[i];
      const float open_fraction = static_cast<float>(sky_open[i]) / ao_samples;
      const float sky_visibility = s.sky_rays[i] != 0 ? open_fraction : 1.0f;
      float r = key_lit * ((kv * key_radiance.x) * kd.y);
      float g = key_lit * ((kv * key_radiance.y) * kd.y);
      float b = key_lit * ((kv * key_radiance.z) * kd.y);
      r += fill.x;
      g += fill.y;
      b += fill.z;
      r += rim.x;
      g += rim.y;
      b += rim.z;
      r += open_sky.x * sky_visibility;
      g += open_sky.y * sky_visibility;
      b += open_sky.z * sky_visibility;
      ground_r[i] = r * albedo.x;
      ground_g[i] = g * albedo.y;
      ground_b[i] = b * albedo.z;
      ground_a[i] = 1.0f;
    }
  }
  for (int i = 0; i < N; ++i) {
    const bool surface = s.kind[i] == SampleKind::surface;
    const bool ground = s.kind[i] == SampleKind::ground;
    s.rgb.x[i] = surface ? s.rgb.x[i] : ground ? ground_r[i] : background.r;
    s.rgb.y[i] = surface ? s.rgb.y[i] : ground ? ground_g[i] : background.g;
    s.rgb.z[i] = surface ? s.rgb.z[i] : ground ? ground_b[i] : background.b;
    s.alpha[i] = surface ? 1.0f : ground ? ground_a[i] : background.a;
  }
}

}  // namespace
}  // namespace xanim::render
