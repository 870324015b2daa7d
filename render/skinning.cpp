// SPDX-License-Identifier: MIT
#include "render/skinning.h"

#include <cassert>
#include <cstddef>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace xanim::render {
namespace {

glm::mat3 normal_matrix(const glm::mat4& m) {
  return glm::transpose(glm::inverse(glm::mat3(m)));
}

}  // namespace

void skin_vertices(const Skin& skin, std::span<const glm::mat4> world_from_bone,
                   const glm::mat4& world_from_object, std::span<const glm::vec3> positions,
                   std::span<const glm::vec3> normals, std::span<glm::vec3> posed_positions,
                   std::span<glm::vec3> posed_normals) {
  const std::size_t bones = skin.bone_from_mesh.size();
  assert(world_from_bone.size() == bones);
  assert(skin.influence_begin.size() == positions.size() + 1);
  assert(posed_positions.size() == positions.size());
  assert(normals.size() == posed_normals.size());
  assert(normals.empty() || normals.size() == positions.size());
  // One product per bone, not per influence: meshes have far more vertices than bones.
  std::vector<glm::mat4> world_from_mesh(bones);
  std::vector<glm::mat3> normal_from_mesh(bones);
  for (std::size_t b = 0; b < bones; ++b) {
    world_from_mesh[b] = world_from_bone[b] * skin.bone_from_mesh[b];
    normal_from_mesh[b] = normal_matrix(world_from_mesh[b]);
  }
  const glm::mat3 fallback_normals = normal_matrix(world_from_object);
  const bool has_normals = !normals.empty();
  // Each vertex is written by exactly one task, from its own influences only, so the result is
  // the same for any split of the range.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, positions.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t v = range.begin(); v != range.end(); ++v) {
                        const glm::vec4 p(positions[v], 1.0f);
                        glm::vec3 posed(0.0f), normal(0.0f);
                        float weight_sum = 0.0f;
                        for (uint32_t i = skin.influence_begin[v]; i < skin.influence_begin[v + 1];
                             ++i) {
                          const SkinInfluence& inf = skin.influences[i];
                          if (inf.weight == 0.0f) continue;
                          weight_sum += inf.weight;
                          posed += inf.weight * glm::vec3(world_from_mesh[inf.bone] * p);
                          if (has_normals)
                            normal += inf.weight * (normal_from_mesh[inf.bone] * normals[v]);
                        }
                        // Unweighted vertices (D3DX leaves them where the mesh's frame puts them).
                        if (weight_sum == 0.0f) {
                          posed = glm::vec3(world_from_object * p);
                          if (has_normals) normal = fallback_normals * normals[v];
                        }
                        posed_positions[v] = posed;
                        if (has_normals) posed_normals[v] = normal;
                      }
                    });
}

}  // namespace xanim::render
