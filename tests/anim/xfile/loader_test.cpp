// SPDX-License-Identifier: MIT
// The loader: .X objects into frames, meshes, materials, skins and animation sets
// (xfile-format.md §7 for the templates, §8 for the animation objects, §9 for placement).
#include "anim/xfile/loader.h"

#include "test_util.h"

#include <gtest/gtest.h>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

namespace xanim::anim::xfile {
namespace {

using test::BinaryWriter;
using test::fixture;
using test::load_text;

std::string load_error(std::string text) {
  auto m = load_text(std::move(text));
  return m ? std::string("(loaded)") : to_string(m.error());
}

bool has_warning(const Model& m, WarningKind kind, std::string_view text) {
  for (const Warning& w : m.warnings) {
    if (w.kind == kind && w.message.find(text) != std::string::npos) return true;
  }
  return false;
}

void expect_near(const Mat4& a, const Mat4& b, double tol) {
  const double* pa = glm::value_ptr(a);
  const double* pb = glm::value_ptr(b);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(pa[i], pb[i], tol) << "element " << i;
}

// --- Invalid input ------------------------------------------------------------------------------

TEST(LoaderTest, MissingFileIsAnError) {
  auto m = load_file("/nonexistent/dir/none.x");
  ASSERT_FALSE(m);
  EXPECT_NE(to_string(m.error()).find("/nonexistent/dir/none.x: cannot open"), std::string::npos);
}

// xfile-format.md §7 (Mesh): face indices index the vertex list.
TEST(LoaderTest, FaceIndexOutOfRangeIsAnError) {
  std::string e = load_error("Mesh M {\n 3; 0;0;0;, 1;0;0;, 0;1;0;;\n 1;\n 3;0,1,3;;\n}");
  EXPECT_NE(e.find("test.x:5:8: mesh 'Mesh M' face 0 corner 2: index 3 is out of range"),
            std::string::npos)
      << e;
}

// xfile-format.md §7 (MeshNormals): nFaceNormals must equal nFaces.
TEST(LoaderTest, NormalFaceMismatchIsAnError) {
  std::string base = "Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;; ";
  EXPECT_NE(load_error(base + "MeshNormals { 1; 0;0;1;; 2; 3;0,0,0;, 3;0,0,0;; } }")
                .find("MeshNormals of mesh 'Mesh' has 2 faces, the mesh has 1"),
            std::string::npos);
  EXPECT_NE(load_error(base + "MeshNormals { 1; 0;0;1;; 1; 4;0,0,0,0;; } }").find("corners"),
            std::string::npos);
  EXPECT_NE(load_error(base + "MeshNormals { 1; 0;0;1;; 1; 3;0,0,1;; } }").find("out of range"),
            std::string::npos);
}

TEST(LoaderTest, BadMeshDataIsAnError) {
  std::string base = "Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;; ";
  EXPECT_NE(load_error(base + "MeshTextureCoords { 2; 0;0;, 1;1;; } }").find("has 2 coordinates"),
            std::string::npos);
  EXPECT_NE(load_error(base + "MeshVertexColors { 1; 7;1;1;1;1;;; } }").find("vertex index 7"),
            std::string::npos);
  EXPECT_NE(
      load_error(base + "SkinWeights { \"b\"; 1; 1000000; 1; 1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1;; } }")
          .find("vertex index 1000000 is out of range (3 vertices)"),
      std::string::npos);
  EXPECT_NE(
      load_error(base + "MeshMaterialList { 1; 1; 2; Material { 1;1;1;1;; 0; 0;0;0;; 0;0;0;; } } }")
          .find("uses material 2, only 1 are given"),
      std::string::npos);
}

TEST(LoaderTest, InvalidTicksOverrideIsAnError) {
  LoadOptions o;
  o.ticks_per_second = -3;
  auto m = load_text("AnimationSet {}", o);
  ASSERT_FALSE(m);
  EXPECT_NE(to_string(m.error()).find("override"), std::string::npos);
}

TEST(LoaderTest, TruncatedAndGarbageInputFailCleanly) {
  std::string good = test::read_bytes(fixture("animated.x"));
  ASSERT_FALSE(good.empty());
  // Every prefix of a valid file either loads or fails with a message naming the file.
  for (std::size_t n = 0; n < good.size(); n += 7) {
    auto m = load_memory(good.substr(0, n), "cut.x");
    if (!m) {
      EXPECT_EQ(to_string(m.error()).rfind("cut.x", 0), 0u) << to_string(m.error());
    }
  }
  // Deterministic garbage after a valid header, text and binary.
  std::uint32_t seed = 12345;
  for (int round = 0; round < 200; ++round) {
    std::string bytes = round % 2 ? "xof 0303bin 0032" : "xof 0303txt 0032";
    for (int i = 0; i < 300; ++i) {
      seed = seed * 1664525u + 1013904223u;
      bytes += static_cast<char>(seed >> 24);
    }
    auto m = load_memory(bytes, "junk.x");
    if (!m) {
      EXPECT_EQ(to_string(m.error()).rfind("junk.x", 0), 0u) << to_string(m.error());
    }
  }
}

TEST(LoaderTest, BinaryFilesWithFlippedBytesFailCleanly) {
  BinaryWriter b;
  b.name("Frame").name("F").open();
  b.name("FrameTransformMatrix").open().floats({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  b.close();
  b.name("Mesh").open().ints({3}).floats({0, 0, 0, 1, 0, 0, 0, 1, 0}).ints({1, 3, 0, 1, 2});
  b.close().close();
  std::string good = b.file();
  ASSERT_TRUE(load_memory(good, "ok.x")) << to_string(load_memory(good, "ok.x").error());
  for (std::size_t i = 16; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0xff);
    auto m = load_memory(bad, "flip.x");
    if (!m) {
      EXPECT_EQ(to_string(m.error()).rfind("flip.x", 0), 0u);
    }
  }
}

// --- Frames and meshes --------------------------------------------------------------------------

TEST(LoaderTest, MeshesFixture) {
  auto m = load_file(fixture("meshes.x"));
  ASSERT_TRUE(m) << to_string(m.error());
  const FrameHierarchy& h = m->hierarchy;
  ASSERT_EQ(h.size(), 3u);  // Body, Bone, and the synthetic root for the loose mesh
  std::size_t body = h.find("Body");
  std::size_t bone = h.find("Bone");
  ASSERT_NE(body, kNoFrame);
  ASSERT_NE(bone, kNoFrame);
  EXPECT_EQ(h.parent(bone), body);
  ASSERT_NE(m->top_level_frame, kNoFrame);
  EXPECT_EQ(h.parent(m->top_level_frame), kNoFrame);
  EXPECT_EQ(h.name(m->top_level_frame), "");
  EXPECT_EQ(h.parent_from_local(m->top_level_frame), Mat4(1.0));

  ASSERT_EQ(m->meshes.size(), 3u);
  const Mesh& poly = m->meshes[0];
  EXPECT_EQ(poly.name, "Poly");
  EXPECT_EQ(poly.frame, body);
  EXPECT_FALSE(poly.outside_frames);
  ASSERT_EQ(poly.faces.size(), 2u);
  EXPECT_EQ(poly.faces.face(0).size(), 4u);  // the quad is kept as a polygon
  EXPECT_EQ(poly.faces.face(1)[1], 4u);
  ASSERT_EQ(poly.triangles.size(), 3u);  // fan: (0,1,2) (0,2,3) and the triangle
  EXPECT_EQ(poly.triangles[1], (Triangle{0, {0, 2, 3}}));
  EXPECT_EQ(poly.triangles[2], (Triangle{1, {4, 5, 6}}));
  ASSERT_EQ(poly.normals.size(), 2u);
  EXPECT_EQ(poly.normals[poly.normal_faces.indices[poly.triangles[2].corners[0]]], Vec3(0, 0, -1));
  ASSERT_EQ(poly.texcoord_sets.size(), 1u);
  EXPECT_EQ(poly.texcoord_sets[0].values[8], 0.5);
  ASSERT_EQ(poly.vertex_colors.size(), 5u);
  EXPECT_EQ(poly.vertex_colors[0], Vec4(1, 0, 0, 1));
  EXPECT_EQ(poly.vertex_colors[1], Vec4(1, 1, 1, 1));  // unlisted: white
  EXPECT_EQ(poly.vertex_colors[4], Vec4(0, 0, 1, 0.5));
  ASSERT_EQ(poly.materials.size(), 2u);
  EXPECT_EQ(poly.face_materials, (std::vector<std::uint32_t>{1, 0}));
  const Material& shared = m->materials[poly.materials[1]];
  const Material& inl = m->materials[poly.materials[0]];
  EXPECT_EQ(shared.name, "Shared");
  EXPECT_EQ(shared.face_color, Vec4(0.5, 0.25, 1.0, 1.0));
  EXPECT_EQ(shared.power, 8.0);
  EXPECT_EQ(shared.texture_filenames, (std::vector<std::string>{"tex\\shared.png"}));
  EXPECT_EQ(inl.name, "Inline");
  ASSERT_TRUE(inl.effect);
  EXPECT_EQ(inl.effect->filename, "shade.fx");
  ASSERT_EQ(inl.effect->params.size(), 3u);
  EXPECT_TRUE(is_texture_param(inl.effect->params[0]));
  EXPECT_EQ(inl.effect->params[1].floats, (std::vector<double>{1, 1, 1, 1}));
  EXPECT_EQ(inl.effect->params[2].dword, 2u);
  EXPECT_EQ(m->materials.size(), 2u);

  const Mesh& skinned = m->meshes[1];
  ASSERT_TRUE(skinned.skin_header);
  EXPECT_EQ(skinned.skin_header->bones, 2u);
  ASSERT_EQ(skinned.skin.size(), 2u);
  EXPECT_EQ(skinned.skin[0].bone_frame, bone);
  EXPECT_EQ(skinned.skin[0].vertices, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(skinned.skin[0].weights, (std::vector<double>{0.25, 0.75}));
  EXPECT_EQ(skinned.skin[0].bone_from_mesh[3][1], -1.0);
  EXPECT_EQ(skinned.skin[1].bone_frame, kNoFrame);
  EXPECT_TRUE(skinned.skin[1].vertices.empty());
  EXPECT_TRUE(has_warning(*m, WarningKind::missing_skin_bone, "'NoSuchBone'"));

  const Mesh& loose = m->meshes[2];
  EXPECT_TRUE(loose.outside_frames);
  EXPECT_EQ(loose.frame, m->top_level_frame);
  ASSERT_EQ(h.meshes(m->top_level_frame).size(), 1u);
  EXPECT_EQ(h.meshes(m->top_level_frame)[0], 2u);
  EXPECT_EQ(m->controller, nullptr);  // no sets, no controller
}

// xfile-format.md §7 (Frame): no FrameTransformMatrix means identity; xfile-format.md §6: the
// translation is elements 12-14.
TEST(LoaderTest, FrameWithoutMatrixIsIdentityAndFileMatricesAreKept) {
  auto m = load_text(
      "Frame A { Frame B { FrameTransformMatrix { 1,0,0,0,0,1,0,0,0,0,1,0,7,8,9,1;; } } }");
  ASSERT_TRUE(m) << to_string(m.error());
  EXPECT_EQ(m->hierarchy.parent_from_local(m->hierarchy.find("A")), Mat4(1.0));
  // D3DX row 3 (translation) lands in GLM column 3.
  EXPECT_EQ(m->hierarchy.parent_from_local(m->hierarchy.find("B"))[3], glm::dvec4(7, 8, 9, 1));
  EXPECT_EQ(m->file_parent_from_local.size(), 2u);
  EXPECT_EQ(m->top_level_frame, kNoFrame);
}

// xfile-format.md §7 (MeshMaterialList): one face index applies to every face; an unresolved
// material reference is a warning.
TEST(LoaderTest, MaterialListQuirks) {
  std::string mat = "Material { 1;1;1;1;; 0; 0;0;0;; 0;0;0;; }";
  auto one = load_text(
      "Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 2; 3;0,1,2;, 3;0,2,1;; MeshMaterialList { 1; 1; 0;; " +
      mat + " } }");
  ASSERT_TRUE(one) << to_string(one.error());
  EXPECT_EQ(one->meshes[0].face_materials, (std::vector<std::uint32_t>{0, 0}));
  auto unresolved = load_text(
      "Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;; MeshMaterialList { 1; 1; 0;; { Nope } } }");
  ASSERT_TRUE(unresolved) << to_string(unresolved.error());
  EXPECT_TRUE(has_warning(*unresolved, WarningKind::material, "'Nope'"));
  EXPECT_EQ(unresolved->materials.size(), 1u);
}

// xfile-format.md §7 (DeclData, FVFData): per-vertex DWORDs are float bits, bit-cast.
TEST(LoaderTest, DeclDataAndFvfDataGiveNormalsAndTexcoords) {
  // DeclData: NORMAL FLOAT3 then TEXCOORD FLOAT2 per vertex, as float bits.
  auto bits = [](float f) { return std::to_string(std::bit_cast<std::uint32_t>(f)); };
  std::string data;
  for (int v = 0; v < 3; ++v) {
    data += bits(0) + "," + bits(0) + "," + bits(1) + "," + bits(0.5f * v) + "," + bits(0.25f) +
            (v == 2 ? ";" : ",");
  }
  std::string fvf;
  for (int v = 0; v < 3; ++v) fvf += bits(v) + "," + bits(1) + "," + bits(2) + (v == 2 ? ";" : ",");
  auto m = load_text(
      "Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;;\n"
      " DeclData { 2; 2;0;3;0;, 1;0;5;0;; 15; " +
      data +
      " }\n"
      " FVFData { 65792; 9; " +
      fvf + " } }");
  ASSERT_TRUE(m) << to_string(m.error());
  const Mesh& mesh = m->meshes[0];
  ASSERT_EQ(mesh.normals.size(), 3u);
  EXPECT_EQ(mesh.normals[2], Vec3(0, 0, 1));
  EXPECT_EQ(mesh.normal_faces, mesh.faces);
  ASSERT_EQ(mesh.texcoord_sets.size(), 2u);
  EXPECT_EQ(mesh.texcoord_sets[0].dimension, 2u);
  EXPECT_EQ(mesh.texcoord_sets[0].values, (std::vector<double>{0, 0.25, 0.5, 0.25, 1, 0.25}));
  EXPECT_EQ(mesh.texcoord_sets[1].dimension, 3u);
  EXPECT_EQ(mesh.texcoord_sets[1].values[3], 1.0);
}

// --- Animation ----------------------------------------------------------------------------------

TEST(LoaderTest, AnimatedFixture) {
  auto m = load_file(fixture("animated.x"));
  ASSERT_TRUE(m) << to_string(m.error());
  ASSERT_EQ(m->animation_sets.size(), 2u);
  const KeyframedAnimationSet& clip = *m->animation_sets[0];
  EXPECT_EQ(clip.name(), "Clip");
  EXPECT_EQ(clip.playback(), Playback::loop);  // SEMANTICS 1.7
  // AnimTicksPerSecond comes after the set: the first one after it applies.
  EXPECT_EQ(clip.ticks_per_second(), 20.0);
  EXPECT_FALSE(m->animation_set_sources[0].ticks_per_second_defaulted);
  EXPECT_DOUBLE_EQ(clip.period_s(), 2.0);
  ASSERT_EQ(clip.animation_count(), 3u);

  // The GUID reference names Root; the type-3 keys are sorted and decomposed (SEMANTICS 1.6).
  std::size_t root = 0;
  ASSERT_EQ(clip.animation_index("Root", &root), D3dxStatus::ok);
  auto t = clip.translation_keys(root);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].time_ticks, 0.0);
  EXPECT_EQ(t[1].time_ticks, 10.0);
  EXPECT_EQ(t[2].time_ticks, 20.0);
  EXPECT_EQ(t[1].value, Vec3(2, 0, 0));
  EXPECT_EQ(clip.scale_keys(root)[1].value, Vec3(-1, 1, 1));  // mirrored key: s_x negated
  Srt mid;
  ASSERT_EQ(clip.sample_srt(10.0 / 20.0, root, &mid), D3dxStatus::ok);
  Mat4 mirrored(1.0);
  mirrored[0][0] = -1;
  mirrored[3] = glm::dvec4(2, 0, 0, 1);
  expect_near(matrix_from_srt(mid), mirrored, 1e-12);
  EXPECT_EQ(m->animation_set_sources[0].matrix_keys, 3u);
  EXPECT_EQ(m->animation_set_sources[0].key_types, (1u << 0) | (1u << 1) | (1u << 2) | (1u << 3));

  // SRT keys out of order are sorted; the rotation key is stored as written (w, x, y, z).
  std::size_t arm = 0;
  ASSERT_EQ(clip.animation_index("Arm", &arm), D3dxStatus::ok);
  auto r = clip.rotation_keys(arm);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].time_ticks, 0.0);
  EXPECT_EQ(r[2].time_ticks, 40.0);
  EXPECT_FLOAT_EQ(static_cast<float>(r[2].value.w), 0.7071068f);
  EXPECT_FLOAT_EQ(static_cast<float>(r[2].value.y), 0.7071068f);
  EXPECT_EQ(clip.translation_keys(arm)[0].value, Vec3(1, 2, 3));
  // Arm has no scale keys although its matrix scales by 2.
  EXPECT_TRUE(has_warning(*m, WarningKind::missing_channel,
                          "animation 'Arm' of AnimationSet 'Clip' has no scale keys"));

