// SPDX-License-Identifier: MIT
// render::skin_vertices against hand-computed linear blend skinning (render/mesh.h, Skin).
#include "render/skinning.h"

#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

namespace xanim::render {
namespace {

// Two bones at the mesh origin (bone_from_mesh = identity). Bone 0 moves +2 in x, bone 1 moves
// +4 in y. Vertex 0 is weighted 0.5/0.5, vertex 1 belongs to bone 1 alone, vertex 2 has no
// weights and follows world_from_object (+10 in z):
//   v0 (1,0,0) -> 0.5·(3,0,0) + 0.5·(1,4,0) = (2, 2, 0)
//   v1 (0,1,0) -> (0, 5, 0)
//   v2 (0,0,1) -> (0, 0, 11)
TEST(Skinning, TwoBonesHalfAndHalf) {
  Skin skin;
  skin.bone_from_mesh = {glm::mat4(1.0f), glm::mat4(1.0f)};
  skin.influences = {{0, 0.5f}, {1, 0.5f}, {1, 1.0f}};
  skin.influence_begin = {0, 2, 3, 3};
  const std::vector<glm::mat4> world_from_bone = {
      glm::translate(glm::mat4(1.0f), glm::vec3(2, 0, 0)),
      glm::translate(glm::mat4(1.0f), glm::vec3(0, 4, 0))};
  const glm::mat4 world_from_object = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 10));
  const std::vector<glm::vec3> positions = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<glm::vec3> posed(3);
  skin_vertices(skin, world_from_bone, world_from_object, positions, {}, posed, {});
  EXPECT_EQ(posed[0], glm::vec3(2, 2, 0));
  EXPECT_EQ(posed[1], glm::vec3(0, 5, 0));
  EXPECT_EQ(posed[2], glm::vec3(0, 0, 11));
}

// The bind pose inverse is applied before the bone's world matrix, and normals blend with the
// inverse transpose: bone 0 scales x by 2 (so an x-facing normal halves), bone 1 rotates 90°
// about z (x -> y). With weights 0.5/0.5, the normal (1,0,0) becomes 0.5·(0.5,0,0) +
// 0.5·(0,1,0) = (0.25, 0.5, 0), not normalised (Skin's contract).
TEST(Skinning, BindPoseAndNormals) {
  Skin skin;
  // Bone 1's bind pose sits at x = 1: bone_from_mesh moves the mesh by -1 first.
  skin.bone_from_mesh = {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), glm::vec3(-1, 0, 0))};
  skin.influences = {{0, 0.5f}, {1, 0.5f}};
  skin.influence_begin = {0, 2};
  const std::vector<glm::mat4> world_from_bone = {
      glm::scale(glm::mat4(1.0f), glm::vec3(2, 1, 1)),
      glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0)) *
          glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(0, 0, 1))};
  const std::vector<glm::vec3> positions = {{3, 0, 0}};
  const std::vector<glm::vec3> normals = {{1, 0, 0}};
  std::vector<glm::vec3> posed(1), posed_normals(1);
  skin_vertices(skin, world_from_bone, glm::mat4(1.0f), positions, normals, posed, posed_normals);
  // Bone 0: (6, 0, 0). Bone 1: (3,0,0) - (1,0,0) = (2,0,0), rotated (0,2,0), moved (1,2,0).
  EXPECT_NEAR(posed[0].x, 3.5f, 1e-6f);
  EXPECT_NEAR(posed[0].y, 1.0f, 1e-6f);
  EXPECT_NEAR(posed[0].z, 0.0f, 1e-6f);
  EXPECT_NEAR(posed_normals[0].x, 0.25f, 1e-6f);
  EXPECT_NEAR(posed_normals[0].y, 0.5f, 1e-6f);
  EXPECT_NEAR(posed_normals[0].z, 0.0f, 1e-6f);
}

}  // namespace
}  // namespace xanim::render
