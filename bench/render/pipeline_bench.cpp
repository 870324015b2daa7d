// SPDX-License-Identifier: MIT
// Pipeline benchmark: the costs of `xanim render`'s production path, printed with the ratios the
// render issues set targets for, from one run.
// Usage: xanim_pipeline_bench [--quick] [--tiny PATH_TO_tiny.x] [--profile setup|production|bare]
//        [--motion-blur]
// (--tiny defaults to ../shared/xfiles/dxsdk/tiny.x beside the source tree; case 6 is skipped
// when the file is absent. --profile runs one path of case 1 only, 30 frames, for perf: see
// bench/README.md. --motion-blur runs case 7 alone).
//
// The scene is a 64-mesh rigid hierarchy built as an .X model (8 arms of 8 chained frames, each
// frame carrying a bumpy sphere, every frame animated) and converted by scenes/model_scene.h.
//  1. Throughput: the production renderer limited to primary + one shadow ray per sample with
//     Lambert shading, against a bare Embree loop tracing the same kind of rays
//     (rtcIntersect16 / rtcOccluded16 over 4x4 packets in 16x16 tiles, no shading) on the same
//     Embree scene; then both with 2 ambient-occlusion rays per sample added (the bare loop
//     traces them as rtcOccluded16 packets of the same length). Targets: >= 0.9 each.
//  2. Scene update per frame (world matrices + instance transforms + top-level rebuild) over the
//     frame's render time at 640x360, 4 spp (target <= 1 %), and against re-posing every mesh on
//     the CPU and rebuilding one flat BVH (target >= 1000x cheaper).
//  3. Thread scaling: render time with 1 thread over 2 threads (target >= 1.9).
//  4. End to end: a 120-frame `run_render_job` (EXR writes included) wall time over the sum of
//     its frames' render times (target <= 1.05).
//  5. Static merge: one fixed 1M-triangle mesh (render::Placement::fixed) and 8 moving meshes,
//     traced by the bare loop through the production scene, against one flat BVH of the same
//     posed triangles (target: within 10 %) and against the same scene with every mesh
//     instanced (the instancing tax the merge removes).
//  6. tiny.x, 31 frames at 320x240, 4 spp: the real `xanim render` process from start to exit
//     (target <= 1.0 s), printed beside its render time (the host's speed).
//  7. Motion blur (issue 22): the case-2 hierarchy with every mesh moving, 3 time steps over a
//     180-degree shutter (quaternion instance motion), rendered by production Render with the
//     default lighting against the same scene and path without blur (target: blur >= 0.75x the
//     speed), and the per-frame update with blur (3 world passes, 64 set_motion_transforms, the
//     top-level motion-blur BVH) as a share of the blurred frame (target <= 3 %).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <spawn.h>
#include <sys/wait.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "anim/file_controller.h"
#include "anim/frame_hierarchy.h"
#include "anim/keyframed_set.h"
#include "anim/xfile/model.h"
#include "anim/xfile/writer.h"
#include "bench/render/hierarchy_model.h"
#include "render/device.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "render/sampling.h"
#include "scenes/pipeline/model_scene.h"
#include "scenes/pipeline/render_job.h"
#include "scenes/playback/frame_loop.h"

namespace {

using namespace xanim;
using bench::hierarchy_model;
using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The 1-minute load average: the machine is shared, and ratios (thread scaling above all) are
// only meaningful when it is near the bench's own thread count.
std::string load_average() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return "?";
  char buf[64] = {0};
  const bool ok = std::fgets(buf, sizeof buf, f) != nullptr;
  std::fclose(f);
  if (!ok) return "?";
  std::string s(buf);
  return s.substr(0, s.find(' '));
}

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "xanim_pipeline_bench: %s\n", what.c_str());
  std::exit(1);  // a benchmark tool may exit; the libraries never do
}

template <typename T>
T check(Expected<T> r, const char* what) {
  if (!r.has_value()) die(std::string(what) + ": " + r.error().message);
  return std::move(r).value();
}
void check(const Expected<void>& s, const char* what) {
  if (!s.has_value()) die(std::string(what) + ": " + s.error().message);
}

// Lambert + one hard shadow ray per sample: what the bare loop below also traces.
render::RenderSettings primary_and_shadow(int width, int height, int spp) {
  render::RenderSettings s;
  s.width = width;
  s.height = height;
  s.spp = spp;
  s.lighting.fill.radiance = glm::vec3(0.0f);
  s.lighting.sky = glm::vec3(0.0f);
  s.lighting.ao_samples = 0;
  s.lighting.key.angular_diameter_deg = 0.0f;
  s.packets = render::PacketMode::packet16;
  return s;
}

