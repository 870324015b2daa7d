// SPDX-License-Identifier: MIT
// The CPU ray tracer: renders one frame of a committed Scene into a Framebuffer.
//
// Shading model (all values linear RGB, no tone mapping):
//   colour = emissive
//          + sum over {key, fill, rim}:  visibility * radiance * (albedo * max(0, N.L)
//                                   + specular * max(0, N.H)^power  [only where N.L > 0])
//          + sky * albedo * (fraction of ambient-occlusion rays that escape)
// with albedo = material diffuse * texture * vertex colour (render/mesh.h). `radiance` is what
// a white Lambertian surface facing the light reflects (so its irradiance is pi * radiance).
// Only the key light casts shadows; the fill and rim lights are unshadowed (visibility 1). The
// rim light sits behind the subject (its direction points away from the camera) and so lights
// only the edges facing away from the viewer; its default radiance is 0 (off). A visible ground
// receives radiance * L.y from each light above it (shadowed for the key) plus sky * AO.
// Transparency: a surface whose material has alpha_blend on (Direct3D 9's alpha blending, off by
// default: render/mesh.h) has the opacity diffuse.a * texture alpha * vertex-colour alpha; every
// other surface is opaque, whatever its alpha. Camera rays pass it with probability
// 1 - opacity; key-light shadow rays and AO rays are blocked by it with probability opacity,
// decided by one random number per (ray, surface triangle), so a shadow through a
// half-transparent surface has, on average, half the strength. Meshes that are fully opaque
// are traced without any filter (Embree's occlusion filter is installed only on meshes that
// can be see-through). Surfaces are two-sided: the normal is turned towards
// the viewer, so winding and mirrored (negative-determinant) transforms never show back faces
// darkened. Lights are given in camera space and so ride with the camera (a turntable keeps
// its lighting).
//
// Sampling: `spp` samples per pixel with a box filter, from `sampler`'s patterns (Owen-scrambled
// Sobol by default, or stratified jitter). Every random number is
// derived from (seed, frame, pixel, sample, dimension), so a pixel's value is a pure function
// of (scene, camera, settings, frame, pixel) and images are bit-identical for any thread
// count, tile size or tile order. Camera rays are traced in coherent 4x4 (16-wide) or 4x2
// (8-wide) packets where the CPU supports them natively, and the shadow and occlusion rays of
// a packet's samples as packets of the same width (fewer than three go one by one). Hit
// processing and shading run over a packet's samples as arrays, in loops compiled for AVX-512,
// AVX2 and baseline x86-64 alike and picked by the CPU at load time; all three compute the same
// values. Packet and single-ray tracing give the same image up to rare grazing-angle pixels.
//
// Motion blur (render/scene.h): when some instance has more than one time step, or the render is
// given more than one camera, each camera sample gets a time of its own, a stratified dimension
// of the pixel's samples, a pattern drawn independently of the others, uniformly over
// [shutter_open, shutter_close]; the camera ray, its transparency continuations, its key-light
// shadow ray and its AO rays are all traced at that time, and the sample is shaded with the scene's
// pose then. So the AOVs blur with the colour: Cryptomatte coverage is the fraction of samples that
// end on an instance over the shutter, Z / N / id are those of the nearest sample (of any time). A
// pixel is still a function of (scene, cameras, settings, frame, pixel). Without motion the time
// is neither drawn nor used, and the image is the static render's, bit for bit.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "base/expected.h"
#include "base/limits.h"
#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/sampling.h"
#include "render/scene.h"

