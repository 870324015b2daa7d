// SPDX-License-Identifier: MIT
// Issue 8 item 2: every .X file the project writes is read with Assimp (5.2, Debian's
// libassimp-dev), the reader most other tools use, and what Assimp sees is compared with what
// xanim reads from the same bytes. The files: the bundled scenes' models (scenes/bundled, written
// by the generator), `xanim split` outputs (split_model_set + write_text, what split_and_save
// saves), the writer's output for its test fixtures, and load → write_text round trips of every
// good file of the shared corpus.
//
// Compared, with Assimp's conventions (code/AssetLib/X, read with no post-processing):
// - Frames: Assimp's named nodes in pre-order are xanim's named frames in storage order (also
//   pre-order, siblings in file order). Not comparable: Assimp's own nodes ("$dummy_root" above
//   several root frames, "$dummy_node" for a file of meshes without frames), the unnamed frames
//   (Assimp 5.2 keeps no node for them: dxsdk/arrow.x's two unnamed frames are gone from its
//   scene) and xanim's unnamed frame for meshes outside any Frame (Model::top_level_frame).
// - Meshes: Assimp splits each X mesh by material, one aiMesh per material slot that some face
//   uses, and gives every face corner its own vertex. So the aiMesh count is compared with the
//   number of used slots per mesh, the face count with xanim's face count (polygons are kept as
//   written), and the vertex count with the number of face corners — not with the X vertex
//   count, which Assimp does not keep.
// - Animations: Assimp drops an AnimationSet without Animations and has one ticks-per-second
//   for the whole file (the last AnimTicksPerSecond it read), so sets are compared in order
//   among the non-empty ones, ticks per second where every set of the file has the same, and
//   per channel (one per Animation, in order): the frame it names and the key times of each of
//   position, rotation and scaling (ticks, as written: Assimp converts nothing; a channel the
//   file leaves empty gets one key at time 0 from Assimp when it names a frame).
#include "anim/xfile/animation_files.h"
#include "anim/xfile/loader.h"
#include "anim/xfile/reduce_keys.h"
#include "anim/xfile/split.h"
#include "anim/xfile/writer.h"
#include "test_util.h"

#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace xanim::anim::xfile {
namespace {

namespace fs = std::filesystem;
using test::corpus_dir;
using test::fixture;
using test::read_bytes;

const fs::path kBundledDir = XANIM_BUNDLED_DIR;

// The corpus files that must fail to load (MANIFEST.md, "Bad input"); every other one is good.
const std::set<std::string> kBadCorpusFiles = {"assimp/invalid_empty.x", "assimp/OV_GetNextToken",
                                               "assimp/malformed_skinweights_oob.x"};

// Named frames in storage order.
std::vector<std::string> xanim_frames(const Model& m) {
  std::vector<std::string> names;
  for (std::size_t f = 0; f < m.hierarchy.size(); ++f) {
    if (!m.hierarchy.name(f).empty()) names.emplace_back(m.hierarchy.name(f));
  }
  return names;
}

void assimp_nodes(const aiNode* node, std::vector<std::string>& names) {
  names.emplace_back(node->mName.C_Str());
  for (unsigned c = 0; c < node->mNumChildren; ++c) assimp_nodes(node->mChildren[c], names);
}

// Reads `text` (a file we wrote, named `label`) with Assimp and with xanim and compares them.
void expect_assimp_reads_as_xanim(const std::string& label, const std::string& text) {
  SCOPED_TRACE(label);
  auto model = load_memory(text, label);
  ASSERT_TRUE(model) << model.error().message;
  const Model& m = *model;

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(text.data(), text.size(), 0, "x");
  ASSERT_NE(scene, nullptr) << "Assimp: " << importer.GetErrorString();
  ASSERT_NE(scene->mRootNode, nullptr);

  // Frames.
  std::vector<std::string> nodes;
  assimp_nodes(scene->mRootNode, nodes);
  std::erase_if(nodes, [](const std::string& n) { return n.empty() || n.starts_with("$dummy"); });
  EXPECT_EQ(nodes, xanim_frames(m));

  // Meshes.
  std::size_t meshes = 0, faces = 0, corners = 0;
  for (const Mesh& mesh : m.meshes) {
    std::set<std::uint32_t> slots(mesh.face_materials.begin(), mesh.face_materials.end());
    const std::size_t face_count = mesh.faces.offsets.empty() ? 0 : mesh.faces.offsets.size() - 1;
    if (face_count > 0) meshes += std::max<std::size_t>(1, slots.size());
    faces += face_count;
    corners += mesh.faces.indices.size();
  }
  std::size_t a_faces = 0, a_vertices = 0;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    a_faces += scene->mMeshes[i]->mNumFaces;
    a_vertices += scene->mMeshes[i]->mNumVertices;
  }
  EXPECT_EQ(scene->mNumMeshes, meshes) << "aiMeshes vs used material slots";
  EXPECT_EQ(a_faces, faces);
  EXPECT_EQ(a_vertices, corners) << "Assimp vertices vs xanim face corners";

