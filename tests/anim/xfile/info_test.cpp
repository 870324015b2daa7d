// SPDX-License-Identifier: MIT
// `xanim info`: what an .X file holds, as text and as the JSON of anim/xfile/INFO-JSON.md.
#include "anim/xfile/info.h"

#include "anim/xfile/animation_files.h"
#include "anim/xfile/loader.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace xanim::anim::xfile {
namespace {

using test::fixture;

TEST(InfoTest, JsonReplacesInvalidUtf8InsteadOfFailing) {
  InfoReport r;
  r.file = "bad\xff\xfename.x";
  auto j = info_to_json(r);
  ASSERT_TRUE(j) << j.error().message;
  auto parsed = nlohmann::json::parse(*j);
  EXPECT_EQ(parsed["schema"], "xanim-info/1");
}

TEST(InfoTest, MeshesFixtureCounts) {
  auto m = load_file(fixture("meshes.x"));
  ASSERT_TRUE(m) << m.error().message;
  InfoReport r = make_info(*m);
  EXPECT_EQ(r.format.encoding, Encoding::text);
  EXPECT_EQ(r.frames, 2u);  // the synthetic frame for the loose mesh is not a Frame object
  EXPECT_EQ(r.named_frames, 2u);
  EXPECT_EQ(r.unnamed_frames, 0u);
  EXPECT_EQ(r.meshes, 3u);
  EXPECT_EQ(r.meshes_outside_frames, 1u);
  EXPECT_EQ(r.skinned_meshes, 1u);
  EXPECT_EQ(r.skin_weights, 2u);
  EXPECT_EQ(r.materials, 2u);
  EXPECT_EQ(r.texture_references, 2u);  // TextureFileName + "Texture0@Name"
  EXPECT_EQ(r.faces, 4u);
  EXPECT_EQ(r.triangles, 5u);
  EXPECT_TRUE(r.sets.empty());
}

// meshes.x (INFO-JSON.md "frame_tree", "mesh_list"):
//   [0] Body        meshes Poly, Skinned
//     [1] Bone      (child of Body, no mesh)
//   [2] (synthetic) mesh Loose, written outside any Frame
TEST(InfoTest, MeshesFixtureFrameTreeAndMeshList) {
  auto m = load_file(fixture("meshes.x"));
  ASSERT_TRUE(m) << m.error().message;
  InfoReport r = make_info(*m);
  ASSERT_EQ(r.frame_tree.size(), 3u);
  EXPECT_EQ(r.frame_tree[0].name, "Body");
  EXPECT_EQ(r.frame_tree[0].parent, std::nullopt);
  EXPECT_EQ(r.frame_tree[0].meshes, 2u);
  EXPECT_FALSE(r.frame_tree[0].synthetic);
  EXPECT_EQ(r.frame_tree[1].name, "Bone");
  EXPECT_EQ(r.frame_tree[1].parent, std::optional<std::size_t>(0));
  EXPECT_EQ(r.frame_tree[1].meshes, 0u);
  EXPECT_EQ(r.frame_tree[2].name, "");
  EXPECT_EQ(r.frame_tree[2].parent, std::nullopt);
  EXPECT_EQ(r.frame_tree[2].meshes, 1u);
  EXPECT_TRUE(r.frame_tree[2].synthetic);
  ASSERT_EQ(r.mesh_list.size(), 3u);
  EXPECT_EQ(r.mesh_list[0].name, "Poly");
  EXPECT_EQ(r.mesh_list[0].frame, std::optional<std::size_t>(0));
  EXPECT_EQ(r.mesh_list[0].vertices, 5u);
  EXPECT_EQ(r.mesh_list[0].faces, 2u);
  EXPECT_EQ(r.mesh_list[0].triangles, 3u);
  EXPECT_EQ(r.mesh_list[1].name, "Skinned");
  EXPECT_EQ(r.mesh_list[1].skin_weights, 2u);
  EXPECT_EQ(r.mesh_list[2].name, "Loose");
  EXPECT_EQ(r.mesh_list[2].frame, std::optional<std::size_t>(2));
  EXPECT_TRUE(r.mesh_list[2].outside_frames);

  auto json = info_to_json(r);
  ASSERT_TRUE(json) << json.error().message;
  auto j = nlohmann::json::parse(*json);
  EXPECT_EQ(j["schema"], "xanim-info/1");  // additive: the schema stays
  ASSERT_EQ(j["frame_tree"].size(), 3u);
  EXPECT_EQ(j["frame_tree"][0]["name"], "Body");
  EXPECT_TRUE(j["frame_tree"][0]["parent"].is_null());
  EXPECT_EQ(j["frame_tree"][1]["parent"], 0);
  EXPECT_EQ(j["frame_tree"][0]["meshes"], 2);
  EXPECT_EQ(j["frame_tree"][2]["synthetic"], true);
  EXPECT_EQ(j["mesh_list"][2]["frame"], 2);
  EXPECT_EQ(j["mesh_list"][2]["outside_frames"], true);
  EXPECT_EQ(j["mesh_list"][1]["skin_weights"], 2);
  // The new keys come after every key of the first version.
  EXPECT_LT(json->find("\"warnings\""), json->find("\"frame_tree\""));
  EXPECT_LT(json->find("\"frame_tree\""), json->find("\"mesh_list\""));
  // The per-frame counts add up to the meshes.
  std::size_t sum = 0;
  for (const auto& f : j["frame_tree"]) sum += f["meshes"].get<std::size_t>();
  EXPECT_EQ(sum, j["meshes"]["total"].get<std::size_t>());
}

TEST(InfoTest, HandBuiltMeshWithoutFrameHasNullFrame) {
  InfoReport r;
  r.mesh_list.push_back(MeshInfo{});
  auto json = info_to_json(r);
  ASSERT_TRUE(json) << json.error().message;
  auto j = nlohmann::json::parse(*json);
  EXPECT_TRUE(j["mesh_list"][0]["frame"].is_null());
  EXPECT_TRUE(j["frame_tree"].empty());
}

TEST(InfoTest, AnimatedFixtureSetsAndWarnings) {
  auto m = load_file(fixture("animated.x"));
  ASSERT_TRUE(m) << m.error().message;
  InfoReport r = make_info(*m);
  ASSERT_EQ(r.sets.size(), 2u);
  const SetInfo& clip = r.sets[0];
  EXPECT_EQ(clip.name, "Clip");
  EXPECT_EQ(clip.ticks_per_second, 20.0);
  EXPECT_FALSE(clip.ticks_per_second_defaulted);
  EXPECT_DOUBLE_EQ(clip.period_s, 2.0);
  EXPECT_EQ(clip.animations, 3u);
  EXPECT_EQ(clip.keys.scale, 3u + 1u);
  EXPECT_EQ(clip.keys.rotation, 3u + 3u);
  EXPECT_EQ(clip.keys.translation, 3u + 2u);
  EXPECT_EQ(clip.matrix_keys, 3u);
  EXPECT_EQ(clip.key_types, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(clip.playback, "loop");
  ASSERT_EQ(clip.options.size(), 1u);
  EXPECT_EQ(clip.missing_targets, (std::vector<std::string>{"Ghost"}));
  EXPECT_EQ(r.sets[1].period_s, 0.0);

  auto json = info_to_json(r);
  ASSERT_TRUE(json) << json.error().message;
  auto j = nlohmann::json::parse(*json);
  EXPECT_EQ(j["schema"], "xanim-info/1");
  EXPECT_EQ(j["format"]["name"], "txt");
  EXPECT_EQ(j["format"]["float_bits"], 32);
  EXPECT_EQ(j["frames"]["total"], 2);
  EXPECT_EQ(j["animation_sets"][0]["name"], "Clip");
  EXPECT_EQ(j["animation_sets"][0]["keys"]["from_matrix_keys"], 3);
  EXPECT_EQ(j["animation_sets"][0]["animation_options"][0]["open_closed"], 1);
  EXPECT_EQ(j["animation_sets"][0]["missing_targets"][0], "Ghost");
  bool missing_target = false, missing_channel = false;
  for (const auto& w : j["warnings"]) {
    missing_target = missing_target || w["kind"] == "missing_animation_target";
    missing_channel = missing_channel || w["kind"] == "missing_channel";
  }
  EXPECT_TRUE(missing_target);
  EXPECT_TRUE(missing_channel);
  // Stable: the same report gives the same text, and keys come in the documented order.
  EXPECT_EQ(*json, *info_to_json(make_info(*m)));
  EXPECT_LT(json->find("\"schema\""), json->find("\"format\""));
  EXPECT_LT(json->find("\"animation_sets\""), json->find("\"warnings\""));
  auto one_line = info_to_json(r, -1);
  ASSERT_TRUE(one_line);
  EXPECT_EQ(one_line->find('\n'), std::string::npos);
}

TEST(InfoTest, CorpusTinyReportsDefaultedTicksAndMatrixKeys) {
  XANIM_REQUIRE_CORPUS();
  auto m = load_file(test::corpus_dir() / "dxsdk/tiny.x");
  ASSERT_TRUE(m) << m.error().message;
  InfoReport r = make_info(*m);
  ASSERT_EQ(r.sets.size(), 1u);
  EXPECT_EQ(r.sets[0].name, "");
  EXPECT_TRUE(r.sets[0].ticks_per_second_defaulted);
  EXPECT_EQ(r.sets[0].key_types, (std::vector<int>{4}));
  EXPECT_NEAR(r.sets[0].period_s, 4960.0 / 4800.0, 1e-12);
  EXPECT_GT(r.sets[0].matrix_keys, 0u);
  EXPECT_EQ(r.sets[0].keys.scale, r.sets[0].matrix_keys);
  // tiny.x has no mesh outside frames: the tree is exactly its Frame objects, parents first.
  ASSERT_EQ(r.frame_tree.size(), r.frames);
  std::size_t meshes = 0;
  for (std::size_t f = 0; f < r.frame_tree.size(); ++f) {
    if (r.frame_tree[f].parent) {
      EXPECT_LT(*r.frame_tree[f].parent, f);
    }
    EXPECT_FALSE(r.frame_tree[f].synthetic);
    meshes += r.frame_tree[f].meshes;
  }
  EXPECT_EQ(meshes, r.meshes);
  EXPECT_EQ(r.frame_tree[0].parent, std::nullopt);
}

// The bind-pose bound: a rigid mesh placed by its frame (scaled ×2, moved +10 y), and a skinned
// mesh under a frame at +100 z whose bone (a child frame at +5 x, identity offset) carries two
// vertices, while the third, unweighted, rides the mesh's frame.
TEST(InfoTest, BoundPlacesRigidAndSkinnedVerticesAsTheRendererPosesThem) {
  auto m = test::load_text(R"(xof 0303txt 0032
Frame Rigid {
  FrameTransformMatrix { 2,0,0,0, 0,2,0,0, 0,0,2,0, 0,10,0,1;; }
  Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;; }
}
Frame Skinned {
  FrameTransformMatrix { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,100,1;; }
  Frame Bone { FrameTransformMatrix { 1,0,0,0, 0,1,0,0, 0,0,1,0, 5,0,0,1;; } }
  Mesh {
    3; -1;-1;-1;, -2;0;0;, 0;0;-3;;
    1; 3;0,1,2;;
    XSkinMeshHeader { 1; 1; 1; }
    SkinWeights { "Bone"; 2; 0, 1; 1.0, 1.0; 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1;; }
  }
}
)");
  ASSERT_TRUE(m) << m.error().message;
  const InfoReport r = make_info(*m);
  ASSERT_TRUE(r.bound_min && r.bound_max);
  // Rigid: (0,10,0), (2,10,0), (0,12,0). Skinned: (4,−1,99), (3,0,100); unweighted (0,0,97).
  EXPECT_EQ(*r.bound_min, Vec3(0, -1, 0));
  EXPECT_EQ(*r.bound_max, Vec3(4, 12, 100));
  auto j = info_to_json(r);
  ASSERT_TRUE(j) << j.error().message;
  const auto parsed = nlohmann::ordered_json::parse(*j);
  EXPECT_EQ(parsed["bound"]["extent"], nlohmann::ordered_json::parse("[4.0, 13.0, 100.0]"));
  EXPECT_EQ(parsed["bound"]["min"][1], -1.0);
  // INFO-JSON.md: the schema only grows at the end, so later keys follow it in order.
  std::vector<std::string> keys;
  for (auto it = parsed.begin(); it != parsed.end(); ++it) keys.push_back(it.key());
  const std::vector<std::string> tail = {"mesh_list", "bound", "animation_files",
                                         "textures_looked_up", "textures"};
  ASSERT_GE(keys.size(), tail.size());
  EXPECT_EQ(std::vector<std::string>(keys.end() - 5, keys.end()), tail);
  // No vertex: null.
  EXPECT_TRUE(nlohmann::json::parse(*info_to_json(InfoReport{}))["bound"].is_null());
}

// Issue 29: the report carries the loader's findings (INFO-JSON.md): the period-setting
// animation and the sorted keys per set, every animation file's summary, the textures looked up
// with what was found; and the warnings are the model's list, unchanged.
TEST(InfoTest, JsonCarriesTheLoadersFindings) {
  test_support::TempDir dir;
  const auto model = dir.write("m.x", R"(xof 0303txt 0032
Frame Root { Frame A {} Frame B {}
 Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;;
  MeshMaterialList { 1; 1; 0;; Material { 1;1;1;1;; 0; 0;0;0;; 0;0;0;; TextureFilename { "t.png"; } } } } }
AnimTicksPerSecond { 30; }
AnimationSet Walk {
 Animation { { A } AnimationKey { 2; 3; 0;3; 0,0,0;;, 30;3; 1,0,0;;, 15;3; 2,0,0;;; } }
 Animation { { B } AnimationKey { 2; 2; 0;3; 0,1,0;;, 90;3; 0,1,0;;; } }
}
)");
  const auto clip = dir.write("c.x", R"(xof 0303txt 0032
AnimTicksPerSecond { 30; }
AnimationSet Nod { Animation { { A } AnimationKey { 2; 1; 0;3; 0,0,0;;; } }
                   Animation { { Ghost } AnimationKey { 2; 1; 0;3; 0,0,0;;; } } }
)");
  auto m = load_file(model);
  ASSERT_TRUE(m) << m.error().message;
  const AnimationFile clips[] = {{clip, {}, {}}};
  ASSERT_TRUE(add_animation_files(*m, clips));
  const InfoReport r = make_info(*m);
  EXPECT_EQ(r.warnings.size(), m->warnings.size());
  auto j = info_to_json(r);
  ASSERT_TRUE(j) << j.error().message;
  const nlohmann::json parsed = nlohmann::json::parse(*j);
  const nlohmann::json& walk = parsed["animation_sets"][0];
  EXPECT_EQ(walk["period_set_by"]["animation"], "B");
  EXPECT_EQ(walk["period_set_by"]["key_types"], nlohmann::json::parse("[2]"));
  EXPECT_EQ(walk["period_set_by"]["last_key_ticks"], 90.0);
  EXPECT_EQ(walk["period_set_by"]["next_longest_ticks"], 30.0);
  EXPECT_EQ(walk["period_set_by"]["constant"], true);
  EXPECT_EQ(walk["sorted_keys"], nlohmann::json::parse(
                                     R"([{"animation": "A", "key_type": 2, "keys": 3,
                                          "out_of_order": 1}])"));
  EXPECT_TRUE(parsed["animation_sets"][1]["period_set_by"].is_null());
  ASSERT_EQ(parsed["animation_files"].size(), 1u);
  const nlohmann::json& file = parsed["animation_files"][0];
  EXPECT_EQ(file["file"], clip.string());
  EXPECT_EQ(file["animations"], 2);
  EXPECT_EQ(file["bound"], 1);
  EXPECT_EQ(file["unbound"], nlohmann::json::parse(R"(["Ghost"])"));
  EXPECT_EQ(file["summary"], summary_line(m->animation_files[0], m->source_name));
  EXPECT_EQ(parsed["textures_looked_up"], true);
  EXPECT_EQ(parsed["textures"], nlohmann::json::parse(R"([{"name": "t.png", "file": null}])"));
  std::size_t kinds = 0;
  for (const auto& w : parsed["warnings"]) {
    kinds += w["kind"] == "period" || w["kind"] == "key_order" || w["kind"] == "texture";
  }
  EXPECT_EQ(kinds, 3u);
}

}  // namespace
}  // namespace xanim::anim::xfile
