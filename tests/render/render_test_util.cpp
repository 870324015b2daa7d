// SPDX-License-Identifier: MIT
#include "render_test_util.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "tests/support/uv_sphere.h"

namespace xanim::render::test {

std::shared_ptr<Device> shared_device() {
  static std::shared_ptr<Device> device = [] {
    Expected<std::shared_ptr<Device>> d = Device::create();
    EXPECT_TRUE(d.has_value()) << d.error().message;
    return d.has_value() ? *d : nullptr;
  }();
  return device;
}

MeshData uv_sphere(float radius, int rings, int segments) {
  MeshData m;
  test_support::uv_sphere_lattice<float>(
      rings, segments,
      [&](const test_support::SphereVertex<float>& v) {
        m.positions.push_back(radius * v.normal);
        m.normals.push_back(v.normal);
        m.uvs.emplace_back(static_cast<float>(v.segment) / segments,
                           static_cast<float>(v.ring) / rings);
      },
      [&](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
        m.triangles.emplace_back(a, b, d);
        m.triangles.emplace_back(a, d, c);
      });
  m.materials.push_back(Material{});
  return m;
}

MeshData quad(float h) {
  MeshData m;
  m.positions = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
  m.normals.assign(4, glm::vec3(0, 0, -1));
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.materials.push_back(Material{});
  return m;
}

MeshData cube() {
  MeshData m;
  const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a) {
    for (float sign : {-1.0f, 1.0f}) {
      const glm::vec3 n = sign * axes[a];
      const glm::vec3 u = axes[(a + 1) % 3], v = axes[(a + 2) % 3];
      const uint32_t base = static_cast<uint32_t>(m.positions.size());
      for (int k = 0; k < 4; ++k) {
        const float su = (k == 1 || k == 2) ? 0.5f : -0.5f;
        const float sv = (k >= 2) ? 0.5f : -0.5f;
        m.positions.push_back(0.5f * n + su * u + sv * v);
        m.normals.push_back(n);
      }
      m.triangles.emplace_back(base, base + 1, base + 2);
      m.triangles.emplace_back(base, base + 2, base + 3);
    }
  }
  m.materials.push_back(Material{});
  return m;
}

MeshData l_shape() {
  // Union of two boxes: a tall bar at x in [-1,-0.4] and a foot along +X at the bottom.
  MeshData bar = cube(), foot = cube();
  for (auto& p : bar.positions) p = p * glm::vec3(0.6f, 2.0f, 0.6f) + glm::vec3(-0.7f, 0.0f, 0.0f);
  for (auto& p : foot.positions) p = p * glm::vec3(1.4f, 0.6f, 0.6f) + glm::vec3(0.3f, -0.7f, 0.0f);
  MeshData m = bar;
  const uint32_t base = static_cast<uint32_t>(m.positions.size());
  m.positions.insert(m.positions.end(), foot.positions.begin(), foot.positions.end());
  m.normals.insert(m.normals.end(), foot.normals.begin(), foot.normals.end());
  for (const auto& t : foot.triangles) m.triangles.push_back(t + glm::uvec3(base));
  return m;
}

RenderSettings plain_settings(int width, int height, int spp) {
  RenderSettings s;
  s.width = width;
  s.height = height;
  s.spp = spp;
  s.lighting.key.angular_diameter_deg = 0.0f;
  s.lighting.fill.radiance = glm::vec3(0.0f);
  s.lighting.sky = glm::vec3(0.0f);
  s.lighting.ao_samples = 0;
  return s;
}

Scene scene_with_mesh(const MeshData& mesh, const glm::mat4& world_from_object, uint32_t id) {
  Expected<Scene> scene = Scene::create(shared_device());
  EXPECT_TRUE(scene.has_value()) << scene.error().message;
  Expected<MeshId> m = scene->add_mesh(mesh);
  EXPECT_TRUE(m.has_value()) << m.error().message;
  Expected<InstanceId> i = scene->add_instance(*m, world_from_object, id);
  EXPECT_TRUE(i.has_value()) << i.error().message;
  Expected<void> c = scene->commit();
  EXPECT_TRUE(c.has_value()) << c.error().message;
  return std::move(scene).value();
}

Framebuffer render_or_die(const Scene& scene, const Camera& camera, const RenderSettings& s,
                          uint32_t frame) {
  Framebuffer fb;
  Expected<RenderStats> r = render(scene, camera, s, frame, fb);
  EXPECT_TRUE(r.has_value()) << r.error().message;
  return fb;
}

double coverage(const Framebuffer& fb) {
  double sum = 0.0;
  for (const auto& p : fb.rgba) sum += p.a;
  return sum;
}

Difference compare(const Framebuffer& a, const Framebuffer& b, float tol) {
  Difference d;
  EXPECT_EQ(a.rgba.size(), b.rgba.size());
  for (size_t i = 0; i < std::min(a.rgba.size(), b.rgba.size()); ++i) {
    float e = 0.0f;
    for (int c = 0; c < 4; ++c) e = std::max(e, std::fabs(a.rgba[i][c] - b.rgba[i][c]));
    d.max_error = std::max(d.max_error, e);
    if (e > tol) ++d.pixels_over;
  }
  return d;
}

}  // namespace xanim::render::test
