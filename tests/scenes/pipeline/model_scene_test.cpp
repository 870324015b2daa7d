// SPDX-License-Identifier: MIT
// Model → render conversion: vertex splitting, materials, skin data, posed bounds.
#include <cstring>
#include <fstream>
#include <map>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "anim/xfile/loader.h"
#include "pipeline_test_util.h"
#include "render/renderer.h"
#include "render/texture.h"
#include "scenes/pipeline/model_scene.h"

namespace xanim::scenes::pipeline {
namespace {

anim::xfile::Model load(const test::XFile& f, const anim::xfile::LoadOptions& options = {}) {
  auto m = anim::xfile::load_memory(test::to_text(f), "test.x", options);
  EXPECT_TRUE(m.has_value()) << (m ? "" : m.error().message);
  return std::move(m).value();
}

// The loader's warnings that hold `text` (what concerns the file is the loader's to report:
// model_scene.h).
std::size_t loader_warnings(const anim::xfile::Model& m, anim::xfile::WarningKind kind,
                            const std::string& text) {
  std::size_t n = 0;
  for (const anim::xfile::Warning& w : m.warnings) {
    if (w.kind == kind && w.message.find(text) != std::string::npos) ++n;
  }
  return n;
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
  // Both are the file's, reported by the loader (so `xanim info` says so too), not again here.
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(loader_warnings(model, anim::xfile::WarningKind::normals, "Tri'"), 1u);
  EXPECT_EQ(loader_warnings(model, anim::xfile::WarningKind::mesh, "Line' has no triangles"), 1u);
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
  EXPECT_TRUE(warnings.empty()) << warnings.front();  // the loader's, once
  EXPECT_EQ(loader_warnings(model, anim::xfile::WarningKind::missing_skin_bone, "'Ghost'"), 1u);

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

// model_scene.h: a frame is fixed when no animation of the controller's sets names it or one
// of its ancestors. Here "Arm" is animated, so "Arm" and its child "Hand" move; "Root", "Base"
// and the top-level "Still" do not. Without a set every frame is fixed. The rigid meshes of
// fixed frames are merged into one BVH (render::Placement::fixed) and the picture is the same
// as with every mesh instanced, in every pose.
//   ticks      0        30       60
//   Arm  T     (0,0,0)  (0,1,0)  (0,0,0)
TEST(ModelSceneFixedFrames, FramesNoAnimationReachesAreMerged) {
  test::XFile f;
  test::XFrame hand{
      "Hand", test::translate({1, 0, 0}), {test::box({0, 0, 0}, {0.3, 0.3, 0.3})}, {}};
  test::XFrame arm{"Arm", glm::dmat4(1.0), {test::box({0, 0, 0}, {1, 0.2, 0.2})}, {hand}};
  test::XFrame base{
      "Base", test::translate({-1, 0, 0}), {test::box({-0.5, -0.5, -0.5}, {0, 0, 0})}, {}};
  f.frames.push_back({"Root", glm::dmat4(1.0), {}, {base, arm}});
  f.frames.push_back(
      {"Still", test::translate({0, -1, 0}), {test::box({0, 0, 0}, {0.5, 0.2, 0.5})}, {}});
  test::XAnimationSet set{"Lift", 30.0, {}};
  set.animations.push_back({"Arm", {}, {{0, {0, 0, 0}}, {30, {0, 1, 0}}, {60, {0, 0, 0}}}, {}});
  f.sets.push_back(set);

  const anim::xfile::Model still = load(test::XFile{f.frames, {}, {}});
  auto converted_still = convert_model(still, {});
  ASSERT_TRUE(converted_still.has_value());
  EXPECT_EQ(converted_still->fixed_frames, std::vector<bool>(still.hierarchy.size(), true));

  anim::xfile::Model model = load(f);
  auto converted = convert_model(model, {});
  ASSERT_TRUE(converted.has_value());
  const std::vector<bool>& fixed = converted->fixed_frames;
  ASSERT_EQ(fixed.size(), model.hierarchy.size());
  for (const char* name : {"Root", "Base", "Still"})
    EXPECT_TRUE(fixed[model.hierarchy.find(name)]) << name;
  for (const char* name : {"Arm", "Hand"}) EXPECT_FALSE(fixed[model.hierarchy.find(name)]) << name;

  ConvertedModel all_moving = *converted;
  all_moving.fixed_frames.clear();
  auto device = render::Device::create();
  ASSERT_TRUE(device.has_value());
  std::vector<anim::Mat4> world(model.hierarchy.size());
  ASSERT_TRUE(model.hierarchy.compute_world_from_local(world));
  auto merged = ModelScene::create(*device, *converted, nullptr, world);
  auto instanced = ModelScene::create(*device, all_moving);
  ASSERT_TRUE(merged.has_value() && instanced.has_value());
  render::Camera cam;
  cam.from = glm::vec3(1.0f, 2.0f, -6.0f);
  render::RenderSettings s;
  s.width = 96;
  s.height = 64;
  s.spp = 2;
  s.aov_id = true;
  for (const glm::dvec3 arm_at : {glm::dvec3(0, 0, 0), glm::dvec3(0, 1, 0)}) {
    // Poses by hand: the arm where the set would put it, everything else as loaded.
    world[model.hierarchy.find("Arm")] = glm::translate(glm::dmat4(1.0), arm_at);
    world[model.hierarchy.find("Hand")] =
        world[model.hierarchy.find("Arm")] * test::translate({1, 0, 0});
    ASSERT_TRUE(merged->pose(world).has_value());
    ASSERT_TRUE(instanced->pose(world).has_value());
    render::Framebuffer a, b;
    ASSERT_TRUE(render::render(merged->scene(), cam, s, 0, a).has_value());
    ASSERT_TRUE(render::render(instanced->scene(), cam, s, 0, b).has_value());
    int differ = 0, still_pixels = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i) {
      differ += glm::length(a.rgba[i] - b.rgba[i]) > 1e-3f || a.id[i] != b.id[i];
      still_pixels += a.id[i] == model.hierarchy.find("Still");
    }
    EXPECT_LE(differ, 6) << arm_at.y;
    EXPECT_GT(still_pixels, 20);
  }
}

// --- Cryptomatte names ---------------------------------------------------------------------

// model_scene.h: a mesh's matte is named by its frame's path when that names something, else
// after the mesh itself (its name, else "mesh<N>", N its index in Model::meshes), made unique
// with "_2", "_3", ... against every other name. The loader numbers the meshes inside frames
// first, then those at the top level:
//   #0 Mesh Arm        Frame Arm                 -> "Arm" (the frame's path)
//   #1 Mesh (unnamed)  Frame Arm                 -> "Arm" (meshes of a frame share a matte)
//   #2 Mesh Loose      Frame "" { Frame "" }     -> "Loose" (the path "/" names nothing)
//   #3 Mesh (unnamed)  Frame Root { Frame "" }   -> "Root/" (a path with a name is kept)
//   #4 Mesh mesh5      top level                 -> "mesh5"
//   #5 Mesh (unnamed)  top level                 -> "mesh5_2" (#4 has "mesh5")
//   #6 Mesh Arm        top level                 -> "Arm_2" (the frame Arm has "Arm")
//   #7 Mesh Loose      top level                 -> "Loose_2" (#2 has "Loose")
TEST(ModelSceneCryptomatte, MeshesOutsideNamedFramesAreNamedAfterThemselves) {
  auto mesh = [](const std::string& name) {
    test::XMesh m = test::box({0, 0, 0}, {1, 1, 1});
    m.name = name;
    return m;
  };
  test::XFile f;
  f.meshes = {mesh("mesh5"), mesh(""), mesh("Arm"), mesh("Loose")};
  f.frames.push_back({"Arm", glm::dmat4(1.0), {mesh("Arm"), mesh("")}, {}});
  f.frames.push_back({"", glm::dmat4(1.0), {}, {{"", glm::dmat4(1.0), {mesh("Loose")}, {}}}});
  f.frames.push_back({"Root", glm::dmat4(1.0), {}, {{"", glm::dmat4(1.0), {mesh("")}, {}}}});
  const anim::xfile::Model model = load(f);
  ASSERT_EQ(model.meshes.size(), 8u);
  EXPECT_TRUE(model.meshes[4].outside_frames);
  auto converted = convert_model(model, {});
  ASSERT_TRUE(converted.has_value()) << converted.error().message;
  std::map<std::string, std::vector<std::size_t>> by_name;
  for (const ConvertedMesh& m : converted->meshes)
    by_name[m.cryptomatte_name].push_back(m.model_mesh);
  const std::map<std::string, std::vector<std::size_t>> expected = {
      {"Arm", {0, 1}},  {"Loose", {2}}, {"Root/", {3}},  {"mesh5", {4}},
      {"mesh5_2", {5}}, {"Arm_2", {6}}, {"Loose_2", {7}}};
  EXPECT_EQ(by_name, expected);

  // The scene's layer holds exactly these names, and a second conversion gives the same ones.
  auto device = render::Device::create();
  ASSERT_TRUE(device.has_value());
  auto scene = ModelScene::create(*device, *converted);
  ASSERT_TRUE(scene.has_value()) << scene.error().message;
  std::vector<std::string> layer_names, expected_names;
  const nlohmann::json manifest =
      nlohmann::json::parse(scene->cryptomatte_layer()->manifest_json());
  for (const auto& [name, id] : manifest.items()) layer_names.push_back(name);
  for (const auto& [name, meshes] : expected) expected_names.push_back(name);
  EXPECT_EQ(layer_names, expected_names);  // both sorted by name
  auto again = convert_model(load(f), {});
  ASSERT_TRUE(again.has_value());
  for (std::size_t i = 0; i < again->meshes.size(); ++i)
    EXPECT_EQ(again->meshes[i].cryptomatte_name, converted->meshes[i].cryptomatte_name);
}

// --- Material alpha ---------------------------------------------------------------------------

// model_scene.h: every material keeps the file's alpha and takes ConvertOptions::alpha_blend
// (off by default, Direct3D 9's default). When every material the triangles use has alpha 0,
// the loader's one warning (anim/xfile/file_checks.h, so `info` says it too) names the model
// and says what happens either way, and the conversion adds none; a material with alpha 0 that
// no triangle uses, or one visible material, or a mesh without materials (the default grey),
// says nothing.
TEST(ModelSceneMaterials, AlphaBlendAndTheAllTransparentWarning) {
  test::XMaterial clear, solid;
  clear.rgba = {0.8, 0.2, 0.1, 0.0};
  solid.rgba = {0.8, 0.2, 0.1, 0.5};
  auto file = [](std::vector<test::XMaterial> materials, std::vector<uint32_t> face_materials) {
    test::XFile f;
    test::XMesh quad = test::quad(1.0);
    quad.materials = std::move(materials);
    quad.face_materials = std::move(face_materials);
    f.frames.push_back({"Q", glm::dmat4(1.0), {quad}, {}});
    return f;
  };
  auto warnings_of = [](const test::XFile& f, bool blend) {
    const anim::xfile::Model model = load(f);
    ConvertOptions options;
    options.alpha_blend = blend;
    std::vector<std::string> converted_warnings;
    auto converted = convert_model(model, options, &converted_warnings);
    EXPECT_TRUE(converted.has_value());
    for (const render::Material& m : converted->meshes[0].data.materials) {
      EXPECT_EQ(m.alpha_blend, blend);
    }
    EXPECT_TRUE(converted_warnings.empty()) << converted_warnings.front();
    std::vector<std::string> warnings;
    for (const anim::xfile::Warning& w : model.warnings) {
      if (w.kind == anim::xfile::WarningKind::transparent) warnings.push_back(w.message);
    }
    return warnings;
  };
  const test::XFile all_clear = file({clear}, {});
  for (const bool blend : {false, true}) {
    const std::vector<std::string> w = warnings_of(all_clear, blend);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("test.x: every material its faces use has diffuse alpha 0"),
              std::string::npos)
        << w[0];
    EXPECT_NE(w[0].find("drawn opaque, as Direct3D 9 draws with alpha blending off"),
              std::string::npos)
        << w[0];
    EXPECT_NE(w[0].find("--alpha-blend"), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("nothing of the model is seen"), std::string::npos) << w[0];
  }
  EXPECT_EQ(convert_model(load(all_clear), {})->meshes[0].data.materials[0].diffuse.a, 0.0f);
  // The quad's two triangles are face 0; material 1 is listed but unused.
  EXPECT_EQ(warnings_of(file({clear, solid}, {0}), false).size(), 1u);
  EXPECT_TRUE(warnings_of(file({solid, clear}, {0}), false).empty());
  EXPECT_TRUE(warnings_of(file({}, {}), false).empty());
}

// --- Vertex colours ---------------------------------------------------------------------------

// xfile-format.md §7 (MeshVertexColors): colours are indexed by position, like the texture
// coordinates, so every render vertex split from a position (here 8 positions, 24 render
// vertices: one per face normal) carries that position's colour.
TEST(ModelSceneVertexColours, FollowTheirPositionAcrossSplitVertices) {
  test::XFile f;
  test::XMesh cube = shared_cube();
  for (int i = 0; i < 8; ++i)
    cube.colors.push_back(
        {i & 1 ? 1.0 : 0.0, i & 2 ? 1.0 : 0.25, i & 4 ? 0.5 : 0.0, 1.0 - 0.1 * i});
  f.frames.push_back({"F", glm::dmat4(1.0), {cube}, {}});
  std::string text = test::to_text(f);
  const std::string normals =
      "MeshNormals { 6; 0;0;-1;, 0;0;1;, 0;-1;0;, 0;1;0;, -1;0;0;, 1;0;0;; "
      "6; 4;0,0,0,0;, 4;1,1,1,1;, 4;2,2,2,2;, 4;3,3,3,3;, 4;4,4,4,4;, 4;5,5,5,5;; }\n";
  text.insert(text.find("MeshVertexColors"), normals);
  auto model = anim::xfile::load_memory(text, "cube.x");
  ASSERT_TRUE(model) << model.error().message;
  std::vector<std::string> warnings;
  auto converted = convert_model(*model, {}, &warnings);
  ASSERT_TRUE(converted.has_value()) << converted.error().message;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  const render::MeshData& d = converted->meshes[0].data;
  ASSERT_EQ(d.positions.size(), 24u);
  ASSERT_EQ(d.colors.size(), 24u);
  for (std::size_t v = 0; v < d.positions.size(); ++v) {
    const glm::vec3& p = d.positions[v];
    const int i = (p.x > 0 ? 1 : 0) | (p.y > 0 ? 2 : 0) | (p.z > 0 ? 4 : 0);
    EXPECT_EQ(d.colors[v], glm::vec4(cube.colors[i])) << "render vertex " << v;
  }
}

// Out-of-range values are clamped (the loader reports them), and a list that is all opaque white is
// dropped: the mesh renders exactly as one without colours.
TEST(ModelSceneVertexColours, ClampedAndDroppedWhenAllWhite) {
  test::XFile f;
  test::XMesh tri;
  tri.name = "Tri";
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.faces = {{0, 1, 2}};
  tri.colors = {{-1.0, 0.5, 2.0, 1.5}, {1, 1, 1, 1}, {1, 1, 1, -0.5}};
  f.frames.push_back({"F", glm::dmat4(1.0), {tri}, {}});
  std::vector<std::string> warnings;
  const anim::xfile::Model model = load(f);
  auto converted = convert_model(model, {}, &warnings);
  ASSERT_TRUE(converted.has_value()) << converted.error().message;
  const render::MeshData& d = converted->meshes[0].data;
  ASSERT_EQ(d.colors.size(), 3u);
  auto colour_at = [&](const glm::vec3& p) {
    for (std::size_t v = 0; v < d.positions.size(); ++v) {
      if (d.positions[v] == p) return d.colors[v];
    }
    ADD_FAILURE() << "no render vertex at " << p.x << "," << p.y << "," << p.z;
    return glm::vec4(-1.0f);
  };
  EXPECT_EQ(colour_at({0, 0, 0}), glm::vec4(0.0f, 0.5f, 2.0f, 1.0f));  // RGB above 1 is kept
  EXPECT_EQ(colour_at({1, 0, 0}), glm::vec4(1.0f));
  EXPECT_EQ(colour_at({0, 1, 0}), glm::vec4(1.0f, 1.0f, 1.0f, 0.0f));
  EXPECT_TRUE(warnings.empty()) << warnings.front();  // the loader's, once
  EXPECT_EQ(loader_warnings(model, anim::xfile::WarningKind::mesh, "Tri': 2 vertex colours"), 1u);

  f.frames[0].meshes[0].colors = {{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}};
  converted = convert_model(load(f), {}, &warnings);
  ASSERT_TRUE(converted.has_value());
  EXPECT_TRUE(converted->meshes[0].data.colors.empty());
}

// --- Texture search ----------------------------------------------------------------------------

// A uniform 4x4 image of 8-bit sRGB (200, 100, 50), written with OpenImageIO in `format`.
constexpr unsigned char kTexel[3] = {200, 100, 50};

void write_uniform_texture(const std::filesystem::path& path) {
  std::vector<unsigned char> pixels(4 * 4 * 3);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = kTexel[i % 3];
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out) << path << ": " << OIIO::geterror();
  OIIO::ImageSpec spec(4, 4, 3, OIIO::TypeDesc::UINT8);
  ASSERT_TRUE(out->open(path.string(), spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, pixels.data())) << out->geterror();
  ASSERT_TRUE(out->close());
}

