// SPDX-License-Identifier: MIT
//
// libFuzzer target for the .X loader (load_memory). The contract it enforces, beyond "no crash, no
// hang, no sanitizer report":
// - a failed load carries a non-empty message;
// - a successful load is a self-consistent Model: every index the Model stores points inside the
//   array it indexes, parallel arrays have matching sizes, the hierarchy is parents-first, every
//   animation's keys are finite and sorted by time, and the controller exists exactly when there
//   are sets and can be advanced;
// - writer.h's promise: when write_text accepts the Model, the loader reads the text back, with
//   the same number of frames, the same meshes (vertex and face counts) and as many sets.
// A violation prints what broke and calls __builtin_trap(), so libFuzzer records the input as a
// crash just like a sanitizer report (a contract break is as much a bug as an out-of-bounds read).
//
// The same file is compiled by g++ into the regression replay driver (replay_main.cpp), so it must
// stay warning-free under the project's flags.
#include "anim/xfile/loader.h"
#include "anim/xfile/writer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace {

using namespace xanim::anim;
using namespace xanim::anim::xfile;

[[noreturn]] void violated(const char* what, std::size_t a = 0, std::size_t b = 0) {
  std::fprintf(stderr, "xfile fuzz: loader contract violated: %s (%zu, %zu)\n", what, a, b);
  std::fflush(stderr);
  __builtin_trap();
}

