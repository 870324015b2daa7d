// SPDX-License-Identifier: MIT
// The UV sphere of the tests and the benchmarks: one lattice of latitude rings and longitude
// segments, which each caller turns into its own mesh (render::MeshData triangles, the quads of
// an .X mesh, a displaced benchmark surface). Header-only and std + GLM only, so that the
// benchmarks, which cannot link test code, build their spheres from it too.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include <glm/vec3.hpp>

namespace xanim::test_support {

// One lattice point: ring r of 0..rings from the +Y pole (theta = pi r / rings) to the -Y pole,
// segment s of 0..segments around +Y from +X towards +Z (phi = 2 pi s / segments; s = segments
// repeats s = 0, so that a texture's u runs 0..1 without a seam vertex).
template <typename T>
struct SphereVertex {
  int ring = 0, segment = 0;
  T theta = 0, phi = 0;
  glm::vec<3, T> normal{0};  // the outward unit normal, (sin θ cos φ, cos θ, sin θ sin φ)
};

// Calls vertex(SphereVertex<T>) for the (rings + 1) * (segments + 1) points, ring by ring, then
// quad(a, b, c, d) for the rings * segments cells, where a = (r, s), b = (r, s + 1),
// c = (r + 1, s), d = (r + 1, s + 1) index the points in that order (a, b, d, c runs
// counter-clockwise seen from outside). The angles are computed in T exactly as written above,
// so a float and a double sphere differ only in rounding. rings >= 1, segments >= 3.
template <typename T, typename Vertex, typename Quad>
void uv_sphere_lattice(int rings, int segments, Vertex&& vertex, Quad&& quad) {
  for (int r = 0; r <= rings; ++r) {
    const T theta = std::numbers::pi_v<T> * static_cast<T>(r) / static_cast<T>(rings);
    for (int s = 0; s <= segments; ++s) {
      const T phi = T(2) * std::numbers::pi_v<T> * static_cast<T>(s) / static_cast<T>(segments);
      vertex(SphereVertex<T>{r, s, theta, phi,
                             glm::vec<3, T>(std::sin(theta) * std::cos(phi), std::cos(theta),
                                            std::sin(theta) * std::sin(phi))});
    }
  }
  const uint32_t row = static_cast<uint32_t>(segments) + 1;
  for (uint32_t r = 0; r < static_cast<uint32_t>(rings); ++r) {
    for (uint32_t s = 0; s < static_cast<uint32_t>(segments); ++s) {
      const uint32_t a = r * row + s;
      quad(a, a + 1, a + row, a + row + 1);
    }
  }
}

}  // namespace xanim::test_support