// The bare Embree loop: per 16x16 tile, 4x4 packets of camera rays (one per sample, the same
// stratified positions are not needed for a cost comparison: the pixel grid jittered by the
// sample index), rtcIntersect16, then rtcOccluded16 towards the key light for the lanes that
// hit. Returns the number of rays traced.
// With `single_shadows`, the shadow rays go one by one through rtcOccluded1 (what render/
// does), to attribute the gap between production and the packet loop.
// With `ao_rays` > 0, each hit also traces that many occlusion rays of length `ao_distance` as
// rtcOccluded16 packets, cosine-distributed around the direction back to the camera (the same
// kind and length of rays as the renderer's ambient occlusion; their exact directions do not
// matter for a cost comparison).
uint64_t bare_loop(RTCScene top, const render::Camera& cam, const render::RenderSettings& s,
                   double* ms, int threads, bool single_shadows = false, int ao_rays = 0,
                   float ao_distance = 1.0f) {
  const glm::vec3 forward = glm::normalize(cam.to - cam.from);
  const glm::vec3 right = glm::normalize(glm::cross(cam.up, forward));
  const glm::vec3 up = glm::cross(forward, right);
  const float tan_y = std::tan(glm::radians(cam.vertical_fov_deg) * 0.5f);
  const float tan_x = tan_y * static_cast<float>(s.width) / static_cast<float>(s.height);
  const glm::vec3 l = s.lighting.key.direction_to_light;
  const glm::vec3 to_light = glm::normalize(right * l.x + up * l.y + forward * l.z);
  const int tiles_x = (s.width + 15) / 16, tiles_y = (s.height + 15) / 16;
  std::atomic<uint64_t> rays{0};
  const auto t0 = Clock::now();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 0, tiles_x), [&](const auto& r) {
      uint64_t local = 0;
      RTCIntersectContext coherent, incoherent;
      rtcInitIntersectContext(&coherent);
      coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcInitIntersectContext(&incoherent);
      for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty) {
        for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx) {
          for (int sample = 0; sample < s.spp; ++sample) {
            const float jx = (static_cast<float>(sample % 2) + 0.5f) * 0.5f;
            const float jy = (static_cast<float>(sample / 2 % 2) + 0.5f) * 0.5f;
            for (int py = ty * 16; py < std::min(ty * 16 + 16, s.height); py += 4) {
              for (int px = tx * 16; px < std::min(tx * 16 + 16, s.width); px += 4) {
                alignas(64) int valid[16];
                alignas(64) RTCRayHit16 rh;
                for (int i = 0; i < 16; ++i) {
                  const int x = px + i % 4, y = py + i / 4;
                  valid[i] = (x < s.width && y < s.height) ? -1 : 0;
                  const float u = ((x + jx) / s.width * 2 - 1) * tan_x;
                  const float v = (1 - (y + jy) / s.height * 2) * tan_y;
                  const glm::vec3 d = glm::normalize(forward + u * right + v * up);
                  rh.ray.org_x[i] = cam.from.x;
                  rh.ray.org_y[i] = cam.from.y;
                  rh.ray.org_z[i] = cam.from.z;
                  rh.ray.dir_x[i] = d.x;
                  rh.ray.dir_y[i] = d.y;
                  rh.ray.dir_z[i] = d.z;
                  rh.ray.tnear[i] = 0.0f;
                  rh.ray.tfar[i] = valid[i] ? std::numeric_limits<float>::infinity()
                                            : -std::numeric_limits<float>::infinity();
                  rh.ray.time[i] = 0.0f;
                  rh.ray.mask[i] = 0xffffffffu;
                  rh.ray.id[i] = i;
                  rh.ray.flags[i] = 0;
                  rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
                  rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
                  local += valid[i] != 0;
                }
                rtcIntersect16(valid, top, &coherent, &rh);
                alignas(64) int shadow_valid[16];
                alignas(64) RTCRay16 sh;
                for (int i = 0; i < 16; ++i) {
                  const bool hit = valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
                  shadow_valid[i] = hit ? -1 : 0;
                  const float t = hit ? rh.ray.tfar[i] : 0.0f;
                  sh.org_x[i] = rh.ray.org_x[i] + t * rh.ray.dir_x[i];
                  sh.org_y[i] = rh.ray.org_y[i] + t * rh.ray.dir_y[i];
                  sh.org_z[i] = rh.ray.org_z[i] + t * rh.ray.dir_z[i];
                  sh.dir_x[i] = to_light.x;
                  sh.dir_y[i] = to_light.y;
                  sh.dir_z[i] = to_light.z;
                  sh.tnear[i] = 1e-3f;
                  sh.tfar[i] = hit ? std::numeric_limits<float>::infinity()
                                   : -std::numeric_limits<float>::infinity();
                  sh.time[i] = 0.0f;
                  sh.mask[i] = 0xffffffffu;
                  sh.id[i] = i;
                  sh.flags[i] = 0;
                  local += hit;
                }
                for (int j = 0; j < ao_rays; ++j) {
                  alignas(64) RTCRay16 ao;
                  for (int i = 0; i < 16; ++i) {
                    const glm::vec3 n(-rh.ray.dir_x[i], -rh.ray.dir_y[i], -rh.ray.dir_z[i]);
                    const glm::vec3 a =
                        std::fabs(n.x) > 0.5f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
                    const glm::vec3 t = glm::normalize(glm::cross(a, n)), b = glm::cross(n, t);
                    const uint32_t h =
                        render::sampling::hash(static_cast<uint32_t>(px * 7 + i),
                                               static_cast<uint32_t>(py), sample * 8 + j);
                    const float u1 = render::sampling::to_unit_float(h);
                    const float u2 = render::sampling::to_unit_float(render::sampling::hash(h));
                    const float rad = std::sqrt(u1), phi = 2.0f * std::numbers::pi_v<float> * u2;
                    const glm::vec3 d = rad * std::cos(phi) * t + rad * std::sin(phi) * b +
                                        std::sqrt(std::fmax(0.0f, 1.0f - u1)) * n;
                    ao.org_x[i] = sh.org_x[i];
                    ao.org_y[i] = sh.org_y[i];
                    ao.org_z[i] = sh.org_z[i];
                    ao.dir_x[i] = d.x;
                    ao.dir_y[i] = d.y;
                    ao.dir_z[i] = d.z;
                    ao.tnear[i] = 1e-3f;
                    ao.tfar[i] =
                        shadow_valid[i] ? ao_distance : -std::numeric_limits<float>::infinity();
                    ao.time[i] = 0.0f;
                    ao.mask[i] = 0xffffffffu;
                    ao.id[i] = i;
                    ao.flags[i] = 0;
                    local += shadow_valid[i] != 0;
                  }
                  rtcOccluded16(shadow_valid, top, &incoherent, &ao);
                }
                if (!single_shadows) {
                  rtcOccluded16(shadow_valid, top, &incoherent, &sh);
                  continue;
                }
                for (int i = 0; i < 16; ++i) {
                  if (!shadow_valid[i]) continue;
                  RTCRay ray{};
                  ray.org_x = sh.org_x[i];
                  ray.org_y = sh.org_y[i];
                  ray.org_z = sh.org_z[i];
                  ray.dir_x = sh.dir_x[i];
                  ray.dir_y = sh.dir_y[i];
                  ray.dir_z = sh.dir_z[i];
                  ray.tnear = sh.tnear[i];
                  ray.tfar = sh.tfar[i];
                  ray.mask = 0xffffffffu;
                  rtcOccluded1(top, &incoherent, &ray);
                }
              }
            }
          }
        }
      }
      rays += local;
    });
  });
  *ms = elapsed_ms(t0, Clock::now());
  return rays.load();
}