  // Animations.
  std::vector<const KeyframedAnimationSet*> sets;
  std::set<double> tps;
  for (const auto& set : m.animation_sets) {
    tps.insert(set->ticks_per_second());
    if (set->animation_count() > 0) sets.push_back(set.get());
  }
  ASSERT_EQ(scene->mNumAnimations, sets.size());
  for (std::size_t s = 0; s < sets.size(); ++s) {
    const KeyframedAnimationSet& set = *sets[s];
    const aiAnimation& anim = *scene->mAnimations[s];
    SCOPED_TRACE("set " + std::string(set.name()));
    EXPECT_EQ(std::string(anim.mName.C_Str()), set.name());
    if (tps.size() == 1) {
      EXPECT_EQ(anim.mTicksPerSecond, set.ticks_per_second());
    }
    ASSERT_EQ(anim.mNumChannels, set.animation_count());
    for (std::size_t a = 0; a < set.animation_count(); ++a) {
      const aiNodeAnim& channel = *anim.mChannels[a];
      std::string_view name;
      ASSERT_EQ(set.animation_name(a, &name), D3dxStatus::ok);
      EXPECT_EQ(std::string(channel.mNodeName.C_Str()), name);
      auto times = [](const auto* keys, unsigned n) {
        std::vector<double> t;
        for (unsigned k = 0; k < n; ++k) t.push_back(keys[k].mTime);
        return t;
      };
      // Assimp gives a channel the file leaves empty one key at time 0, the value of the node
      // it names; when no node has that name, none.
      const bool names_a_frame = m.hierarchy.find(name) != kNoFrame;
      auto ours = [names_a_frame](auto keys) {
        std::vector<double> t;
        for (const auto& k : keys) t.push_back(k.time_ticks);
        if (t.empty() && names_a_frame) t.push_back(0.0);
        return t;
      };
      EXPECT_EQ(times(channel.mPositionKeys, channel.mNumPositionKeys),
                ours(set.translation_keys(a)))
          << name;
      EXPECT_EQ(times(channel.mRotationKeys, channel.mNumRotationKeys), ours(set.rotation_keys(a)))
          << name;
      EXPECT_EQ(times(channel.mScalingKeys, channel.mNumScalingKeys), ours(set.scale_keys(a)))
          << name;
    }
  }
}

// Assimp 5.2 refuses an .X file without a Frame or Mesh ("No root node"), so it cannot read an
// animation file (clips/wave.x, clips/reach.x) on its own, as it cannot read any exporter's clip
// file; what it reads is their merge (MergedModelAndAnimationFiles).
void expect_assimp_refuses_animation_file(const fs::path& path) {
  SCOPED_TRACE(path.string());
  const std::string text = read_bytes(path);
  Assimp::Importer importer;
  EXPECT_EQ(importer.ReadFileFromMemory(text.data(), text.size(), 0, "x"), nullptr);
  EXPECT_NE(std::string(importer.GetErrorString()).find("No root node"), std::string::npos)
      << importer.GetErrorString();
}

TEST(AssimpReadback, BundledSceneModels) {
  std::size_t files = 0, animation_files = 0;
  for (const auto& dir : fs::directory_iterator(kBundledDir)) {
    if (!dir.is_directory()) continue;
    for (const auto& entry : fs::directory_iterator(dir.path())) {
      if (entry.path().extension() != ".x") continue;
      auto model = load_file(entry.path());
      ASSERT_TRUE(model) << model.error().message;
      if (model->hierarchy.size() == 0) {
        expect_assimp_refuses_animation_file(entry.path());
        ++animation_files;
        continue;
      }
      expect_assimp_reads_as_xanim(entry.path().string(), read_bytes(entry.path()));
      ++files;
    }
  }
  EXPECT_GE(files, 8u);            // seven generated scenes and default/boxes.x
  EXPECT_EQ(animation_files, 2u);  // clips/wave.x and clips/reach.x
}