  // The missing target is kept and reported.
  std::size_t ghost = 0;
  EXPECT_EQ(clip.animation_index("Ghost", &ghost), D3dxStatus::ok);
  EXPECT_EQ(m->animation_set_sources[0].missing_targets, (std::vector<std::string>{"Ghost"}));
  EXPECT_TRUE(has_warning(*m, WarningKind::missing_animation_target, "'Ghost'"));

  // AnimationOptions is reported, not applied.
  ASSERT_EQ(m->animation_set_sources[0].options.size(), 1u);
  EXPECT_EQ(m->animation_set_sources[0].options[0].animation, "Root");
  EXPECT_EQ(m->animation_set_sources[0].options[0].open_closed, 1u);

  // The empty set is kept with period 0 and the preceding AnimTicksPerSecond.
  const KeyframedAnimationSet& empty = *m->animation_sets[1];
  EXPECT_EQ(empty.name(), "Empty");
  EXPECT_EQ(empty.animation_count(), 0u);
  EXPECT_EQ(empty.period_s(), 0.0);
  EXPECT_EQ(empty.ticks_per_second(), 20.0);

  // The controller (SEMANTICS 5.2): the last set on track 0.
  ASSERT_NE(m->controller, nullptr);
}

TEST(LoaderTest, ControllerPosesTheHierarchy) {
  auto m = load_file(fixture("animated.x"));
  ASSERT_TRUE(m) << to_string(m.error());
  AnimationController& c = *m->controller;
  ASSERT_EQ(c.set_track_animation_set(0, m->animation_sets[0]), D3dxStatus::ok);
  ASSERT_EQ(c.advance_time(0.5), D3dxStatus::ok);  // tick 10: the mirrored key
  Mat4 expected(1.0);
  expected[0][0] = -1;
  expected[3] = glm::dvec4(2, 0, 0, 1);
  expect_near(m->hierarchy.parent_from_local(m->hierarchy.find("Root")), expected, 1e-9);
}

