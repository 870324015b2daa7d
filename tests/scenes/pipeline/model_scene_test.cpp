// SPDX-License-Identifier: MIT
// Model → render conversion: vertex splitting, materials, skin data, posed bounds.
#include <gtest/gtest.h>

#include "anim/xfile/loader.h"
#include "pipeline_test_util.h"
#include "scenes/pipeline/model_scene.h"

namespace xanim::scenes {
namespace {

anim::xfile::Model load(const test::XFile& f) {
  auto m = anim::xfile::load_memory(test::to_text(f), "test.x");
  EXPECT_TRUE(m.has_value()) << (m ? "" : m.error().message);
  return std::move(m).value();
}

// A cube of 8 shared positions with one normal per face: 24 render vertices.
test::XMesh shared_cube() {
  test::XMesh m;
  m.name = "Cube";
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1});
  m.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return m;
}

// xfile-format.md §7 (MeshNormals, MeshMaterialList): normal indices are per face corner,
// independent of the positions'; material indices refer to the original polygons.
TEST(ModelSceneConvert, SplitsVerticesPerNormalAndMapsFaceMaterials) {
  test::XFile f;
  test::XMesh cube = shared_cube();
  test::XMaterial red, blue;
  red.rgba = {1, 0, 0, 0.5};
  red.power = 8;
  red.specular = {0.5, 0.5, 0.5};
  blue.rgba = {0, 0, 1, 1};
  blue.emissive = {0.1, 0.2, 0.3};
  cube.materials = {red, blue};
  cube.face_materials = {0, 1, 0, 1, 0, 1};
  f.frames.push_back({"F", glm::dmat4(1.0), {cube}, {}});
  std::string text = test::to_text(f);
  // Add MeshNormals with one normal per face by hand (the builder writes per-vertex normals).
  const std::string normals =
      "MeshNormals { 6; 0;0;-1;, 0;0;1;, 0;-1;0;, 0;1;0;, -1;0;0;, 1;0;0;; "
      "6; 4;0,0,0,0;, 4;1,1,1,1;, 4;2,2,2,2;, 4;3,3,3,3;, 4;4,4,4,4;, 4;5,5,5,5;; }\n";
  text.insert(text.find("MeshMaterialList"), normals);
  auto model = anim::xfile::load_memory(text, "cube.x");
  ASSERT_TRUE(model) << model.error().message;
  std::vector<std::string> warnings;
  auto converted = convert_model(*model, {}, &warnings);
  ASSERT_TRUE(converted.has_value()) << converted.error().message;
  ASSERT_EQ(converted->meshes.size(), 1u);
  const render::MeshData& d = converted->meshes[0].data;
  EXPECT_EQ(d.positions.size(), 24u);
  EXPECT_EQ(d.normals.size(), 24u);
  EXPECT_EQ(d.triangles.size(), 12u);
  ASSERT_EQ(d.triangle_materials.size(), 12u);
  EXPECT_EQ(d.triangle_materials[0], 0u);
  EXPECT_EQ(d.triangle_materials[2], 1u);  // face 1 → triangles 2, 3
  ASSERT_EQ(d.materials.size(), 2u);
  EXPECT_EQ(d.materials[0].diffuse, glm::vec4(1, 0, 0, 0.5f));
  EXPECT_EQ(d.materials[0].power, 8.0f);
  EXPECT_EQ(d.materials[0].specular, glm::vec3(0.5f));
  EXPECT_EQ(d.materials[1].emissive, glm::vec3(0.1f, 0.2f, 0.3f));
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(converted->meshes[0].object_box.lo, glm::vec3(-1));
  EXPECT_EQ(converted->meshes[0].object_box.hi, glm::vec3(1));
}

TEST(ModelSceneConvert, MeshWithoutMaterialsOrTrianglesAndZeroNormals) {
  test::XFile f;
  test::XMesh tri;
  tri.name = "Tri";
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.normals = {{0, 0, 0}, {0, 0, -1}, {0, 0, -1}};  // one zero normal
  tri.faces = {{0, 1, 2}};
  test::XMesh line;
  line.name = "Line";
  line.positions = {{0, 0, 0}, {1, 1, 1}};
  line.faces = {{0, 1}};
  f.frames.push_back({"F", glm::dmat4(1.0), {tri, line}, {}});
  anim::xfile::Model model = load(f);
  std::vector<std::string> warnings;
  auto converted = convert_model(model, {}, &warnings);
  ASSERT_TRUE(converted.has_value()) << converted.error().message;
  ASSERT_EQ(converted->meshes.size(), 1u);  // the line has no triangle
  const render::MeshData& d = converted->meshes[0].data;
  ASSERT_EQ(d.materials.size(), 1u);
  EXPECT_EQ(d.materials[0].diffuse, render::Material{}.diffuse);
  EXPECT_NEAR(std::fabs(d.normals[0].z), 1.0f, 1e-6f);  // replaced by the face normal
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("normals"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("'Line'"), std::string::npos) << warnings[1];
}

