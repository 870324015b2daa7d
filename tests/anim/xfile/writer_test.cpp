// SPDX-License-Identifier: MIT
// The writer: text .X (xfile-format.md §3) that our loader, D3DX's reader and Assimp all read
// back as written.
#include "anim/xfile/writer.h"

#include "anim/xfile/file_checks.h"
#include "anim/xfile/loader.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace xanim::anim::xfile {
namespace {

using test::corpus_dir;
using test::expect_same_mesh_data;
using test::fixture;

std::string write_error(const Model& m) {
  auto t = write_text(m);
  return t ? std::string("(written)") : t.error().message;
}

// Load → save → load gives identical hierarchy, meshes and keys.
void expect_round_trip(const Model& a) {
  auto text = write_text(a);
  ASSERT_TRUE(text) << text.error().message;
  auto b = load_memory(*text, "saved.x");
  ASSERT_TRUE(b) << b.error().message << "\n" << text->substr(0, 2000);
  ASSERT_EQ(a.hierarchy.size(), b->hierarchy.size());
  for (std::size_t f = 0; f < a.hierarchy.size(); ++f) {
    EXPECT_EQ(a.hierarchy.name(f), b->hierarchy.name(f));
    EXPECT_EQ(a.hierarchy.parent(f), b->hierarchy.parent(f));
    EXPECT_EQ(a.hierarchy.parent_from_local(f), b->hierarchy.parent_from_local(f)) << f;
    EXPECT_EQ(
        std::vector<MeshHandle>(a.hierarchy.meshes(f).begin(), a.hierarchy.meshes(f).end()),
        std::vector<MeshHandle>(b->hierarchy.meshes(f).begin(), b->hierarchy.meshes(f).end()));
  }
  EXPECT_EQ(a.top_level_frame, b->top_level_frame);
  ASSERT_EQ(a.meshes.size(), b->meshes.size());
  for (std::size_t i = 0; i < a.meshes.size(); ++i) {
    const Mesh& x = a.meshes[i];
    const Mesh& y = b->meshes[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.frame, y.frame);
    EXPECT_EQ(x.outside_frames, y.outside_frames);
    expect_same_mesh_data(x, y);
    EXPECT_EQ(x.duplication_indices, y.duplication_indices);
    ASSERT_EQ(x.materials.size(), y.materials.size());
    for (std::size_t k = 0; k < x.materials.size(); ++k) {
      EXPECT_EQ(a.materials[x.materials[k]], b->materials[y.materials[k]]);
    }
  }
  // What the loader carried (writer.h): the same objects where they were, the same templates.
  EXPECT_EQ(a.top_level_carried, b->top_level_carried);
  EXPECT_EQ(a.frame_carried, b->frame_carried);
  for (std::size_t i = 0; i < a.meshes.size(); ++i) {
    EXPECT_EQ(a.meshes[i].carried, b->meshes[i].carried);
  }
  std::set<std::string> ta, tb;
  for (const CarriedTemplate& t : a.carried_templates) ta.insert(t.name);
  for (const CarriedTemplate& t : b->carried_templates) tb.insert(t.name);
  EXPECT_EQ(ta, tb);
  ASSERT_EQ(a.animation_sets.size(), b->animation_sets.size());
  for (std::size_t s = 0; s < a.animation_sets.size(); ++s) {
    if (s < a.animation_set_sources.size() && s < b->animation_set_sources.size()) {
      const auto& oa = a.animation_set_sources[s].options;
      const auto& ob = b->animation_set_sources[s].options;
      ASSERT_EQ(oa.size(), ob.size());
      for (std::size_t k = 0; k < oa.size(); ++k) {
        EXPECT_EQ(oa[k].animation, ob[k].animation);
        EXPECT_EQ(oa[k].open_closed, ob[k].open_closed);
        EXPECT_EQ(oa[k].position_quality, ob[k].position_quality);
      }
    }
    const KeyframedAnimationSet& p = *a.animation_sets[s];
    const KeyframedAnimationSet& q = *b->animation_sets[s];
    EXPECT_EQ(p.name(), q.name());
    EXPECT_EQ(p.ticks_per_second(), q.ticks_per_second());
    EXPECT_EQ(p.period_ticks(), q.period_ticks());
    ASSERT_EQ(p.animation_count(), q.animation_count());
    for (std::size_t i = 0; i < p.animation_count(); ++i) {
      std::string_view n1, n2;
      p.animation_name(i, &n1);
      q.animation_name(i, &n2);
      EXPECT_EQ(n1, n2);
      auto same = [](auto l, auto r) {
        ASSERT_EQ(l.size(), r.size());
        for (std::size_t k = 0; k < l.size(); ++k) {
          EXPECT_EQ(l[k].time_ticks, r[k].time_ticks);
          EXPECT_EQ(l[k].value, r[k].value);
        }
      };
      same(p.scale_keys(i), q.scale_keys(i));
      same(p.rotation_keys(i), q.rotation_keys(i));
      same(p.translation_keys(i), q.translation_keys(i));
    }
  }
}

TEST(WriterTest, UnwritableNamesAreErrors) {
  auto m = test::load_text("Frame F {}");
  ASSERT_TRUE(m);
  FrameHierarchyBuilder b;
  b.add_frame(kNoFrame, "has space", Mat4(1.0));
  m->hierarchy = std::move(*b.build());
  EXPECT_NE(write_error(*m).find("frame name 'has space' cannot be written"), std::string::npos);
  FrameHierarchyBuilder b2;
  b2.add_frame(kNoFrame, "brace{", Mat4(1.0));
  m->hierarchy = std::move(*b2.build());
  EXPECT_NE(write_error(*m).find("cannot be written"), std::string::npos);
}

TEST(WriterTest, QuoteInAStringIsAnError) {
  auto m = load_file(fixture("meshes.x"));
  ASSERT_TRUE(m) << m.error().message;
  m->materials[0].texture_filenames[0] = "a\"b.png";
  EXPECT_NE(write_error(*m).find("contains '\"'"), std::string::npos);
}

TEST(WriterTest, FractionalKeyTimesAndTicksAreErrors) {
  auto set = KeyframedAnimationSet::create("S", 30, Playback::loop, 1);
  ASSERT_TRUE(set);
  VectorKey k{2.5, Vec3(1, 2, 3)};
  ASSERT_EQ((*set)->register_animation_srt_keys("F", {}, {}, std::span<const VectorKey>(&k, 1)),
            D3dxStatus::ok);
  Model m;
  m.animation_sets.push_back(*set);
  EXPECT_NE(write_error(m).find("key time 2.5 is not a whole number"), std::string::npos)
      << write_error(m);
  auto odd = KeyframedAnimationSet::create("S", 29.97, Playback::loop, 1);
  Model m2;
  m2.animation_sets.push_back(*odd);
  EXPECT_NE(write_error(m2).find("ticks per second 29.97"), std::string::npos);
}

TEST(WriterTest, MeshesFixtureRoundTrips) {
  auto m = load_file(fixture("meshes.x"));
  ASSERT_TRUE(m) << m.error().message;
  expect_round_trip(*m);
  auto text = write_text(*m);
  ASSERT_TRUE(text);
  EXPECT_TRUE(text->starts_with("xof 0303txt 0032\n"));
  EXPECT_NE(text->find("\"tex\\\\shared.png\""), std::string::npos);  // backslash doubled
  EXPECT_NE(text->find("{ Shared }"), std::string::npos);
}

TEST(WriterTest, AnimatedFixtureRoundTripsAtSixtyFourBits) {
  // Decomposed matrix keys are not all floats: the writer switches to 64-bit text.
  auto m = load_file(fixture("animated.x"));
  ASSERT_TRUE(m) << m.error().message;
  auto text32 = write_text(*m);
  ASSERT_TRUE(text32);
  EXPECT_TRUE(text32->starts_with("xof 0303txt 0032\n"));  // every value is still a float
  expect_round_trip(*m);
  VectorKey k;
  ASSERT_EQ(m->animation_sets[0]->get_translation_key(0, 1, &k), D3dxStatus::ok);
  k.value.x = 0.1;  // not a float
  ASSERT_EQ(m->animation_sets[0]->set_translation_key(0, 1, k), D3dxStatus::ok);
  auto text = write_text(*m);
  ASSERT_TRUE(text);
  EXPECT_TRUE(text->starts_with("xof 0303txt 0064\n"));
  expect_round_trip(*m);
}

// Issue 8: other readers must read what we write. D3DX's text reader takes a float only as
// [-]digits[.digits] (Wine's d3dxof: no exponent, no '+'), and Assimp reads "1,0" as the
// decimal-comma 1.0, so every float has a decimal point and none an exponent, and the values
// still read back exactly (from the smallest subnormal double to 1e300). assimp_readback_test.cpp
// reads every file we write with Assimp itself.
TEST(WriterTest, FloatsHaveADecimalPointAndNoExponentAndReadBackExactly) {
  auto m = load_file(fixture("animated.x"));
  ASSERT_TRUE(m) << m.error().message;
  VectorKey k;
  ASSERT_EQ(m->animation_sets[0]->get_translation_key(0, 1, &k), D3dxStatus::ok);
  const Vec3 values[] = {Vec3(1.0, 0.0, -0.0), Vec3(1e-7, 1e20, -3.5),
                         Vec3(5e-324, 1e300, 123456789.125)};
  for (const Vec3& v : values) {
    k.value = v;
    ASSERT_EQ(m->animation_sets[0]->set_translation_key(0, 1, k), D3dxStatus::ok);
    auto text = write_text(*m);
    ASSERT_TRUE(text);
    const std::size_t set = text->find("\nAnimationSet");
    ASSERT_NE(set, std::string::npos);
    // After the templates (whose GUIDs hold letters), no number token has an exponent, and
    // a float key's value is never a bare integer.
    for (std::size_t i = set; i + 1 < text->size(); ++i) {
      const char c = (*text)[i], next = (*text)[i + 1];
      ASSERT_FALSE(std::isdigit(static_cast<unsigned char>(c)) && (next == 'e' || next == 'E'))
          << text->substr(i - 20, 40);
    }
    EXPECT_EQ(text->find(";1,0,"), std::string::npos);
    EXPECT_EQ(text->find("-0.0"), std::string::npos);  // -0 is written as 0.0
    expect_round_trip(*m);
  }
  auto text = write_text(*m);
  ASSERT_TRUE(text);
  EXPECT_NE(text->find("3;0.0000000000000000000000000000000000"), std::string::npos);
  EXPECT_NE(text->find(",123456789.125;"), std::string::npos);
  // 1e300 is written as the double's exact integer (301 digits), with its point.
  const std::size_t big = text->find(",1000000000000000052504760255204420248704468581108");
  ASSERT_NE(big, std::string::npos);
  EXPECT_EQ(text->substr(big + 1 + 301, 3), ".0,");
}

TEST(WriterTest, SaveToFile) {
  auto m = load_file(fixture("meshes.x"));
  ASSERT_TRUE(m);
  auto path = std::filesystem::temp_directory_path() / "xanim_writer_test_save.x";
  auto n = save_text_file(*m, path);
  ASSERT_TRUE(n) << n.error().message;
  EXPECT_EQ(*n, std::filesystem::file_size(path));
  auto back = load_file(path);
  EXPECT_TRUE(back) << back.error().message;
  std::filesystem::remove(path);
  auto bad = save_text_file(*m, "/nonexistent/dir/out.x");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("cannot open for writing"), std::string::npos);
}