// xfile-format.md §8.4: without AnimTicksPerSecond, 4800 ticks per second; the last one read
// before a set applies to it.
TEST(LoaderTest, TicksPerSecondDefaultAndOverride) {
  std::string set =
      "Frame F {} AnimationSet S { Animation { { F } AnimationKey { 2; 1; 9600;3; 1,2,3;;; } } }";
  auto d = load_text(set);
  ASSERT_TRUE(d) << to_string(d.error());
  EXPECT_EQ(d->animation_sets[0]->ticks_per_second(), 4800.0);
  EXPECT_TRUE(d->animation_set_sources[0].ticks_per_second_defaulted);
  EXPECT_DOUBLE_EQ(d->animation_sets[0]->period_s(), 2.0);
  LoadOptions o;
  o.ticks_per_second = 30;
  auto ov = load_text(set, o);
  ASSERT_TRUE(ov);
  EXPECT_EQ(ov->animation_sets[0]->ticks_per_second(), 30.0);
  EXPECT_TRUE(ov->animation_set_sources[0].ticks_per_second_overridden);
  // Each set takes the nearest AnimTicksPerSecond before it.
  auto two = load_text(
      "AnimTicksPerSecond { 24; } AnimationSet A {} AnimTicksPerSecond { 30; } AnimationSet B {}");
  ASSERT_TRUE(two);
  EXPECT_EQ(two->animation_sets[0]->ticks_per_second(), 24.0);
  EXPECT_EQ(two->animation_sets[1]->ticks_per_second(), 30.0);
  EXPECT_TRUE(has_warning(*two, WarningKind::ticks_per_second, "differs"));
}