namespace xanim::render {

// A directional light defined in camera space.
struct DirectionalLight {
  // Direction from the surface towards the light, camera space (+X right, +Y up, +Z forward
  // into the picture). Any non-zero length; normalised internally.
  glm::vec3 direction_to_light{-0.5f, 0.7f, -0.6f};
  // Linear RGB radiance scale (>= 0); see the shading model above. Zero disables the light.
  glm::vec3 radiance{1.0f};
  // Key light only: full angular diameter in degrees of the light's disc, in
  // [0, kMaxKeyAngularDiameterDeg]. 0 gives
  // hard shadows; larger values soften them (shading itself uses the central direction).
  float angular_diameter_deg = 2.0f;
};

struct Lighting {
  DirectionalLight key;                                               // casts shadows
  DirectionalLight fill{{0.7f, 0.1f, -0.6f}, glm::vec3(0.2f), 0.0f};  // no shadows
  // Behind the subject, above it: lights silhouette edges facing away from the camera. No
  // shadows. Off (radiance 0) by default; front ends choose its strength.
  DirectionalLight rim{{0.0f, 0.6f, 0.8f}, glm::vec3(0.0f), 0.0f};
  // Uniform sky radiance (>= 0) seen by the ambient-occlusion rays.
  glm::vec3 sky{0.25f};
  // Occlusion rays per camera sample, in [0, kMaxAoSamples]; 0 applies the sky unoccluded.
  int ao_samples = 2;
  // Maximum occluder distance in world units; 0 means the scene's bounding-sphere radius.
  float ao_distance = 0.0f;
};

enum class GroundMode {
  none,            // no ground
  shadow_catcher,  // invisible ground whose key-light shadow darkens the image: it adds black
                   // with alpha = shadow * shadow_opacity, so it composites over anything
  visible,         // an opaque lit ground plane of colour `albedo`
};

// An infinite horizontal plane y = height, seen only from above.
struct Ground {
  GroundMode mode = GroundMode::none;
  float height = 0.0f;  // world units; e.g. Scene::world_bounds().lo.y
  glm::vec3 albedo{0.5f};
  float shadow_opacity = 0.6f;  // [0, 1], shadow_catcher only
};

enum class PacketMode {
  automatic,  // the widest packet the CPU traces natively (16 with AVX-512, 8 with AVX2), else
              // single
  single,     // rtcIntersect1 per primary ray
  packet8,    // rtcIntersect8
  packet16,   // rtcIntersect16 (emulated, and slower, where not native)
};

struct RenderSettings {
  int width = 640;    // pixels, [1, kMaxImageSide] (base/limits.h)
  int height = 360;   // pixels, [1, kMaxImageSide]
  int spp = 4;        // samples per pixel, [1, kMaxSpp]
  uint32_t seed = 0;  // changes the noise pattern only
  // The sample pattern of every sampled dimension (pixel position, ray time, key-light disc,
  // AO directions): Owen-scrambled Sobol by default; stratified N-rooks jitter renders the
  // images of xanim before the Sobol sampler bit for bit (render/sampling.h).
  sampling::Sampler sampler = sampling::Sampler::sobol;
  // Worker threads, 0 = all available. Never changes the image.
  int threads = 0;
  // Square tile edge in pixels: 4, 8, 16 or 32. Never changes the image.
  int tile_size = 16;
  PacketMode packets = PacketMode::automatic;
  // Premultiplied linear RGBA behind everything; transparent (alpha 0) by default, so output
  // alpha is coverage.
  glm::vec4 background{0.0f};
  Lighting lighting;
  Ground ground;
  // Camera rays pass at most this many partly transparent surfaces
  // ([0, kMaxTransparentLayers]); after that the next one is taken as opaque. Fully transparent
  // surfaces (opacity 0) add nothing and are always passed, uncounted.
  int max_transparent_layers = 8;
  // Which optional AOVs to fill (see Framebuffer).
  bool aov_depth = false;
  bool aov_normal = false;
  bool aov_id = false;
  // Framebuffer::cryptomatte: per pixel, the kCryptomatteRanks instances of most coverage,
  // from every camera sample's final surface (a sample that passes transparent surfaces counts
  // for the one it ends on, weight 1), coverage = samples / spp. Instances without a
  // Cryptomatte id and the ground add nothing. Exact while a pixel sees at most
  // cryptomatte_ids_per_pixel(spp) distinct instances. Deterministic like the colour.
  bool aov_cryptomatte = false;
  // Motion blur: the camera rays' times, in the span of the scene's time steps and cameras
  // (0 = every instance's and camera's first step, 1 = the last; render/scene.h). 0 <=
  // shutter_open <= shutter_close <= 1. Equal values put every ray at that one time. The
  // default, the whole span, is what a caller who samples its steps over the shutter interval
  // wants. Ignored (never even drawn) when nothing has more than one step.
  float shutter_open = 0.0f;
  float shutter_close = 1.0f;
  // Adaptive sampling: 0 (the default) gives every pixel `spp` samples, as always, bit for bit.
  // T > 0 (finite) lets a pixel stop early once its estimated noise is below T. Samples are
  // taken in rounds that end at adaptive_round_end: 4 (the first pass), 8, then every
  // max(8, spp / 4) up to spp. After a round that ends at n < spp samples, a pixel is quiet when
  //   e = (s_r + s_g + s_b + s_a) / (1e-4 + sqrt(r + g + b)) < T,
  // with (r, g, b, a) the mean of its n samples and s_c = sqrt(var_c / n) the standard error of
  // channel c's mean, var_c the unbiased variance of its n samples. (Not Cycles' difference from
  // the mean of the even-indexed half: with the Sobol sampler both halves are stratified alike,
  // so a penumbra's halves agree and it would stop at once; the variance overstates the error of
  // a stratified mean, so it errs on the side of more samples.) Pixels stop by blocks of 4 x 4
  // aligned to the image (x / 4, y / 4; cut by the image's right and bottom edges): a block
  // stops when all its pixels are quiet. Four samples of one pixel can agree by chance (an edge
  // they all missed) where its neighbours' do not, and a block is one 16-ray packet (two 8-ray
  // ones), which costs nearly as much with one pixel left as with sixteen. T is the noise left, as
  // a fraction of the square root of the pixel's brightness (so dark pixels are held to a finer
  // absolute noise). 0.01 is Cycles' default; 0.02 - 0.05 suits previews. Alpha counts in the
  // noise, so a shadow catcher's penumbra keeps sampling. A pixel that stops after n samples used
  // sample indices 0..n-1, and it, its alpha, its Cryptomatte coverage and its AOVs are resolved
  // with 1 / n. The decisions read the samples of the pixel's block only, and tiles are whole
  // blocks (tile_size is a multiple of 4), so they are the same for any tile size, tile order,
  // thread count or packet width, and in a frame rendered alone or in a range. With spp <= 4 every
  // pixel takes spp.
  float noise_threshold = 0.0f;
  // Framebuffer::spp: the samples each pixel took (spp everywhere when noise_threshold is 0).
  bool aov_spp = false;
};

// Adaptive sampling's schedule (RenderSettings::noise_threshold) for `spp` >= 1 samples per
// pixel: the first pass, and the side of the aligned blocks of pixels that stop together.
inline constexpr int kAdaptiveFirstPass = 4;
inline constexpr int kAdaptiveBlock = 4;
// The rounds after the one ending at 8: max(8, spp / 4) samples, rounded up to even, at most spp.
int adaptive_round_size(int spp);
// The sample count at which the round after `done` samples ends (0 <= done < spp): 4 for the
// first pass, then 8, then done + adaptive_round_size(spp); never past spp.
int adaptive_round_end(int spp, int done);

// The one check of a RenderSettings: every range stated above. The error names the first bad
// field as a path from the settings ("settings.lighting.key.radiance: ..."), so front ends can
// pass it on unchanged.
Expected<void> validate_settings(const RenderSettings& settings);

struct RenderStats {
  uint64_t primary_rays = 0;  // camera rays, including continuations through transparency
  uint64_t shadow_rays = 0;
  uint64_t occlusion_rays = 0;  // ambient occlusion
  int packet_width = 1;         // the primary-ray packet width used
  double seconds = 0.0;         // wall-clock time of the render call
  // Pixels whose RGBA came out NaN or infinite (a bug or absurd input, e.g. radiance 1e38),
  // and the first of them in row-major order ((-1, -1) when none). Re-run that pixel with
  // TracePixel to see its samples.
  uint64_t nonfinite_pixels = 0;
  glm::ivec2 first_nonfinite{-1, -1};
};

// How far a render call has come, for progress displays: readable from any thread while the
// render runs. render() sets `tiles_total` before the first tile and counts finished tiles in
// `tiles_done` (relaxed increments: a reader sees a value that was true recently).
struct RenderProgress {
  std::atomic<int64_t> tiles_done{0};
  std::atomic<int64_t> tiles_total{0};
};

// Renders `frame` (any value; it only decorrelates noise between frames) of a committed scene
// seen through `camera` into `out`, which is resized as needed and may be reused across
// frames. `progress` (optional, not owned) is reset and then advanced tile by tile; it never
// changes the image. Errors: invalid settings or camera, uncommitted scene, or an Embree error
// reported during tracing. On error `out` holds unspecified pixels.
Expected<RenderStats> render(const Scene& scene, const Camera& camera,
                             const RenderSettings& settings, uint32_t frame, Framebuffer& out,
                             RenderProgress* progress = nullptr);

// Camera motion blur: `cameras` holds the camera at each of K time steps, evenly spaced over
// ray time [0, 1] like the scene's steps (render/scene.h), K in [1, kMaxMotionSteps]; every one
// is validated. A sample at time t sees through the camera interpolated between its two
// neighbouring steps: the eye linearly, the orientation by slerp, the field of view linearly.
// K = 1 is the single-camera render() exactly. Errors as render(), plus an empty span or more
// than kMaxMotionSteps cameras.
Expected<RenderStats> render(const Scene& scene, std::span<const Camera> cameras,
                             const RenderSettings& settings, uint32_t frame, Framebuffer& out,
                             RenderProgress* progress = nullptr);

// One camera sample of a traced pixel.
struct SampleTrace {
  glm::vec2 position;            // continuous pixel coordinates of the sample
  glm::vec3 direction;           // world-space unit ray direction
  glm::vec4 rgba;                // the sample's premultiplied value
  float depth;                   // view-axis depth of the object hit (Framebuffer), +inf when none
  uint32_t id;                   // instance id, kNoInstanceId when no object
  uint32_t cryptomatte_id_bits;  // the instance's Cryptomatte id bits, 0 when none or no object
  float time;                    // the sample's ray time in [0, 1]; 0 when nothing moves
};

// Debugging aid: re-traces every sample of pixel (x, y) exactly as Render computes it (single
// rays) and returns them in sample order: all spp, or with a noise threshold the n the pixel
// took (the same per-pixel rule). Their sum in sample order times (1.0f / n) is the pixel Render
// writes with PacketMode::single, bit for bit. Errors like Render, plus a pixel
// outside the image.
Expected<std::vector<SampleTrace>> trace_pixel(const Scene& scene, const Camera& camera,
                                               const RenderSettings& settings, uint32_t frame,
                                               int x, int y);
// The same for a render with one camera per time step (render()'s span overload).
Expected<std::vector<SampleTrace>> trace_pixel(const Scene& scene, std::span<const Camera> cameras,
                                               const RenderSettings& settings, uint32_t frame,
                                               int x, int y);

}  // namespace xanim::render