// A displaced UV sphere of about 2 * rings * segments triangles, centred at the origin.
render::MeshData render_sphere(int rings, int segments, float radius) {
  render::MeshData m;
  test_support::uv_sphere_lattice<float>(
      rings, segments,
      [&](const test_support::SphereVertex<float>& v) {
        m.positions.push_back(
            radius * (1.0f + 0.05f * std::sin(9.0f * v.theta) * std::sin(7.0f * v.phi)) * v.normal);
        m.normals.push_back(v.normal);
      },
      [&](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
        m.triangles.push_back({a, c, b});
        m.triangles.push_back({b, c, d});
      });
  render::Material grey;
  grey.diffuse = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
  m.materials = {grey};
  return m;
}

// 5. One fixed 1M-triangle mesh and 8 moving ones: the merged scene against one flat BVH of the
// same posed triangles, and against every mesh instanced.
void static_merge(const std::shared_ptr<render::Device>& device, int reps) {
  const render::MeshData big = render_sphere(512, 1024, 1.0f);  // 1,048,576 triangles
  const render::MeshData small = render_sphere(50, 50, 0.25f);  // 5,000 triangles
  std::vector<glm::mat4> small_at;
  for (int k = 0; k < 8; ++k) {
    const float a = 2.0f * std::numbers::pi_v<float> * static_cast<float>(k) / 8.0f;
    small_at.push_back(
        glm::translate(glm::mat4(1.0f), glm::vec3(1.5f * std::cos(a), 0.3f, 1.5f * std::sin(a))));
  }
  auto build = [&](render::Placement big_placement) {
    render::Scene scene = check(render::Scene::create(device), "scene");
    const render::MeshId b = check(scene.add_mesh(big), "big mesh");
    const render::MeshId m = check(scene.add_mesh(small), "small mesh");
    check(scene.add_instance(b, glm::mat4(1.0f), 0, big_placement), "big instance");
    for (int k = 0; k < 8; ++k)
      check(scene.add_instance(m, small_at[static_cast<size_t>(k)], static_cast<uint32_t>(k + 1)),
            "small");
    check(scene.commit(), "commit");
    return scene;
  };
  const auto t0 = Clock::now();
  render::Scene merged = build(render::Placement::fixed);
  const double merged_build_ms = elapsed_ms(t0, Clock::now());
  const auto t1 = Clock::now();
  render::Scene instanced = build(render::Placement::moving);
  const double instanced_build_ms = elapsed_ms(t1, Clock::now());
  // The flat reference: every posed triangle in one Embree scene, no instance at all.
  RTCScene flat = rtcNewScene(device->handle());
  rtcSetSceneBuildQuality(flat, RTC_BUILD_QUALITY_HIGH);
  auto add_flat = [&](const render::MeshData& mesh, const glm::mat4& world_from_object) {
    RTCGeometry g = rtcNewGeometry(device->handle(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, mesh.positions.size()));
    void* idx = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12,
                                        mesh.triangles.size());
    std::memcpy(idx, mesh.triangles.data(), mesh.triangles.size() * 12);
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      const glm::vec3 p = glm::vec3(world_from_object * glm::vec4(mesh.positions[i], 1.0f));
      v[3 * i] = p.x;
      v[3 * i + 1] = p.y;
      v[3 * i + 2] = p.z;
    }
    rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_HIGH);
    rtcCommitGeometry(g);
    rtcAttachGeometry(flat, g);
    rtcReleaseGeometry(g);
  };
  add_flat(big, glm::mat4(1.0f));
  for (const glm::mat4& m : small_at) add_flat(small, m);
  rtcCommitScene(flat);
  check(device->take_error("flat scene"), "flat scene");

  const render::Camera camera = render::turntable(merged.world_bounds().bounding_sphere(), 30.0f,
                                                  25.0f, 40.0f, 16.0f / 9.0f, 0.05f);
  const render::RenderSettings s = primary_and_shadow(640, 360, 4);
  std::vector<double> on_merged, on_flat, on_instanced, prod_merged, prod_instanced;
  render::Framebuffer fb;
  for (int r = 0; r < reps; ++r) {
    double ms = 0;
    uint64_t n = bare_loop(merged.embree_scene(), camera, s, &ms, tbb::task_arena::automatic);
    on_merged.push_back(static_cast<double>(n) / ms * 1e-3);
    n = bare_loop(flat, camera, s, &ms, tbb::task_arena::automatic);
    on_flat.push_back(static_cast<double>(n) / ms * 1e-3);
    n = bare_loop(instanced.embree_scene(), camera, s, &ms, tbb::task_arena::automatic);
    on_instanced.push_back(static_cast<double>(n) / ms * 1e-3);
    render::RenderStats st = check(render::render(merged, camera, s, 0, fb), "render merged");
    prod_merged.push_back(static_cast<double>(st.primary_rays + st.shadow_rays) / st.seconds *
                          1e-6);
    st = check(render::render(instanced, camera, s, 0, fb), "render instanced");
    prod_instanced.push_back(static_cast<double>(st.primary_rays + st.shadow_rays) / st.seconds *
                             1e-6);
  }
  rtcReleaseScene(flat);
  std::printf(
      "\n[5] static merge: 1 fixed mesh of %zu triangles + 8 moving of %zu, 640x360, 4 spp, "
      "primary + shadow\n",
      big.triangles.size(), small.triangles.size());
  std::printf("  bare packet loop: merged scene %.1f Mrays/s, flat BVH %.1f, all instanced %.1f\n",
              median(on_merged), median(on_flat), median(on_instanced));
  std::printf("  production Render: merged %.1f Mrays/s, all instanced %.1f (x%.2f)\n",
              median(prod_merged), median(prod_instanced),
              median(prod_merged) / median(prod_instanced));
  std::printf("  scene build: merged %.0f ms, all instanced %.0f ms\n", merged_build_ms,
              instanced_build_ms);
  std::printf("  merged / flat: %.3f (target >= 0.9); instanced / flat: %.3f\n",
              median(on_merged) / median(on_flat), median(on_instanced) / median(on_flat));
}