TEST(WriterTest, CorpusFilesRoundTrip) {
  XANIM_REQUIRE_CORPUS();
  for (const char* file :
       {"assimp/BCN_Epileptic.X", "assimp/Testwuson.X", "assimp/anim_test.x",
        "assimp/test_cube_binary.x", "assimp/kwxport_test_cubewithvcolors.x", "assimp/test.x",
        "dxsdk/tiny.x", "dxsdk/ball.x", "dxsdk/Dwarf.x", "dxsdk/tiger.x", "dxsdk/alley_skybox.x",
        "dxsdk/rock.x", "dxsdk/quadlow.x", "dxsdk/cube_on_plane.x",
        "assimp/fromtruespace_bin32.x"}) {
    SCOPED_TRACE(file);
    auto m = load_file(corpus_dir() / file);
    ASSERT_TRUE(m) << m.error().message;
    expect_round_trip(*m);
  }
}

// --- Issue 29: what the writer carries over, rewrites and says it lacks ---------------------

// A binary file declaring its own template and using it inside a Frame: the object is carried
// as text (spelled from its template and values: binary files are carried too), with its
// declaration, and reads back the same.
TEST(WriterCarried, ObjectsOfAFilesOwnTemplateAreCarriedFromABinaryFile) {
  test::BinaryWriter w;
  // template Note { <95A48E28-7EF4-4419-A16A-BA9DBDF0D2BE> DWORD n; array FLOAT values[n]; }
  w.token(31).name("Note").open().guid(0x95A48E28, 0x7EF4, 0x4419, 0xA16ABA9DBDF0D2BEull);
  w.token(41).name("n").token(20);
  w.token(52).token(42).name("values").token(14).name("n").token(15).token(20);
  w.close();
  // Frame F { Note nt { 2; 0.25, 1.5; } }
  w.name("Frame").name("F").open();
  w.name("Note").name("nt").open().ints({2}).floats({0.25, 1.5}).close();
  w.close();
  auto m = load_memory(w.file(), "note.x");
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->frame_carried.size(), 1u);
  ASSERT_EQ(m->frame_carried[0].size(), 1u);
  EXPECT_EQ(m->frame_carried[0][0].type, "Note");
  EXPECT_EQ(m->frame_carried[0][0].text, "Note nt {\n 2;0.25,1.5;\n}");
  ASSERT_EQ(m->carried_templates.size(), 1u);
  EXPECT_EQ(m->carried_templates[0].declaration,
            "template Note {\n <95A48E28-7EF4-4419-A16A-BA9DBDF0D2BE>\n DWORD n;\n"
            " array FLOAT values[n];\n}\n");
  auto text = write_text(*m);
  ASSERT_TRUE(text) << text.error().message;
  EXPECT_NE(text->find(m->carried_templates[0].declaration), std::string::npos) << *text;
  EXPECT_NE(text->find("Frame F {\n FrameTransformMatrix {"), std::string::npos);
  EXPECT_NE(text->find(" Note nt {\n  2;0.25,1.5;\n }\n"), std::string::npos) << *text;
  expect_round_trip(*m);
}

