// SPDX-License-Identifier: MIT
#include "render/mesh.h"

#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "render_test_util.h"

namespace xanim::render {
namespace {

MeshData skinned_triangle() {
  MeshData m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  m.materials.push_back(Material{});
  Skin skin;
  skin.bone_from_mesh = {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0))};
  skin.influence_begin = {0, 1, 2, 4};
  skin.influences = {{0, 1.0f}, {0, 1.0f}, {0, 0.5f}, {1, 0.5f}};
  m.skin = skin;
  return m;
}

void expect_invalid(const MeshData& m, const std::string& fragment) {
  const Expected<void> s = validate_mesh(m);
  ASSERT_FALSE(s.has_value()) << "expected an error mentioning \"" << fragment << "\"";
  EXPECT_NE(s.error().message.find(fragment), std::string::npos) << s.error().message;
}

TEST(MeshValidity, AcceptsTheTestMeshes) {
  EXPECT_TRUE(validate_mesh(test::quad(1.0f)).has_value());
  EXPECT_TRUE(validate_mesh(test::uv_sphere(1.0f, 4, 8)).has_value());
  EXPECT_TRUE(validate_mesh(test::l_shape()).has_value());
  EXPECT_TRUE(validate_mesh(skinned_triangle()).has_value());
}

TEST(MeshValidity, RejectsEveryBadField) {
  MeshData m = test::quad(1.0f);
  m.positions.clear();
  expect_invalid(m, "no vertices");

  m = test::quad(1.0f);
  m.triangles.clear();
  expect_invalid(m, "no triangles");

  m = test::quad(1.0f);
  m.positions[2].y = NAN;
  expect_invalid(m, "vertex 2 position");
  m.positions[2].y = INFINITY;
  expect_invalid(m, "not finite");

  m = test::quad(1.0f);
  m.triangles[1].z = 4;
  expect_invalid(m, "triangle 1: index 4 out of range (4 vertices)");

  m = test::quad(1.0f);
  m.normals.pop_back();
  expect_invalid(m, "3 normals for 4 vertices");
  m = test::quad(1.0f);
  m.normals[0] = glm::vec3(0.0f);
  expect_invalid(m, "vertex 0 normal");
  m.normals[0] = glm::vec3(NAN, 0, 1);
  expect_invalid(m, "vertex 0 normal");

  m = test::quad(1.0f);
  m.uvs.resize(5);
  expect_invalid(m, "5 uvs for 4 vertices");
  m = test::quad(1.0f);
  m.uvs[3].x = NAN;
  expect_invalid(m, "vertex 3 uv");

  // Vertex colours: one per vertex, RGB finite and >= 0, alpha in [0, 1].
  m = test::quad(1.0f);
  m.colors.assign(4, glm::vec4(1.0f));
  EXPECT_TRUE(validate_mesh(m).has_value());
  m.colors[1] = glm::vec4(2.0f, 0.0f, 0.5f, 0.0f);  // above 1 brightens; alpha 0 is allowed
  EXPECT_TRUE(validate_mesh(m).has_value());
  m.colors.pop_back();
  expect_invalid(m, "mesh has 3 colours for 4 vertices");
  m.colors.resize(5, glm::vec4(1.0f));
  expect_invalid(m, "mesh has 5 colours for 4 vertices");
  m.colors.assign(4, glm::vec4(1.0f));
  m.colors[2].g = NAN;
  expect_invalid(m, "vertex 2 colour must be finite and >= 0");
  m.colors[2] = glm::vec4(1.0f, 1.0f, INFINITY, 1.0f);
  expect_invalid(m, "vertex 2 colour must be finite and >= 0");
  m.colors[2] = glm::vec4(1.0f, -0.25f, 1.0f, 1.0f);
  expect_invalid(m, "vertex 2 colour must be finite and >= 0");
  m.colors[2] = glm::vec4(1.0f, 1.0f, 1.0f, NAN);
  expect_invalid(m, "vertex 2 colour must be finite and >= 0");
  m.colors[2] = glm::vec4(1.0f, 1.0f, 1.0f, 1.5f);
  expect_invalid(m, "vertex 2 colour alpha 1.500000 outside [0, 1]");
  m.colors[2] = glm::vec4(1.0f, 1.0f, 1.0f, -0.5f);
  expect_invalid(m, "vertex 2 colour alpha -0.500000 outside [0, 1]");

  m = test::quad(1.0f);
  m.materials.clear();
  expect_invalid(m, "no materials");
  m = test::quad(1.0f);
  m.triangle_materials = {0};
  expect_invalid(m, "1 triangle materials for 2 triangles");
  m.triangle_materials = {0, 1};
  expect_invalid(m, "triangle 1: material 1 out of range (1 materials)");

  const auto bad_material = [](auto mutate, const std::string& fragment) {
    MeshData q = test::quad(1.0f);
    mutate(q.materials[0]);
    expect_invalid(q, fragment);
  };
  bad_material([](Material& x) { x.diffuse.r = NAN; }, "diffuse");
  bad_material([](Material& x) { x.diffuse.g = -0.1f; }, "diffuse");
  bad_material([](Material& x) { x.diffuse.a = 1.5f; }, "alpha");
  bad_material([](Material& x) { x.specular = glm::vec3(-1.0f); }, "specular");
  bad_material([](Material& x) { x.power = -2.0f; }, "power");
  bad_material([](Material& x) { x.power = NAN; }, "power");
  bad_material([](Material& x) { x.emissive.b = INFINITY; }, "emissive");
}

