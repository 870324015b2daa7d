// SPDX-License-Identifier: MIT
// PRIVATE to render/: the data a Scene shares with the renderer. Not part of the library's API;
// only render/scene.cpp and the renderer (render/renderer.cpp, render/tile_loop.cpp and the
// tile loop's private headers) include it (each .cpp defines XANIM_RENDER_INTERNAL first, as
// anim/internal/ does), and it refuses to compile anywhere else. Code outside render/ reaches
// Embree through Scene::embree_scene().
#pragma once

#ifndef XANIM_RENDER_INTERNAL
#error "render/internal/ headers are private to render/: include render/scene.h instead"
#endif

#include <cmath>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <embree3/rtcore.h>
#include <embree3/rtcore_quaternion.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "render/device.h"
#include "render/mesh.h"
#include "render/scene.h"
#include "render/texture.h"

namespace xanim::render {

struct ShadeMaterial {
  Material material;
  std::shared_ptr<const Texture> texture;  // null when absent or failed to load
};

// A prototype: the immutable shading data of one AddMesh call, plus its rigid Embree scene.
struct MeshRecord {
  std::vector<glm::vec3> positions;  // object space
  std::vector<glm::vec3> normals;    // object space, empty when the mesh has none
  std::vector<glm::vec2> uvs;        // empty when absent
  std::vector<glm::vec4> colors;     // empty when absent (white)
  std::vector<glm::uvec3> triangles;
  std::vector<uint32_t> triangle_materials;  // one per triangle (filled with 0 if absent)
  std::vector<ShadeMaterial> materials;
  std::optional<Skin> skin;
  Box object_bounds;
  // Some material that blends (Material::alpha_blend) has a diffuse alpha, texture alpha or
  // vertex-colour alpha below 1: the mesh's Embree geometry gets the occlusion filter that lets
  // shadow and AO rays through (tile_loop.cpp). Opaque meshes have no filter, so their shadow
  // rays cost what they always did.
  bool may_be_transparent = false;
  // The rigid prototype, created on first rigid use; `built` once committed.
  RTCScene rtc_scene = nullptr;
  bool built = false;
};

// Top-level geometry ids: the merged BVH of fixed instances is 0, and every other instance i is
// i + 1. Inside the merged BVH, fixed instance i is geometry i. So an Embree hit names its
// instance without a table: instance_index(hit.instID[0], hit.geomID).
constexpr uint32_t kFixedGroupId = 0;
inline uint32_t top_level_id(uint32_t instance) {
  return instance + 1;
}
inline uint32_t instance_index(uint32_t top_id, uint32_t geom_id) {
  return top_id == kFixedGroupId ? geom_id : top_id - 1;
}

struct InstanceRecord {
  const MeshRecord* mesh = nullptr;
  uint32_t user_id = 0;
  uint32_t cryptomatte_id_bits = 0;  // 0: not in the mattes
  bool skinned = false;
  // Placement::fixed: the triangles live in world space in SceneData::fixed.
  bool fixed = false;
  bool visible = true;
  bool transform_dirty = true;
  bool pose_dirty = true;
  // Rigid: the instance transform. Skinned: applied to vertices without weights. With motion,
  // that of time step 0.
  glm::mat4 world_from_object{1.0f};
  // Motion blur: the transform of every time step (render/scene.h), N >= 2; empty when the
  // instance has one step (world_from_object). Steps that are all the same matrix are kept as
  // one: an instance that stands still is traced as a static one.
  std::vector<glm::mat4> world_from_object_steps;
  // Rigid motion, per step of world_from_object_steps: the rotation and the upper-triangular
  // scale/shear of its quaternion decomposition (scene.cpp), which Embree interpolates; the
  // shading interpolates them the same way for the normals (normals_at).
  // Embree moves the instance through the steps it was given at the last commit, which may be
  // fewer than world_from_object_steps (scene.cpp, coarsest_stride): motion_keys has one key per
  // such step, and `steps` counts them.
  struct MotionKey {
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::mat3 scale_shear{1.0f};
    glm::mat3 linear{1.0f};  // the step matrix's linear part, for interpolated matrices
  };
  std::vector<MotionKey> motion_keys;
  // Quaternion motion (rotations slerped, scale/shear lerped); false: the matrices are lerped.
  bool slerps = false;
  std::vector<RTCQuaternionDecomposition> motion_decompositions;  // commit's scratch, per step
  // The time steps of the instance's Embree geometry as last set (rigid: the instance's; skinned:
  // the posed mesh's): 1 until motion comes.
  unsigned embree_steps = 1;
  // At the last commit: the instance's number of time steps (rigid: of its transform; skinned:
  // of its posed vertices, whose normals posed_normals then holds step after step). Read by the
  // shading, which interpolates the normals at each ray's time when it is above 1.
  unsigned steps = 1;
  // Inverse transpose of the linear part, for the mesh's normals (identity for skinned
  // instances, whose posed data is already in world space).
  glm::mat3 world_from_object_normals{1.0f};
  // In the top-level scene at top_level_id(index); null for a fixed instance.
  RTCGeometry rtc_instance = nullptr;
  // Fixed only: its world-space triangles, geometry `index` of SceneData::fixed.
  RTCGeometry fixed_geometry = nullptr;
  // Skinned only.
  RTCScene skin_scene = nullptr;
  RTCGeometry skin_geometry = nullptr;
  // bone_steps x bones matrices, step-major (set_motion_bone_matrices).
  std::vector<glm::mat4> world_from_bone;
  unsigned bone_steps = 1;
  // World space, `steps` x vertices (step-major), empty when the mesh has no normals.
  std::vector<glm::vec3> posed_normals;
  Box posed_bounds;
};

// Where ray time `time` in [0, 1] falls among `steps` (>= 2) evenly spaced time steps: the segment
// [k, k + 1] and the fraction of the way through it, as Embree's timeSegment computes them.
struct TimeSegment {
  unsigned k;
  float fraction;
};
inline TimeSegment time_segment(float time, unsigned steps) {
  const float scaled = time * static_cast<float>(steps - 1);
  const float k = std::fmin(std::floor(scaled), static_cast<float>(steps - 2));
  const float clamped = std::fmax(k, 0.0f);
  return TimeSegment{static_cast<unsigned>(clamped), scaled - clamped};
}

// A rigid moving instance's normal matrix (the inverse transpose of its linear part) at ray time
// `time`, for an instance of more than one step, as Embree moves the instance between the two
// neighbouring steps: with quaternion motion its rotation slerped and its scale/shear lerped,
// else its linear part lerped.
inline glm::mat3 normals_at(const InstanceRecord& inst, float time) {
  const TimeSegment seg = time_segment(time, static_cast<unsigned>(inst.motion_keys.size()));
  const InstanceRecord::MotionKey& a = inst.motion_keys[seg.k];
  const InstanceRecord::MotionKey& b = inst.motion_keys[seg.k + 1];
  if (!inst.slerps) {
    // The inverse transpose of L is its cofactor matrix over its determinant: three cross
    // products, where a slerp costs an acos and two sines per hit. A singular L (a mirroring
    // flipping within the shutter) keeps its cofactors: the shading normalises the normals.
    const glm::mat3 l = a.linear + (b.linear - a.linear) * seg.fraction;
    const glm::mat3 cofactors(glm::cross(l[1], l[2]), glm::cross(l[2], l[0]),
                              glm::cross(l[0], l[1]));
    const float det = glm::dot(l[0], cofactors[0]);
    return det != 0.0f ? cofactors * (1.0f / det) : cofactors;
  }
  const glm::mat3 rotation = glm::mat3_cast(glm::slerp(a.rotation, b.rotation, seg.fraction));
  const glm::mat3 scale_shear = a.scale_shear + (b.scale_shear - a.scale_shear) * seg.fraction;
  return rotation * glm::transpose(glm::inverse(scale_shear));
}

// Opacity of a mesh's surface at barycentrics (u, v) of triangle `prim`: diffuse.a x texture
// alpha x vertex-colour alpha where its material blends, else 1 (render/mesh.h). Defined in
// tile_loop.cpp; scene.cpp installs the occlusion filter that calls it.
float surface_opacity(const MeshRecord& mesh, uint32_t prim, float u, float v);

// The Embree occluded-filter function installed on geometry of meshes that may be transparent
// (geometry user data: the MeshRecord). Defined in tile_loop.cpp.
void transparent_occlusion_filter(const RTCFilterFunctionNArguments* args);

struct SceneData {
  std::shared_ptr<Device> device;
  RTCScene top = nullptr;
  // Every fixed instance's triangles in one flat BVH, instanced once in `top` (identity, at
  // kFixedGroupId); null until the first fixed instance. Rebuilt by the commit after any of its
  // members moved, appeared or disappeared.
  RTCScene fixed = nullptr;
  RTCGeometry fixed_instance = nullptr;
  bool fixed_dirty = false;
  std::vector<std::unique_ptr<MeshRecord>> meshes;
  std::vector<InstanceRecord> instances;
  std::unordered_map<std::string, std::shared_ptr<const Texture>> textures;
  bool committed = false;
  Box world_bounds;
  // Some visible instance has more than one time step at the last commit.
  bool has_motion = false;

  ~SceneData();
};

}  // namespace xanim::render
