// SPDX-License-Identifier: MIT
// render() and trace_pixel() (render/renderer.h): the settings' validation, the per-render
// constants (FrameContext), and the parallel loop over tiles. The tracing and shading of a tile
// is render/tile_loop.cpp's.
#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/
#include "render/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "render/cryptomatte.h"
#include "render/internal/scene_internal.h"
#include "render/internal/tile_loop.h"
#include "render/sampling.h"

namespace xanim::render {
namespace {

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool non_negative(const glm::vec3& v) {
  return v.x >= 0.0f && v.y >= 0.0f && v.z >= 0.0f;
}

// `field` is the light's path in RenderSettings ("settings.lighting.key").
Expected<void> validate_light(const DirectionalLight& light, const std::string& field, bool cone) {
  if (!finite(light.direction_to_light) || glm::length(light.direction_to_light) == 0.0f) {
    return unexpected(field + ".direction_to_light: must be finite and non-zero");
  }
  if (!finite(light.radiance) || !non_negative(light.radiance)) {
    return unexpected(field + ".radiance: must be finite and >= 0");
  }
  if (cone && !(light.angular_diameter_deg >= 0.0f &&
                light.angular_diameter_deg <= kMaxKeyAngularDiameterDeg)) {
    return unexpected(
        field + ".angular_diameter_deg: " + std::to_string(light.angular_diameter_deg) +
        " is outside [0, " + std::to_string(static_cast<int>(kMaxKeyAngularDiameterDeg)) + "]");
  }
  return ok();
}

std::string outside(const char* field, long value, long lo, long hi) {
  return std::string("settings.") + field + ": " + std::to_string(value) + " is outside [" +
         std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

}  // namespace

Expected<void> validate_settings(const RenderSettings& s) {
  if (s.width < 1 || s.width > kMaxImageSide) {
    return unexpected(outside("width", s.width, 1, kMaxImageSide));
  }
  if (s.height < 1 || s.height > kMaxImageSide) {
    return unexpected(outside("height", s.height, 1, kMaxImageSide));
  }
  if (s.spp < 1 || s.spp > kMaxSpp) return unexpected(outside("spp", s.spp, 1, kMaxSpp));
  if (s.sampler != sampling::Sampler::sobol && s.sampler != sampling::Sampler::stratified) {
    return unexpected("settings.sampler: " + std::to_string(static_cast<int>(s.sampler)) +
                      " is neither sobol nor stratified");
  }
  if (s.threads < 0) {
    return unexpected("settings.threads: " + std::to_string(s.threads) + " is below 0");
  }
  // At most kMaxTile: the tile accumulator is a fixed kMaxTile x kMaxTile block on the stack
  // (tile_loop.cpp), so a larger tile has nowhere to go.
  if (s.tile_size != 4 && s.tile_size != 8 && s.tile_size != 16 && s.tile_size != 32) {
    return unexpected("settings.tile_size: " + std::to_string(s.tile_size) +
                      " is not 4, 8, 16 or 32");
  }
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(s.background[k]) || s.background[k] < 0.0f) {
      return unexpected("settings.background: must be finite and >= 0");
    }
  }
  // Colour may exceed 1 (an HDR background is legitimate in an EXR), alpha may not: it is a
  // coverage.
  if (s.background.a > 1.0f) return unexpected("settings.background: alpha above 1");
  if (auto light = validate_light(s.lighting.key, "settings.lighting.key", true); !light) {
    return light;
  }
  if (auto light = validate_light(s.lighting.fill, "settings.lighting.fill", false); !light) {
    return light;
  }
  if (auto light = validate_light(s.lighting.rim, "settings.lighting.rim", false); !light) {
    return light;
  }
  if (!finite(s.lighting.sky) || !non_negative(s.lighting.sky)) {
    return unexpected("settings.lighting.sky: must be finite and >= 0");
  }
  if (s.lighting.ao_samples < 0 || s.lighting.ao_samples > kMaxAoSamples) {
    return unexpected(outside("lighting.ao_samples", s.lighting.ao_samples, 0, kMaxAoSamples));
  }
  if (!std::isfinite(s.lighting.ao_distance) || s.lighting.ao_distance < 0.0f) {
    return unexpected("settings.lighting.ao_distance: must be finite and >= 0");
  }
  if (!std::isfinite(s.ground.height)) {
    return unexpected("settings.ground.height: must be finite");
  }
  if (!finite(s.ground.albedo) || !non_negative(s.ground.albedo)) {
    return unexpected("settings.ground.albedo: must be finite and >= 0");
  }
  if (!(s.ground.shadow_opacity >= 0.0f && s.ground.shadow_opacity <= 1.0f)) {
    return unexpected("settings.ground.shadow_opacity: must be in [0, 1]");
  }
  if (s.max_transparent_layers < 0 || s.max_transparent_layers > kMaxTransparentLayers) {
    return unexpected(
        outside("max_transparent_layers", s.max_transparent_layers, 0, kMaxTransparentLayers));
  }
  if (!(s.shutter_open >= 0.0f && s.shutter_open <= 1.0f)) {
    return unexpected("settings.shutter_open: " + std::to_string(s.shutter_open) +
                      " is outside [0, 1]");
  }
  if (!(s.shutter_close >= s.shutter_open && s.shutter_close <= 1.0f)) {
    return unexpected("settings.shutter_close: " + std::to_string(s.shutter_close) +
                      " is outside [shutter_open, 1] (shutter_open " +
                      std::to_string(s.shutter_open) + ")");
  }
  if (!(std::isfinite(s.noise_threshold) && s.noise_threshold >= 0.0f)) {
    return unexpected("settings.noise_threshold: " + std::to_string(s.noise_threshold) +
                      " must be finite and >= 0 (0 = off)");
  }
  return ok();
}