// 6. The real CLI on tiny.x, process start to exit.
void tiny_end_to_end(const std::filesystem::path& tiny, int reps) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("xanim_pipeline_bench_tiny_" + std::to_string(::getpid()));
  std::vector<double> wall_s;
  for (int r = 0; r < reps; ++r) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string out = (dir / "f.####.exr").string();
    const std::string model = tiny.string();
    std::vector<std::string> args = {
        XANIM_CLI_PATH, "render", model, "--frames", "0-30", "--size",
        "320x240",      "--spp",  "4",   "--out",    out,    "--quiet"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const auto t0 = Clock::now();
    pid_t pid = 0;
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
      die("cannot start xanim");
    int status = 0;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      die("xanim render tiny.x failed");
    }
    wall_s.push_back(elapsed_ms(t0, Clock::now()) * 1e-3);
  }
  // The same job in-process, for the split of its time.
  scenes::pipeline::RenderJob job;
  job.model = tiny;
  job.frames = scenes::playback::FrameRange{0, 30};
  job.settings.width = 320;
  job.settings.height = 240;
  job.settings.spp = 4;
  job.output.pattern = (dir / "g.####.exr").string();
  auto summary = scenes::pipeline::run_render_job(job);
  if (!summary) die(summary.error().message);
  std::filesystem::remove_all(dir);
  std::printf("\n[6] tiny.x, 31 frames 320x240 4 spp, `xanim render` process start to exit\n");
  std::printf(
      "  end to end %.2f s (target <= 1.0 s); in-process: setup %.2f s, frame loop %.2f s, of "
      "which rendering %.2f s\n",
      median(wall_s), summary->setup_s, summary->wall_s, summary->render_s);
}

}  // namespace