// Everywhere the loader leaves objects uninterpreted: the top level, Materials, Meshes, Frames;
// with standard templates the writer does not otherwise declare (MeshFaceWraps needs Boolean2d,
// which needs Boolean), and nested objects and references of an open template.
TEST(WriterCarried, CarriedEverywhereWithTheDeclarationsTheyNeed) {
  auto m = test::load_text(R"(template Tag {
 <26e6b1c3-3d4d-4a1d-a437-b33668ffa1c9>
 STRING key;
 [...]
}
Tag top { "a\\b"; Tag inner { "nested"; } }
Material Mat { 1;1;1;1;; 0; 0;0;0;; 0;0;0;; Tag { "in a material"; } }
Frame F {
 Tag { "in a frame"; { Mat } }
 Mesh M { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;;
  MeshFaceWraps { 1; 1;0;;; }
  MeshMaterialList { 1; 1; 0;; { Mat } }
 }
}
)");
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->top_level_carried.size(), 1u);
  EXPECT_EQ(m->top_level_carried[0].text,
            "Tag top {\n \"a\\\\b\";\n Tag inner {\n  \"nested\";\n }\n}");
  ASSERT_EQ(m->materials[0].carried.size(), 1u);
  ASSERT_EQ(m->meshes[0].carried.size(), 1u);
  EXPECT_EQ(m->meshes[0].carried[0].type, "MeshFaceWraps");
  std::vector<std::string> names;
  for (const CarriedTemplate& t : m->carried_templates) names.push_back(t.name);
  EXPECT_EQ(names, (std::vector<std::string>{"Tag", "Boolean", "Boolean2d", "MeshFaceWraps"}));
  auto text = write_text(*m);
  ASSERT_TRUE(text) << text.error().message;
  // Declared once each, dependencies first.
  EXPECT_LT(text->find("template Boolean {"), text->find("template Boolean2d {"));
  EXPECT_LT(text->find("template Boolean2d {"), text->find("template MeshFaceWraps {"));
  EXPECT_EQ(text->find("template Tag {"), text->rfind("template Tag {"));
  expect_round_trip(*m);
}