int adaptive_round_size(int spp) {
  const int m = std::max(8, spp / 4);
  return std::min(spp, m + (m & 1));
}

int adaptive_round_end(int spp, int done) {
  // A first pass of 4 is safe because the decisions are by blocks (render/tile_loop.cpp): pixel
  // by pixel, 4 samples let too many stop on a chance agreement (an edge all 4 missed, an AO-lit
  // surface whose samples agree), which cost more error than the samples saved. A first pass
  // of 2, even by blocks, left more error at every spp on spaceport frame 300 (quality bench).
  if (done < kAdaptiveFirstPass) return std::min(spp, kAdaptiveFirstPass);
  if (done < 8) return std::min(spp, 8);
  return std::min(spp, done + adaptive_round_size(spp));
}

namespace {

// The calling thread's Cryptomatte accumulator, sized for the largest tile: made on its first
// Cryptomatte tile and kept for the thread's life (TBB's workers outlive a render call), remade
// only when another spp asks for another number of ids per pixel.
CryptomatteAccumulator& thread_cryptomatte_accumulator(int ids_per_pixel) {
  thread_local std::optional<CryptomatteAccumulator> accumulator;
  thread_local int made_for = 0;
  if (!accumulator || made_for != ids_per_pixel) {
    accumulator.emplace(kMaxTile * kMaxTile, ids_per_pixel);
    made_for = ids_per_pixel;
  }
  return *accumulator;
}

// Validates the inputs and derives the per-render constants.
Expected<void> prepare_frame(const Scene& scene, std::span<const Camera> cameras,
                             const RenderSettings& settings, uint32_t frame, FrameContext& f,
                             int& packet_width) {
  Expected<void> s = validate_settings(settings);
  if (!s.has_value()) return unexpected(s.error());
  if (cameras.empty() || cameras.size() > static_cast<size_t>(kMaxMotionSteps)) {
    return unexpected("render: " + std::to_string(cameras.size()) +
                      " camera time steps, outside [1, " + std::to_string(kMaxMotionSteps) + "]");
  }
  for (size_t k = 0; k < cameras.size(); ++k) {
    s = validate_camera(cameras[k]);
    if (!s.has_value()) {
      if (cameras.size() == 1) return unexpected(s.error());
      return unexpected("camera time step " + std::to_string(k) + ": " + s.error().message);
    }
  }
  if (!scene.committed()) {
    return unexpected("render: the scene has changes that were not committed");
  }
  const SceneData& data = scene.data();
  packet_width = 1;
  switch (settings.packets) {
    // Only a width the CPU traces natively: on any other, Embree 3.13.5 routes rtcIntersect8/16
    // through its ray-stream path, which ignores `valid` (render-anchors §4, the packet trap); the
    // native widths are where packets measured 3x single rays (§2b).
    case PacketMode::automatic:
      packet_width = data.device->native_packet_width() >= 16  ? 16
                     : data.device->native_packet_width() >= 8 ? 8
                                                               : 1;
      break;
    case PacketMode::single:
      packet_width = 1;
      break;
    case PacketMode::packet8:
      packet_width = 8;
      break;
    case PacketMode::packet16:
      packet_width = 16;
      break;
  }

  f.scene = &data;
  f.top = data.top;
  f.width = settings.width;
  f.height = settings.height;
  f.spp = settings.spp;
  f.sampler = settings.sampler;
  f.aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  f.motion = data.has_motion || cameras.size() > 1;
  f.time_open = settings.shutter_open;
  f.time_span = settings.shutter_close - settings.shutter_open;
  glm::mat3 world_from_camera;
  if (cameras.size() == 1) {
    const Camera& camera = cameras[0];
    world_from_camera = glm::transpose(glm::mat3(render::camera_from_world(camera)));
    f.eye = camera.from;
    f.tan_y = std::tan(camera.vertical_fov_deg * (std::numbers::pi_v<float> / 180.0f) * 0.5f);
    f.tan_x = f.tan_y * static_cast<float>(settings.width) / static_cast<float>(settings.height);
  } else {
    f.camera_motion = true;
    f.cameras.reserve(cameras.size());
    for (const Camera& camera : cameras) {
      // The camera basis (right, up, forward columns) is a rotation: camera_from_world is rigid.
      glm::quat q = glm::normalize(
          glm::quat_cast(glm::transpose(glm::mat3(render::camera_from_world(camera)))));
      // q and -q are the same orientation; the one nearer the previous step's keeps slerp short.
      if (!f.cameras.empty() && glm::dot(f.cameras.back().orientation, q) < 0.0f) q = -q;
      f.cameras.push_back(CameraStep{camera.from, q, camera.vertical_fov_deg});
    }
    // The lights ride with the camera at the middle of the shutter's time range (they do not
    // blur), and that camera stands for the frame's wherever one camera is needed.
    const CameraView middle = camera_at(f, f.time_open + 0.5f * f.time_span);
    world_from_camera = glm::mat3(middle.right, middle.up, middle.forward);
    f.eye = middle.eye;
    f.tan_x = middle.tan_x;
    f.tan_y = middle.tan_y;
  }
  f.right = world_from_camera[0];
  f.up = world_from_camera[1];
  f.forward = world_from_camera[2];
  // Every random number of the frame descends from (seed, frame) and then the pixel (pixel_key): a
  // pixel is a function of scene, settings, pixel and sample, never of the thread or tile that
  // traced it.
  f.frame_key = sampling::hash(settings.seed, frame);
  const Lighting& l = settings.lighting;
  // The lights are given in camera space (renderer.h) and turned into world space once per frame,
  // so the lanes never transform a light direction.
  f.key_dir = glm::normalize(world_from_camera * l.key.direction_to_light);
  orthonormal_basis(f.key_dir, f.key_t, f.key_b);
  f.key_radiance = l.key.radiance;
  f.key_cos_max =
      std::cos(l.key.angular_diameter_deg * 0.5f * (std::numbers::pi_v<float> / 180.0f));
  // Set exactly rather than trusting cos to return 1: key_ray_direction takes the hard-shadow path
  // only when key_cos_max is not below 1.
  if (l.key.angular_diameter_deg == 0.0f) f.key_cos_max = 1.0f;
  f.fill_dir = glm::normalize(world_from_camera * l.fill.direction_to_light);
  f.fill_radiance = l.fill.radiance;
  f.rim_dir = glm::normalize(world_from_camera * l.rim.direction_to_light);
  f.rim_radiance = l.rim.radiance;
  f.sky = l.sky;
  f.ao_samples = l.ao_samples;
  const Sphere bounds = data.world_bounds.bounding_sphere();
  const float radius = std::fmax(bounds.radius, 1e-6f);
  f.ao_distance = l.ao_distance > 0.0f ? l.ao_distance : radius;
  f.ground = settings.ground;
  f.background = settings.background;
  f.max_layers = settings.max_transparent_layers;
  // One flag for the whole frame: an opaque scene then skips every pass-or-block key and the
  // filter's hand-over (light_rays.h), and its image is the same either way.
  for (const auto& mesh : data.meshes) f.see_through |= mesh->may_be_transparent;
  // Ray offsets scale with the scene so any length unit works.
  f.eps = 1e-4f * std::fmax(radius, glm::length(bounds.center) * 0.01f);
  f.aovs = settings.aov_depth || settings.aov_normal || settings.aov_id;
  f.noise_threshold = settings.noise_threshold;

  return ok();
}

}  // namespace

