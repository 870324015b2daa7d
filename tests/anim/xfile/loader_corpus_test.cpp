// SPDX-License-Identifier: MIT
// The loader against real exports in shared/xfiles (skipped when that folder is absent).
#include "anim/xfile/file_checks.h"
#include "anim/xfile/info.h"
#include "anim/xfile/loader.h"
#include "anim/xfile/parser.h"

#include "test_util.h"

#include <gtest/gtest.h>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <set>

namespace xanim::anim::xfile {
namespace {

using test::corpus_dir;
using test::expect_same_mesh_data;

// Counts from shared/xfiles/MANIFEST.md: frames, meshes, meshes outside frames, SkinWeights,
// animation sets, ticks per second (0: no animation; -1: absent, so 4800 is assumed).
struct Expect {
  const char* file;
  std::size_t frames, meshes, outside, skin_weights, sets;
  double tps;
};

constexpr Expect kGood[] = {
    {"assimp/BCN_Epileptic.X", 57, 3, 0, 54, 1, 4800},
    {"assimp/Testwuson.X", 39, 1, 0, 37, 3, 4800},
    {"assimp/anim_test.x", 4, 1, 0, 4, 1, 24},
    {"assimp/fromtruespace_bin32.x", 1, 1, 0, 0, 0, 0},
    {"assimp/kwxport_test_cubewithvcolors.x", 1, 1, 0, 0, 0, 0},
    {"assimp/test.x", 1, 1, 0, 0, 0, 0},
    {"assimp/test_cube_binary.x", 2, 1, 0, 1, 0, 0},
    {"assimp/test_cube_compressed.x", 2, 1, 0, 1, 0, 0},
    {"assimp/test_cube_text.x", 2, 1, 0, 1, 0, 0},
    {"dxsdk/Cube.x", 1, 1, 0, 0, 0, 0},
    {"dxsdk/Dwarf.x", 13, 6, 0, 0, 0, 0},
    {"dxsdk/DwarfWithEffectInstance.x", 13, 6, 0, 0, 0, 0},
    {"dxsdk/acropolis_ground.x", 16, 1, 0, 0, 0, 0},
    {"dxsdk/airplane_2.x", 9, 8, 0, 0, 0, 0},
    {"dxsdk/alley_skybox.x", 2, 1, 0, 0, 0, 0},
    {"dxsdk/arrow.x", 6, 2, 0, 0, 0, 0},
    {"dxsdk/ball.x", 0, 1, 1, 0, 0, 0},
    {"dxsdk/bigship1.x", 1, 1, 0, 0, 0, 0},
    {"dxsdk/car.x", 6, 5, 0, 0, 0, 0},
    {"dxsdk/cell.x", 0, 1, 1, 0, 0, 0},
    {"dxsdk/cube_on_plane.x", 1, 1, 0, 0, 0, 0},
    {"dxsdk/quad.x", 3, 1, 0, 0, 0, 0},
    {"dxsdk/quadlow.x", 4, 1, 0, 0, 0, 0},
    {"dxsdk/rock.x", 2, 1, 0, 0, 0, 0},
    {"dxsdk/room.x", 0, 1, 1, 0, 0, 0},
    {"dxsdk/scannerarm.x", 1, 1, 0, 0, 0, 0},
    {"dxsdk/seafloor.x", 1, 1, 0, 0, 0, 0},
    {"dxsdk/skybox01.x", 2, 1, 0, 0, 0, 0},
    {"dxsdk/sphere0.x", 0, 1, 1, 0, 0, 0},
    {"dxsdk/sphereband.x", 0, 1, 1, 0, 0, 0},
    {"dxsdk/tiger.x", 0, 1, 1, 0, 0, 0},
    {"dxsdk/tiny.x", 48, 1, 0, 35, 1, -1},
    {"dxsdk/vinestart.x", 0, 1, 1, 0, 0, 0},
};

TEST(LoaderCorpusTest, EveryGoodFileLoadsWithTheManifestCounts) {
  XANIM_REQUIRE_CORPUS();
  for (const Expect& e : kGood) {
    SCOPED_TRACE(e.file);
    auto m = load_file(corpus_dir() / e.file);
    ASSERT_TRUE(m) << to_string(m.error());
    InfoReport r = make_info(*m);
    EXPECT_EQ(r.frames, e.frames);
    EXPECT_EQ(r.meshes, e.meshes);
    EXPECT_EQ(r.meshes_outside_frames, e.outside);
    EXPECT_EQ(r.skin_weights, e.skin_weights);
    ASSERT_EQ(r.sets.size(), e.sets);
    for (const SetInfo& s : r.sets) {
      EXPECT_EQ(s.ticks_per_second, e.tps < 0 ? 4800.0 : e.tps);
      EXPECT_EQ(s.ticks_per_second_defaulted, e.tps < 0);
    }
    EXPECT_EQ(m->controller != nullptr, e.sets > 0);
    for (const Mesh& mesh : m->meshes) {
      for (const Triangle& t : mesh.triangles) {
        for (std::uint32_t c : t.corners) ASSERT_LT(mesh.faces.indices[c], mesh.positions.size());
      }
    }
  }
}

TEST(LoaderCorpusTest, EveryCorpusFileIsCovered) {
  XANIM_REQUIRE_CORPUS();
  std::size_t files = 0;
  for (const auto& dir : std::filesystem::directory_iterator(corpus_dir())) {
    if (!dir.is_directory()) continue;
    for (const auto& f : std::filesystem::directory_iterator(dir.path())) {
      ++files;
      std::string rel = dir.path().filename().string() + "/" + f.path().filename().string();
      bool known = rel == "assimp/invalid_empty.x" || rel == "assimp/OV_GetNextToken" ||
                   rel == "assimp/malformed_skinweights_oob.x";
      for (const Expect& e : kGood) known = known || rel == e.file;
      EXPECT_TRUE(known) << rel << " is not in the test's manifest table";
    }
  }
  EXPECT_EQ(files, std::size(kGood) + 3);
}

TEST(LoaderCorpusTest, BadFilesFailWithTheExpectedError) {
  XANIM_REQUIRE_CORPUS();
  auto empty = load_file(corpus_dir() / "assimp/invalid_empty.x");
  ASSERT_FALSE(empty);
  EXPECT_NE(to_string(empty.error()).find("invalid_empty.x: empty file"), std::string::npos);
  auto ov = load_file(corpus_dir() / "assimp/OV_GetNextToken");
  ASSERT_FALSE(ov);
  EXPECT_NE(
      to_string(ov.error()).find("MSZIP chunk 1: inflates to 2797 bytes, its header says 2800"),
      std::string::npos)
      << to_string(ov.error());
  auto oob = load_file(corpus_dir() / "assimp/malformed_skinweights_oob.x");
  ASSERT_FALSE(oob);
  EXPECT_NE(to_string(oob.error()).find("vertex index 1000000 is out of range (24 vertices)"),
            std::string::npos)
      << to_string(oob.error());
  EXPECT_NE(to_string(oob.error()).find("malformed_skinweights_oob.x:"), std::string::npos);
}

void expect_same_model(const Model& a, const Model& b) {
  ASSERT_EQ(a.hierarchy.size(), b.hierarchy.size());
  for (std::size_t f = 0; f < a.hierarchy.size(); ++f) {
    EXPECT_EQ(a.hierarchy.name(f), b.hierarchy.name(f));
    EXPECT_EQ(a.hierarchy.parent(f), b.hierarchy.parent(f));
    EXPECT_EQ(a.hierarchy.parent_from_local(f), b.hierarchy.parent_from_local(f));
  }
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (std::size_t i = 0; i < a.meshes.size(); ++i) {
    const Mesh& x = a.meshes[i];
    const Mesh& y = b.meshes[i];
    expect_same_mesh_data(x, y);
    ASSERT_EQ(x.materials.size(), y.materials.size());
    for (std::size_t k = 0; k < x.materials.size(); ++k) {
      // The exporter printed material colours with 6 digits in the text twin but stored full
      // floats in the binary one: equal to float precision only.
      const Material& p = a.materials[x.materials[k]];
      const Material& q = b.materials[y.materials[k]];
      EXPECT_EQ(p.name, q.name);
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(p.face_color[c], q.face_color[c], 1e-6);
      EXPECT_NEAR(p.power, q.power, 1e-5);
      EXPECT_NEAR(glm::length(p.specular - q.specular), 0.0, 1e-6);
      EXPECT_NEAR(glm::length(p.emissive - q.emissive), 0.0, 1e-6);
      EXPECT_EQ(p.texture_filenames, q.texture_filenames);
    }
  }
}

TEST(LoaderCorpusTest, TextBinaryAndCompressedCubesAreIdentical) {
  XANIM_REQUIRE_CORPUS();
  auto text = load_file(corpus_dir() / "assimp/test_cube_text.x");
  auto bin = load_file(corpus_dir() / "assimp/test_cube_binary.x");
  auto zip = load_file(corpus_dir() / "assimp/test_cube_compressed.x");
  ASSERT_TRUE(text) << to_string(text.error());
  ASSERT_TRUE(bin) << to_string(bin.error());
  ASSERT_TRUE(zip) << to_string(zip.error());
  EXPECT_EQ(text->format.encoding, Encoding::text);
  EXPECT_EQ(bin->format.encoding, Encoding::binary);
  EXPECT_EQ(zip->format.compression, Compression::mszip);
  ASSERT_FALSE(text->meshes.empty());
  EXPECT_FALSE(text->meshes[0].skin.empty());
  {
    SCOPED_TRACE("text vs binary");
    expect_same_model(*text, *bin);
  }
  {
    SCOPED_TRACE("binary vs compressed");
    expect_same_model(*bin, *zip);
  }
}

// SEMANTICS 1.5: with the conjugate rule, the first key of every animated bone reproduces its
// FrameTransformMatrix.
TEST(LoaderCorpusTest, EpilepticFirstKeysReproduceTheBindPose) {
  XANIM_REQUIRE_CORPUS();
  auto m = load_file(corpus_dir() / "assimp/BCN_Epileptic.X");
  ASSERT_TRUE(m) << to_string(m.error());
  ASSERT_EQ(m->animation_sets.size(), 1u);
  const KeyframedAnimationSet& set = *m->animation_sets[0];
  std::size_t checked = 0;
  for (std::size_t a = 0; a < set.animation_count(); ++a) {
    std::string_view name;
    ASSERT_EQ(set.animation_name(a, &name), D3dxStatus::ok);
    std::size_t frame = m->hierarchy.find(name);
    ASSERT_NE(frame, kNoFrame) << name;
    double first = 1e300;
    for (const auto& k : set.scale_keys(a)) first = std::min(first, k.time_ticks);
    for (const auto& k : set.rotation_keys(a)) first = std::min(first, k.time_ticks);
    for (const auto& k : set.translation_keys(a)) first = std::min(first, k.time_ticks);
    ASSERT_LT(first, 1e300) << name;
    Srt srt;
    ASSERT_EQ(set.sample_srt(first / set.ticks_per_second(), a, &srt), D3dxStatus::ok);
    Mat4 pose = matrix_from_srt(srt);
    const double* p = glm::value_ptr(pose);
    const double* f = glm::value_ptr(m->hierarchy.parent_from_local(frame));
    for (int i = 0; i < 16; ++i) EXPECT_NEAR(p[i], f[i], 1e-4) << name << " element " << i;
    ++checked;
  }
  EXPECT_EQ(checked, 57u);
}

// SEMANTICS 1.6: matrix keys rebuild from their decomposed S, R, T, mirrored ones included.
TEST(LoaderCorpusTest, TinyMatrixKeysRebuildFromTheirDecomposition) {
  XANIM_REQUIRE_CORPUS();
  // The raw matrices are re-read from the parsed objects to compare against.
  std::string bytes = test::read_bytes(corpus_dir() / "dxsdk/tiny.x");
  auto src = open_source(bytes, "tiny.x");
  ASSERT_TRUE(src);
  auto parsed = parse(*src);
  ASSERT_TRUE(parsed) << to_string(parsed.error());
  auto m = load_memory(bytes, "tiny.x");
  ASSERT_TRUE(m) << to_string(m.error());
  const KeyframedAnimationSet& set = *m->animation_sets[0];
  EXPECT_EQ(set.name(), "");
  EXPECT_DOUBLE_EQ(set.period_ticks(), 4960.0);
  std::size_t keys = 0, mirrored = 0;
  std::function<void(const std::vector<DataObject>&)> walk =
      [&](const std::vector<DataObject>& objs) {
        for (const DataObject& o : objs) {
          if (o.is_reference) continue;
          if (o.type == "Animation") {
            std::string target;
            for (const DataObject& c : o.children) {
              if (c.is_reference) target = c.name;
            }
            std::size_t a = 0;
            ASSERT_EQ(set.animation_index(target, &a), D3dxStatus::ok) << target;
            for (const DataObject& c : o.children) {
              if (c.is_reference || c.type != "AnimationKey") continue;
              ASSERT_EQ(c.numbers[0], 4.0);
              std::size_t n = static_cast<std::size_t>(c.numbers[1]);
              for (std::size_t k = 0; k < n; ++k) {
                const double* v = &c.numbers[2 + k * 18];
                double time = v[0];
                Mat4 key(1.0);
                double* kp = glm::value_ptr(key);
                for (int i = 0; i < 16; ++i) kp[i] = v[2 + i];
                if (glm::determinant(glm::dmat3(key)) < 0) ++mirrored;
                // The keys at this time in the set (tiny's times are unique per animation).
                auto s = set.scale_keys(a);
                auto r = set.rotation_keys(a);
                auto t = set.translation_keys(a);
                auto at = [time](const auto& list) {
                  for (std::size_t i = 0; i < list.size(); ++i) {
                    if (list[i].time_ticks == time) return i;
                  }
                  return list.size();
                };
                std::size_t is = at(s), ir = at(r), it = at(t);
                ASSERT_LT(is, s.size());
                ASSERT_LT(ir, r.size());
                ASSERT_LT(it, t.size());
                Srt srt{s[is].value, glm::conjugate(r[ir].value), t[it].value};
                Mat4 rebuilt = matrix_from_srt(srt);
                const double* rp = glm::value_ptr(rebuilt);
                for (int i = 0; i < 16; ++i)
                  ASSERT_NEAR(rp[i], kp[i], 1e-5) << target << " t=" << time;
                ++keys;
              }
            }
            continue;
          }
          walk(o.children);
        }
      };
  walk(parsed->objects);
  EXPECT_GT(keys, 1000u);
  EXPECT_EQ(mirrored, 186u);  // MANIFEST / research note: 186 negative-determinant keys
}

// Issue 29, the loader's file checks against every good export (numbers of no one file assumed):
// - a set's period_set_by (and its warning) is there exactly when the documented criterion holds
//   (loader.h: the longest animation ends > 10 % and > 1/30 s past every other that spans time);
// - every texture name a material shows is looked up beside the file, and the warnings name
//   exactly the ones not found there;
// - the normals warning counts exactly the normals in use that a float renderer cannot use.
TEST(LoaderCorpusTest, FileChecksFollowTheirDocumentedCriteria) {
  XANIM_REQUIRE_CORPUS();
  for (const Expect& e : kGood) {
    SCOPED_TRACE(e.file);
    auto m = load_file(corpus_dir() / e.file);
    ASSERT_TRUE(m) << to_string(m.error());
    for (std::size_t s = 0; s < m->animation_sets.size(); ++s) {
      const KeyframedAnimationSet& set = *m->animation_sets[s];
      std::vector<double> ends;
      for (std::size_t a = 0; a < set.animation_count(); ++a) {
        double first = 1e300, last = -1;
        auto widen = [&](auto keys) {
          for (const auto& k : keys) {
            first = std::min(first, k.time_ticks);
            last = std::max(last, k.time_ticks);
          }
        };
        widen(set.scale_keys(a));
        widen(set.rotation_keys(a));
        widen(set.translation_keys(a));
        if (last > first) ends.push_back(last);
      }
      std::sort(ends.rbegin(), ends.rend());
      const bool expected = ends.size() >= 2 && ends[0] > ends[1] &&
                            ends[0] - ends[1] > 0.1 * ends[1] &&
                            (ends[0] - ends[1]) / set.ticks_per_second() > 1.0 / 30.0;
      EXPECT_EQ(m->animation_set_sources[s].period_set_by.has_value(), expected) << set.name();
    }
    const std::filesystem::path dir = (corpus_dir() / e.file).parent_path();
    std::set<std::string> missing;
    for (const Material& mat : m->materials) {
      const std::string shown = material_texture(mat);
      if (shown.empty()) continue;
      ASSERT_TRUE(m->textures.found.contains(shown)) << shown;
      bool exists = false;
      for (const auto& c : texture_candidates(shown, dir, {})) {
        exists = exists || std::filesystem::is_regular_file(c);
      }
      EXPECT_EQ(!m->textures.found.at(shown).empty(), exists) << shown;
      if (!exists) missing.insert(shown);
    }
    std::size_t texture_warnings = 0;
    for (const Warning& w : m->warnings) texture_warnings += w.kind == WarningKind::texture;
    EXPECT_EQ(texture_warnings, missing.size());
    std::size_t meshes_with_unusable = 0, normal_warnings = 0;
    for (const Mesh& mesh : m->meshes) {
      bool any = false;
      for (const Triangle& t : mesh.triangles) {
        for (std::uint32_t c : t.corners) {
          if (!mesh.normals.empty() &&
              is_unusable_normal(glm::vec3(mesh.normals[mesh.normal_faces.indices[c]]))) {
            any = true;
          }
        }
      }
      meshes_with_unusable += any;
    }
    for (const Warning& w : m->warnings) normal_warnings += w.kind == WarningKind::normals;
    EXPECT_EQ(normal_warnings, meshes_with_unusable);
  }
}

}  // namespace
}  // namespace xanim::anim::xfile