#define XFUZZ_CHECK(cond, ...)                               \
  do {                                                       \
    if (!(cond)) violated(#cond __VA_OPT__(, ) __VA_ARGS__); \
  } while (0)

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void check_polygons(const PolygonList& p, std::size_t index_limit) {
  XFUZZ_CHECK(!p.offsets.empty());
  XFUZZ_CHECK(p.offsets.front() == 0);
  XFUZZ_CHECK(p.offsets.back() == p.indices.size(), p.offsets.back(), p.indices.size());
  for (std::size_t f = 0; f + 1 < p.offsets.size(); ++f) {
    XFUZZ_CHECK(p.offsets[f] <= p.offsets[f + 1], f);
  }
  for (std::uint32_t i : p.indices) XFUZZ_CHECK(i < index_limit, i, index_limit);
}

void check_hierarchy(const Model& model) {
  const FrameHierarchy& h = model.hierarchy;
  XFUZZ_CHECK(model.file_parent_from_local.size() == h.size(), model.file_parent_from_local.size(),
              h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    // Parents first (frame_hierarchy.h): the world pass relies on it.
    XFUZZ_CHECK(h.parent(i) == kNoFrame || h.parent(i) < i, i, h.parent(i));
    for (MeshHandle m : h.meshes(i)) {
      XFUZZ_CHECK(static_cast<std::size_t>(m) < model.meshes.size(), i);
      XFUZZ_CHECK(model.meshes[static_cast<std::size_t>(m)].frame == i, i);
    }
  }
  for (std::size_t r : h.roots()) {
    XFUZZ_CHECK(r < h.size() && h.parent(r) == kNoFrame, r);
  }
  if (model.top_level_frame != kNoFrame) {
    XFUZZ_CHECK(model.top_level_frame < h.size(), model.top_level_frame, h.size());
    XFUZZ_CHECK(h.name(model.top_level_frame).empty());
    XFUZZ_CHECK(h.parent(model.top_level_frame) == kNoFrame);
  }
}

void check_mesh(const Model& model, std::size_t mi) {
  const Mesh& mesh = model.meshes[mi];
  const std::size_t nv = mesh.positions.size();
  XFUZZ_CHECK(mesh.frame < model.hierarchy.size(), mi, mesh.frame);
  XFUZZ_CHECK(mesh.outside_frames == (mesh.frame == model.top_level_frame), mi);
  check_polygons(mesh.faces, nv);

  // The fan triangulation: exactly (corners − 2) triangles per face with ≥ 3 corners, in order,
  // each made of corners of its own face.
  std::size_t expected_triangles = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    std::size_t corners = mesh.faces.face(f).size();
    if (corners >= 3) expected_triangles += corners - 2;
  }
  XFUZZ_CHECK(mesh.triangles.size() == expected_triangles, mesh.triangles.size(),
              expected_triangles);
  for (const Triangle& t : mesh.triangles) {
    XFUZZ_CHECK(t.face < mesh.faces.size(), t.face);
    std::uint32_t begin = mesh.faces.offsets[t.face], end = mesh.faces.offsets[t.face + 1];
    XFUZZ_CHECK(t.corners[0] == begin, t.corners[0], begin);
    for (std::uint32_t c : t.corners) XFUZZ_CHECK(c >= begin && c < end, c, end);
  }

  // Normals: none, or one polygon per face with the face's corner count, indexing `normals`.
  check_polygons(mesh.normal_faces, mesh.normals.size());
  if (!mesh.normals.empty() || mesh.normal_faces.size() != 0) {
    XFUZZ_CHECK(mesh.normal_faces.size() == mesh.faces.size(), mesh.normal_faces.size(),
                mesh.faces.size());
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      XFUZZ_CHECK(mesh.normal_faces.face(f).size() == mesh.faces.face(f).size(), f);
    }
  }

  for (const TexcoordSet& set : mesh.texcoord_sets) {
    XFUZZ_CHECK(set.dimension >= 1 && set.dimension <= 4, set.dimension);
    XFUZZ_CHECK(set.values.size() == std::size_t{set.dimension} * nv, set.values.size(), nv);
  }
  XFUZZ_CHECK(mesh.vertex_colors.empty() || mesh.vertex_colors.size() == nv,
              mesh.vertex_colors.size(), nv);

  for (std::size_t m : mesh.materials) XFUZZ_CHECK(m < model.materials.size(), m);
  XFUZZ_CHECK(mesh.face_materials.empty() || mesh.face_materials.size() == mesh.faces.size(),
              mesh.face_materials.size(), mesh.faces.size());
  for (std::uint32_t m : mesh.face_materials) XFUZZ_CHECK(m < mesh.materials.size(), m);

  for (const SkinWeights& w : mesh.skin) {
    XFUZZ_CHECK(w.vertices.size() == w.weights.size(), w.vertices.size(), w.weights.size());
    for (std::uint32_t v : w.vertices) XFUZZ_CHECK(v < nv, v, nv);
    if (w.bone_frame != kNoFrame) {
      XFUZZ_CHECK(w.bone_frame < model.hierarchy.size(), w.bone_frame);
      XFUZZ_CHECK(model.hierarchy.name(w.bone_frame) == w.bone_name);
    } else {
      // Bones that name no frame are kept unresolved, never silently mis-resolved.
      XFUZZ_CHECK(model.hierarchy.find(w.bone_name) == kNoFrame);
    }
  }
}

template <class Key>
void check_keys(std::span<const Key> keys) {
  for (std::size_t k = 0; k < keys.size(); ++k) {
    XFUZZ_CHECK(std::isfinite(keys[k].time_ticks) && keys[k].time_ticks >= 0, k);
    if (k > 0) XFUZZ_CHECK(keys[k - 1].time_ticks <= keys[k].time_ticks, k);
  }
}