Expected<RenderStats> render(const Scene& scene, const Camera& camera,
                             const RenderSettings& settings, uint32_t frame, Framebuffer& out,
                             RenderProgress* progress) {
  return render(scene, std::span<const Camera>(&camera, 1), settings, frame, out, progress);
}

Expected<RenderStats> render(const Scene& scene, std::span<const Camera> cameras,
                             const RenderSettings& settings, uint32_t frame, Framebuffer& out,
                             RenderProgress* progress) {
  const auto start = std::chrono::steady_clock::now();
  FrameContext f;
  int packet_width = 1;
  Expected<void> s = prepare_frame(scene, cameras, settings, frame, f, packet_width);
  if (!s.has_value()) return unexpected(s.error());
  const SceneData& data = scene.data();

  const size_t pixels = static_cast<size_t>(settings.width) * settings.height;
  out.width = settings.width;
  out.height = settings.height;
  out.rgba.resize(pixels);
  if (settings.aov_depth) {
    out.depth.resize(pixels);
  } else {
    out.depth.clear();
  }
  if (settings.aov_normal) {
    out.normal.resize(pixels);
  } else {
    out.normal.clear();
  }
  if (settings.aov_id) {
    out.id.resize(pixels);
  } else {
    out.id.clear();
  }
  if (settings.aov_spp) {
    out.spp.resize(pixels);
  } else {
    out.spp.clear();
  }
  if (settings.aov_cryptomatte) {
    out.cryptomatte.resize(settings.width, settings.height);
  } else {
    out.cryptomatte.resize(0, 0);
  }
  // One accumulator per worker thread (thread_cryptomatte_accumulator), reused for all its tiles
  // and frames: the hot path never allocates.
  const int ids_per_pixel = cryptomatte_ids_per_pixel(settings.spp);

  const int ts = settings.tile_size;
  const int tiles_x = (settings.width + ts - 1) / ts;
  const int tiles_y = (settings.height + ts - 1) / ts;
  if (progress) {
    progress->tiles_done.store(0, std::memory_order_relaxed);
    progress->tiles_total.store(static_cast<int64_t>(tiles_x) * tiles_y, std::memory_order_relaxed);
  }
  std::atomic<uint64_t> primary{0}, shadow{0}, occlusion{0}, nonfinite{0};
  std::atomic<size_t> first_nonfinite{pixels};
  (void)data.device->take_error("render: stale");  // errors before this call are not ours
  try {
    tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(
          // Grain 1 with the simple partitioner: one tile per task, so tiles of very different cost
          // (empty background beside the model) balance across the workers. The order tiles run in
          // never shows in the image: each pixel's numbers depend only on its keys.
          tbb::blocked_range<int>(0, tiles_x * tiles_y, 1),
          [&](const tbb::blocked_range<int>& range) {
            Counters c;
            CryptomatteAccumulator* cryptomatte =
                settings.aov_cryptomatte ? &thread_cryptomatte_accumulator(ids_per_pixel) : nullptr;
            for (int t = range.begin(); t != range.end(); ++t) {
              TileRect r;
              r.x0 = (t % tiles_x) * ts;
              r.y0 = (t / tiles_x) * ts;
              r.w = std::min(ts, settings.width - r.x0);
              r.h = std::min(ts, settings.height - r.y0);
              const bool finite = render_tile(f, r, packet_width, cryptomatte, out, c);
              // render_tile answers finite or not for the whole tile, branch-free; the rare tile
              // that is not is scanned again here, off the hot path, to count its pixels.
              for (int y = 0; !finite && y < r.h; ++y) {
                for (int x = 0; x < r.w; ++x) {
                  const size_t o = static_cast<size_t>(r.y0 + y) * f.width + (r.x0 + x);
                  const glm::vec4& p = out.rgba[o];
                  if (std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) &&
                      std::isfinite(p.a)) {
                    continue;
                  }
                  ++nonfinite;
                  size_t seen = first_nonfinite.load();
                  // The lowest pixel index wins, so the pixel reported first is the same whatever
                  // order the threads finished in.
                  while (o < seen && !first_nonfinite.compare_exchange_weak(seen, o)) {
                  }
                }
              }
              if (progress) progress->tiles_done.fetch_add(1, std::memory_order_relaxed);
            }
            // Counted per task in plain integers and added to the atomics once: an atomic add per
            // ray would make the workers contend on one cache line.
            primary += c.primary;
            shadow += c.shadow;
            occlusion += c.occlusion;
          },
          tbb::simple_partitioner());
    });
  } catch (const std::exception& e) {
    return unexpected(std::string("render: ") + e.what());
  }
  s = data.device->take_error("render: tracing");
  if (!s.has_value()) return unexpected(s.error());
  RenderStats stats;
  stats.primary_rays = primary.load();
  stats.shadow_rays = shadow.load();
  stats.occlusion_rays = occlusion.load();
  stats.packet_width = packet_width;
  stats.nonfinite_pixels = nonfinite.load();
  if (first_nonfinite.load() < pixels) {
    stats.first_nonfinite = glm::ivec2(static_cast<int>(first_nonfinite.load() % f.width),
                                       static_cast<int>(first_nonfinite.load() / f.width));
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

Expected<std::vector<SampleTrace>> trace_pixel(const Scene& scene, const Camera& camera,
                                               const RenderSettings& settings, uint32_t frame,
                                               int x, int y) {
  return trace_pixel(scene, std::span<const Camera>(&camera, 1), settings, frame, x, y);
}

Expected<std::vector<SampleTrace>> trace_pixel(const Scene& scene, std::span<const Camera> cameras,
                                               const RenderSettings& settings, uint32_t frame,
                                               int x, int y) {
  FrameContext f;
  int packet_width = 1;
  Expected<void> s = prepare_frame(scene, cameras, settings, frame, f, packet_width);
  if (!s.has_value()) return unexpected(s.error());
  if (x < 0 || y < 0 || x >= settings.width || y >= settings.height) {
    return unexpected("trace: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                      ") outside the " + std::to_string(settings.width) + "x" +
                      std::to_string(settings.height) + " image");
  }
  (void)scene.data().device->take_error("trace: stale");
  std::vector<SampleTrace> samples = trace_pixel_samples(f, x, y);
  s = scene.data().device->take_error("trace: tracing");
  if (!s.has_value()) return unexpected(s.error());
  return samples;
}

}  // namespace xanim::render