// Case 7. Each time step's pose comes from a controller of its own, driven through the frames at
// the step's offset from the frame time (the shutter [t, t + 0.5 frame] sampled at 3 steps), so
// that every step is what the animation gives at that time; the pipeline's clone of the primary
// controller (issue 22) samples the same times.
void motion_blur(const scenes::pipeline::ConvertedModel& converted,
                 const std::shared_ptr<render::Device>& device, const render::Camera& camera,
                 bool quick) {
  constexpr int kSteps = 3;
  constexpr double kFps = 30.0, kShutter = 0.5;
  std::vector<anim::xfile::Model> models;
  std::vector<scenes::playback::FrameLoop> loops;
  models.reserve(kSteps);
  loops.reserve(kSteps);
  for (int k = 0; k < kSteps; ++k) {
    models.push_back(hierarchy_model(50, 50));
    loops.emplace_back(
        *models.back().controller,
        scenes::playback::FrameLoopSpec{kFps, kShutter * k / (kSteps - 1) / kFps, std::nullopt});
  }
  render::Scene blurred = check(render::Scene::create(device), "scene");
  render::Scene still = check(render::Scene::create(device), "scene");
  std::vector<render::InstanceId> blurred_ids, still_ids;
  for (const scenes::pipeline::ConvertedMesh& m : converted.meshes) {
    const render::MeshId b = check(blurred.add_mesh(m.data), "mesh");
    const render::MeshId st = check(still.add_mesh(m.data), "mesh");
    blurred_ids.push_back(
        check(blurred.add_instance(b, glm::mat4(1.0f), static_cast<uint32_t>(m.frame)), "inst"));
    still_ids.push_back(
        check(still.add_instance(st, glm::mat4(1.0f), static_cast<uint32_t>(m.frame)), "inst"));
  }
  check(blurred.commit(), "commit");
  check(still.commit(), "commit");
  const std::size_t frames_count = models[0].hierarchy.size();
  std::vector<std::vector<anim::Mat4>> world(kSteps, std::vector<anim::Mat4>(frames_count));
  std::vector<glm::mat4> steps(kSteps);
  render::RenderSettings s;  // production defaults: key + fill + sky AO
  s.width = 640;
  s.height = 360;
  s.spp = 4;
  render::Framebuffer fb;
  std::vector<double> update_ms, blur_ms, still_ms;
  const int frames = quick ? 6 : 24;
  for (int f = 0; f < frames; ++f) {
    for (int k = 0; k < kSteps; ++k) {
      if (!loops[k].next()) die("advance");
    }
    const auto t0 = Clock::now();
    for (int k = 0; k < kSteps; ++k) {
      if (!models[k].hierarchy.compute_world_from_local(world[k])) die("world");
    }
    for (std::size_t i = 0; i < converted.meshes.size(); ++i) {
      for (int k = 0; k < kSteps; ++k) {
        steps[k] = scenes::pipeline::to_render(world[k][converted.meshes[i].frame]);
      }
      check(blurred.set_motion_transforms(blurred_ids[i], steps), "motion");
    }
    check(blurred.commit(), "commit");
    update_ms.push_back(elapsed_ms(t0, Clock::now()));
    // The still scene at the shutter's middle step: the same poses, no blur.
    for (std::size_t i = 0; i < converted.meshes.size(); ++i) {
      check(still.set_transform(still_ids[i], scenes::pipeline::to_render(
                                                  world[kSteps / 2][converted.meshes[i].frame])),
            "pose");
    }
    check(still.commit(), "commit");
    if (!blurred.has_motion()) die("the blurred scene does not move");
    const uint32_t frame = static_cast<uint32_t>(f);
    blur_ms.push_back(check(render::render(blurred, camera, s, frame, fb), "render").seconds * 1e3);
    still_ms.push_back(check(render::render(still, camera, s, frame, fb), "render").seconds * 1e3);
  }
  const double up = median(update_ms), blur = median(blur_ms), plain = median(still_ms);
  std::printf(
      "\n[7] motion blur, 64-mesh hierarchy all moving, %d steps, shutter %.1f, 640x360, "
      "4 spp (default lighting)\n",
      kSteps, kShutter);
  std::printf("  render without blur %.1f ms, with blur %.1f ms\n", plain, blur);
  std::printf("  speed with blur / without: %.3f (target >= 0.75)\n", plain / blur);
  std::printf(
      "  per-frame update with blur (3 world passes + 64 motion transforms + commit): "
      "%.3f ms, %.2f %% of the frame (target <= 3 %%), load average %s\n",
      up, 100.0 * up / (up + blur), load_average().c_str());
}

