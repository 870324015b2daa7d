// SPDX-License-Identifier: MIT
// Linear blend skinning, the formula of render::Skin (mesh.h), in one place: the renderer poses
// skinned instances with it and the pipeline's framing pass bounds posed meshes with it, so the
// camera frames exactly the vertices that are rendered.
#pragma once

#include <span>

#include <glm/glm.hpp>

#include "render/mesh.h"

namespace xanim::render {

// Poses every vertex of a skinned mesh:
//   posed_v = sum_i weight_i * world_from_bone[bone_i] * bone_from_mesh[bone_i] * position_v
// with the weights used as given; a vertex whose weights sum to 0 follows `world_from_object`.
// Normals (optional: pass empty `normals` and `posed_normals` to skip them) use the inverse
// transpose of each bone's world_from_mesh, blended with the same weights and not normalised.
// Contract (asserted): world_from_bone has one matrix per bone of `skin`; `positions`,
// `posed_positions` (and, when given, `normals`, `posed_normals`) have one entry per vertex of
// `skin`. Runs in parallel over vertices; the result does not depend on the thread count.
void skin_vertices(const Skin& skin, std::span<const glm::mat4> world_from_bone,
                   const glm::mat4& world_from_object, std::span<const glm::vec3> positions,
                   std::span<const glm::vec3> normals, std::span<glm::vec3> posed_positions,
                   std::span<glm::vec3> posed_normals);

}  // namespace xanim::render