// Two bones: vertex weights go to the render vertices of their positions; PosedBounds skins
// exactly (xfile-format.md §7, SkinWeights: Σ w · v · offset · boneWorld); a bone without a
// frame keeps its bind pose.
TEST(ModelSceneConvert, SkinWeightsBecomeInfluencesAndPoseBounds) {
  test::XFile f;
  test::XMesh bar;
  bar.name = "Bar";
  bar.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  bar.faces = {{0, 1, 2, 3}};
  bar.skin = {{"A", {0, 3}, {1.0, 1.0}, glm::dmat4(1.0)},
              {"B", {1, 2}, {1.0, 1.0}, test::translate({-1, 0, 0})},
              {"Ghost", {2}, {0.0}, glm::dmat4(1.0)}};
  f.frames.push_back({"Root",
                      glm::dmat4(1.0),
                      {bar},
                      {{"A", glm::dmat4(1.0), {}, {}}, {"B", test::translate({1, 0, 0}), {}, {}}}});
  anim::xfile::Model model = load(f);
  std::vector<std::string> warnings;
  auto converted = convert_model(model, {}, &warnings);
  ASSERT_TRUE(converted.has_value()) << converted.error().message;
  const ConvertedMesh& mesh = converted->meshes[0];
  ASSERT_TRUE(mesh.data.skin.has_value());
  EXPECT_EQ(mesh.data.skin->bone_from_mesh.size(), 3u);
  EXPECT_EQ(mesh.data.skin->influence_begin.size(), mesh.data.positions.size() + 1);
  EXPECT_EQ(mesh.bone_frames[2], anim::kNoFrame);
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("'Ghost'"), std::string::npos);

  std::vector<anim::Mat4> world(model.hierarchy.size());
  ASSERT_TRUE(model.hierarchy.compute_world_from_local(world));
  render::Box bind = posed_bounds(*converted, world);
  EXPECT_EQ(bind.lo, glm::vec3(0, 0, 0));
  EXPECT_EQ(bind.hi, glm::vec3(1, 1, 0));
  // Move bone B up by 2: its vertices (x = 1) follow.
  world[model.hierarchy.find("B")] = test::translate({1, 2, 0});
  render::Box posed = posed_bounds(*converted, world);
  EXPECT_EQ(posed.hi, glm::vec3(1, 3, 0));
  EXPECT_EQ(posed.lo, glm::vec3(0, 0, 0));
}

TEST(ModelSceneConvert, ZeroScaleHidesARigidMeshInBoundsAndScene) {
  test::XFile f;
  f.frames.push_back({"Gone", test::scale({0, 0, 0}), {test::box({0, 0, 0}, {1, 1, 1})}, {}});
  f.frames.push_back({"Here", glm::dmat4(1.0), {test::box({2, 2, 2}, {3, 3, 3})}, {}});
  anim::xfile::Model model = load(f);
  auto converted = convert_model(model, {});
  ASSERT_TRUE(converted.has_value());
  std::vector<anim::Mat4> world(model.hierarchy.size());
  ASSERT_TRUE(model.hierarchy.compute_world_from_local(world));
  const render::Box box = posed_bounds(*converted, world);
  EXPECT_EQ(box.lo, glm::vec3(2));
  auto device = render::Device::create();
  ASSERT_TRUE(device.has_value());
  auto scene = ModelScene::create(*device, *converted);
  ASSERT_TRUE(scene.has_value()) << scene.error().message;
  ASSERT_TRUE(scene->pose(world).has_value());
  EXPECT_EQ(scene->scene().world_bounds().lo, glm::vec3(2));
  // A non-finite matrix is an error naming the frame.
  world[0][3][0] = std::numeric_limits<double>::quiet_NaN();
  const Expected<void> s = scene->pose(world);
  EXPECT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find("frame 0"), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace xanim::scenes