// xfile-format.md §8.1: unknown key types and wrong value counts are dropped with a warning;
// xfile-format.md §8.3: an Animation without a frame reference is kept and reported.
TEST(LoaderTest, BadKeysAreDroppedAndDuplicatesReported) {
  auto m = load_text(R"(Frame F {}
AnimationSet S {
  Animation { { F } AnimationKey { 7; 1; 0;1; 5;;; } AnimationKey { 2; 2; 0;2; 1,2;;, 5;3; 1,2,3;;; } }
  Animation { { F } AnimationKey { 1; 1; 0;3; 1,1,1;;; } }
  Animation { AnimationKey { 1; 1; 0;3; 1,1,1;;; } }
})");
  ASSERT_TRUE(m) << to_string(m.error());
  const KeyframedAnimationSet& s = *m->animation_sets[0];
  ASSERT_EQ(s.animation_count(), 2u);  // F and the unnamed one; the second F is dropped
  EXPECT_EQ(s.translation_key_count(0), 1u);
  EXPECT_TRUE(has_warning(*m, WarningKind::animation_key, "type 7"));
  EXPECT_TRUE(has_warning(*m, WarningKind::animation_key, "do not have 3 values"));
  EXPECT_TRUE(has_warning(*m, WarningKind::duplicate_animation, "'F'"));
  EXPECT_TRUE(has_warning(*m, WarningKind::missing_animation_target, "without a frame reference"));
}

