// SPDX-License-Identifier: MIT
// Helpers of the render tests (xanim_render_tests): geometry, scenes, renders, comparisons.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <glm/glm.hpp>

#include "render/device.h"
#include "render/framebuffer.h"
#include "render/mesh.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "tests/support/cli_run.h"
#include "tests/support/files.h"

namespace xanim::render::test {

// One Embree device for the whole test binary (creating devices is slow-ish).
std::shared_ptr<Device> shared_device();

// A UV sphere (tests/support/uv_sphere.h) with outward per-vertex normals and uvs (u around,
// v from the +Y pole), `rings` latitude bands, `segments` longitudes, two triangles a cell.
MeshData uv_sphere(float radius, int rings = 64, int segments = 128);

// A square in the z = 0 plane from (-h,-h) to (h,h), normals -Z (towards the default camera),
// uvs with (0,0) at the top-left (-h, +h) corner.
MeshData quad(float half_size);

// A unit cube [-0.5, 0.5]^3 with flat normals (24 vertices).
MeshData cube();

// An asymmetric "L" prism: obviously different from its mirror image.
MeshData l_shape();

// Settings that make shading easy to predict: no fill, no sky, hard key light of radiance 1.
RenderSettings plain_settings(int width, int height, int spp);

// Builds a committed scene from one mesh placed at `world_from_object`.
Scene scene_with_mesh(const MeshData& mesh, const glm::mat4& world_from_object = glm::mat4(1.0f),
                      uint32_t id = 7);

// Renders or fails the test.
Framebuffer render_or_die(const Scene& scene, const Camera& camera, const RenderSettings& s,
                          uint32_t frame = 0);

// Sum of alpha over the image (the covered area in pixels).
double coverage(const Framebuffer& fb);

// Largest per-channel RGBA difference and the number of pixels differing by more than `tol`.
struct Difference {
  float max_error = 0.0f;
  int pixels_over = 0;
};
Difference compare(const Framebuffer& a, const Framebuffer& b, float tol);

// Temporary folders and whole files (tests/support/files.h), shell commands' output (cli_run.h).
using test_support::read_bytes;
using test_support::shell_output;
using test_support::TempDir;

}  // namespace xanim::render::test