// What `xanim merge` saves: the clips scene's rigged arm with wave.x and reach.x (issue 13).
// Assimp keeps one ticks per second per file (the last AnimTicksPerSecond: 30, Reach's), which
// expect_assimp_reads_as_xanim does not compare for files of several rates.
TEST(AssimpReadback, MergedModelAndAnimationFiles) {
  const fs::path dir = kBundledDir / "clips";
  const AnimationFile clips[] = {{dir / "wave.x", {}, {}}, {dir / "reach.x", 30.0, {}}};
  test_support::TempDir out;
  Model merged;
  auto bytes = merge_and_save({dir / "clips.x", {}, {}}, clips, out / "merged.x", merged);
  ASSERT_TRUE(bytes) << bytes.error().message;
  const std::string text = read_bytes(out / "merged.x");
  expect_assimp_reads_as_xanim("clips merged", text);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(text.data(), text.size(), 0, "x");
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumAnimations, 3u);
  EXPECT_EQ(std::string(scene->mAnimations[1]->mName.C_Str()), "Wave");
  EXPECT_EQ(std::string(scene->mAnimations[2]->mName.C_Str()), "Reach");
  EXPECT_EQ(scene->mAnimations[2]->mTicksPerSecond, 30.0);
  // The skin survives: Assimp's bones are the arm's SkinWeights.
  ASSERT_EQ(scene->mNumMeshes, 3u);  // one aiMesh per material slot
  std::set<std::string> bones;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    for (unsigned b = 0; b < scene->mMeshes[m]->mNumBones; ++b) {
      bones.insert(scene->mMeshes[m]->mBones[b]->mName.C_Str());
    }
  }
  EXPECT_EQ(bones, (std::set<std::string>{"Elbow", "Rig", "Shoulder"}));
}

// What `xanim split` saves: the set cut into named ranges, written out (chapter Lab 10.2).
TEST(AssimpReadback, SplitOutputs) {
  auto model = load_file(kBundledDir / "spaceport" / "spaceport.x");
  ASSERT_TRUE(model) << model.error().message;
  const double period_s = model->animation_sets[0]->period_s();
  const SplitRange ranges[] = {{"First", 0.0, period_s / 3},
                               {"Rest", period_s / 3, period_s},
                               {"Still", period_s / 2, period_s / 2}};
  auto added = split_model_set(*model, 0, ranges, /*keep_source=*/true);
  ASSERT_TRUE(added) << added.error().message;
  auto text = write_text(*model);
  ASSERT_TRUE(text) << text.error().message;
  expect_assimp_reads_as_xanim("spaceport split", *text);
  if (test::have_corpus()) {
    auto tiny = load_file(corpus_dir() / "dxsdk" / "tiny.x");
    ASSERT_TRUE(tiny) << tiny.error().message;
    const double p = tiny->animation_sets[0]->period_s();
    const SplitRange halves[] = {{"A", 0.0, p / 2}, {"B", p / 2, p}};
    ASSERT_TRUE(split_model_set(*tiny, 0, halves));
    auto tiny_text = write_text(*tiny);
    ASSERT_TRUE(tiny_text) << tiny_text.error().message;
    expect_assimp_reads_as_xanim("tiny.x split", *tiny_text);
  }
}

// What `xanim compress` saves: every set keeping only the keys a world-space bound needs (issue
// 28). Assimp sees exactly the kept key times, and the skin and hierarchy it saw before.
TEST(AssimpReadback, ReducedKeyOutputs) {
  auto model = load_file(kBundledDir / "spaceport" / "spaceport.x");
  ASSERT_TRUE(model) << model.error().message;
  auto reduced = reduce_model_keys(*model, CompressTarget::lossiness(0.4));
  ASSERT_TRUE(reduced) << reduced.error().message;
  auto text = write_text(*model);
  ASSERT_TRUE(text) << text.error().message;
  expect_assimp_reads_as_xanim("spaceport reduced", *text);
  if (test::have_corpus()) {
    auto tiny = load_file(corpus_dir() / "dxsdk" / "tiny.x");
    ASSERT_TRUE(tiny) << tiny.error().message;
    auto tiny_reduced = reduce_model_keys(*tiny, CompressTarget::lossiness(0.4));
    ASSERT_TRUE(tiny_reduced) << tiny_reduced.error().message;
    ASSERT_EQ(tiny_reduced->size(), 1u);
    const KeyReduction& r = (*tiny_reduced)[0].reduction;
    EXPECT_LT(r.keys_after * 4, r.keys_before);
    EXPECT_LE(r.error.max, r.target.bound);
    auto tiny_text = write_text(*tiny);
    ASSERT_TRUE(tiny_text) << tiny_text.error().message;
    expect_assimp_reads_as_xanim("tiny.x reduced", *tiny_text);
  }
}

