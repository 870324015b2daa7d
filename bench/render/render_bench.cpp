// SPDX-License-Identifier: MIT
// Renderer benchmark: prints per-frame costs of the design choices made in render/ and the
// ratios between them, from a single run. Usage: xanim_render_bench [--quick]
//
//  1. Scene update for 64 rigid meshes (20k triangles each) moving every frame:
//     instances (prototypes built once, top level rebuilt) vs rebuilding one flat BVH of the
//     re-posed meshes every frame.
//  2. Skinned mesh update: refit (what Scene does) vs a full rebuild of the same dynamic mesh.
//  3. Primary rays: coherent packets (8/16) vs single rays, Mrays/s.
//  4. Full shading (key shadows, AO) Mrays/s, and EXR writing inline vs on the WriterQueue.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>
#include <glm/gtc/matrix_transform.hpp>

#include "render/cryptomatte.h"
#include "render/device.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "render/writer_queue.h"
#include "tests/support/uv_sphere.h"  // header-only: the tests' sphere

namespace {

using namespace xanim::render;
using xanim::Expected;
using Clock = std::chrono::steady_clock;

double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <typename T>
T check(Expected<T> r, const char* what) {
  if (!r.has_value()) {
    std::fprintf(stderr, "%s: %s\n", what, r.error().message.c_str());
    std::exit(1);  // a benchmark tool may exit; the library never does
  }
  return std::move(r).value();
}

void check(const Expected<void>& s, const char* what) {
  if (!s.has_value()) {
    std::fprintf(stderr, "%s: %s\n", what, s.error().message.c_str());
    std::exit(1);
  }
}

// A bumpy sphere of about 2 * rings * segments triangles.
MeshData bumpy_sphere(int rings, int segments, float bumps) {
  MeshData m;
  xanim::test_support::uv_sphere_lattice<float>(
      rings, segments,
      [&](const xanim::test_support::SphereVertex<float>& v) {
        const float radius = 1.0f + bumps * std::sin(7.0f * v.theta) * std::sin(5.0f * v.phi);
        m.positions.push_back(radius * v.normal);
        m.normals.push_back(v.normal);
      },
      [&](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
        m.triangles.emplace_back(a, b, d);
        m.triangles.emplace_back(a, d, c);
      });
  m.materials.push_back(Material{});
  return m;
}

glm::mat4 grid_placement(int k, int frame) {
  const float x = static_cast<float>(k % 8) * 2.5f - 8.75f;
  const float y = static_cast<float>(k / 8) * 2.5f - 8.75f;
  const float angle = 0.05f * static_cast<float>(frame) + 0.3f * static_cast<float>(k);
  return glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(x, y, 0.1f * frame)), angle,
                     glm::normalize(glm::vec3(1.0f, 1.0f, 0.0f)));
}

struct FlatRebuild {
  RTCDevice device;
  RTCScene scene = nullptr;
  std::vector<RTCGeometry> geoms;
  const MeshData* mesh;