// OpenImageIO reads DDS but cannot write it: an uncompressed 32-bit A8R8G8B8 DDS by hand
// (DDS_HEADER: size 124, flags CAPS|HEIGHT|WIDTH|PITCH|PIXELFORMAT, pitch 16; DDS_PIXELFORMAT:
// size 32, flags RGB|ALPHAPIXELS, 32 bits, masks R 0xff0000 G 0xff00 B 0xff A 0xff000000;
// caps TEXTURE). Pixels are stored B, G, R, A in memory.
void write_uniform_dds(const std::filesystem::path& path) {
  std::uint32_t header[31] = {};
  header[0] = 124;
  header[1] = 0x1 | 0x2 | 0x4 | 0x8 | 0x1000;
  header[2] = 4;   // height
  header[3] = 4;   // width
  header[4] = 16;  // pitch
  header[18] = 32;
  header[19] = 0x40 | 0x1;
  header[21] = 32;
  header[22] = 0x00ff0000u;
  header[23] = 0x0000ff00u;
  header[24] = 0x000000ffu;
  header[25] = 0xff000000u;
  header[26] = 0x1000;
  std::string bytes = "DDS ";
  bytes.append(reinterpret_cast<const char*>(header), sizeof header);
  for (int i = 0; i < 16; ++i) {
    bytes += static_cast<char>(kTexel[2]);
    bytes += static_cast<char>(kTexel[1]);
    bytes += static_cast<char>(kTexel[0]);
    bytes += static_cast<char>(0xff);
  }
  test::write_text(path, bytes);
}