TEST(AssimpReadback, WriterOutputForItsFixtures) {
  for (const char* name : {"meshes.x", "animated.x"}) {
    auto model = load_file(fixture(name));
    ASSERT_TRUE(model) << model.error().message;
    auto text = write_text(*model);
    ASSERT_TRUE(text) << text.error().message;
    expect_assimp_reads_as_xanim(std::string("written ") + name, *text);
  }
}

TEST(AssimpReadback, RoundTripsOfEveryGoodCorpusFile) {
  XANIM_REQUIRE_CORPUS();
  std::size_t files = 0;
  for (const char* folder : {"assimp", "dxsdk"}) {
    for (const auto& entry : fs::directory_iterator(corpus_dir() / folder)) {
      const std::string rel = std::string(folder) + "/" + entry.path().filename().string();
      if (kBadCorpusFiles.count(rel) != 0) continue;
      auto model = load_file(entry.path());
      ASSERT_TRUE(model) << rel << ": " << model.error().message;
      auto text = write_text(*model);
      ASSERT_TRUE(text) << rel << ": " << text.error().message;
      expect_assimp_reads_as_xanim("round trip of " + rel, *text);
      ++files;
    }
  }
  EXPECT_EQ(files, 33u);  // 36 in MANIFEST.md, less the 3 bad ones
}

// Issue 29 wrong result 3: `xanim merge` (merge_and_save) and `xanim split` (split_model_set +
// save_text_file) write a file elsewhere than the model's folder. The model's material names
// "maps\\wood.png" (beside the model, in maps/) and carries a BumpMapFilename, a template the
// writer does not interpret, declared in the file; its Mesh and Frame carry objects of another
// declared template, and its Frame one of an undeclared template (whose layout nobody knows).
// The written file must find the same texture from its own folder (Assimp's path, relative to
// the output), carry the declared objects verbatim with their declarations (our loader reads them
// back), and name the undeclared one in a warning.
constexpr const char* kModelWithExtras = R"(xof 0303txt 0032
template BumpMapFilename {
 <95a48e28-7ef4-4419-a16a-ba9dbdf0d2bd>
 STRING filename;
}
template Note {
 <95a48e28-7ef4-4419-a16a-ba9dbdf0d2be>
 DWORD n;
 array FLOAT values[n];
 Vector where;
 [...]
}
Material Wood {
 1.0;1.0;1.0;1.0;; 8.0; 0.5;0.5;0.5;; 0.0;0.0;0.0;;
 TextureFilename { "maps\\wood.png"; }
 BumpMapFilename { "maps\\wood_bump.png"; }
}
Frame Root {
 Note frame_note { 2; 0.25, 1.5; 1.0;2.0;3.0;; { Wood } }
 Mystery { 1; 2; 3; }
 Frame Arm {
  FrameTransformMatrix { 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,2,0,1;; }
  Mesh Box {
   3; 0;0;0;, 1;0;0;, 0;1;0;;
   1; 3;0,1,2;;
   MeshTextureCoords { 3; 0;0;, 1;0;, 0;1;; }
   MeshMaterialList { 1; 1; 0;; { Wood } }
   Note { 0; ; 0.0;0.0;1.0;; }
  }
 }
}
)";

constexpr const char* kExtrasClip = R"(xof 0303txt 0032
AnimTicksPerSecond { 30; }
AnimationSet Walk { Animation { { Arm } AnimationKey { 2; 2; 0;3; 0,2,0;;, 30;3; 3,2,0;;; } } }
)";