// A carried object keeps its values as the file spelled them: from a file of 64-bit floats, a
// FLOAT member can hold what no float holds (the fuzzer's 2e52, and 0.1 exactly). The written
// file is then 64-bit too, or it would not read back (2e52 overflows a 32-bit float) or would
// round (0.1); a carried object of float values alone keeps a 32-bit file 32-bit.
TEST(WriterCarried, ACarriedValueNoFloatHoldsMakesTheFile64Bit) {
  const std::string objects = R"(template Pair {
 <01020304-0506-0708-090a-0b0c0d0e0f10>
 DWORD n;
 array FLOAT v[n];
}
Pair P { 2; 1.5, 20000000000000000000000000000000000000000000000000000.5;; }
Pair Q { 1; 0.1;; }
Frame F { Pair R { 1; 0.25;; } }
)";
  auto wide = test::load_text("xof 0303txt 0064\n" + objects);
  ASSERT_TRUE(wide) << wide.error().message;
  ASSERT_EQ(wide->top_level_carried.size(), 2u);
  EXPECT_TRUE(wide->top_level_carried[0].float64);
  EXPECT_TRUE(wide->top_level_carried[1].float64);
  ASSERT_EQ(wide->frame_carried.size(), 1u);
  ASSERT_EQ(wide->frame_carried[0].size(), 1u);
  EXPECT_FALSE(wide->frame_carried[0][0].float64);
  auto text = write_text(*wide);
  ASSERT_TRUE(text) << text.error().message;
  EXPECT_TRUE(text->starts_with("xof 0303txt 0064\n"));
  auto back = load_memory(*text, "saved.x");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->top_level_carried, wide->top_level_carried);
  expect_round_trip(*wide);
  // The same objects with float values only, from a 32-bit file: it stays 32-bit.
  auto narrow = test::load_text(R"(template Pair {
 <01020304-0506-0708-090a-0b0c0d0e0f10>
 DWORD n;
 array FLOAT v[n];
}
Pair P { 2; 1.5, 0.25;; }
)");
  ASSERT_TRUE(narrow) << narrow.error().message;
  ASSERT_EQ(narrow->top_level_carried.size(), 1u);
  EXPECT_FALSE(narrow->top_level_carried[0].float64);
  auto text32 = write_text(*narrow);
  ASSERT_TRUE(text32) << text32.error().message;
  EXPECT_TRUE(text32->starts_with("xof 0303txt 0032\n"));
}