test::XFile textured_wall(const std::string& texture) {
  test::XFile f;
  test::XMesh quad = test::quad(1.0);
  test::XMaterial m;
  m.rgba = {0.5, 0.25, 1.0, 1.0};
  m.texture = texture;
  quad.materials = {m};
  f.frames.push_back({"Wall", glm::dmat4(1.0), {quad}, {}});
  return f;
}

// The centre pixel of the converted model seen head-on under a key light of radiance 1 along
// the view axis (N.L = 1, no other light): diffuse x texel, exactly (the texture is uniform).
glm::vec4 centre_pixel(const ConvertedModel& converted, std::vector<std::string>* warnings) {
  auto device = render::Device::create();
  EXPECT_TRUE(device.has_value());
  auto scene = ModelScene::create(*device, converted, warnings);
  EXPECT_TRUE(scene.has_value()) << scene.error().message;
  render::Camera cam;
  cam.from = glm::vec3(0.0f, 0.0f, -3.0f);
  cam.to = glm::vec3(0.0f);
  render::RenderSettings s;
  s.width = s.height = 9;
  s.spp = 1;
  s.lighting.key.direction_to_light = glm::vec3(0.0f, 0.0f, -1.0f);
  s.lighting.key.angular_diameter_deg = 0.0f;
  s.lighting.fill.radiance = glm::vec3(0.0f);
  s.lighting.sky = glm::vec3(0.0f);
  s.lighting.ao_samples = 0;
  render::Framebuffer fb;
  EXPECT_TRUE(render::render(scene->scene(), cam, s, 0, fb).has_value());
  return fb.rgba[4 * 9 + 4];
}