// What the written file `out` must hold (see above); `src` is the model's folder.
void expect_extras_carried_and_textures_rebased(const fs::path& out, const fs::path& src,
                                                const std::vector<Warning>& warnings) {
  SCOPED_TRACE(out.string());
  const std::string text = read_bytes(out);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(text.data(), text.size(), 0, "x");
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  bool textured = false;
  for (unsigned m = 0; m < scene->mNumMaterials; ++m) {
    aiString path;
    if (scene->mMaterials[m]->GetTexture(aiTextureType_DIFFUSE, 0, &path) != AI_SUCCESS) continue;
    textured = true;
    const fs::path found = out.parent_path() / path.C_Str();
    EXPECT_TRUE(fs::is_regular_file(found)) << path.C_Str() << " from " << out.parent_path();
    EXPECT_TRUE(fs::equivalent(found, src / "maps" / "wood.png")) << found;
  }
  EXPECT_TRUE(textured) << "Assimp sees no diffuse texture";

  auto back = load_memory(text, out.string());
  ASSERT_TRUE(back) << back.error().message;
  for (const Warning& w : back->warnings) {
    EXPECT_NE(w.kind, WarningKind::syntax) << w.message;
    EXPECT_EQ(w.message.find("undeclared"), std::string::npos) << w.message;
  }
  EXPECT_NE(text.find("template BumpMapFilename"), std::string::npos);
  EXPECT_NE(text.find("template Note"), std::string::npos);
  const std::size_t material = text.find("Material Wood");
  const std::size_t bump = text.find("BumpMapFilename {", material);
  ASSERT_NE(bump, std::string::npos) << text;
  // The bump map is a texture path too: rebased like the diffuse one.
  EXPECT_NE(
      text.find(fs::relative(src / "maps" / "wood_bump.png", out.parent_path()).generic_string(),
                bump),
      std::string::npos)
      << text.substr(bump, 200);
  EXPECT_NE(text.find("Note frame_note"), std::string::npos);
  EXPECT_NE(text.find("0.25,1.5;"), std::string::npos);
  EXPECT_NE(text.find("{ Wood }", text.find("Note frame_note")), std::string::npos);
  // The Mesh's Note, inside the mesh.
  const std::size_t mesh = text.find("Mesh Box");
  ASSERT_NE(mesh, std::string::npos);
  EXPECT_NE(text.find("Note {", mesh), std::string::npos);
  EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(), [](const Warning& w) {
    return w.message.find("Mystery") != std::string::npos &&
           w.message.find("not written") != std::string::npos;
  })) << "the undeclared Mystery object is named in a warning of what the file lacks";
}

TEST(AssimpReadback, MergeCarriesUnknownObjectsAndRebasesTextures) {
  test_support::TempDir dir;
  fs::create_directories(dir.path() / "src" / "maps");
  fs::create_directories(dir.path() / "out" / "deeper");
  dir.write("src/maps/wood.png", "not really a png");
  dir.write("src/maps/wood_bump.png", "not really a png");
  const fs::path model = dir.write("src/model.x", kModelWithExtras);
  const fs::path clip = dir.write("src/walk.x", kExtrasClip);
  const AnimationFile clips[] = {{clip, {}, {}}};
  const fs::path out = dir.path() / "out" / "deeper" / "merged.x";
  Model merged;
  auto bytes = merge_and_save({model, {}, {}}, clips, out, merged);
  ASSERT_TRUE(bytes) << bytes.error().message;
  expect_extras_carried_and_textures_rebased(out, dir.path() / "src", merged.warnings);
}

TEST(AssimpReadback, SplitCarriesUnknownObjectsAndRebasesTextures) {
  test_support::TempDir dir;
  fs::create_directories(dir.path() / "src" / "maps");
  fs::create_directories(dir.path() / "out");
  dir.write("src/maps/wood.png", "not really a png");
  dir.write("src/maps/wood_bump.png", "not really a png");
  const fs::path model = dir.write(
      "src/model.x", std::string(kModelWithExtras) +
                         "AnimTicksPerSecond { 30; }\nAnimationSet Walk { Animation { { Arm } "
                         "AnimationKey { 2; 2; 0;3; 0,2,0;;, 30;3; 3,2,0;;; } } }\n");
  auto loaded = load_file(model);
  ASSERT_TRUE(loaded) << loaded.error().message;
  const SplitRange halves[] = {{"A", 0.0, 0.5}, {"B", 0.5, 1.0}};
  const fs::path out = dir.path() / "out" / "split.x";
  auto bytes = split_and_save(*loaded, 0, halves, out);
  ASSERT_TRUE(bytes) << bytes.error().message;
  // split_and_save appends the writer's warnings to the model's.
  expect_extras_carried_and_textures_rebased(out, dir.path() / "src", loaded->warnings);
}

}  // namespace
}  // namespace xanim::anim::xfile