void check_animation(Model& model) {
  XFUZZ_CHECK(model.animation_sets.size() == model.animation_set_sources.size(),
              model.animation_sets.size(), model.animation_set_sources.size());
  XFUZZ_CHECK((model.controller != nullptr) == !model.animation_sets.empty());
  for (const auto& set : model.animation_sets) {
    XFUZZ_CHECK(set != nullptr);
    XFUZZ_CHECK(std::isfinite(set->ticks_per_second()) && set->ticks_per_second() > 0);
    XFUZZ_CHECK(std::isfinite(set->period_ticks()) && set->period_ticks() >= 0);
    for (std::size_t a = 0; a < set->animation_count(); ++a) {
      check_keys(set->scale_keys(a));
      check_keys(set->rotation_keys(a));
      check_keys(set->translation_keys(a));
      for (const VectorKey& k : set->scale_keys(a)) XFUZZ_CHECK(finite(k.value), a);
      for (const VectorKey& k : set->translation_keys(a)) XFUZZ_CHECK(finite(k.value), a);
      for (const QuaternionKey& k : set->rotation_keys(a)) {
        XFUZZ_CHECK(std::isfinite(k.value.w) && std::isfinite(k.value.x) &&
                        std::isfinite(k.value.y) && std::isfinite(k.value.z),
                    a);
      }
      // Every key lies inside the set's period (the period is the latest key time).
      for (const VectorKey& k : set->scale_keys(a))
        XFUZZ_CHECK(k.time_ticks <= set->period_ticks());
      for (const QuaternionKey& k : set->rotation_keys(a)) {
        XFUZZ_CHECK(k.time_ticks <= set->period_ticks());
      }
      for (const VectorKey& k : set->translation_keys(a)) {
        XFUZZ_CHECK(k.time_ticks <= set->period_ticks());
      }
      // Names are unique within a set: the name finds this very animation.
      std::string_view name;
      XFUZZ_CHECK(set->animation_name(a, &name) == D3dxStatus::ok, a);
      std::size_t found = kNoFrame;
      XFUZZ_CHECK(set->animation_index(name, &found) == D3dxStatus::ok && found == a, a, found);
    }
  }
  if (model.controller) {
    // Play a little: sampling and writing the frame matrices must not crash on what loaded.
    XFUZZ_CHECK(model.controller->advance_time(0.25) == D3dxStatus::ok);
    XFUZZ_CHECK(model.controller->advance_time(1000.0) == D3dxStatus::ok);
  }
  std::vector<Mat4> world(model.hierarchy.size());
  XFUZZ_CHECK(model.hierarchy.compute_world_from_local(world).has_value());
}

void check_round_trip(const Model& model) {
  auto text = write_text(model);
  if (!text) return;  // a documented refusal (a name the text encoding cannot carry, …)
  auto again = load_memory(*text, "fuzz-rewritten.x");
  if (!again) {
    std::fprintf(stderr, "xfile fuzz: the rewritten text does not load: %s\n",
                 again.error().message.c_str());
    violated("write_text output loads");
  }
  XFUZZ_CHECK(again->hierarchy.size() == model.hierarchy.size(), again->hierarchy.size(),
              model.hierarchy.size());
  XFUZZ_CHECK(again->meshes.size() == model.meshes.size(), again->meshes.size(),
              model.meshes.size());
  // The writer may order meshes differently (a frame's meshes before its child frames), so the
  // meshes are compared as a multiset of (vertex count, face count).
  auto shapes = [](const Model& m) {
    std::vector<std::pair<std::size_t, std::size_t>> v;
    for (const Mesh& mesh : m.meshes) v.emplace_back(mesh.positions.size(), mesh.faces.size());
    std::sort(v.begin(), v.end());
    return v;
  };
  XFUZZ_CHECK(shapes(*again) == shapes(model));
  XFUZZ_CHECK(again->animation_sets.size() == model.animation_sets.size(),
              again->animation_sets.size(), model.animation_sets.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  // Default options: the limits under test are the ones every caller gets.
  auto loaded = load_memory(std::move(bytes), "fuzz.x");
  if (!loaded) {
    XFUZZ_CHECK(!loaded.error().message.empty());
    return 0;
  }
  Model& model = *loaded;
  check_hierarchy(model);
  for (std::size_t m = 0; m < model.meshes.size(); ++m) check_mesh(model, m);
  check_animation(model);
  check_round_trip(model);
  return 0;
}