// The loader takes a Material, AnimationSet, Animation or AnimTicksPerSecond wherever it stands,
// so none is carried as well (a fuzzer found a set nested in a frame written twice, loading back
// as two sets): one nested in a frame is loaded and not carried; a wrapper around one is not
// carried and is named as not written.
TEST(WriterCarried, WhatTheLoaderTakesAtAnyDepthIsNeverCarriedToo) {
  auto m = test::load_text(R"(template Tag {
 <26e6b1c3-3d4d-4a1d-a437-b33668ffa1c9>
 STRING key;
 [...]
}
Frame F {
 AnimationSet Nested { Animation { { F } AnimationKey { 2; 1; 0;3; 0,0,0;;; } } }
 AnimTicksPerSecond { 30; }
 Tag wrapper { "holds a material"; Material Mat { 1;1;1;1;; 0; 0;0;0;; 0;0;0;; } }
 Tag plain { "kept"; }
}
)");
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->animation_sets.size(), 1u);
  ASSERT_EQ(m->frame_carried.size(), 1u);
  ASSERT_EQ(m->frame_carried[0].size(), 1u);
  EXPECT_EQ(m->frame_carried[0][0].name, "plain");
  std::vector<Warning> lacks;
  WriteOptions options;
  options.warnings = &lacks;
  options.out_name = "out.x";
  auto text = write_text(*m, options);
  ASSERT_TRUE(text) << text.error().message;
  EXPECT_EQ(text->find("AnimationSet Nested"), text->rfind("AnimationSet Nested")) << *text;
  ASSERT_EQ(lacks.size(), 1u);
  EXPECT_NE(lacks[0].message.find("'Tag wrapper'"), std::string::npos) << lacks[0].message;
  auto again = load_memory(*text, "saved.x");
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->animation_sets.size(), 1u);
  EXPECT_EQ(again->frame_carried[0].size(), 1u);
}