int main(int argc, char** argv) {
  bool quick = false, motion_only = false;
  std::string profile;
  std::filesystem::path tiny =
      std::filesystem::path(XANIM_SOURCE_DIR) / "../shared/xfiles/dxsdk/tiny.x";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--quick") {
      quick = true;
    } else if (arg == "--motion-blur") {
      motion_only = true;
    } else if (arg == "--tiny" && i + 1 < argc) {
      tiny = argv[++i];
    } else if (arg == "--profile" && i + 1 < argc &&
               (std::string(argv[i + 1]) == "setup" || std::string(argv[i + 1]) == "production" ||
                std::string(argv[i + 1]) == "bare")) {
      profile = argv[++i];
    } else {
      die("usage: xanim_pipeline_bench [--quick] [--tiny PATH_TO_tiny.x] [--profile "
          "setup|production|bare] [--motion-blur]");
    }
  }
  if (std::string_view(XANIM_CLI_PATH).empty()) {
    std::printf("(case 6 skipped: built without the xanim CLI)\n");
    tiny.clear();
  } else if (!std::filesystem::exists(tiny)) {
    std::printf("(case 6 skipped: %s not found)\n", tiny.string().c_str());
    tiny.clear();
  }
  const int reps = quick ? 2 : 5;
  anim::xfile::Model model = hierarchy_model(50, 50);  // 64 × 5,000 triangles
  auto converted = check(scenes::pipeline::convert_model(model, {}), "convert");
  auto device = check(render::Device::create(), "device");
  scenes::pipeline::ModelScene scene =
      check(scenes::pipeline::ModelScene::create(device, converted), "scene");
  std::vector<anim::Mat4> world(model.hierarchy.size());
  scenes::playback::FrameLoop loop(*model.controller, {30.0, 0.0, std::nullopt});
  if (!loop.next()) die("advance");
  if (!model.hierarchy.compute_world_from_local(world)) die("world");
  check(scene.pose(world), "first pose");
  const render::Sphere bound = scene.scene().world_bounds().bounding_sphere();
  const render::Camera camera = render::turntable(bound, 30.0f, 25.0f, 40.0f, 16.0f / 9.0f, 0.05f);
  std::printf(
      "xanim_pipeline_bench: %zu meshes x %zu triangles, native packet width %d%s, load average "
      "%s\n",
      converted.meshes.size(), converted.meshes[0].data.triangles.size(),
      device->native_packet_width(), quick ? " (quick)" : "", load_average().c_str());

  if (motion_only) {
    motion_blur(converted, device, camera, quick);
    return 0;
  }
  if (!profile.empty()) {
    // One path of case 1 only, 30 frames, for `perf stat` / `perf record` (bench/README.md):
    // the setup alone, production Render, or the bare loop.
    const render::RenderSettings s = primary_and_shadow(640, 360, 4);
    render::Framebuffer fb;
    double ms = 0;
    for (int r = 0; r < 30 && profile != "setup"; ++r) {
      if (profile == "production") {
        check(render::render(scene.scene(), camera, s, 0, fb), "render");
      } else {
        bare_loop(scene.scene().embree_scene(), camera, s, &ms, tbb::task_arena::automatic);
      }
    }
    return 0;
  }
  // 1. Throughput.
  {
    const render::RenderSettings s = primary_and_shadow(640, 360, 4);
    render::Framebuffer fb;
    std::vector<double> prod, bare, bare_single;
    uint64_t prod_rays = 0, bare_rays = 0;
    for (int r = 0; r < reps; ++r) {
      const render::RenderStats st =
          check(render::render(scene.scene(), camera, s, 0, fb), "render");
      prod_rays = st.primary_rays + st.shadow_rays + st.occlusion_rays;
      prod.push_back(static_cast<double>(prod_rays) / st.seconds * 1e-6);
      double ms = 0;
      bare_rays =
          bare_loop(scene.scene().embree_scene(), camera, s, &ms, tbb::task_arena::automatic);
      bare.push_back(static_cast<double>(bare_rays) / ms * 1e-3);
      const uint64_t n =
          bare_loop(scene.scene().embree_scene(), camera, s, &ms, tbb::task_arena::automatic, true);
      bare_single.push_back(static_cast<double>(n) / ms * 1e-3);
    }
    std::printf("\n[1] throughput, 640x360, 4 spp, primary + 1 shadow ray, Lambert\n");
    std::printf("  production Render:   %6.1f Mrays/s (%llu rays)\n", median(prod),
                static_cast<unsigned long long>(prod_rays));
    std::printf("  bare rtcIntersect16/rtcOccluded16 loop: %6.1f Mrays/s (%llu rays)\n",
                median(bare), static_cast<unsigned long long>(bare_rays));
    std::printf("  the same loop with rtcOccluded1 shadow rays (render/'s choice): %6.1f Mrays/s\n",
                median(bare_single));
    std::printf(
        "  ratio production / bare: %.3f (target >= 0.9); against the single-shadow loop "
        "%.3f\n",
        median(prod) / median(bare), median(prod) / median(bare_single));

    // The same with ambient occlusion: 2 rays per sample, as long as the renderer's default.
    render::RenderSettings ao = s;
    ao.lighting.sky = glm::vec3(0.25f);
    ao.lighting.ao_samples = 2;
    const float ao_distance = scene.scene().world_bounds().bounding_sphere().radius;
    std::vector<double> prod_ao, bare_ao;
    for (int r = 0; r < reps; ++r) {
      const render::RenderStats st =
          check(render::render(scene.scene(), camera, ao, 0, fb), "render");
      prod_ao.push_back(static_cast<double>(st.primary_rays + st.shadow_rays + st.occlusion_rays) /
                        st.seconds * 1e-6);
      double ms = 0;
      const uint64_t n = bare_loop(scene.scene().embree_scene(), camera, ao, &ms,
                                   tbb::task_arena::automatic, false, 2, ao_distance);
      bare_ao.push_back(static_cast<double>(n) / ms * 1e-3);
    }
    std::printf("  with 2 AO rays per sample: production %.1f Mrays/s, bare packet loop %.1f\n",
                median(prod_ao), median(bare_ao));
    std::printf("  ratio production / bare with AO: %.3f (target >= 0.9)\n",
                median(prod_ao) / median(bare_ao));
  }

  // 2. Scene update vs render, and vs a flat rebuild.
  {
    render::RenderSettings s;  // production defaults: key + fill + sky AO
    s.width = 640;
    s.height = 360;
    s.spp = 4;
    render::Framebuffer fb;
    std::vector<double> update_ms, render_ms;
    const int frames = quick ? 6 : 24;
    for (int f = 0; f < frames; ++f) {
      if (!loop.next()) die("advance");
      const auto t0 = Clock::now();
      if (!model.hierarchy.compute_world_from_local(world)) die("world");
      check(scene.pose(world), "pose");
      update_ms.push_back(elapsed_ms(t0, Clock::now()));
      const render::RenderStats st =
          check(render::render(scene.scene(), camera, s, static_cast<uint32_t>(f), fb), "render");
      render_ms.push_back(st.seconds * 1e3);
    }
    // The alternative: re-pose every mesh's vertices on the CPU and rebuild one flat BVH.
    RTCScene flat = rtcNewScene(device->handle());
    std::vector<RTCGeometry> geoms;
    for (const scenes::pipeline::ConvertedMesh& m : converted.meshes) {
      RTCGeometry g = rtcNewGeometry(device->handle(), RTC_GEOMETRY_TYPE_TRIANGLE);
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12,
                              m.data.positions.size());
      void* idx = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12,
                                          m.data.triangles.size());
      std::memcpy(idx, m.data.triangles.data(), m.data.triangles.size() * 12);
      rtcAttachGeometry(flat, g);
      geoms.push_back(g);
    }
    std::vector<double> flat_ms;
    for (int f = 0; f < std::max(3, frames / 4); ++f) {
      if (!loop.next()) die("advance");
      const auto t0 = Clock::now();
      if (!model.hierarchy.compute_world_from_local(world)) die("world");
      tbb::parallel_for(std::size_t{0}, converted.meshes.size(), [&](std::size_t k) {
        const scenes::pipeline::ConvertedMesh& m = converted.meshes[k];
        const glm::mat4 w = scenes::pipeline::to_render(world[m.frame]);
        auto* v =
            static_cast<float*>(rtcGetGeometryBufferData(geoms[k], RTC_BUFFER_TYPE_VERTEX, 0));
        for (std::size_t i = 0; i < m.data.positions.size(); ++i) {
          const glm::vec3 p = glm::vec3(w * glm::vec4(m.data.positions[i], 1.0f));
          v[3 * i] = p.x;
          v[3 * i + 1] = p.y;
          v[3 * i + 2] = p.z;
        }
      });
      for (RTCGeometry g : geoms) {
        rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
        rtcCommitGeometry(g);
      }
      rtcCommitScene(flat);
      flat_ms.push_back(elapsed_ms(t0, Clock::now()));
    }
    for (RTCGeometry g : geoms) rtcReleaseGeometry(g);
    rtcReleaseScene(flat);
    check(device->take_error("flat rebuild"), "flat rebuild");
    const double up = median(update_ms), rend = median(render_ms), fl = median(flat_ms);
    std::printf("\n[2] scene update, 64-mesh rigid hierarchy, 640x360, 4 spp (default lighting)\n");
    std::printf("  per-frame update (world pass + 64 transforms + top-level commit): %.3f ms\n",
                up);
    std::printf("  per-frame render: %.1f ms\n", rend);
    std::printf("  re-pose every mesh + flat MEDIUM rebuild: %.1f ms\n", fl);
    std::printf("  update / render: %.3f %% (target <= 1 %%)\n", 100.0 * up / rend);
    std::printf("  flat rebuild / update: %.0fx cheaper (target >= 1000x)\n", fl / up);
  }

  // 3. Thread scaling.
  {
    render::RenderSettings s;
    s.width = 640;
    s.height = 360;
    s.spp = 4;
    render::Framebuffer fb;
    double seconds[2] = {0, 0};
    for (int t = 1; t <= 2; ++t) {
      s.threads = t;
      std::vector<double> v;
      for (int r = 0; r < reps; ++r) {
        v.push_back(check(render::render(scene.scene(), camera, s, 0, fb), "render").seconds);
      }
      seconds[t - 1] = median(v);
    }
    std::printf("\n[3] thread scaling, 640x360, 4 spp\n");
    std::printf("  1 thread: %.1f ms, 2 threads: %.1f ms\n", seconds[0] * 1e3, seconds[1] * 1e3);
    std::printf("  speed-up 2 over 1: %.2fx (target >= 1.9x), load average %s\n",
                seconds[0] / seconds[1], load_average().c_str());
  }

  // 4. End to end: a 120-frame render through run_render_job.
  {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("xanim_pipeline_bench_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    // The model is the same hierarchy, written as .X (the job loads a file).
    anim::xfile::Model small = hierarchy_model(16, 16);
    if (auto w = anim::xfile::save_text_file(small, dir / "h.x"); !w) die(w.error().message);
    scenes::pipeline::RenderJob job;
    job.model = dir / "h.x";
    job.frames = scenes::playback::FrameRange{0, quick ? 29 : 119};
    job.settings.width = 320;
    job.settings.height = 180;
    job.settings.spp = 4;
    job.output.pattern = (dir / "f.####.exr").string();
    job.camera.turntable_deg = 90;
    job.camera.elevation_deg = 20;
    auto summary = scenes::pipeline::run_render_job(job);
    if (!summary) die(summary.error().message);
    std::filesystem::remove_all(dir);
    std::printf("\n[4] end to end, %ld frames 320x180 4 spp (64 meshes x %zu triangles), EXR %s\n",
                summary->rendered, static_cast<std::size_t>(2 * 16 * 16),
                std::string(render::exr_compression_name(render::default_exr_compression(320, 180)))
                    .c_str());
    std::printf("  setup (load, convert, framing pass, BVH builds) %.2f s\n", summary->setup_s);
    std::printf("  frame loop wall %.2f s, sum of render times %.2f s (%.1f ms/frame)\n",
                summary->wall_s, summary->render_s, summary->render_s * 1e3 / summary->rendered);
    std::printf("  wall / render: %.3f (target <= 1.05)\n", summary->wall_s / summary->render_s);
  }
  static_merge(device, reps);
  if (!tiny.empty()) tiny_end_to_end(tiny, quick ? 1 : 3);
  motion_blur(converted, device, camera, quick);
  std::printf("\nload average at the end: %s (2 cores)\n", load_average().c_str());
  return 0;
}