// model_scene.h: the diffuse texture is the one the loader found (anim/xfile/file_checks.h: the
// model's folder, then each extra folder in order). Without the extra folder it is not found (the
// loader's warning names it and every place looked in; the diffuse colour alone); with it, the
// centre pixel is diffuse x the texel decoded from sRGB, for each format D3D exports use (BMP,
// TGA, PNG, JPEG, DDS; JPEG within its quantisation error). The search order itself is
// file_checks_test.cpp's.
TEST(ModelSceneTextures, ExtraFoldersAreSearchedForEveryFormat) {
  test::TempDir model_dir, texture_dir, empty_dir;
  const glm::vec3 diffuse(0.5f, 0.25f, 1.0f);
  const glm::vec3 texel(render::srgb_to_linear(kTexel[0] / 255.0f),
                        render::srgb_to_linear(kTexel[1] / 255.0f),
                        render::srgb_to_linear(kTexel[2] / 255.0f));
  for (const char* format : {"png", "tga", "bmp", "jpg", "dds"}) {
    const std::string ext = format;
    const std::string name = "wall." + ext;
    if (ext == "dds") {
      write_uniform_dds(texture_dir.path() / name);
    } else {
      write_uniform_texture(texture_dir.path() / name);
    }
    anim::xfile::LoadOptions options;
    options.texture_dir = model_dir.path();
    const anim::xfile::Model model = load(textured_wall("maps/" + name), options);

    std::vector<std::string> warnings;
    auto without = convert_model(model, {}, &warnings);
    ASSERT_TRUE(without.has_value()) << without.error().message;
    EXPECT_EQ(without->meshes[0].data.materials[0].diffuse_texture, "");
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    EXPECT_EQ(loader_warnings(model, anim::xfile::WarningKind::texture,
                              "texture 'maps/" + name + "' not found"),
              1u)
        << ext;
    EXPECT_EQ(loader_warnings(model, anim::xfile::WarningKind::texture,
                              (model_dir.path() / "maps" / name).string()),
              1u);
    const glm::vec4 plain = centre_pixel(*without, nullptr);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(plain[k], diffuse[k], 1e-5f) << ext;

    options.texture_paths = {empty_dir.path(), texture_dir.path()};
    const anim::xfile::Model found = load(textured_wall("maps/" + name), options);
    EXPECT_EQ(loader_warnings(found, anim::xfile::WarningKind::texture, ""), 0u);
    auto with = convert_model(found, {}, &warnings);
    ASSERT_TRUE(with.has_value()) << with.error().message;
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    EXPECT_EQ(with->meshes[0].data.materials[0].diffuse_texture,
              (texture_dir.path() / name).string());
    const glm::vec4 textured = centre_pixel(*with, &warnings);
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    const float tolerance = ext == "jpg" ? 0.02f : 1e-4f;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(textured[k], diffuse[k] * texel[k], tolerance) << ext << " channel " << k;
    }
    EXPECT_EQ(textured.a, 1.0f);
  }
}

// A model whose textures were never looked up (built in memory without a folder) renders its
// colours: nothing is guessed from the current folder.
TEST(ModelSceneTextures, NoLookupNoTexture) {
  test::TempDir dir;
  write_uniform_texture(dir.path() / "t.png");
  const anim::xfile::Model model = load(textured_wall("t.png"));
  ASSERT_FALSE(model.textures.done);
  auto c = convert_model(model, {});
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->meshes[0].data.materials[0].diffuse_texture, "");
}

}  // namespace
}  // namespace xanim::scenes::pipeline
