// SPDX-License-Identifier: MIT
#include "scenes/pipeline/overlay_layers.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "scenes/pipeline/render_job.h"

namespace xanim::scenes::pipeline {
namespace {

bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

Skeleton posed_skeleton(const anim::xfile::Model& model,
                        std::span<const anim::Mat4> world_from_local) {
  Skeleton s;
  const std::size_t n = std::min(model.hierarchy.size(), world_from_local.size());
  std::vector<std::optional<glm::vec3>> joint(n);
  for (std::size_t f = 0; f < n; ++f) {
    if (f == model.top_level_frame) continue;
    const glm::vec3 p = glm::vec3(glm::dvec3(world_from_local[f][3]));
    if (!finite3(p)) continue;
    joint[f] = p;
    s.joints.push_back(p);
    // Parents come first in the hierarchy's order, so the parent's joint is known here.
    const std::size_t parent = model.hierarchy.parent(f);
    if (parent < n && joint[parent]) s.bones.push_back({*joint[parent], p});
  }
  return s;
}

std::vector<render::OverlaySegment> posed_edges(const ConvertedModel& converted,
                                                std::span<const anim::Mat4> world_from_local) {
  std::vector<render::OverlaySegment> edges;
  std::vector<glm::mat4> bones;
  std::vector<glm::vec3> posed;
  std::vector<uint64_t> keys;
  for (const ConvertedMesh& mesh : converted.meshes) {
    std::span<const glm::vec3> positions;
    if (mesh.data.skin) {
      positions = skinned_world_positions(mesh, world_from_local, bones, posed);
    } else {
      if (mesh.frame >= world_from_local.size()) continue;
      const glm::mat4 world_from_object = to_render(world_from_local[mesh.frame]);
      if (!is_renderable_affine(world_from_object)) continue;  // hidden, as ModelScene hides it
      posed.resize(mesh.data.positions.size());
      for (std::size_t v = 0; v < posed.size(); ++v) {
        posed[v] = glm::vec3(world_from_object * glm::vec4(mesh.data.positions[v], 1.0f));
      }
      positions = posed;
    }
    // Each edge once, whichever triangles share it (a key of its two vertex indices).
    keys.clear();
    for (const glm::uvec3& t : mesh.data.triangles) {
      for (int e = 0; e < 3; ++e) {
        const uint32_t a = t[e], b = t[(e + 1) % 3];
        keys.push_back(static_cast<uint64_t>(std::min(a, b)) << 32 | std::max(a, b));
      }
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (const uint64_t key : keys) {
      edges.push_back({positions[key >> 32], positions[key & 0xffffffffu]});
    }
  }
  return edges;
}

std::vector<render::OverlayLayer> overlay_layers(const playback::Overlays& overlays,
                                                 const anim::xfile::Model& model,
                                                 const ConvertedModel& converted,
                                                 std::span<const anim::Mat4> world_from_local,
                                                 float bound_radius, int image_height) {
  std::vector<render::OverlayLayer> layers;
  const float lines = static_cast<float>(image_height);
  if (overlays.wireframe) {
    render::OverlayLayer& w = layers.emplace_back();
    w.segments = posed_edges(converted, world_from_local);
    w.color = kWireframeColor;
    w.line_width_px = std::max(1.0f, lines / 360.0f);
    w.depth_bias = 0.01f * bound_radius;
    w.depth_bias_px = 2.0f;
  }
  if (overlays.skeleton || overlays.skeleton_xray) {
    Skeleton s = posed_skeleton(model, world_from_local);
    const float width = std::max(1.0f, lines / 180.0f);
    render::OverlayLayer& bones = layers.emplace_back();
    bones.segments = std::move(s.bones);
    bones.color = kSkeletonColor;
    bones.line_width_px = width;
    bones.depth_test = !overlays.skeleton_xray;
    render::OverlayLayer& joints = layers.emplace_back();
    joints.dots = std::move(s.joints);
    joints.color = kJointColor;
    joints.dot_radius_px = 1.5f * width + 0.5f;
    joints.depth_test = !overlays.skeleton_xray;
  }
  return layers;
}

}  // namespace xanim::scenes::pipeline
