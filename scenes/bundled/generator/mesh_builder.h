// SPDX-License-Identifier: MIT
//
// Small building blocks for the bundled scenes' models (scenes/bundled/generator/scene_models.cpp):
// flat-shaded boxes, smooth cylinders and spheres, a diamond "ship" hull, and a model builder
// that collects materials, named frames, meshes and animation sets into an xfile::Model.
//
// Every angle used here is a multiple of 22.5°, whose sines and cosines are computed with
// square roots only: IEEE sqrt is correctly rounded, so the generated .x files are the same on
// every platform (std::sin/std::cos are not guaranteed to be), and the committed files can be
// checked byte for byte.
#pragma once

#include "anim/frame_hierarchy.h"
#include "anim/keyframed_set.h"
#include "anim/keys.h"
#include "anim/math.h"
#include "anim/xfile/model.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace xanim::scenes::bundled::generator {

using anim::Quat;
using anim::Vec3;

// cos and sin of k · 22.5° (any integer k), exactly as the nearest doubles of the sqrt forms.
struct CosSin {
  double c = 1.0;
  double s = 0.0;
};
CosSin cos_sin_eighth_pi(int k);

// A stored rotation key (keys.h, SEMANTICS 1.5) for a turn of k · 45° about a unit axis: the
// conjugate of the rotation sampling returns, so GetSRT gives angleAxis(k · 45°, axis).
anim::QuaternionKey turn_key(double ticks, int eighths, Vec3 axis);

// Builds one mesh. Polygons get their corners reordered when needed so that they wind
// clockwise seen from outside (Direct3D front faces; cross(p1 − p0, p2 − p0) points outwards).
class MeshBuilder {
 public:
  explicit MeshBuilder(std::string name) { mesh_.name = std::move(name); }

  // `material` is an index into the model's materials (ModelBuilder::material).
  void add_flat(std::span<const Vec3> corners, Vec3 outward, std::size_t material);
  void add_smooth(std::span<const Vec3> corners, std::span<const Vec3> normals,
                  std::size_t material);

  // An axis-aligned box [lo, hi], flat faces.
  void add_box(Vec3 lo, Vec3 hi, std::size_t material);
  // A capped cylinder about +Y from base_centre up `height`, 16 sides, smooth sides.
  void add_cylinder_y(Vec3 base_centre, double radius, double height, std::size_t material);
  // A sphere of 16 × 8 patches, smooth.
  void add_sphere(Vec3 centre, double radius, std::size_t material);
  // A flat-faced octahedron with the given half extents along x, y, z. Faces on the side of
  // `front` (a nose colour for a ship) get `front_material`, the others `material`.
  void add_octahedron(Vec3 centre, Vec3 half, std::size_t material, Vec3 front,
                      std::size_t front_material);

  anim::xfile::Mesh finish() &&;

 private:
  std::uint32_t slot(std::size_t material);
  anim::xfile::Mesh mesh_;
};

// Collects a model: materials, a frame hierarchy with meshes, animation sets.
class ModelBuilder {
 public:
  std::size_t material(std::string name, Vec3 rgb, double power = 0.0, Vec3 specular = {},
                       Vec3 emissive = {});
  // A frame under `parent` (anim::kNoFrame: a root) whose matrix is a translation (the rest
  // pose; animated frames get keys for every channel their matrix has, so the loader has
  // nothing to warn about).
  std::size_t frame(std::size_t parent, std::string name, Vec3 translation);
  void attach(std::size_t frame, anim::xfile::Mesh mesh);

  // A LOOP set (the .X format has no playback type: scene files set it, SEMANTICS 1.7).
  anim::KeyframedAnimationSet& add_set(std::string name, double ticks_per_second,
                                       std::size_t max_animations);
  // Registers one animation; records the failure (reported by build()) if the set refuses it.
  void animate(anim::KeyframedAnimationSet& set, std::string_view frame,
               std::vector<anim::VectorKey> scale, std::vector<anim::QuaternionKey> rotation,
               std::vector<anim::VectorKey> translation);

  // The model, or a message saying what went wrong.
  xanim::Expected<anim::xfile::Model> build() &&;

 private:
  struct PendingMesh {
    std::size_t frame;
    anim::xfile::Mesh mesh;
  };
  std::vector<anim::xfile::Material> materials_;
  anim::FrameHierarchyBuilder frames_;
  std::vector<PendingMesh> meshes_;
  std::vector<std::shared_ptr<anim::KeyframedAnimationSet>> sets_;
  std::string error_;
};

// Keys for a translation that holds still over [0, end_ticks] (an animation needs keys for
// every channel its frame's matrix has; SEMANTICS 1.4).
std::vector<anim::VectorKey> held_at(Vec3 t, double end_ticks);

}  // namespace xanim::scenes::bundled::generator