// xfile-format.md §4: in a 0064 binary file float lists hold doubles.
TEST(LoaderTest, BinarySixtyFourBitFileLoads) {
  BinaryWriter b(true);
  b.name("Frame").name("Root").open();
  b.name("FrameTransformMatrix")
      .open()
      .floats({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.1, 0.2, 0.3, 1});
  b.close();
  b.name("Mesh").name("").open().ints({3}).floats({0, 0, 0, 1, 0, 0, 0, 1e-300, 0});
  b.ints({1, 3, 0, 1, 2});
  b.name("MeshMaterialList").open().ints({1, 1, 0});
  b.name("Material").name("M").open().floats({1, 0.5, 0.25, 1, 10, 0, 0, 0, 0, 0, 0});
  b.name("TextureFilename").open().string("t.dds").close();
  b.close().close();
  b.close().close();
  b.name("AnimTicksPerSecond").open().ints({30}).close();
  b.name("AnimationSet").name("Go").open();
  b.name("Animation").open().open().name("Root").close();
  b.name("AnimationKey").open().ints({2, 2, 0, 3}).floats({0.1, 0.2, 0.3});
  b.ints({60, 3}).floats({1.1, 2.2, 3.3}).close();
  b.close().close();
  auto m = load_memory(b.file(), "b64.x");
  ASSERT_TRUE(m) << to_string(m.error());
  EXPECT_EQ(m->format.float_bits, 64);
  EXPECT_EQ(m->format.encoding, Encoding::binary);
  EXPECT_EQ(m->hierarchy.parent_from_local(0)[3], glm::dvec4(0.1, 0.2, 0.3, 1));  // double exact
  EXPECT_EQ(m->meshes[0].positions[2].y, 1e-300);
  EXPECT_EQ(m->materials[0].texture_filenames[0], "t.dds");
  ASSERT_EQ(m->animation_sets.size(), 1u);
  EXPECT_EQ(m->animation_sets[0]->ticks_per_second(), 30.0);
  EXPECT_EQ(m->animation_sets[0]->translation_keys(0)[1].value, Vec3(1.1, 2.2, 3.3));
  EXPECT_DOUBLE_EQ(m->animation_sets[0]->period_s(), 2.0);
}

