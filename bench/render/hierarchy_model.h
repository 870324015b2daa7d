// SPDX-License-Identifier: MIT
// The pipeline bench's scene as an .X model, shared by xanim_pipeline_bench and
// xanim_quality_bench: 8 arms of 8 chained frames, each frame carrying a bumpy sphere of
// 2 * rings * segments triangles, every frame animated (one 4 s loop at 30 ticks per second).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "anim/file_controller.h"
#include "anim/frame_hierarchy.h"
#include "anim/keyframed_set.h"
#include "anim/xfile/model.h"
#include "tests/support/uv_sphere.h"  // header-only: the tests' sphere

namespace xanim::bench {

// A bench tool may exit; the libraries never do.
[[noreturn]] inline void model_die(const char* what) {
  std::fprintf(stderr, "bench model: %s failed\n", what);
  std::exit(1);
}

// A bumpy UV sphere of radius ~0.4 as an .X mesh (2 * rings * segments triangles as quads).
inline anim::xfile::Mesh sphere(int rings, int segments, std::size_t material) {
  anim::xfile::Mesh m;
  test_support::uv_sphere_lattice<double>(
      rings, segments,
      [&](const test_support::SphereVertex<double>& v) {
        m.positions.push_back(0.4 * (1.0 + 0.05 * std::sin(7 * v.theta) * std::sin(5 * v.phi)) *
                              v.normal);
        m.normals.push_back(v.normal);
      },
      [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
        for (std::uint32_t i : {a, b, d, c}) {
          m.faces.indices.push_back(i);
          m.normal_faces.indices.push_back(i);
        }
        m.faces.offsets.push_back(static_cast<std::uint32_t>(m.faces.indices.size()));
        m.normal_faces.offsets.push_back(static_cast<std::uint32_t>(m.faces.indices.size()));
        const std::uint32_t corner = static_cast<std::uint32_t>(m.faces.indices.size()) - 4;
        const std::uint32_t face = static_cast<std::uint32_t>(m.faces.size()) - 1;
        m.triangles.push_back({face, {corner, corner + 1, corner + 2}});
        m.triangles.push_back({face, {corner, corner + 2, corner + 3}});
        m.face_materials.push_back(0);
      });
  m.materials = {material};
  return m;
}

// 8 arms × 8 chained frames = 64 meshes; every frame turns, so world matrices compose down the
// chains. One 4 s loop at 30 ticks per second.
inline anim::xfile::Model hierarchy_model(int rings, int segments) {
  anim::xfile::Model model;
  anim::xfile::Material grey;
  grey.face_color = {0.7, 0.7, 0.7, 1.0};
  model.materials = {grey};
  anim::FrameHierarchyBuilder b;
  const std::size_t root = b.add_frame(anim::kNoFrame, "Root", anim::Mat4(1.0));
  std::vector<std::string> names;
  std::vector<anim::Vec3> offsets;
  std::vector<std::size_t> mesh_frames;  // builder ids
  for (int arm = 0; arm < 8; ++arm) {
    std::size_t parent = root;
    for (int link = 0; link < 8; ++link) {
      const double angle = 2 * std::numbers::pi * arm / 8;
      const anim::Vec3 offset = link == 0 ? anim::Vec3(std::cos(angle), 0, std::sin(angle)) * 0.5
                                          : anim::Vec3(0.9, 0.15, 0);
      anim::Mat4 m(1.0);
      m[3] = glm::dvec4(offset, 1.0);
      // (snprintf: string concatenation here trips a g++ 12 -Wrestrict false positive)
      char name[32];
      std::snprintf(name, sizeof name, "A%dL%d", arm, link);
      names.emplace_back(name);
      offsets.push_back(offset);
      parent = b.add_frame(parent, names.back(), m);
      mesh_frames.push_back(parent);
      b.attach_mesh(parent, static_cast<anim::MeshHandle>(model.meshes.size()));
      model.meshes.push_back(sphere(rings, segments, 0));
    }
  }
  std::vector<std::size_t> to_frame;
  auto h = b.build(&to_frame);
  if (!h) model_die("hierarchy");
  model.hierarchy = std::move(h).value();
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    model.meshes[m].frame = to_frame[mesh_frames[m]];
  }
  for (std::size_t f = 0; f < model.hierarchy.size(); ++f) {
    model.file_parent_from_local.push_back(model.hierarchy.parent_from_local(f));
  }
  auto set = anim::KeyframedAnimationSet::create("Wave", 30, anim::Playback::loop, 64);
  if (!set) model_die("set");
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::vector<anim::QuaternionKey> rot;
    for (int k = 0; k <= 8; ++k) {
      const double a = 0.25 * std::sin(k * std::numbers::pi / 4 + static_cast<double>(i));
      rot.push_back({k * 15.0, glm::conjugate(glm::angleAxis(a, anim::Vec3(0, 0, 1)))});
    }
    const std::vector<anim::VectorKey> t = {{0, offsets[i]}, {120, offsets[i]}};
    if ((*set)->register_animation_srt_keys(names[i], {}, rot, t) != anim::D3dxStatus::ok)
      model_die("keys");
  }
  model.animation_sets.push_back(*set);
  model.animation_set_sources.emplace_back();
  const std::vector<std::shared_ptr<anim::AnimationSet>> sets(model.animation_sets.begin(),
                                                              model.animation_sets.end());
  auto controller = anim::make_file_controller(model.hierarchy, sets);
  if (!controller) model_die("controller");
  model.controller = std::move(controller).value();
  return model;
}

}  // namespace xanim::bench
