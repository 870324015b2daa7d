// SPDX-License-Identifier: MIT
// What the loader checks beyond the format (anim/xfile/file_checks.h): where textures are looked
// for and in which order, one warning per missing texture, and the normal test the renderer
// shares.
#include "anim/xfile/file_checks.h"

#include "anim/xfile/loader.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace xanim::anim::xfile {
namespace {

namespace fs = std::filesystem;
using test_support::TempDir;

// One quad whose material shows `texture`; `materials` materials in all, each showing it.
std::string textured(const std::string& texture, int materials = 1) {
  std::string text =
      "xof 0303txt 0032\nFrame Wall { Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;;\n"
      " MeshMaterialList { " +
      std::to_string(materials) + "; 1; 0;;\n";
  for (int i = 0; i < materials; ++i) {
    text += "  Material M" + std::to_string(i) +
            " { 1;1;1;1;; 0; 0;0;0;; 0;0;0;; TextureFilename { \"" + texture + "\"; } }\n";
  }
  return text + " } } }\n";
}

void touch(const fs::path& path) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << "texels";
}

std::size_t texture_warnings(const Model& m) {
  std::size_t n = 0;
  for (const Warning& w : m.warnings) n += w.kind == WarningKind::texture;
  return n;
}

TEST(FileChecksTextures, CandidatesInOrder) {
  const fs::path model = "/m", a = "/a", b = "/b";
  const std::vector<fs::path> extra = {a, b};
  // A relative path: as written, then the bare name, in each folder in turn.
  EXPECT_EQ(texture_candidates("maps\\t.png", model, extra),
            (std::vector<fs::path>{"/m/maps/t.png", "/m/t.png", "/a/maps/t.png", "/a/t.png",
                                   "/b/maps/t.png", "/b/t.png"}));
  EXPECT_EQ(texture_candidates("t.png", model, {}), (std::vector<fs::path>{"/m/t.png"}));
  // An absolute one first as it is; a Windows one ("C:\…") is no path here: only its name.
  EXPECT_EQ(texture_candidates("/abs/t.png", model, {}),
            (std::vector<fs::path>{"/abs/t.png", "/m/t.png"}));
  EXPECT_EQ(texture_candidates("C:\\art\\t.png", model, extra),
            (std::vector<fs::path>{"/m/t.png", "/a/t.png", "/b/t.png"}));
  EXPECT_TRUE(is_absolute_texture_name("C:\\art\\t.png"));
  EXPECT_TRUE(is_absolute_texture_name("\\\\server\\t.png"));
  EXPECT_TRUE(is_absolute_texture_name("/t.png"));
  EXPECT_FALSE(is_absolute_texture_name("maps/t.png"));
  EXPECT_FALSE(is_absolute_texture_name("c.png"));
}

// The search order: the model's folder beats the extra folders, and the first extra folder
// beats the second; in each folder the path as written beats the bare file name.
TEST(FileChecksTextures, SearchOrderIsModelFolderThenExtraFoldersInOrder) {
  TempDir model_dir, first, second;
  auto found = [&] {
    LoadOptions options;
    options.texture_dir = model_dir.path();
    options.texture_paths = {first.path(), second.path()};
    auto m = load_memory(textured("maps/t.png"), "wall.x", options);
    EXPECT_TRUE(m) << m.error().message;
    EXPECT_TRUE(m->textures.done);
    return found_texture(*m, "maps/t.png");
  };
  EXPECT_EQ(found(), fs::path());
  touch(second.path() / "t.png");
  EXPECT_EQ(found(), second.path() / "t.png");
  touch(second.path() / "maps" / "t.png");
  EXPECT_EQ(found(), second.path() / "maps" / "t.png");
  touch(first.path() / "t.png");
  EXPECT_EQ(found(), first.path() / "t.png");
  touch(model_dir.path() / "t.png");
  EXPECT_EQ(found(), model_dir.path() / "t.png");
}