// WriteOptions::warnings: what the file lacks, each naming the place in the source.
TEST(WriterCarried, WhatTheFileLacksIsAWarning) {
  auto m = test::load_text(R"(Frame F {
 Mystery { 1; }
 { F }
 Mesh M { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;;
  DeclData { 2; 2;0;6;0;, 2;0;3;0;; 18; 0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0, 0,0,0; }
 }
}
AnimationSet S { Animation { { F } Stray { 2; } AnimationKey { 2; 1; 0;3; 0,0,0;;; } } }
)");
  ASSERT_TRUE(m) << m.error().message;
  m->animation_sets[0]->set_playback(Playback::once);
  std::vector<Warning> lacks;
  WriteOptions options;
  options.warnings = &lacks;
  options.out_name = "out.x";
  ASSERT_TRUE(write_text(*m, options));
  auto has = [&](const std::string& a, const std::string& b) {
    for (const Warning& w : lacks) {
      if (w.kind == WarningKind::not_written && w.message.starts_with("out.x: not written: ") &&
          w.message.find(a) != std::string::npos && w.message.find(b) != std::string::npos) {
        return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(has("test.x:3:2", "undeclared template 'Mystery' in 'Frame F'"));
  EXPECT_TRUE(has("test.x:4:2", "a data reference inside frame 'F'"));
  EXPECT_TRUE(has("DeclData elements tangent 0", "mesh 'Mesh M'"));
  EXPECT_TRUE(has("undeclared template 'Stray'", "Animation"));
  EXPECT_TRUE(has("set 'S'", "playback type"));
  EXPECT_EQ(lacks.size(), 5u);
  for (const Warning& w : lacks) EXPECT_TRUE(is_important(w.kind));
}

// Texture paths (TextureFilename, effect texture parameters, carried "…Filename" objects) are
// rewritten relative to the written file's folder, naming what the loader found; a name not found
// is rebased from the model's folder, an absolute one kept; a model never looked up keeps all.
TEST(WriterCarried, TexturePathsAreRewrittenForTheWrittenFilesFolder) {
  test_support::TempDir dir;
  std::filesystem::create_directories(dir.path() / "models" / "maps");
  std::filesystem::create_directories(dir.path() / "textures");
  std::filesystem::create_directories(dir.path() / "out");
  std::ofstream(dir.path() / "models" / "maps" / "wood.png") << "x";
  std::ofstream(dir.path() / "textures" / "fx.png") << "x";
  const std::filesystem::path model = dir.write("models/m.x", R"(xof 0303txt 0032
template BumpMapFilename { <95a48e28-7ef4-4419-a16a-ba9dbdf0d2bd> STRING filename; }
Material Wood { 1;1;1;1;; 0; 0;0;0;; 0;0;0;;
 TextureFilename { "maps\\wood.png"; }
 TextureFilename { "gone\\moss.png"; }
 TextureFilename { "C:\\art\\lost.png"; }
 BumpMapFilename bump { "maps\\wood.png"; }
 EffectInstance { "x.fx"; EffectParamString { "Texture0@Name"; "fx.png"; } }
}
Frame F { Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;; MeshMaterialList { 1; 1; 0;; { Wood } } } }
)");
  LoadOptions load;
  load.texture_paths = {dir.path() / "textures"};
  auto m = load_file(model, load);
  ASSERT_TRUE(m) << m.error().message;
  WriteOptions options;
  options.out_dir = dir.path() / "out";
  auto text = write_text(*m, options);
  ASSERT_TRUE(text) << text.error().message;
  EXPECT_NE(text->find("TextureFilename { \"../models/maps/wood.png\"; }"), std::string::npos)
      << *text;
  EXPECT_NE(text->find("TextureFilename { \"../models/gone/moss.png\"; }"), std::string::npos);
  EXPECT_NE(text->find("TextureFilename { \"C:\\\\art\\\\lost.png\"; }"), std::string::npos);
  EXPECT_NE(text->find("BumpMapFilename bump { \"../models/maps/wood.png\"; }"), std::string::npos);
  EXPECT_NE(text->find("EffectParamString { \"Texture0@Name\"; \"../textures/fx.png\"; }"),
            std::string::npos);
  // Read back from out/, the textures are found again.
  const std::filesystem::path written = dir.path() / "out" / "w.x";
  std::ofstream(written) << *text;
  auto back = load_file(written);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_TRUE(std::filesystem::equivalent(found_texture(*back, "../models/maps/wood.png"),
                                          dir.path() / "models" / "maps" / "wood.png"));
  EXPECT_TRUE(std::filesystem::equivalent(found_texture(*back, "../textures/fx.png"),
                                          dir.path() / "textures" / "fx.png"));
  // Without an output folder, or for a model never looked up, names stay as written.
  auto plain = write_text(*m);
  ASSERT_TRUE(plain);
  EXPECT_NE(plain->find("TextureFilename { \"maps\\\\wood.png\"; }"), std::string::npos);
}

}  // namespace
}  // namespace xanim::anim::xfile
