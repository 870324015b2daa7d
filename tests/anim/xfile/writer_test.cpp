// SPDX-License-Identifier: MIT
// The writer: text .X (xfile-format.md §3) that our loader, D3DX's reader and Assimp all read
// back as written.
#include "anim/xfile/writer.h"

#include "anim/xfile/loader.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cctype>
#include <string>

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
  ASSERT_EQ(a.animation_sets.size(), b->animation_sets.size());
  for (std::size_t s = 0; s < a.animation_sets.size(); ++s) {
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

}  // namespace
}  // namespace xanim::anim::xfile