// xfile-format.md §5: tzip is MSZIP-compressed text.
TEST(LoaderTest, TzipFileLoadsLikeItsTextTwin) {
  std::string text = test::read_bytes(fixture("animated.x"));
  ASSERT_GT(text.size(), 16u);
  std::string body = text.substr(16);
  // Small chunks make a multi-chunk file whose later chunks need the dictionary.
  std::string zipped = test::mszip("xof 0303tzip0032", body, 512);
  auto plain = load_memory(text, "a.x");
  auto packed = load_memory(zipped, "a.tzip.x");
  ASSERT_TRUE(plain) << to_string(plain.error());
  ASSERT_TRUE(packed) << to_string(packed.error());
  EXPECT_EQ(packed->format.compression, Compression::mszip);
  EXPECT_GT(packed->format.mszip_chunks, 2u);
  ASSERT_EQ(packed->animation_sets.size(), plain->animation_sets.size());
  for (std::size_t s = 0; s < plain->animation_sets.size(); ++s) {
    const auto& a = *plain->animation_sets[s];
    const auto& b = *packed->animation_sets[s];
    ASSERT_EQ(a.animation_count(), b.animation_count());
    for (std::size_t i = 0; i < a.animation_count(); ++i) {
      ASSERT_EQ(a.rotation_key_count(i), b.rotation_key_count(i));
      for (std::size_t k = 0; k < a.rotation_key_count(i); ++k) {
        EXPECT_EQ(a.rotation_keys(i)[k].value, b.rotation_keys(i)[k].value);
      }
    }
  }
  // A corrupt chunk in the middle is an error naming that chunk.
  std::string broken = zipped;
  for (std::size_t i = zipped.size() / 2; i < zipped.size() / 2 + 32; ++i) {
    broken[i] = static_cast<char>(broken[i] ^ 0x55);
  }
  auto bad = load_memory(broken, "bad.x");
  ASSERT_FALSE(bad);
  EXPECT_NE(to_string(bad.error()).find("bad.x"), std::string::npos);
}