  // Re-poses every mesh on the CPU and rebuilds one flat BVH (scene MEDIUM, non-dynamic).
  void frame(int count, int frame) {
    if (scene == nullptr) {
      scene = rtcNewScene(device);
      for (int k = 0; k < count; ++k) {
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12,
                                mesh->positions.size());
        auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
            g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, mesh->triangles.size()));
        std::memcpy(idx, mesh->triangles.data(), mesh->triangles.size() * 12);
        rtcAttachGeometry(scene, g);
        geoms.push_back(g);
      }
    }
    tbb::parallel_for(0, count, [&](int k) {
      const glm::mat4 m = grid_placement(k, frame);
      auto* v = static_cast<float*>(rtcGetGeometryBufferData(geoms[k], RTC_BUFFER_TYPE_VERTEX, 0));
      for (size_t i = 0; i < mesh->positions.size(); ++i) {
        const glm::vec3 p = glm::vec3(m * glm::vec4(mesh->positions[i], 1.0f));
        v[3 * i] = p.x;
        v[3 * i + 1] = p.y;
        v[3 * i + 2] = p.z;
      }
    });
    for (RTCGeometry g : geoms) {
      rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
      rtcCommitGeometry(g);
    }
    rtcCommitScene(scene);
  }
  ~FlatRebuild() {
    for (RTCGeometry g : geoms) rtcReleaseGeometry(g);
    if (scene) rtcReleaseScene(scene);
  }
};

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  const int frames = quick ? 6 : 24;
  std::shared_ptr<Device> device = check(Device::create(), "device");
  std::printf("xanim_render_bench: native packet width %d%s\n", device->native_packet_width(),
              quick ? " (quick)" : "");

  // 1. 64 moving rigid meshes.
  constexpr int kMeshes = 64;
  const MeshData sphere = bumpy_sphere(100, 100, 0.05f);  // 20,000 triangles
  std::printf("\n[1] %d rigid meshes x %zu triangles, moving every frame, %d frames\n", kMeshes,
              sphere.triangles.size(), frames);
  Scene scene = check(Scene::create(device), "scene");
  std::vector<InstanceId> instances;
  for (int k = 0; k < kMeshes; ++k) {
    const MeshId id = check(scene.add_mesh(sphere), "mesh");
    instances.push_back(check(scene.add_instance(id, grid_placement(k, 0), k), "instance"));
  }
  auto t0 = Clock::now();
  check(scene.commit(), "commit");
  const double prototype_ms = ms(t0, Clock::now());
  std::vector<double> instanced_ms, flat_ms;
  for (int f = 1; f <= frames; ++f) {
    t0 = Clock::now();
    for (int k = 0; k < kMeshes; ++k)
      check(scene.set_transform(instances[k], grid_placement(k, f)), "move");
    check(scene.commit(), "commit");
    instanced_ms.push_back(ms(t0, Clock::now()));
  }
  {
    FlatRebuild flat{device->handle(), nullptr, {}, &sphere};
    flat.frame(kMeshes, 0);
    for (int f = 1; f <= frames; ++f) {
      t0 = Clock::now();
      flat.frame(kMeshes, f);
      flat_ms.push_back(ms(t0, Clock::now()));
    }
    check(device->take_error("flat rebuild"), "flat rebuild");
  }
  std::printf("  one-time prototype build (HIGH, parallel): %8.1f ms\n", prototype_ms);
  std::printf("  instanced update (64 transforms + top-level commit): %8.3f ms/frame\n",
              median(instanced_ms));
  std::printf("  flat re-pose + full MEDIUM rebuild:                 %8.1f ms/frame\n",
              median(flat_ms));
  std::printf("  ratio full rebuild / top-level rebuild: %.0fx\n",
              median(flat_ms) / median(instanced_ms));

  // 2. A skinned mesh of ~320k triangles: refit per frame.
  {
    MeshData skinned = bumpy_sphere(400, 400, 0.02f);
    Skin skin;
    skin.bone_from_mesh = {glm::mat4(1.0f), glm::mat4(1.0f)};
    skin.influence_begin.push_back(0);
    for (const glm::vec3& p : skinned.positions) {
      const float w = glm::clamp(p.y * 0.5f + 0.5f, 0.0f, 1.0f);
      skin.influences.push_back({0, 1.0f - w});
      skin.influences.push_back({1, w});
      skin.influence_begin.push_back(static_cast<uint32_t>(skin.influences.size()));
    }
    skinned.skin = skin;
    Scene s = check(Scene::create(device), "scene");
    const MeshId mesh = check(s.add_mesh(skinned), "skinned mesh");
    const InstanceId inst = check(s.add_skinned_instance(mesh, 0), "skinned instance");
    t0 = Clock::now();
    check(s.commit(), "commit");
    const double first_ms = ms(t0, Clock::now());
    std::vector<double> refit_ms;
    for (int f = 1; f <= frames; ++f) {
      const std::vector<glm::mat4> bones = {
          glm::mat4(1.0f), glm::rotate(glm::mat4(1.0f), 0.03f * f, glm::vec3(0, 0, 1))};
      check(s.set_bone_matrices(inst, bones), "bones");
      t0 = Clock::now();
      check(s.commit(), "commit");
      refit_ms.push_back(ms(t0, Clock::now()));
    }
    // The same geometry built from scratch, as a non-dynamic scene would every frame.
    MeshData rigid = skinned;
    rigid.skin.reset();
    std::vector<double> rebuild_ms;
    for (int f = 1; f <= std::max(2, frames / 4); ++f) {
      Scene fresh = check(Scene::create(device), "scene");
      const MeshId m = check(fresh.add_mesh(rigid), "mesh");
      check(fresh.add_instance(m, glm::mat4(1.0f), 0), "instance");
      t0 = Clock::now();
      check(fresh.commit(), "commit");
      rebuild_ms.push_back(ms(t0, Clock::now()));
    }
    std::printf("\n[2] skinned mesh, %zu triangles, %zu vertices, 2 bones\n",
                skinned.triangles.size(), skinned.positions.size());
    std::printf("  first commit (skin + initial dynamic build): %8.1f ms\n", first_ms);
    std::printf("  per-frame skin + refit + top-level commit:   %8.1f ms/frame\n",
                median(refit_ms));
    std::printf("  rigid HIGH build of the same mesh:           %8.1f ms\n", median(rebuild_ms));
    std::printf("  ratio HIGH rebuild / refit: %.1fx\n", median(rebuild_ms) / median(refit_ms));
  }

  // 3. Primary rays only, packets vs single rays: the 64-instance grid, then one big mesh
  // filling the frame (the coherent case packets are made for).
  const Box bounds = scene.world_bounds();
  const Camera camera = frame_sphere(bounds.bounding_sphere(), 40.0f, 16.0f / 9.0f, 0.05f);
  RenderSettings primary;
  primary.width = quick ? 640 : 1280;
  primary.height = quick ? 360 : 720;
  primary.spp = 1;
  primary.lighting.key.radiance = glm::vec3(0.0f);
  primary.lighting.fill.radiance = glm::vec3(0.0f);
  primary.lighting.sky = glm::vec3(0.0f);
  primary.lighting.ao_samples = 0;
  Framebuffer fb;
  Scene big = check(Scene::create(device), "scene");
  check(big.add_instance(check(big.add_mesh(bumpy_sphere(500, 1000, 0.03f)), "mesh"),
                         glm::mat4(1.0f), 0),
        "instance");
  check(big.commit(), "commit");
  const Camera close_up = frame_sphere(Sphere{glm::vec3(0.0f), 0.6f}, 40.0f, 16.0f / 9.0f, 0.0f);
  const struct {
    const char* name;
    const Scene* scene;
    const Camera* camera;
  } cases[] = {{"64 instances x 20k tris", &scene, &camera},
               {"one 1M-tri mesh filling the frame", &big, &close_up}};
  std::printf("\n[3] primary rays only, %dx%d, 1 spp\n", primary.width, primary.height);
  for (const auto& c : cases) {
    std::printf("  %s\n", c.name);
    double single_mrays = 0.0;
    for (PacketMode mode : {PacketMode::single, PacketMode::packet8, PacketMode::packet16}) {
      primary.packets = mode;
      std::vector<double> rates;
      RenderStats st;
      for (int rep = 0; rep < 3; ++rep) {
        st = check(render(*c.scene, *c.camera, primary, 0, fb), "render");
        rates.push_back(static_cast<double>(st.primary_rays) / st.seconds * 1e-6);
      }
      const double mrays = median(rates);
      if (mode == PacketMode::single) single_mrays = mrays;
      std::printf("    width %2d: %6.1f Mrays/s  (%.2fx single)\n", st.packet_width, mrays,
                  mrays / single_mrays);
    }
  }

  // 4. Default shading and writing.
  RenderSettings shaded;
  shaded.width = 640;
  shaded.height = 360;
  shaded.spp = 4;
  shaded.ground.mode = GroundMode::shadow_catcher;
  shaded.ground.height = bounds.lo.y;
  shaded.aov_depth = shaded.aov_normal = shaded.aov_id = true;
  const int shaded_frames = quick ? 3 : 8;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "xanim_render_bench_frames";
  std::filesystem::create_directories(dir);
  double rays = 0, render_s = 0;
  t0 = Clock::now();
  for (int f = 0; f < shaded_frames; ++f) {
    const RenderStats st = check(render(scene, camera, shaded, f, fb), "render");
    rays += static_cast<double>(st.primary_rays + st.shadow_rays + st.occlusion_rays);
    render_s += st.seconds;
    ExrOptions o;
    set_camera_matrices(o, camera, fb.width, fb.height);
    check(write_exr((dir / ("inline." + std::to_string(f) + ".exr")).string(), fb, o), "exr");
  }
  const double inline_ms = ms(t0, Clock::now());
  t0 = Clock::now();
  {
    WriterQueue queue(2);
    for (int f = 0; f < shaded_frames; ++f) {
      Framebuffer frame;
      check(render(scene, camera, shaded, f, frame), "render");
      const std::string path = (dir / ("queued." + std::to_string(f) + ".exr")).string();
      queue.submit([frame = std::move(frame), path, camera] {
        ExrOptions o;
        set_camera_matrices(o, camera, frame.width, frame.height);
        return write_exr(path, frame, o);
      });
    }
    check(queue.drain(), "queued writes");
  }
  const double queued_ms = ms(t0, Clock::now());
  std::filesystem::remove_all(dir);
  std::printf("\n[4] shaded 640x360, 4 spp, key shadows + 2 AO rays, shadow catcher, AOVs\n");
  std::printf("  all rays: %.1f Mrays/s, %.1f ms/frame render\n", rays / render_s * 1e-6,
              render_s * 1e3 / shaded_frames);
  std::printf(
      "  render + EXR (PIZ) inline: %.1f ms/frame, with WriterQueue: %.1f ms/frame "
      "(%.2fx)\n",
      inline_ms / shaded_frames, queued_ms / shaded_frames, inline_ms / queued_ms);

  // 5. The Cryptomatte AOV's cost: the same shaded frames with and without it (alternating, so
  // a busy machine slows both alike), and the EXR write of its 12 float channels.
  {
    CryptomatteLayer layer = check(CryptomatteLayer::create(), "layer");
    for (int k = 0; k < kMeshes; ++k) {
      const uint32_t bits = layer.add("Root/Grid/Sphere" + std::to_string(k));
      check(scene.set_cryptomatte_id(instances[k], bits), "cryptomatte id");
    }
    ExrOptions o;
    set_camera_matrices(o, camera, shaded.width, shaded.height);
    o.cryptomatte = std::make_shared<const CryptomatteLayer>(std::move(layer));
    RenderSettings plain = shaded, crypto = shaded;
    plain.aov_cryptomatte = false;
    crypto.aov_cryptomatte = true;
    std::vector<double> plain_ms, crypto_ms, plain_write_ms, crypto_write_ms;
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "crypto.exr").string();
    for (int f = 0; f < shaded_frames; ++f) {
      for (const bool on : {false, true}) {
        const RenderStats st = check(render(scene, camera, on ? crypto : plain, f, fb), "render");
        (on ? crypto_ms : plain_ms).push_back(st.seconds * 1e3);
        t0 = Clock::now();
        check(write_exr(path, fb, o), "exr");
        (on ? crypto_write_ms : plain_write_ms).push_back(ms(t0, Clock::now()));
      }
    }
    std::filesystem::remove_all(dir);
    std::printf("\n[5] Cryptomatte (CryptoObject, 6 ranks) on [4]'s frames, %d named instances\n",
                kMeshes);
    std::printf("  render: %.1f ms/frame without, %.1f ms/frame with (%.3fx)\n", median(plain_ms),
                median(crypto_ms), median(crypto_ms) / median(plain_ms));
    std::printf("  EXR write (PIZ): %.1f ms/frame without, %.1f ms/frame with (%.2fx)\n",
                median(plain_write_ms), median(crypto_write_ms),
                median(crypto_write_ms) / median(plain_write_ms));
  }
  return 0;
}
