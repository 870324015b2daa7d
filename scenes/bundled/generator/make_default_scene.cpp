// SPDX-License-Identifier: MIT
//
// Writes the default scene's model (scenes/bundled/default/boxes.x) with the project's .X writer: a
// little machine of boxes on a floor, one 4 s loop at 30 ticks per second.
//   - "Floor": a wide flat slab (static).
//   - "Tower" turns about +Y; its child "Arm" swings about +Z; the arm's child "Hand" spins:
//     a three-level hierarchy, so world matrices compose parents first.
//   - "Mirror": a frame with a negative X scale (a mirrored transform) carrying an L-shaped
//     block, slowly turning.
//   - "Bouncer" hops up and down with squash-and-stretch scale keys; it glows a little.
// Usage: xanim_make_default_scene OUT.x
#include <cmath>
#include <cstdio>
#include <glm/gtc/quaternion.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "anim/frame_hierarchy.h"
#include "anim/keyframed_set.h"
#include "anim/xfile/model.h"
#include "anim/xfile/writer.h"

namespace {

using namespace xanim::anim;
using xanim::anim::xfile::Mesh;
using xanim::anim::xfile::Model;

constexpr double kTicksPerSecond = 30.0;
constexpr double kLoopTicks = 120.0;  // 4 s

// Appends an axis-aligned box [lo, hi] (24 vertices, flat normals, quads) to `mesh`.
void add_box(Mesh& mesh, Vec3 lo, Vec3 hi) {
  const Vec3 n[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const Vec3& normal : n) {
    // Two axes spanning the face; corners listed clockwise seen from outside (D3D front faces;
    // the renderer is two-sided either way).
    const int axis = normal.x != 0 ? 0 : normal.y != 0 ? 1 : 2;
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const double sign = normal[axis];
    const std::uint32_t base = static_cast<std::uint32_t>(mesh.positions.size());
    const std::uint32_t nbase = static_cast<std::uint32_t>(mesh.normals.size());
    mesh.normals.push_back(normal);
    const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
    for (int c = 0; c < 4; ++c) {
      Vec3 p;
      p[axis] = sign > 0 ? hi[axis] : lo[axis];
      const int k = sign > 0 ? c : 3 - c;
      p[u] = cu[k] ? hi[u] : lo[u];
      p[v] = cv[k] ? hi[v] : lo[v];
      mesh.positions.push_back(p);
    }
    for (int c = 0; c < 4; ++c) {
      mesh.faces.indices.push_back(base + c);
      mesh.normal_faces.indices.push_back(nbase);
    }
    mesh.faces.offsets.push_back(static_cast<std::uint32_t>(mesh.faces.indices.size()));
    mesh.normal_faces.offsets.push_back(
        static_cast<std::uint32_t>(mesh.normal_faces.indices.size()));
    mesh.face_materials.push_back(0);
  }
}

Mesh box_mesh(std::string name, Vec3 lo, Vec3 hi, std::size_t material) {
  Mesh m;
  m.name = std::move(name);
  add_box(m, lo, hi);
  m.materials = {material};
  return m;
}

xfile::Material make_material(std::string name, Vec3 rgb, double power, Vec3 specular,
                              Vec3 emissive = {0, 0, 0}) {
  xfile::Material m;
  m.name = std::move(name);
  m.face_color = xfile::Vec4(rgb, 1.0);
  m.power = power;
  m.specular = specular;
  m.emissive = emissive;
  return m;
}

Mat4 translation(Vec3 t) {
  Mat4 m(1.0);
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

// A stored rotation key for a turn of `radians` about `axis` (SEMANTICS 1.5: the stored
// quaternion is the conjugate of the rotation sampling returns).
QuaternionKey turn(double ticks, double radians, Vec3 axis) {
  const Quat q = glm::angleAxis(radians, glm::normalize(axis));
  return {ticks, glm::conjugate(q)};
}

// Eight keys per full turn, so each slerp stays on the intended arc.
std::vector<QuaternionKey> full_turns(double turns, Vec3 axis) {
  std::vector<QuaternionKey> keys;
  const int steps = static_cast<int>(std::ceil(std::fabs(turns) * 8));
  for (int i = 0; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    keys.push_back(turn(s * kLoopTicks, s * turns * 2 * std::numbers::pi, axis));
  }
  return keys;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.x\n", argv[0]);
    return 2;
  }
  Model model;
  model.materials = {
      make_material("FloorGrey", {0.55, 0.55, 0.52}, 0, {0, 0, 0}),
      make_material("TowerBlue", {0.15, 0.3, 0.75}, 20, {0.3, 0.3, 0.3}),
      make_material("ArmOrange", {0.9, 0.45, 0.1}, 12, {0.2, 0.2, 0.2}),
      make_material("HandWhite", {0.85, 0.85, 0.85}, 40, {0.5, 0.5, 0.5}),
      make_material("MirrorGreen", {0.2, 0.65, 0.3}, 8, {0.1, 0.1, 0.1}),
      make_material("BouncerRed", {0.8, 0.1, 0.12}, 30, {0.4, 0.4, 0.4}, {0.12, 0.0, 0.0}),
  };
  model.meshes.push_back(box_mesh("FloorMesh", {-4, -0.2, -3}, {4, 0, 3}, 0));
  model.meshes.push_back(box_mesh("TowerMesh", {-0.35, 0, -0.35}, {0.35, 2.2, 0.35}, 1));
  model.meshes.push_back(box_mesh("ArmMesh", {0, -0.15, -0.15}, {1.6, 0.15, 0.15}, 2));
  model.meshes.push_back(box_mesh("HandMesh", {-0.25, -0.25, -0.25}, {0.25, 0.25, 0.25}, 3));
  Mesh ell = box_mesh("MirrorMesh", {0, 0, -0.3}, {1.0, 0.3, 0.3}, 4);
  add_box(ell, {0, 0.3, -0.3}, {0.3, 1.2, 0.3});
  ell.face_materials.assign(ell.faces.size(), 0);
  model.meshes.push_back(std::move(ell));
  model.meshes.push_back(box_mesh("BouncerMesh", {-0.4, 0, -0.4}, {0.4, 0.8, 0.4}, 5));

  FrameHierarchyBuilder b;
  const std::size_t root = b.add_frame(kNoFrame, "Scene", Mat4(1.0));
  const std::size_t floor = b.add_frame(root, "Floor", Mat4(1.0));
  const std::size_t tower = b.add_frame(root, "Tower", translation({-1.2, 0, 0.5}));
  const std::size_t arm = b.add_frame(tower, "Arm", translation({0, 1.9, 0}));
  const std::size_t hand = b.add_frame(arm, "Hand", translation({1.6, 0, 0}));
  Mat4 mirrored = translation({1.2, 0, -1.2});
  mirrored[0][0] = -1.0;  // a mirror in X
  const std::size_t mirror = b.add_frame(root, "Mirror", mirrored);
  const std::size_t bouncer = b.add_frame(root, "Bouncer", translation({2.4, 0, 1.0}));
  const std::size_t frames[] = {floor, tower, arm, hand, mirror, bouncer};
  for (std::uint32_t m = 0; m < 6; ++m) b.attach_mesh(frames[m], m);
  std::vector<std::size_t> to_frame;
  auto built = b.build(&to_frame);
  if (!built) {
    std::fprintf(stderr, "hierarchy: %s\n", std::string(to_string(built.error())).c_str());
    return 1;
  }
  model.hierarchy = std::move(built).value();
  for (std::size_t m = 0; m < 6; ++m) model.meshes[m].frame = to_frame[frames[m]];
  for (std::size_t f = 0; f < model.hierarchy.size(); ++f) {
    model.file_parent_from_local.push_back(model.hierarchy.parent_from_local(f));
  }

  auto set = KeyframedAnimationSet::create("Loop", kTicksPerSecond, Playback::loop, 8);
  if (!set) return 1;
  KeyframedAnimationSet& s = **set;
  const std::vector<VectorKey> none;
  auto fixed_at = [](Vec3 t) { return std::vector<VectorKey>{{0, t}, {kLoopTicks, t}}; };
  bool ok = true;
  ok &= s.register_animation_srt_keys("Tower", none, full_turns(1, {0, 1, 0}),
                                      fixed_at({-1.2, 0, 0.5})) == D3dxStatus::ok;
  std::vector<QuaternionKey> swing;
  for (int i = 0; i <= 8; ++i) {
    swing.push_back(turn(i * kLoopTicks / 8, 0.6 * std::sin(i * std::numbers::pi / 2), {0, 0, 1}));
  }
  ok &= s.register_animation_srt_keys("Arm", none, swing, fixed_at({0, 1.9, 0})) == D3dxStatus::ok;
  ok &= s.register_animation_srt_keys("Hand", none, full_turns(-3, {1, 1, 0}),
                                      fixed_at({1.6, 0, 0})) == D3dxStatus::ok;
  // The mirror's scale key keeps its negative X through the animation.
  const std::vector<VectorKey> mirror_scale = {{0, {-1, 1, 1}}, {kLoopTicks, {-1, 1, 1}}};
  ok &= s.register_animation_srt_keys("Mirror", mirror_scale, full_turns(0.5, {0, 1, 0}),
                                      fixed_at({1.2, 0, -1.2})) == D3dxStatus::ok;
  std::vector<VectorKey> hop, squash;
  for (int i = 0; i <= 20; ++i) {  // keys every 6 ticks (whole ticks, as .X stores them)
    const double ticks = i * kLoopTicks / 20;
    const double phase = std::fmod(i / 5.0, 1.0);  // four hops per loop
    hop.push_back({ticks, {2.4, 1.4 * std::sin(phase * std::numbers::pi), 1.0}});
    const double squashed = phase == 0.0 ? 0.7 : 1.0;  // squashed on landing
    squash.push_back({ticks, {1.0 / std::sqrt(squashed), squashed, 1.0 / std::sqrt(squashed)}});
  }
  ok &= s.register_animation_srt_keys("Bouncer", squash, {}, hop) == D3dxStatus::ok;
  if (!ok) {
    std::fprintf(stderr, "could not register the animations\n");
    return 1;
  }
  model.animation_sets.push_back(*set);
  model.animation_set_sources.emplace_back();

  auto written = xfile::save_text_file(model, argv[1]);
  if (!written) {
    std::fprintf(stderr, "%s\n", written.error().message.c_str());
    return 1;
  }
  std::printf("wrote %s (%zu bytes)\n", argv[1], *written);
  return 0;
}