// load_file looks beside the file; load_memory only in a folder it is given; a clip's textures
// are never looked up (its materials are not used).
TEST(FileChecksTextures, WhereTheLoaderLooks) {
  TempDir dir;
  touch(dir.path() / "t.png");
  const fs::path model = dir.write("wall.x", textured("t.png"));
  auto from_file = load_file(model);
  ASSERT_TRUE(from_file);
  EXPECT_EQ(found_texture(*from_file, "t.png"), dir.path() / "t.png");
  EXPECT_EQ(texture_warnings(*from_file), 0u);
  auto from_memory = load_memory(textured("t.png"), "wall.x");
  ASSERT_TRUE(from_memory);
  EXPECT_FALSE(from_memory->textures.done);
  EXPECT_EQ(texture_warnings(*from_memory), 0u);
  LoadOptions clip;
  clip.animation_target = &*from_file;
  auto as_clip = load_file(dir.write("gone.x", textured("gone.png")), clip);
  ASSERT_TRUE(as_clip);
  EXPECT_FALSE(as_clip->textures.done);
  EXPECT_EQ(texture_warnings(*as_clip), 0u);
}

// One warning per missing texture, naming every place looked in and the materials that show it
// (a few, then how many more).
TEST(FileChecksTextures, OneWarningPerMissingTexture) {
  TempDir dir;
  LoadOptions options;
  options.texture_dir = dir.path();
  auto m = load_memory(textured("maps\\gone.png", 6), "wall.x", options);
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(texture_warnings(*m), 1u);
  const Warning& w = m->warnings.back();
  EXPECT_EQ(w.kind, WarningKind::texture);
  EXPECT_TRUE(is_important(w.kind));
  for (const std::string& part :
       {std::string("wall.x: texture 'maps\\gone.png' not found"),
        (dir.path() / "maps" / "gone.png").string(), (dir.path() / "gone.png").string(),
        std::string("material 'M0' (#0)"), std::string("material 'M3' (#3) and 2 more render"),
        std::string("--texture-path")}) {
    EXPECT_NE(w.message.find(part), std::string::npos) << part << "\n" << w.message;
  }
  EXPECT_EQ(m->textures.found.size(), 1u);
  EXPECT_EQ(found_texture(*m, "maps\\gone.png"), fs::path());
}

// The shown texture is the first TextureFilename, else the first effect texture parameter; every
// name of a material is looked up (the writer rewrites them all).
TEST(FileChecksTextures, ShownTextureAndEveryName) {
  Material m;
  EXPECT_EQ(material_texture(m), "");
  m.effect = EffectInstance{"fx.fx",
                            {{EffectParam::Kind::string, "Texture0@Name", {}, 0, "e.png"},
                             {EffectParam::Kind::string, "Other", {}, 0, "x"}}};
  EXPECT_EQ(material_texture(m), "e.png");
  m.texture_filenames = {"a.png", "b.png"};
  EXPECT_EQ(material_texture(m), "a.png");
  EXPECT_EQ(material_texture_names(m), (std::vector<std::string>{"a.png", "b.png", "e.png"}));
}

// As a float renderer reads it: not finite, or of length 0 once converted to float (1e-30
// squares to 0 in float, 1e-20 does not).
TEST(FileChecksNormals, UnusableNormals) {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(is_unusable_normal({0, 0, 0}));
  EXPECT_TRUE(is_unusable_normal({inf, 0, 0}));
  EXPECT_TRUE(is_unusable_normal({0, nan, 1}));
  EXPECT_TRUE(is_unusable_normal({1e-30f, 0, 0}));
  EXPECT_FALSE(is_unusable_normal({1e-20f, 0, 0}));
  EXPECT_FALSE(is_unusable_normal({0, 0, -1}));
}

// The loader's normals warning: once per mesh, counting the distinct normals the faces use.
TEST(FileChecksNormals, LoaderCountsTheNormalsInUse) {
  auto m = test::load_text(R"(Frame F { Mesh Quad {
  4; 0;0;0;, 1;0;0;, 1;1;0;, 0;1;0;;
  2; 3;0,1,2;, 3;0,2,3;;
  MeshNormals { 3; 0;0;0;, 0;0;-1;, 0;0;0;; 2; 3;0,1,0;, 3;0,0,1;; }
} })");
  ASSERT_TRUE(m) << m.error().message;
  std::size_t found = 0;
  for (const Warning& w : m->warnings) {
    if (w.kind != WarningKind::normals) continue;
    ++found;
    // Normals 0 and 1 are used (normal 2 is not): one of the two has no direction.
    EXPECT_NE(w.message.find("Quad': 1 of the 2 normals its faces use"), std::string::npos)
        << w.message;
  }
  EXPECT_EQ(found, 1u);
}

}  // namespace
}  // namespace xanim::anim::xfile