TEST(MeshValidity, RejectsEveryBadSkinField) {
  const auto bad_skin = [](auto mutate, const std::string& fragment) {
    MeshData m = skinned_triangle();
    mutate(*m.skin);
    expect_invalid(m, fragment);
  };
  bad_skin([](Skin& s) { s.bone_from_mesh.clear(); }, "no bones");
  bad_skin([](Skin& s) { s.bone_from_mesh[1][3][3] = 2.0f; }, "not affine");
  bad_skin([](Skin& s) { s.bone_from_mesh[0][0][0] = NAN; }, "non-finite");
  bad_skin([](Skin& s) { s.bone_from_mesh[0] = glm::mat4(0.0f); }, "not affine");
  bad_skin([](Skin& s) { s.bone_from_mesh[0][0] = glm::vec4(0.0f); }, "singular");
  bad_skin([](Skin& s) { s.influence_begin.pop_back(); }, "expected 4");
  bad_skin([](Skin& s) { s.influence_begin[0] = 1; }, "influence_begin[0]");
  bad_skin([](Skin& s) { s.influence_begin[3] = 3; }, "ends at 3");
  bad_skin([](Skin& s) { s.influence_begin[1] = 3; }, "decreases at vertex 1");
  bad_skin([](Skin& s) { s.influences[2].bone = 2; }, "bone 2 out of range (2 bones)");
  bad_skin([](Skin& s) { s.influences[0].weight = -0.5f; }, "weight");
  bad_skin([](Skin& s) { s.influences[0].weight = NAN; }, "weight");
}

TEST(AffineValidity, RejectsNonFiniteProjectiveAndSingular) {
  EXPECT_TRUE(validate_affine(glm::mat4(1.0f), "m").has_value());
  // Mirrors and tiny (but regular) scales are fine at any unit.
  EXPECT_TRUE(validate_affine(glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1)), "m").has_value());
  EXPECT_TRUE(validate_affine(glm::scale(glm::mat4(1.0f), glm::vec3(1e-3f)), "m").has_value());
  glm::mat4 m(1.0f);
  m[3][0] = NAN;
  EXPECT_FALSE(validate_affine(m, "m").has_value());
  m = glm::mat4(1.0f);
  m[0][3] = 0.5f;
  EXPECT_NE(validate_affine(m, "world").error().message.find("world: matrix is not affine"),
            std::string::npos);
  m = glm::mat4(1.0f);
  m[2] = m[1];  // two equal columns
  EXPECT_NE(validate_affine(m, "m").error().message.find("singular"), std::string::npos);
}

}  // namespace
}  // namespace xanim::render
