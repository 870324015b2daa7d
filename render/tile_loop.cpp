// SPDX-License-Identifier: MIT
// The tile loop: every sample of a tile's pixels, in packets of camera rays with their shadow
// and occlusion rays as packets too (PacketTracer), or with single rays, shaded over the
// packet's lanes and accumulated per pixel; render_tile is compiled three times, for x86-64-v4,
// v3 and the baseline. Also the single-ray re-trace of one pixel (trace_pixel) and the occlusion
// filter Embree calls for see-through meshes, which reads the ray keys this file's occlusion
// queries hand over.
#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include "render/cryptomatte.h"
#include "render/internal/scene_internal.h"
#include "render/internal/tile_loop.h"
#include "render/renderer.h"
#include "render/sampling.h"

namespace xanim::render {
namespace {

bool is_black(const glm::vec3& v) {
  return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f;
}

// An object intersection in the form both packet and single-ray paths produce.
struct Hit {
  float t = kInf;
  float u = 0.0f, v = 0.0f;
  glm::vec3 ng_object{0.0f};
  uint32_t prim = RTC_INVALID_GEOMETRY_ID;
  uint32_t instance = RTC_INVALID_GEOMETRY_ID;
  bool valid() const { return instance != RTC_INVALID_GEOMETRY_ID; }
};

struct SampleValue {
  glm::vec4 rgba{0.0f};
  float depth = kInf;  // view-axis depth, object hits only
  glm::vec3 normal{0.0f};
  uint32_t id = kNoInstanceId;
  uint32_t cryptomatte_id_bits = 0;  // 0: no named object
};

// surface_tint's texture look-up and vertex-colour interpolation, out of line.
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

Hit intersect1(const FrameContext& f, const glm::vec3& org, const glm::vec3& dir, float tnear) {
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
  rh.ray.time = 0.0f;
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

// `key` drives the pass-or-block choices at partly transparent surfaces (one random number per
// ray and surface, see transparent_occlusion_filter).
bool occluded1(const FrameContext& f, const glm::vec3& org, const glm::vec3& dir, float tfar,
               uint32_t key) {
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
  ray.time = 0.0f;
  ray.tfar = tfar;
  ray.mask = 0xffffffffu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(f.top, &ctx, &ray);
  // Embree marks an occluded ray by setting tfar to -inf.
  return ray.tfar < 0.0f;
}

// Distance along the ray to the ground plane, or +inf when it is not hit from above.
float ground_distance(const FrameContext& f, const glm::vec3& org, const glm::vec3& dir) {
  if (f.ground.mode == GroundMode::none) return kInf;
  if (!(dir.y < 0.0f) || !(org.y > f.ground.height)) return kInf;
  return (f.ground.height - org.y) / dir.y;
}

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
  uint32_t sky_key[N];         // sky_rays
  // Set by shade_lanes.
  Vec3Array<N> rgb;
  alignas(64) float alpha[N];
};

// The key light's shadow-ray direction for this sample: the light's centre for hard shadows,
// else a stratified point of its disc.
glm::vec3 key_ray_direction(const FrameContext& f, uint32_t pixel_key, uint32_t sample) {
  if (!(f.key_cos_max < 1.0f)) return f.key_dir;
  const sampling::Sample2D s = sampling::stratified_2d(sample, static_cast<uint32_t>(f.spp),
                                                       sampling::hash(pixel_key, kDimKeyLight));
  const float cos_theta = 1.0f - s.x * (1.0f - f.key_cos_max);
  const float sin_theta = std::sqrt(max0(1.0f - cos_theta * cos_theta));
  const float phi = 2.0f * std::numbers::pi_v<float> * s.y;
  return cos_theta * f.key_dir + sin_theta * (std::cos(phi) * f.key_t + std::sin(phi) * f.key_b);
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
// is closed without tracing (into the surface, or the ground nearer than ao_distance).
template <int N>
bool sky_ray_direction(const FrameContext& f, const SampleLanes<N>& s, int i, uint32_t sample,
                       uint32_t j, glm::vec3& dir) {
  const uint32_t n = static_cast<uint32_t>(f.ao_samples);
  const uint32_t total = n * static_cast<uint32_t>(f.spp);
  const sampling::Sample2D u = sampling::stratified_2d(sample * n + j, total, s.sky_key[i]);
  const float r = std::sqrt(u.x);
  const float phi = 2.0f * std::numbers::pi_v<float> * u.y;
  dir = r * std::cos(phi) * s.sky_t.at(i) + r * std::sin(phi) * s.sky_b.at(i) +
        std::sqrt(max0(1.0f - u.x)) * s.ns.at(i);
  // A shading normal tilted away from the geometric one can send rays into the surface.
  if (glm::dot(dir, s.ng.at(i)) <= 0.0f) return false;
  return !(ground_distance(f, s.p_off.at(i), dir) < f.ao_distance);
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
  // world_from_object_normals stays the identity.
  s.ng_world.set(i, inst.fixed ? hit.ng_object : inst.world_from_object_normals * hit.ng_object);
  const std::vector<glm::vec3>& normals = inst.skinned ? inst.posed_normals : mesh.normals;
  glm::vec3 ns_world(0.0f);
  if (!normals.empty()) {
    const glm::uvec3 tri = mesh.triangles[hit.prim];
    const float w0 = 1.0f - hit.u - hit.v;
    const glm::vec3 n = w0 * normals[tri.x] + hit.u * normals[tri.y] + hit.v * normals[tri.z];
    ns_world = inst.skinned ? n : inst.world_from_object_normals * n;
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
      sampling::hash(pixel_key, sample, kDimOpacity, static_cast<uint32_t>(layer)));
  return xi >= opacity;
}

// Follows lane i's camera ray (s.dir) from its first object hit (or miss) through
// stochastically skipped transparent surfaces to what the sample ends on, and gathers that.
template <int N>
[[gnu::always_inline]] inline void resolve_camera_ray(const FrameContext& f, const Hit& first,
                                                      uint32_t pixel_key, uint32_t sample, int i,
                                                      Counters& c, SampleLanes<N>& s) {
  const glm::vec3& org = f.eye;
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
          behind = intersect1(f, org, dir, hit.t + f.eps);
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
// shading point, depth, and which light rays each sample needs. `pixel_keys` by lane.
template <int N>
[[gnu::always_inline]] inline void prepare_lanes(const FrameContext& f, const uint32_t* pixel_keys,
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
  // The ground: lit from above, sky-occluded only where it is visible.
  const glm::vec3 up(0.0f, 1.0f, 0.0f);
  int32_t any_ground = 0;
  for (int i = 0; i < N; ++i) any_ground |= s.kind[i] == SampleKind::ground;
  for (int i = 0; any_ground && i < N; ++i) {
    if (s.kind[i] != SampleKind::ground) continue;
    s.p_off.set(i, (f.eye + s.t[i] * s.dir.at(i)) + up * f.eps);
    s.ng.set(i, up);
    s.ns.set(i, up);
    s.key_lit[i] = kd.y > 0.0f && key_on;
    s.key_ray[i] = s.key_lit[i] && glm::dot(up, kd) > 0.0f;
    s.sky_rays[i] = f.ground.mode == GroundMode::visible && sky_on;
  }
  // Soft shadows: a point of the light's disc per sample.
  if (f.key_cos_max < 1.0f) {
    for (int i = 0; i < N; ++i) {
      if (!s.key_lit[i]) continue;
      const glm::vec3 l = key_ray_direction(f, pixel_keys[i], sample);
      s.key_dir.set(i, l);
      s.key_ray[i] = glm::dot(s.ng.at(i), l) > 0.0f;
    }
  }
  if (sky_on) {
    for (int i = 0; i < N; ++i) {
      if (!s.sky_rays[i]) continue;
      glm::vec3 t, b;
      orthonormal_basis(s.ns.at(i), t, b);
      s.sky_t.set(i, t);
      s.sky_b.set(i, b);
      s.sky_key[i] = sampling::hash(pixel_keys[i], kDimOcclusion);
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
  const auto add_light = [&s](const glm::vec3& l, const glm::vec3& radiance, const float* spec) {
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

// One camera sample with single rays throughout, left in lane 0 of `s`: the single-ray path,
// and what trace_pixel re-traces.
void trace_sample_single(const FrameContext& f, const glm::vec3& dir, const Hit& hit,
                         uint32_t pixel_key, uint32_t sample, Counters& c, SingleLane& s) {
  s.dir.set(0, dir);
  resolve_camera_ray(f, hit, pixel_key, sample, 0, c, s);
  prepare_lanes(f, &pixel_key, sample, s);
  float key_visibility = 0.0f;
  if (s.key_ray[0]) {
    ++c.shadow;
    key_visibility =
        occluded1(f, s.p_off.at(0), s.key_dir.at(0), kInf, shadow_ray_key(f, pixel_key, sample))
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
                     sky_ray_key(f, pixel_key, sample * n + j))) {
        ++open;
      }
    }
  }
  shade_lanes(f, &key_visibility, &open, s);
}

// The camera ray through continuous pixel position (px, py).
glm::vec3 primary_direction(const FrameContext& f, float px, float py) {
  const float sx = (2.0f * px / static_cast<float>(f.width) - 1.0f) * f.tan_x;
  const float sy = (1.0f - 2.0f * py / static_cast<float>(f.height)) * f.tan_y;
  return glm::normalize(f.forward + sx * f.right + sy * f.up);
}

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
  sampling::StratifiedKey jitter_key[kMaxTile * kMaxTile];
  CryptomatteAccumulator* cryptomatte = nullptr;
};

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

inline uint32_t pixel_key(const FrameContext& f, int x, int y) {
  return sampling::hash(f.frame_key, static_cast<uint32_t>(x), static_cast<uint32_t>(y));
}

inline sampling::StratifiedKey jitter_key(uint32_t pixel_key) {
  return sampling::StratifiedKey(sampling::hash(pixel_key, kDimPixel));
}

inline glm::vec2 pixel_jitter(const sampling::StratifiedKey& key, uint32_t sample, int spp) {
  const sampling::Sample2D s = sampling::stratified_2d(sample, static_cast<uint32_t>(spp), key);
  return glm::vec2(s.x, s.y);
}

void trace_tile_single(const FrameContext& f, const TileRect& r, uint32_t sample, TileAccum& acc,
                       Counters& c, SingleLane& s) {
  for (int y = 0; y < r.h; ++y) {
    for (int x = 0; x < r.w; ++x) {
      const int i = y * kMaxTile + x;
      const int px = r.x0 + x, py = r.y0 + y;
      const glm::vec2 j = pixel_jitter(acc.jitter_key[i], sample, f.spp);
      const glm::vec3 dir =
          primary_direction(f, static_cast<float>(px) + j.x, static_cast<float>(py) + j.y);
      ++c.primary;
      const Hit hit = intersect1(f, f.eye, dir, 0.0f);
      trace_sample_single(f, dir, hit, acc.pixel_key[i], sample, c, s);
      acc.rgb.x[i] += s.rgb.x[0];
      acc.rgb.y[i] += s.rgb.y[0];
      acc.rgb.z[i] += s.rgb.z[0];
      acc.alpha[i] += s.alpha[0];
      accumulate_aovs(acc, i, s, 0, f.aovs);
    }
  }
}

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
  int count() const { return count_; }
  // Traces the lanes given a ray since the last clear() or fill().
  void trace(const FrameContext& f) {
    if (count_ == 0) return;
    if (count_ < kPacketOcclusionMin) {
      for (int lane = 0; lane < N; ++lane) {
        if (!valid_[lane]) continue;
        if (occluded1(f, glm::vec3(ray_.org_x[lane], ray_.org_y[lane], ray_.org_z[lane]),
                      glm::vec3(ray_.dir_x[lane], ray_.dir_y[lane], ray_.dir_z[lane]),
                      ray_.tfar[lane], keys_[lane])) {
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

// Traces a tile's samples in packets of N camera rays (Packet<N>::kW x kH pixels), with their
// shadow and occlusion rays as packets too. Made once per tile: what every sample pass of a
// packet shares (its pixels, their keys, the camera-ray packet's constant fields) is set up once,
// and the lanes' scratch is initialised once.
template <int N>
class PacketTracer {
 public:
  // `acc` holds the tile's pixel and jitter keys.
  PacketTracer(const FrameContext& f, const TileRect& r, const TileAccum& acc) : f_(f), lanes_() {
    rtcInitIntersectContext(&ctx_);
    ctx_.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int lane = 0; lane < N; ++lane) {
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
          const sampling::StratifiedKey& k = acc.jitter_key[active ? p.local[lane] : 0];
          p.jitter_keys.key[lane] = k.key;
          p.jitter_keys.x_key[lane] = k.x_key;
          p.jitter_keys.y_key[lane] = k.y_key;
        }
        for (int lane = N; lane < sampling::kLanes; ++lane) {
          p.jitter_keys.key[lane] = p.jitter_keys.x_key[lane] = p.jitter_keys.y_key[lane] = 0;
        }
      }
    }
  }
  PacketTracer(const PacketTracer&) = delete;
  PacketTracer& operator=(const PacketTracer&) = delete;

  // Sample `sample` of every pixel of the tile, added to `acc`.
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
    sampling::StratifiedLanes jitter_keys;
    int row_start[P::kH];  // the tile index of each packet row's first pixel
  };
  static constexpr int kMaxPackets = (kMaxTile / P::kW) * (kMaxTile / P::kH);

  const FrameContext& f_;
  RTCIntersectContext ctx_;
  alignas(64) typename P::RayHit rh_;
  SampleLanes<N> lanes_;
  OcclusionPacket<N> occlusion_;
  PacketPixels packets_[kMaxPackets];
  int packet_count_ = 0;
};

template <int N>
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
    const int* local = p.local;
    const uint32_t* keys = p.keys;
    sampling::stratified_2d_lanes(sample, static_cast<uint32_t>(f.spp), p.jitter_keys, jitter_x,
                                  jitter_y);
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
      rh_.ray.tfar[lane] = valid[lane] ? kInf : -kInf;
      rh_.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
      rh_.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
    }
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
    prepare_lanes(f, keys, sample, s);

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

    alignas(64) int open[N] = {};
    if (any_sky) {
      const uint32_t n = static_cast<uint32_t>(f.ao_samples);
      for (uint32_t j = 0; j < n; ++j) {
        occlusion_.clear();
        for (int lane = 0; lane < N; ++lane) {
          if (!s.sky_rays[lane]) continue;
          glm::vec3 dir_j;
          if (!sky_ray_direction(f, s, lane, sample, j, dir_j)) continue;
          occlusion_.add(lane, s.p_off.at(lane), dir_j, f.ao_distance,
                         sky_ray_key(f, keys[lane], sample * n + j));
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
// (CMakeLists.txt), and vector divides and square roots round like scalar ones.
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
      acc.jitter_key[i] = jitter_key(acc.pixel_key[i]);
    }
  }
  // Samples outermost keeps each packet on one coherent sub-pixel pattern, and adds every
  // pixel's samples in index order: the sum does not depend on the packet layout.
  const uint32_t spp = static_cast<uint32_t>(f.spp);
  if (packet_width == 16) {
    PacketTracer<16> tracer(f, r, acc);
    for (uint32_t sample = 0; sample < spp; ++sample) tracer.trace(sample, acc, c);
  } else if (packet_width == 8) {
    PacketTracer<8> tracer(f, r, acc);
    for (uint32_t sample = 0; sample < spp; ++sample) tracer.trace(sample, acc, c);
  } else {
    SingleLane lane(f);
    for (uint32_t sample = 0; sample < spp; ++sample) trace_tile_single(f, r, sample, acc, c, lane);
  }
  const float inv_spp = 1.0f / static_cast<float>(f.spp);
  bool finite = true;
  for (int y = 0; y < r.h; ++y) {
    for (int x = 0; x < r.w; ++x) {
      const int i = y * kMaxTile + x;
      const size_t o = static_cast<size_t>(r.y0 + y) * f.width + (r.x0 + x);
      const glm::vec4 rgba =
          glm::vec4(acc.rgb.x[i], acc.rgb.y[i], acc.rgb.z[i], acc.alpha[i]) * inv_spp;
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
      if (cryptomatte != nullptr) out.cryptomatte.pixels[o] = cryptomatte->resolve(i, inv_spp);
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
  const uint32_t key = pixel_key(f, x, y);
  const sampling::StratifiedKey jitter = jitter_key(key);
  for (int i = 0; i < f.spp; ++i) {
    const uint32_t sample = static_cast<uint32_t>(i);
    const glm::vec2 j = pixel_jitter(jitter, sample, f.spp);
    const glm::vec2 position(static_cast<float>(x) + j.x, static_cast<float>(y) + j.y);
    const glm::vec3 dir = primary_direction(f, position.x, position.y);
    trace_sample_single(f, dir, intersect1(f, f.eye, dir, 0.0f), key, sample, c, lane);
    const SampleValue v = lane_value(lane, 0);
    samples.push_back(SampleTrace{position, dir, v.rgba, v.depth, v.id, v.cryptomatte_id_bits});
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
    if (opacity >= 1.0f) continue;
    // The ray's id is its lane in the traced packet (0 for a single ray): the index of its key.
    const uint32_t key = occlusion_ray_keys[RTCRayN_id(args->ray, args->N, i)];
    const uint32_t instance = instance_index(RTCHitN_instID(args->hit, args->N, i, 0),
                                             RTCHitN_geomID(args->hit, args->N, i));
    if (sampling::to_unit_float(sampling::hash(key, instance, prim)) >= opacity) args->valid[i] = 0;
  }
}

}  // namespace xanim::render