// --- Issue 29 wrong result 7: the curve that sets the period, keys sorted ------------------------

// A warning whose message holds every one of `words` (any kind).
const Warning* warning_with(const Model& m, const std::vector<std::string>& words) {
  for (const Warning& w : m.warnings) {
    bool all = true;
    for (const std::string& word : words) all = all && w.message.find(word) != std::string::npos;
    if (all) return &w;
  }
  return nullptr;
}

// A set of two animations at 4800 ticks/s: A moves over [0, a_end], B holds one value with keys
// at 0 and b_end. Timeline (ticks):
//   A  |0-----------2400----------4800|
//   B  |0------------------------------------------------7200|   (constant: 0,1,0 throughout)
// The period is B's 7200: for the last third of every loop nothing moves.
std::string two_curves(int a_end, int b_end, int tps = 4800) {
  return "AnimTicksPerSecond { " + std::to_string(tps) + R"(; }
Frame Root { Frame A {} Frame B {} }
AnimationSet Walk {
 Animation { { A } AnimationKey { 2; 3; 0;3; 0,0,0;;, )" +
         std::to_string(a_end / 2) + ";3; 1,0,0;;, " + std::to_string(a_end) +
         R"(;3; 0,0,0;;; } }
 Animation { { B } AnimationKey { 2; 2; 0;3; 0,1,0;;, )" +
         std::to_string(b_end) + R"(;3; 0,1,0;;; } }
})";
}

TEST(LoaderPeriod, TheAnimationThatSetsAFarLongerPeriodIsNamed) {
  auto m = load_text(two_curves(4800, 7200));
  ASSERT_TRUE(m) << to_string(m.error());
  EXPECT_EQ(m->animation_sets[0]->period_ticks(), 7200.0);
  const Warning* w = warning_with(*m, {"'Walk'", "'B'", "translation", "7200", "4800"});
  ASSERT_NE(w, nullptr) << "no warning names B as the animation that sets the period";
  EXPECT_EQ(w->kind, WarningKind::period);
  EXPECT_NE(w->message.find("all equal"), std::string::npos) << w->message;  // B is constant
  EXPECT_NE(w->message.find("33 %"), std::string::npos) << w->message;       // (7200-4800)/7200
  // The fix the message suggests: cut the set to A's end.
  EXPECT_NE(w->message.find("xanim split"), std::string::npos) << w->message;
  // The same in the structured report.
  ASSERT_EQ(m->animation_set_sources.size(), 1u);
  const auto& by = m->animation_set_sources[0].period_set_by;
  ASSERT_TRUE(by.has_value());
  EXPECT_EQ(by->animation, "B");
  EXPECT_EQ(by->last_key_ticks, 7200.0);
  EXPECT_EQ(by->next_longest_ticks, 4800.0);
  EXPECT_TRUE(by->constant);
}

// The documented criterion: more than 10 % and more than a frame (1/30 s) past the next-longest
// animation's last key. Not when within 10 %, not when the overhang is under a frame, not when two
// animations share the longest end.
TEST(LoaderPeriod, OnlyAPeriodWellPastTheRestIsReported) {
  for (const auto& [a_end, b_end, tps, reported] :
       std::vector<std::tuple<int, int, int, bool>>{{4800, 5280, 4800, false},     // exactly 10 %
                                                    {4800, 5300, 4800, true},      // 10.4 %, 0.1 s
                                                    {48, 96, 4800, false},         // 100 %, 10 ms
                                                    {48, 96, 30, true},            // 100 %, 1.6 s
                                                    {7200, 7200, 4800, false}}) {  // a tie
    SCOPED_TRACE(std::to_string(a_end) + " " + std::to_string(b_end) + " " + std::to_string(tps));
    auto m = load_text(two_curves(a_end, b_end, tps));
    ASSERT_TRUE(m) << to_string(m.error());
    EXPECT_EQ(warning_with(*m, {"'B'", "sets"}) != nullptr, reported);
    EXPECT_EQ(m->animation_set_sources[0].period_set_by.has_value(), reported);
  }
  // Poses (every key at one time) are no curve that ends: one animation moving over 3 s among
  // held poses is an ordinary set.
  auto poses = load_text(R"(AnimTicksPerSecond { 30; }
Frame A {} Frame B {} Frame C {}
AnimationSet S {
 Animation { { A } AnimationKey { 2; 2; 0;3; 0,0,0;;, 90;3; 1,0,0;;; } }
 Animation { { B } AnimationKey { 2; 1; 0;3; 0,0,0;;; } }
 Animation { { C } AnimationKey { 0; 2; 0;4; 1,0,0,0;;, 0;4; 1,0,0,0;;; } }
})");
  ASSERT_TRUE(poses) << to_string(poses.error());
  EXPECT_FALSE(poses->animation_set_sources[0].period_set_by.has_value());
  EXPECT_EQ(warning_with(*poses, {"sets its period"}), nullptr);
}

// xfile-format.md §8.1 (adrs2002/wark.x: scale keys 0, 52, 4, 6, 10): keys out of time order are
// sorted, and the warning names the animation, the key type and how many were out of place.
TEST(LoaderPeriod, KeysOutOfOrderAreSortedAndNamed) {
  auto m = load_text(R"(Frame F {} Frame G {}
AnimationSet S {
 Animation { { F }
  AnimationKey { 1; 5; 0;3; 1,1,1;;, 52;3; 2,2,2;;, 4;3; 1,1,1;;, 6;3; 1,1,1;;, 10;3; 1,1,1;;; }
  AnimationKey { 2; 2; 0;3; 0,0,0;;, 52;3; 0,0,0;;; } }
 Animation { { G } AnimationKey { 4; 2;
   9;16; 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1;;,
   3;16; 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1;;; } }
})");
  ASSERT_TRUE(m) << to_string(m.error());
  const KeyframedAnimationSet& s = *m->animation_sets[0];
  std::vector<double> times;
  for (const VectorKey& k : s.scale_keys(0)) times.push_back(k.time_ticks);
  EXPECT_EQ(times, (std::vector<double>{0, 4, 6, 10, 52}));
  const Warning* f = warning_with(*m, {"'F'", "3 of 5 scale keys", "sorted"});
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->kind, WarningKind::key_order);
  EXPECT_EQ(f->message.find("translation"), std::string::npos) << f->message;  // in order
  // Matrix keys are one file key each (the S, R and T keys made from them are not counted thrice).
  const Warning* g = warning_with(*m, {"'G'", "1 of 2 matrix keys", "sorted"});
  ASSERT_NE(g, nullptr);
  const auto& sorted = m->animation_set_sources[0].sorted_keys;
  ASSERT_EQ(sorted.size(), 2u);
  EXPECT_EQ(sorted[0].animation, "F");
  EXPECT_EQ(sorted[0].key_type, 1u);
  EXPECT_EQ(sorted[0].out_of_order, 3u);
  EXPECT_EQ(sorted[0].keys, 5u);
  EXPECT_EQ(sorted[1].animation, "G");
  EXPECT_EQ(sorted[1].key_type, 4u);
  EXPECT_EQ(sorted[1].out_of_order, 1u);
}

}  // namespace
}  // namespace xanim::anim::xfile

namespace xanim::anim::xfile {
namespace {

// xfile-format.md §2: a reference may name its object by GUID (case-insensitive hex).
TEST(LoaderTest, MaterialReferenceByGuid) {
  auto m = test::load_text(R"(
Material Red { <12345678-1234-1234-1234-123456789ABC> 1;0;0;1;; 0; 0;0;0;; 0;0;0;; }
Material Blue { 0;0;1;1;; 0; 0;0;0;; 0;0;0;; }
Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;;
  MeshMaterialList { 1; 1; 0;; { <12345678-1234-1234-1234-123456789abc> } } }
)");
  ASSERT_TRUE(m) << to_string(m.error());
  ASSERT_EQ(m->meshes[0].materials.size(), 1u);
  EXPECT_EQ(m->materials[m->meshes[0].materials[0]].name, "Red");
}

}  // namespace
}  // namespace xanim::anim::xfile
