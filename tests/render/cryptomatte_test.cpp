// SPDX-License-Identifier: MIT
// Cryptomatte: names → ids, the ranking filter and the EXR layout, checked against the
// published test vectors of the specification and of the reference implementations, and
// end to end on a synthetic antialiased image read back with OpenImageIO and its tools.
//
// Sources of the vectors (facts, cited where used):
//   [spec]   Psyop/Cryptomatte specification/cryptomatte_specification.pdf, version 1.2.0
//   [nuke]   Psyop/Cryptomatte nuke/cryptomatte_utilities_tests.py, CryptoHashing
//   [arnold] Psyop/Cryptomatte sample_images/debug_images/special_chars.exr and multichannel.exr
//            (written by Arnold 5 and Houdini's Arnold plug-in): their header manifests
//   [sample] Psyop/Cryptomatte sample_images/cornellBox_CryptoWildcard.0001.exr header
//   [blender] blender/blender source/blender/blenkernel/intern/cryptomatte_test.cc
//   [pymmh3] values computed with Psyop/Cryptomatte nuke/pymmh3.py (the Nuke plug-in's pure
//            Python MurmurHash3) and the spec's mm3hash_float, for cases no file contains
#include "render/cryptomatte.h"

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <thread>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "render/image_io.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "render_test_util.h"
#include "tests/support/allocation_count.h"

namespace xanim::render {
namespace {

namespace fs = std::filesystem;

using test::read_bytes;
using test::TempDir;

float id_of(std::string_view name) {
  return cryptomatte_id_from_bits(cryptomatte_name_id_bits(name));
}

// --- Invalid input first --------------------------------------------------------------------

TEST(CryptomatteValidity, LayerNamesThatDecodersCannotParseAreRefused) {
  // Cryptomatte 1.2.0 Layer naming: channels are "{typename}00.r"...; decoders find the type
  // by stripping the two digits and splitting at '.'.
  struct Case {
    std::string name;
    const char* says;
  };
  const Case cases[] = {
      {"", "empty"},
      {"Crypto.Object", "contains '.'"},
      {"CryptoObject7", "ends in a digit"},
      {"Lan\xe7", "not valid UTF-8"},
      {"Crypto\nObject", "control character"},
      {std::string(252, 'a'), "longer than 251 bytes"},
  };
  for (const Case& c : cases) {
    const Expected<CryptomatteLayer> layer = CryptomatteLayer::create(c.name);
    ASSERT_FALSE(layer.has_value()) << c.name;
    EXPECT_NE(layer.error().message.find(c.says), std::string::npos) << layer.error().message;
    EXPECT_NE(layer.error().message.find("cryptomatte"), std::string::npos);
  }
  EXPECT_TRUE(CryptomatteLayer::create(std::string(251, 'a')).has_value());
  const Expected<CryptomatteLayer> fine = CryptomatteLayer::create();
  ASSERT_TRUE(fine.has_value());
  EXPECT_EQ(fine->type_name(), "CryptoObject");
}

TEST(CryptomatteValidity, FramePathsRefuseInconsistentHierarchies) {
  const std::vector<std::string_view> three = {"Root", "Arm", "Hand"};
  Expected<std::vector<std::string>> paths =
      frame_paths(std::vector<std::size_t>{kNoParent, 0}, three);
  ASSERT_FALSE(paths.has_value());
  EXPECT_NE(paths.error().message.find("2 parent indices but 3 names"), std::string::npos)
      << paths.error().message;

  paths = frame_paths(std::vector<std::size_t>{kNoParent, 0, 3}, three);
  ASSERT_FALSE(paths.has_value());
  EXPECT_NE(paths.error().message.find("frame 2 has parent 3, outside the 3 frames"),
            std::string::npos)
      << paths.error().message;

  // 1 → 2 → 1: a cycle that never reaches a root; 0 is its own parent.
  paths = frame_paths(std::vector<std::size_t>{kNoParent, 2, 1}, three);
  ASSERT_FALSE(paths.has_value());
  EXPECT_NE(paths.error().message.find("cycle"), std::string::npos) << paths.error().message;
  paths = frame_paths(std::vector<std::size_t>{0, 0, 1}, three);
  ASSERT_FALSE(paths.has_value());
  EXPECT_NE(paths.error().message.find("frame 0 is its own ancestor"), std::string::npos)
      << paths.error().message;

  paths = frame_paths({}, {});
  ASSERT_TRUE(paths.has_value());
  EXPECT_TRUE(paths->empty());
}

TEST(CryptomatteValidity, ExrWriterRefusesBadInputAndLeavesNothingBehind) {
  TempDir dir;
  const CryptomatteLayer layer = CryptomatteLayer::create().value();
  CryptomatteImage image;
  image.resize(3, 2);
  const std::vector<glm::vec4> rgba(6, glm::vec4(0.5f));
  struct Case {
    std::string path;
    int width, height;
    std::size_t rgba_pixels;
    const char* says;
  };
  fs::create_directory(dir.file("taken.exr"));
  const Case cases[] = {
      {"", 3, 2, 6, "output path is empty"},
      {dir.file("missing/out.exr"), 3, 2, 6, "does not exist"},
      {dir.file("taken.exr"), 3, 2, 6, "it is a folder"},
      {dir.file("a.exr"), 0, 2, 0, "has no pixels"},
      {dir.file("a.exr"), 3, 2, 5, "5 RGBA pixels for a 3x2 image"},
      {dir.file("a.exr"), 2, 3, 6, "the cryptomatte image is 3x2, the RGBA image 2x3"},
  };
  for (const Case& c : cases) {
    const Expected<void> written = write_cryptomatte_exr(
        c.path, c.width, c.height, std::span(rgba).first(c.rgba_pixels), layer, image);
    ASSERT_FALSE(written.has_value()) << c.says;
    EXPECT_NE(written.error().message.find(c.says), std::string::npos) << written.error().message;
    if (!c.path.empty()) {
      EXPECT_NE(written.error().message.find(c.path), std::string::npos) << written.error().message;
    }
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"taken.exr"});
}

// --- Names to ids ----------------------------------------------------------------------------

// SMHasher's VerificationTest for MurmurHash3_x86_32: hash the keys {}, {0}, {0,1}, ...,
// {0..254} with seeds 256, 255, ..., 1, then hash the 256 little-endian results with seed 0;
// the published value is 0xB0F57EE3. Covers every tail length and the seed.
TEST(CryptomatteIds, MurmurHash3PassesSmhashersVerificationTest) {
  std::string key, hashes;
  for (int i = 0; i < 256; ++i) {
    const uint32_t h = murmur_hash3_x86_32(key, static_cast<uint32_t>(256 - i));
    for (int b = 0; b < 4; ++b) hashes += static_cast<char>((h >> (8 * b)) & 0xffu);
    key += static_cast<char>(i);
  }
  EXPECT_EQ(murmur_hash3_x86_32(hashes), 0xb0f57ee3u);
}

TEST(CryptomatteIds, NamesHashAsThePublishedVectorsSay) {
  // Cryptomatte 1.2.0 Example code and conversions: unsigned hashes of two names.
  EXPECT_EQ(murmur_hash3_x86_32("torus"), 4053562365u);
  EXPECT_EQ(murmur_hash3_x86_32("\xd1\x80\xd0\xb0\xd0\xb2\xd0\xbd\xd0\xb8\xd0\xbd\xd0\xb0"),
            2518896926u);  // "равнина"
  // The same page's floats, and [nuke]'s mm3hash_float_values (printed to 12 digits there;
  // a float has 9, so equality after rounding to float is the exact check).
  struct Case {
    const char* name;
    double published;
  };
  const Case floats[] = {
      {"torus", -1.54943624832e+30},
      {"hello", 6.0705627102400005616e-17},
      {"cube", -4.08461912519e+15},
      {"sphere", 2.79018604383e+15},
      {"plane", 3.66557617593e-11},
      {"\xd1\x80\xd0\xb0\xd0\xb2\xd0\xbd\xd0\xb8\xd0\xbd\xd0\xb0", -1.3192631212399999468e-25},
      {"m\xc3\xa4"
       "dchen",
       6.2361298211599995797e+25},
  };
  for (const Case& c : floats) {
    EXPECT_EQ(id_of(c.name), static_cast<float>(c.published)) << c.name;
  }
  // Manifest entries (name → hex of the float id) of files other programs wrote.
  struct Entry {
    const char* name;
    const char* hex;
  };
  const Entry manifests[] = {
      // [arnold] special_chars.exr
      {"name containing a \"quote\"  ", "af8bfa09"},
      {"name_containing/slash", "b0a04231"},
      {"\xd1\x80\xd0\xb0\xd0\xb2\xd0\xbd\xd0\xb8\xd0\xbd\xd0\xb0", "9623511e"},
      {"name, with, comma", "62fa4db8"},
      // [arnold] multichannel.exr
      {"ball_asset", "79b62f5e"},
      {"toroidal_asset", "1539c043"},
      {"/obj/box:polygons:1", "9d416418"},
      {"/shop/mat3/standard_surface1", "0247c000"},
      // [sample] cornellBox_CryptoWildcard.0001.exr
      {"rect_[_top", "c1fa3f1f"},
      {"has_*_asterisk", "5def0d04"},
      // [spec] Metadata example manifests
      {"bunny", "13851a76"},
      {"default", "42c9679f"},
      {"bunny_porcelain_mat", "b24b26d4"},
  };
  for (const Entry& e : manifests) {
    EXPECT_EQ(cryptomatte_hex(cryptomatte_name_id_bits(e.name)), e.hex) << e.name;
  }
}

// Cryptomatte 1.2.0 Floating point conversion: exponent fields 0 (zero, denormals) and 255
// (inf, NaN) move to 1 and 254; nothing else changes.
TEST(CryptomatteIds, ConversionKeepsEveryIdFiniteAndNormal) {
  // [pymmh3]: names whose raw hashes have exponent field 0 or 255, raw → converted.
  struct Case {
    const char* name;
    uint32_t raw, converted;
  };
  const Case cases[] = {
      {"object85", 0x802d54beu, 0x80ad54beu},    // exponent 0, negative
      {"object365", 0x0064028fu, 0x00e4028fu},   // exponent 0, positive
      {"object878", 0x7fbea3d3u, 0x7f3ea3d3u},   // exponent 255: raw bits are a NaN
      {"object1221", 0xffd06e74u, 0xff506e74u},  // exponent 255, negative
  };
  for (const Case& c : cases) {
    EXPECT_EQ(murmur_hash3_x86_32(c.name), c.raw) << c.name;
    EXPECT_EQ(cryptomatte_name_id_bits(c.name), c.converted) << c.name;
    EXPECT_TRUE(std::isnormal(id_of(c.name))) << c.name;
  }
  for (uint32_t exponent = 0; exponent < 256; ++exponent) {
    for (const uint32_t rest : {0x00000000u, 0x007fffffu, 0x80000000u, 0x80123456u}) {
      const uint32_t hash = exponent << 23 | rest;
      const uint32_t bits = cryptomatte_id_bits(hash);
      const uint32_t kept = exponent == 0 ? 1 : exponent == 255 ? 254 : exponent;
      EXPECT_EQ(bits, kept << 23 | rest) << std::hex << hash;
      EXPECT_TRUE(std::isnormal(cryptomatte_id_from_bits(bits))) << std::hex << hash;
      EXPECT_EQ(cryptomatte_bits_from_id(cryptomatte_id_from_bits(bits)), bits);
    }
  }
}

// The empty name is a name: MurmurHash3 gives 0, the conversion 0x00800000 = FLT_MIN, which
// is not the background's 0 (Cryptomatte 1.2.0 Hash: "no object ... should be zero").
TEST(CryptomatteIds, EmptyNameHasAnIdDistinctFromTheBackground) {
  EXPECT_EQ(murmur_hash3_x86_32(""), 0u);
  EXPECT_EQ(cryptomatte_name_id_bits(""), 0x00800000u);
  EXPECT_EQ(id_of(""), FLT_MIN);
  EXPECT_NE(id_of(""), 0.0f);
  CryptomatteLayer layer = CryptomatteLayer::create().value();
  EXPECT_EQ(layer.add(""), 0x00800000u);
  EXPECT_EQ(layer.manifest_json(), R"({"":"00800000"})");
}

// Unicode 15.0 3.9 Table 3-8 (U+FFFD for maximal subparts):
//   61 F1 80 80 E1 80 C2 62 80 63 80 BF 64
//   a  [F1 80 80] [E1 80] [C2] b [80] c [80] [BF] d   → each [..] one U+FFFD
TEST(CryptomatteIds, InvalidUtf8IsReplacedPerMaximalSubpart) {
  const std::string r = "\xef\xbf\xbd";
  EXPECT_EQ(to_valid_utf8("\x61\xf1\x80\x80\xe1\x80\xc2\x62\x80\x63\x80\xbf\x64"),
            "a" + r + r + r + "b" + r + "c" + r + r + "d");
  EXPECT_EQ(to_valid_utf8("\xc0\xaf"), r + r);                  // C0 never starts a sequence
  EXPECT_EQ(to_valid_utf8("\xed\xa0\x80"), r + r + r);          // a surrogate, U+D800
  EXPECT_EQ(to_valid_utf8("\xf4\x90\x80\x80"), r + r + r + r);  // above U+10FFFF
  EXPECT_EQ(to_valid_utf8("ab\xe2\x82"), "ab" + r);             // truncated at the end
  EXPECT_EQ(to_valid_utf8(std::string("a\0b", 3)), std::string("a\0b", 3));
  for (const char* valid : {"", "Root/Arm/Hand", "\xd1\x80\xd0\xb0\xd0\xb2\xd0\xbd",
                            "\xf0\x9d\x96\x9a", "\xef\xbf\xbd", "\xf4\x8f\xbf\xbf"}) {
    EXPECT_EQ(to_valid_utf8(valid), valid);
  }
}

// Cryptomatte 1.2.0 String Encoding: "the bytes of the UTF encoding are hashed". A name that
// is not UTF-8 (issue 8's set "Lan\xE7", Latin-1 from an old exporter) is hashed as the
// string the manifest can show, "Lan\uFFFD": a decoder that re-hashes manifest names (Nuke's
// test_manifest) then agrees with the pixels.
TEST(CryptomatteIds, NonUtf8NamesHashAsTheirReplacedForm) {
  EXPECT_EQ(cryptomatte_name_id_bits("Lan\xe7"), 0xcf25dfb3u);  // [pymmh3] of "Lan\uFFFD"
  EXPECT_EQ(cryptomatte_name_id_bits("Lan\xe7"), cryptomatte_name_id_bits("Lan\xef\xbf\xbd"));
  EXPECT_NE(cryptomatte_name_id_bits("Lan\xe7"), cryptomatte_name_id_bits("Lan\xc3\xa7"));
  EXPECT_EQ(murmur_hash3_x86_32("Lan\xe7"), 0xd4677775u);  // the raw bytes: never used
  CryptomatteLayer layer = CryptomatteLayer::create().value();
  layer.add("Lan\xe7");
  const nlohmann::json manifest = nlohmann::json::parse(layer.manifest_json());
  ASSERT_EQ(manifest.size(), 1u);
  EXPECT_EQ(manifest.begin().key(), "Lan\xef\xbf\xbd");
  EXPECT_EQ(manifest.begin().value(), "cf25dfb3");
}

// Cryptomatte 1.2.0 Metadata: the key is the first 7 hex digits of the type name's hash. The
// spec's own example keys (adb0a84 for CryptoAsset, d593dd7 for CryptoObject) are not those
// hashes (d593dd7 is "uCryptoAsset"'s); the files encoders wrote are, and we match them.
TEST(CryptomatteIds, LayerKeysMatchTheFilesEncodersWrote) {
  struct Case {
    const char* type_name;
    const char* key;
  };
  const Case cases[] = {
      {"special_chars", "fbb35e3"},             // [arnold] special_chars.exr
      {"crypto_asset", "28322e9"},              // [arnold] multichannel.exr
      {"crypto_material", "bda530a"},           // [arnold] multichannel.exr
      {"crypto_object", "f834d0a"},             // [arnold] multichannel.exr
      {"uCryptoWildcard", "2ae4678"},           // [sample]
      {"ViewLayer_CryptoMaterial", "5e227b0"},  // [pymmh3]: '.' is refused in our type names
      {"CryptoObject", "3ae39a5"},              // [pymmh3]: MurmurHash3("CryptoObject") = 3ae39a58
  };
  for (const Case& c : cases) {
    EXPECT_EQ(CryptomatteLayer::create(c.type_name).value().key(), c.key) << c.type_name;
  }
  // [blender] keys of layer names with '.', which Blender's view layers use: same hash.
  EXPECT_EQ(cryptomatte_hex(murmur_hash3_x86_32("ViewLayer.CryptoMaterial")).substr(0, 7),
            "c7dbf5e");
  EXPECT_EQ(cryptomatte_hex(murmur_hash3_x86_32("viewlayername.layer1")).substr(0, 7), "87f095e");
  EXPECT_EQ(cryptomatte_hex(murmur_hash3_x86_32(
                                "\xf0\x9d\x96\x9a\xf0\x9d\x96\x93\xf0\x9d\x96\x8e\xf0\x9d\x96\x88"
                                "\xf0\x9d\x96\x94\xf0\x9d\x96\x89\xf0\x9d\x96\x8a.CryptoMaterial"))
                .substr(0, 7),
            "b990b65");
}

TEST(CryptomatteIds, MetadataAndChannelsFollowTheSpecification) {
  CryptomatteLayer layer = CryptomatteLayer::create().value();
  layer.add("Root/Arm");
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"cryptomatte/3ae39a5/name", "CryptoObject"},
      {"cryptomatte/3ae39a5/hash", "MurmurHash3_32"},
      {"cryptomatte/3ae39a5/conversion", "uint32_to_float32"},
      {"cryptomatte/3ae39a5/manifest",
       "{\"Root/Arm\":\"" + cryptomatte_hex(cryptomatte_name_id_bits("Root/Arm")) + "\"}"},
  };
  EXPECT_EQ(layer.metadata(), expected);
  for (const auto& [key, value] : layer.metadata()) EXPECT_LE(key.size(), 30u) << key;
  // Cryptomatte 1.2.0 Channel contents: 00.r = id rank 0, 00.g = its coverage, 00.b = id
  // rank 1, 00.a = its coverage, 01 = ranks 2-3, 02 = ranks 4-5.
  const std::vector<std::string> channels = {
      "CryptoObject00.R", "CryptoObject00.G", "CryptoObject00.B", "CryptoObject00.A",
      "CryptoObject01.R", "CryptoObject01.G", "CryptoObject01.B", "CryptoObject01.A",
      "CryptoObject02.R", "CryptoObject02.G", "CryptoObject02.B", "CryptoObject02.A"};
  EXPECT_EQ(layer.channel_names(), channels);
}

TEST(CryptomatteIds, ManifestIsJsonThatAnyReaderParses) {
  CryptomatteLayer layer = CryptomatteLayer::create().value();
  const std::vector<std::string> names = {
      "zeta",        "Root/Arm/Hand",
      "quote\"d",    "back\\slash",
      "line\nbreak", std::string("nul\0", 4),
      "\x01",        "\xd1\x80\xd0\xb0\xd0\xb2\xd0\xbd\xd0\xb8\xd0\xbd\xd0\xb0",
      "Lan\xe7",     ""};
  for (const std::string& n : names) layer.add(n);
  EXPECT_EQ(layer.add("zeta"), cryptomatte_name_id_bits("zeta"));  // a repeat changes nothing
  EXPECT_EQ(layer.size(), names.size());
  const std::string json = layer.manifest_json();
  // Sorted by bytes, no spaces, escapes only where JSON needs them, '/' as is.
  EXPECT_EQ(json.substr(0, 24), "{\"\":\"00800000\",\"\\u0001\":");
  EXPECT_NE(json.find("\"Root/Arm/Hand\":"), std::string::npos);
  EXPECT_NE(json.find("\"quote\\\"d\":"), std::string::npos);
  EXPECT_NE(json.find("\"back\\\\slash\":"), std::string::npos);
  EXPECT_NE(json.find("\"line\\nbreak\":"), std::string::npos);
  EXPECT_NE(json.find("\"nul\\u0000\":"), std::string::npos);
  const nlohmann::json parsed = nlohmann::json::parse(json);
  ASSERT_EQ(parsed.size(), names.size());
  for (const std::string& n : names) {
    const std::string valid = to_valid_utf8(n);
    ASSERT_TRUE(parsed.contains(valid)) << valid;
    EXPECT_EQ(parsed[valid], cryptomatte_hex(cryptomatte_name_id_bits(n))) << valid;
  }
}

TEST(CryptomatteIds, HashCollisionsAreReported) {
  // [pymmh3]: MurmurHash3("mesh44059") = MurmurHash3("mesh151599") = 08121c0d.
  CryptomatteLayer layer = CryptomatteLayer::create().value();
  layer.add("mesh44059");
  layer.add("mesh44059");
  EXPECT_TRUE(layer.collisions().empty());
  EXPECT_EQ(layer.add("mesh151599"), 0x08121c0du);
  ASSERT_EQ(layer.collisions().size(), 1u);
  EXPECT_EQ(layer.collisions()[0].first, "mesh44059");
  EXPECT_EQ(layer.collisions()[0].second, "mesh151599");
  EXPECT_EQ(layer.collisions()[0].id_bits, 0x08121c0du);
}

// --- Names from a hierarchy ------------------------------------------------------------------

TEST(CryptomatteFramePaths, PathsRunFromTheRootDown) {
  //   3 Root ─┬─ 1 Arm ── 0 Hand     children stored before parents: order does not matter
  //           └─ 4 (unnamed) ── 5 Tip
  //   2 Root                          a second root of the same name
  //   6 Hand                          a root named like a leaf elsewhere
  const std::vector<std::size_t> parents = {1, 3, kNoParent, kNoParent, 3, 4, kNoParent};
  const std::vector<std::string_view> names = {"Hand", "Arm", "Root", "Root", "", "Tip", "Hand"};
  const Expected<std::vector<std::string>> paths = frame_paths(parents, names);
  ASSERT_TRUE(paths.has_value()) << paths.error().message;
  const std::vector<std::string> expected = {"Root/Arm/Hand", "Root/Arm",  "Root", "Root",
                                             "Root/",         "Root//Tip", "Hand"};
  EXPECT_EQ(*paths, expected);
  // Frames 2 and 3 are distinct roots named alike: equal strings, so one id, one matte
  // (Cryptomatte 1.2.0 Names: overlapping strings combine, "an expected and desired behavior").
  EXPECT_EQ(cryptomatte_name_id_bits((*paths)[2]), cryptomatte_name_id_bits((*paths)[3]));

  const std::vector<std::size_t> unnamed_root = {kNoParent, 0};
  const std::vector<std::string_view> arm = {"", "Arm\xe7"};
  const Expected<std::vector<std::string>> raw = frame_paths(unnamed_root, arm);
  ASSERT_TRUE(raw.has_value());
  EXPECT_EQ(*raw, (std::vector<std::string>{"", "/Arm\xe7"}));  // bytes kept; add() replaces
}

// --- The ranking filter ------------------------------------------------------------------------

// Cryptomatte 1.2.0 Ranking Pixel Filter: weights per id summed, normalised by the total
// weight, ranked by coverage. Eight ids in one pixel of 16 samples:
//   id bits  10  20  30  40  50  60  70  80
//   samples   1   4   2   4   1   3   1   0.5 (a half-transparent hit)
//   rank     6?  0   3   1   5?  2   7?  -
// Ties (20 and 40 at 4; 10, 50, 70 at 1) go to the lower id bits: ranks 20, 40, 60, 30, 10, 50.
TEST(CryptomatteRanking, RanksByCoverageThenIdAndKeepsSix) {
  CryptomatteAccumulator acc(4, 16);
  acc.clear(4);
  const std::pair<uint32_t, float> samples[] = {
      {70, 1}, {40, 1}, {20, 1}, {60, 1}, {30, 1}, {20, 1}, {40, 1}, {80, 0.5f}, {50, 1},
      {10, 1}, {20, 1}, {60, 1}, {40, 1}, {30, 1}, {40, 1}, {20, 1}, {60, 1}};
  for (const auto& [id, w] : samples) acc.add(2, id, w);
  EXPECT_EQ(acc.id_count(2), 8);
  const CryptomattePixel p = acc.resolve(2, 1.0f / 16.0f);
  const uint32_t ids[] = {20, 40, 60, 30, 10, 50};
  const float coverage[] = {4, 4, 3, 2, 1, 1};
  for (int r = 0; r < kCryptomatteRanks; ++r) {
    EXPECT_EQ(cryptomatte_bits_from_id(p.ranks[r].id), ids[r]) << r;
    EXPECT_EQ(p.ranks[r].coverage, coverage[r] / 16.0f) << r;
    // values() is the channel order: id, coverage, id, coverage, ...
    EXPECT_EQ(p.values()[2 * r], p.ranks[r].id);
    EXPECT_EQ(p.values()[2 * r + 1], p.ranks[r].coverage);
  }
  EXPECT_EQ(acc.dropped_weight(2), 0.0f);
  // Pixels nothing hit are background: every rank {0, 0}.
  const CryptomattePixel empty = acc.resolve(1, 1.0f / 16.0f);
  for (const CryptomatteRank& r : empty.ranks) {
    EXPECT_EQ(cryptomatte_bits_from_id(r.id), 0u);
    EXPECT_EQ(r.coverage, 0.0f);
  }
  acc.add(1, 99, 0.0f);  // zero weight adds no id
  EXPECT_EQ(acc.id_count(1), 0);
  // The same samples in another order give the same ranks (the weights are exact here).
  CryptomatteAccumulator reversed(1, 16);
  reversed.clear(1);
  for (auto it = std::rbegin(samples); it != std::rend(samples); ++it) {
    reversed.add(0, it->first, it->second);
  }
  const CryptomattePixel q = reversed.resolve(0, 1.0f / 16.0f);
  EXPECT_EQ(std::memcmp(&p, &q, sizeof p), 0);
  // clear() forgets everything.
  acc.clear(4);
  EXPECT_EQ(acc.id_count(2), 0);
  EXPECT_EQ(acc.resolve(2, 1.0f).ranks[0].coverage, 0.0f);
}

// More distinct ids than the pixel holds: the last-ranked entry gives way to a heavier one.
//   capacity 2:  add a=3  b=1  c=2  d=0.5  b=1
//   held        {a3}  {a3 b1}  {a3 c2} (b1 out)  {a3 c2} (d out)  {a3 c2} (b1 out again)
TEST(CryptomatteRanking, OverflowEvictsTheLastRankAndCountsIt) {
  CryptomatteAccumulator acc(1, 2);
  acc.clear(1);
  acc.add(0, 1, 3.0f);
  acc.add(0, 2, 1.0f);
  acc.add(0, 3, 2.0f);
  acc.add(0, 4, 0.5f);
  acc.add(0, 2, 1.0f);
  EXPECT_EQ(acc.id_count(0), 2);
  EXPECT_EQ(acc.dropped_weight(0), 2.5f);
  const CryptomattePixel p = acc.resolve(0, 0.125f);
  EXPECT_EQ(cryptomatte_bits_from_id(p.ranks[0].id), 1u);
  EXPECT_EQ(p.ranks[0].coverage, 0.375f);
  EXPECT_EQ(cryptomatte_bits_from_id(p.ranks[1].id), 3u);
  EXPECT_EQ(p.ranks[1].coverage, 0.25f);
  EXPECT_EQ(p.ranks[2].coverage, 0.0f);
  EXPECT_EQ(cryptomatte_ids_per_pixel(1), 1);
  EXPECT_EQ(cryptomatte_ids_per_pixel(16), 16);
  EXPECT_EQ(cryptomatte_ids_per_pixel(4096), kMaxCryptomatteIdsPerPixel);
}

TEST(CryptomatteRanking, TheHotPathNeverAllocates) {
  CryptomatteAccumulator acc(32 * 32, 16);
  const long before = test_support::allocations();
  float sum = 0.0f;
  for (int tile = 0; tile < 4; ++tile) {
    acc.clear(32 * 32);
    for (int s = 0; s < 16; ++s) {
      for (int i = 0; i < 32 * 32; ++i) acc.add(i, 1 + static_cast<uint32_t>((i + s) % 24), 1.0f);
    }
    for (int i = 0; i < 32 * 32; ++i) sum += acc.resolve(i, 1.0f / 16.0f).ranks[0].coverage;
  }
  EXPECT_EQ(test_support::allocations(), before);
  EXPECT_GT(sum, 0.0f);
}

// --- End to end: a synthetic antialiased image ---------------------------------------------------
//
// Eleven discs (the frame hierarchy below gives their names), drawn front to back:
//   Root/Glass     centre (27.3, 15.1) r 8.2   half transparent (opacity 0.5), in front
//   Root/Arm/Hand  centre (19.6, 11.4) r 6.9   opaque
//   Root/Arm       centre (12.2, 14.7) r 8.9   opaque, behind Hand
//   Root/Lan\xE7   centre (33.5,  4.5) r 3.1   opaque, isolated (a non-UTF-8 name)
//   (unnamed root) centre ( 5.5, 24.5) r 1.3   opaque, isolated (the empty name)
//   Root/Fan/Blade0..5: r 0.2, centres 0.3 from (36.5, 23.5) every 60°, opaque: six ids in
//                  pixel (36, 23), so all three layers CryptoObject00..02 carry ranks
// on a 40 x 28 image with 16 samples per pixel: a 4 x 4 grid of strata, one jittered sample
// in each. A sample's hits carry its layering through transparency: Glass 0.5, then what is
// behind 0.5 x its opacity.

constexpr int kWidth = 40, kHeight = 28, kStrata = 4, kSpp = kStrata * kStrata;

struct Disc {
  glm::vec2 centre;
  float radius;
  float opacity;
  glm::vec3 colour;
  std::size_t frame;
};

struct Synthetic {
  std::vector<std::string> paths;  // frame_paths of the hierarchy
  std::vector<Disc> discs;         // front to back
};

Synthetic synthetic_scene() {
  //   0 Root ─┬─ 1 Arm ── 2 Hand
  //           ├─ 3 Glass
  //           ├─ 4 Lan\xE7
  //           └─ 6 Fan ── 7..12 Blade0..Blade5
  //   5 (unnamed root)
  const std::vector<std::size_t> parents = {kNoParent, 0, 1, 0, 0, kNoParent, 0, 6, 6, 6, 6, 6, 6};
  const std::vector<std::string_view> names = {"Root",   "Arm",    "Hand",   "Glass",  "Lan\xe7",
                                               "",       "Fan",    "Blade0", "Blade1", "Blade2",
                                               "Blade3", "Blade4", "Blade5"};
  Synthetic s;
  s.paths = frame_paths(parents, names).value();
  s.discs = {
      {{27.3f, 15.1f}, 8.2f, 0.5f, {0.1f, 0.2f, 0.9f}, 3},
      {{19.6f, 11.4f}, 6.9f, 1.0f, {0.2f, 0.8f, 0.2f}, 2},
      {{12.2f, 14.7f}, 8.9f, 1.0f, {0.9f, 0.2f, 0.1f}, 1},
      {{33.5f, 4.5f}, 3.1f, 1.0f, {0.8f, 0.8f, 0.1f}, 4},
      {{5.5f, 24.5f}, 1.3f, 1.0f, {0.7f, 0.7f, 0.7f}, 5},
  };
  for (std::size_t blade = 0; blade < 6; ++blade) {
    const float angle = static_cast<float>(blade) * (std::numbers::pi_v<float> / 3.0f);
    const glm::vec2 centre =
        glm::vec2(36.5f, 23.5f) + 0.3f * glm::vec2(std::cos(angle), std::sin(angle));
    s.discs.push_back({centre, 0.2f, 1.0f, glm::vec3(0.1f * static_cast<float>(blade)), 7 + blade});
  }
  return s;
}

// A small integer hash for the jitter (any fixed function would do).
float jitter(uint32_t x, uint32_t y, uint32_t s, uint32_t dim) {
  uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ s * 0xcb1ab31fu ^ dim * 0x165667b1u;
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  h *= 0x297a2d39u;
  h ^= h >> 15;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

glm::vec2 sample_position(int x, int y, int s) {
  const auto ux = static_cast<uint32_t>(x), uy = static_cast<uint32_t>(y);
  const auto us = static_cast<uint32_t>(s);
  return {
      static_cast<float>(x) + (static_cast<float>(s % kStrata) + jitter(ux, uy, us, 0)) / kStrata,
      static_cast<float>(y) + (static_cast<float>(s / kStrata) + jitter(ux, uy, us, 1)) / kStrata};
}

bool inside(const Disc& d, glm::vec2 p) {
  const glm::vec2 v = p - d.centre;
  return v.x * v.x + v.y * v.y < d.radius * d.radius;
}

struct Hit {
  std::size_t frame;
  float weight;
};

// One sample: its hits front to back, and its premultiplied colour.
int trace(const Synthetic& scene, glm::vec2 p, Hit (&hits)[8], glm::vec4& rgba) {
  int n = 0;
  float transmittance = 1.0f;
  rgba = glm::vec4(0.0f);
  for (const Disc& d : scene.discs) {
    if (!inside(d, p)) continue;
    const float w = transmittance * d.opacity;
    hits[n++] = {d.frame, w};
    rgba += glm::vec4(d.colour * w, w);
    transmittance *= 1.0f - d.opacity;
    if (transmittance == 0.0f) break;
  }
  return n;
}

struct Rendered {
  std::vector<glm::vec4> rgba;
  CryptomatteImage crypto;
};

// Renders as the renderer's tile loop does: tiles shared out to `threads` workers, samples
// outermost within a tile, one accumulator per worker reused for every tile.
Rendered render(const Synthetic& scene, CryptomatteLayer& layer, int tile, int threads) {
  std::vector<uint32_t> id_bits_of_frame;
  for (const std::string& path : scene.paths) id_bits_of_frame.push_back(layer.add(path));
  Rendered out;
  out.rgba.assign(static_cast<std::size_t>(kWidth) * kHeight, glm::vec4(0.0f));
  out.crypto.resize(kWidth, kHeight);
  const int tiles_x = (kWidth + tile - 1) / tile, tiles_y = (kHeight + tile - 1) / tile;
  std::atomic<int> next{0};
  auto worker = [&] {
    CryptomatteAccumulator acc(tile * tile, cryptomatte_ids_per_pixel(kSpp));
    std::vector<glm::vec4> sum(static_cast<std::size_t>(tile) * tile);
    for (int t = next++; t < tiles_x * tiles_y; t = next++) {
      const int x0 = (t % tiles_x) * tile, y0 = (t / tiles_x) * tile;
      const int w = std::min(tile, kWidth - x0), h = std::min(tile, kHeight - y0);
      acc.clear(tile * tile);
      std::fill(sum.begin(), sum.end(), glm::vec4(0.0f));
      for (int s = 0; s < kSpp; ++s) {
        for (int y = 0; y < h; ++y) {
          for (int x = 0; x < w; ++x) {
            Hit hits[8];
            glm::vec4 rgba;
            const int n = trace(scene, sample_position(x0 + x, y0 + y, s), hits, rgba);
            sum[static_cast<std::size_t>(y * tile + x)] += rgba;
            for (int k = 0; k < n; ++k) {
              acc.add(y * tile + x, id_bits_of_frame[hits[k].frame], hits[k].weight);
            }
          }
        }
      }
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          const std::size_t o = static_cast<std::size_t>(y0 + y) * kWidth + (x0 + x);
          out.rgba[o] = sum[static_cast<std::size_t>(y * tile + x)] * (1.0f / kSpp);
          out.crypto.pixels[o] = acc.resolve(y * tile + x, 1.0f / kSpp);
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  return out;
}

// The reference the issue names: "that object's coverage from a 1-spp id render". Sample s of
// every pixel, traced alone, is a 1-spp render; the coverage of `frame` at a pixel is the
// mean over the 16 such renders of the weight it has there. No accumulator, no ranking.
std::vector<double> reference_coverage(const Synthetic& scene, std::size_t frame) {
  std::vector<double> coverage(static_cast<std::size_t>(kWidth) * kHeight, 0.0);
  for (int s = 0; s < kSpp; ++s) {
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        Hit hits[8];
        glm::vec4 rgba;
        const int n = trace(scene, sample_position(x, y, s), hits, rgba);
        for (int k = 0; k < n; ++k) {
          if (hits[k].frame == frame) {
            coverage[static_cast<std::size_t>(y) * kWidth + x] += hits[k].weight / double{kSpp};
          }
        }
      }
    }
  }
  return coverage;
}

// How many distinct objects the samples of pixel (x, y) see.
int distinct_ids(const Synthetic& scene, int x, int y) {
  std::vector<std::size_t> seen;
  for (int s = 0; s < kSpp; ++s) {
    Hit hits[8];
    glm::vec4 rgba;
    const int n = trace(scene, sample_position(x, y, s), hits, rgba);
    for (int k = 0; k < n; ++k) {
      if (std::find(seen.begin(), seen.end(), hits[k].frame) == seen.end()) {
        seen.push_back(hits[k].frame);
      }
    }
  }
  return static_cast<int>(seen.size());
}

// Area of the disc (centre c, radius r) inside the box [x0, x1] x [y0, y1], exactly: the
// integral over x of the clipped chord length, split where the chord's ends cross y0 or y1.
double disc_box_area(glm::dvec2 c, double r, double x0, double x1, double y0, double y1) {
  x0 -= c.x, x1 -= c.x, y0 -= c.y, y1 -= c.y;
  const double a = std::max(x0, -r), b = std::min(x1, r);
  if (a >= b) return 0.0;
  auto half_chord = [r](double x) { return std::sqrt(std::max(0.0, r * r - x * x)); };
  // ∫ sqrt(r² - x²) dx
  auto chord_integral = [r](double x) {
    const double t = std::clamp(x / r, -1.0, 1.0);
    return 0.5 * (x * std::sqrt(std::max(0.0, r * r - x * x)) + r * r * std::asin(t));
  };
  std::vector<double> cuts = {a, b};
  for (const double y : {y0, y1}) {
    if (std::abs(y) < r) {
      const double x = std::sqrt(r * r - y * y);
      for (const double cut : {-x, x}) {
        if (cut > a && cut < b) cuts.push_back(cut);
      }
    }
  }
  std::sort(cuts.begin(), cuts.end());
  double area = 0.0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double u = cuts[i], v = cuts[i + 1], m = 0.5 * (u + v);
    const double hm = half_chord(m);
    const bool top_is_chord = hm<y1, bottom_is_chord = -hm> y0;
    if (std::min(y1, hm) <= std::max(y0, -hm)) continue;
    const double top = top_is_chord ? chord_integral(v) - chord_integral(u) : y1 * (v - u);
    const double bottom = bottom_is_chord ? -(chord_integral(v) - chord_integral(u)) : y0 * (v - u);
    area += top - bottom;
  }
  return area;
}

// Strata of pixel (x, y) that the circle passes through: only there can one sample's answer
// differ from the stratum's share of the true area (each by at most 1/spp of the pixel).
int strata_on_the_edge(const Disc& d, int x, int y) {
  int n = 0;
  for (int sy = 0; sy < kStrata; ++sy) {
    for (int sx = 0; sx < kStrata; ++sx) {
      const double x0 = x + static_cast<double>(sx) / kStrata, x1 = x0 + 1.0 / kStrata;
      const double y0 = y + static_cast<double>(sy) / kStrata, y1 = y0 + 1.0 / kStrata;
      const double nx = std::clamp(double{d.centre.x}, x0, x1) - d.centre.x;
      const double ny = std::clamp(double{d.centre.y}, y0, y1) - d.centre.y;
      const double fx = std::max(std::abs(x0 - d.centre.x), std::abs(x1 - d.centre.x));
      const double fy = std::max(std::abs(y0 - d.centre.y), std::abs(y1 - d.centre.y));
      const double nearest = std::hypot(nx, ny), farthest = std::hypot(fx, fy);
      if (nearest < d.radius && d.radius < farthest) ++n;
    }
  }
  return n;
}

// What the file says, as read by OpenImageIO: every channel by name, as float.
struct ExrContents {
  OIIO::ImageSpec spec;
  std::vector<float> pixels;  // spec.nchannels per pixel
  int channel(const std::string& name) const {
    for (int c = 0; c < spec.nchannels; ++c) {
      if (spec.channelnames[static_cast<std::size_t>(c)] == name) return c;
    }
    return -1;
  }
  float at(int x, int y, int c) const {
    return pixels[(static_cast<std::size_t>(y) * spec.width + x) * spec.nchannels + c];
  }
};

ExrContents read_exr(const std::string& path) {
  ExrContents out;
  auto in = OIIO::ImageInput::open(path);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return out;
  out.spec = in->spec();
  out.pixels.resize(static_cast<std::size_t>(out.spec.width) * out.spec.height *
                    out.spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, out.spec.nchannels, OIIO::TypeDesc::FLOAT, out.pixels.data()))
      << in->geterror();
  return out;
}

// The decoder of Cryptomatte 1.2.0 (as Nuke's expression and Blender's node compute it): the
// matte of an id is the sum of the coverage channel of every rank whose id channel equals it.
std::vector<float> extract_matte(const ExrContents& exr, const std::string& type, float id) {
  std::vector<float> matte(static_cast<std::size_t>(exr.spec.width) * exr.spec.height, 0.0f);
  for (int layer = 0; layer < kCryptomatteExrLayers; ++layer) {
    const std::string prefix = type + "0" + std::to_string(layer) + ".";
    const int pairs[2][2] = {{exr.channel(prefix + "R"), exr.channel(prefix + "G")},
                             {exr.channel(prefix + "B"), exr.channel(prefix + "A")}};
    for (const auto& pair : pairs) {
      EXPECT_GE(pair[0], 0);
      EXPECT_GE(pair[1], 0);
      if (pair[0] < 0 || pair[1] < 0) return matte;
      for (int y = 0; y < exr.spec.height; ++y) {
        for (int x = 0; x < exr.spec.width; ++x) {
          if (exr.at(x, y, pair[0]) == id) {
            matte[static_cast<std::size_t>(y) * exr.spec.width + x] += exr.at(x, y, pair[1]);
          }
        }
      }
    }
  }
  return matte;
}

float hex_to_float(const std::string& hex) {
  return cryptomatte_id_from_bits(static_cast<uint32_t>(std::stoul(hex, nullptr, 16)));
}

// The issue's test: "extracting a name's matte from the file reproduces that object's
// coverage from a 1-spp id render within 1/spp at every pixel". Here no pixel sees more than
// six ids (pixel (36, 23) sees exactly six), so nothing is truncated and the agreement is exact
// up to float rounding.
TEST(CryptomatteExr, ExtractedMattesReproduceTheCoverageOfOneSampleIdRenders) {
  TempDir dir;
  const Synthetic scene = synthetic_scene();
  CryptomatteLayer layer = CryptomatteLayer::create().value();
  const Rendered image = render(scene, layer, 16, 2);
  const std::string path = dir.file("discs.exr");
  const Expected<void> written =
      write_cryptomatte_exr(path, kWidth, kHeight, image.rgba, layer, image.crypto);
  ASSERT_TRUE(written.has_value()) << written.error().message;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"discs.exr"});  // no temporary left

  const ExrContents exr = read_exr(path);
  ASSERT_EQ(exr.spec.width, kWidth);
  ASSERT_EQ(exr.spec.height, kHeight);
  ASSERT_EQ(exr.spec.nchannels, 4 + kCryptomatteChannels);
  for (const std::string& name : layer.channel_names()) {
    const int c = exr.channel(name);
    ASSERT_GE(c, 0) << name;
    EXPECT_EQ(exr.spec.channelformat(c), OIIO::TypeDesc::FLOAT) << name;
  }
  for (const char* name : {"R", "G", "B", "A"}) {
    ASSERT_GE(exr.channel(name), 0) << name;
    EXPECT_EQ(exr.spec.channelformat(exr.channel(name)), OIIO::TypeDesc::HALF) << name;
  }
  for (const auto& [key, value] : layer.metadata()) {
    EXPECT_EQ(exr.spec.get_string_attribute(key), value) << key;
  }

  int most_ids = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) most_ids = std::max(most_ids, distinct_ids(scene, x, y));
  }
  ASSERT_EQ(most_ids, kCryptomatteRanks);
  ASSERT_EQ(distinct_ids(scene, 36, 23), kCryptomatteRanks);
  EXPECT_GT(exr.at(36, 23, exr.channel("CryptoObject02.A")), 0.0f);  // rank 5 is in the file

  // Names as a compositor sees them: from the manifest in the header.
  const nlohmann::json manifest =
      nlohmann::json::parse(exr.spec.get_string_attribute("cryptomatte/3ae39a5/manifest"));
  ASSERT_EQ(manifest.size(), scene.paths.size());
  const float tolerance = 1.0f / kSpp;
  for (std::size_t frame = 0; frame < scene.paths.size(); ++frame) {
    const std::string name = to_valid_utf8(scene.paths[frame]);
    ASSERT_TRUE(manifest.contains(name)) << name;
    const float id = hex_to_float(manifest[name].get<std::string>());
    EXPECT_EQ(id, id_of(name)) << name;  // the manifest agrees with re-hashing the name
    const std::vector<float> matte = extract_matte(exr, "CryptoObject", id);
    const std::vector<double> expected = reference_coverage(scene, frame);
    double worst = 0.0, total = 0.0;
    for (std::size_t i = 0; i < matte.size(); ++i) {
      worst = std::max(worst, std::abs(matte[i] - expected[i]));
      total += expected[i];
      ASSERT_LE(std::abs(matte[i] - expected[i]), tolerance)
          << name << " at pixel (" << i % kWidth << ", " << i / kWidth << ")";
    }
    EXPECT_LE(worst, 1e-6) << name;
    RecordProperty("worst_error_frame_" + std::to_string(frame), std::to_string(worst));
    // Root (0) and Root/Fan (6) own no disc; every other frame shows up.
    if (frame == 0 || frame == 6) {
      EXPECT_EQ(total, 0.0) << name;
    } else {
      EXPECT_GE(total, frame > 6 ? 1.0 / kSpp : 1.0) << name;
    }
  }
  // An id no pixel holds extracts nothing.
  for (float v : extract_matte(exr, "CryptoObject", id_of("Root/Leg"))) ASSERT_EQ(v, 0.0f);
  // Every hit is an object here, so a pixel's coverages add up to its alpha.
  const int a = exr.channel("A");
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      float sum = 0.0f;
      for (int r = 0; r < kCryptomatteRanks; ++r) {
        sum += image.crypto.pixels[static_cast<std::size_t>(y) * kWidth + x].ranks[r].coverage;
      }
      ASSERT_NEAR(sum, exr.at(x, y, a), 1e-3) << x << ", " << y;  // alpha is half
    }
  }
}

// The isolated opaque discs against their exact area per pixel: a sample can only be wrong
// in a stratum the circle crosses, so |matte - area| <= (such strata) / spp, and the matte's
// sum is the disc's area within the same total.
TEST(CryptomatteExr, IsolatedDiscsMatchTheirExactAreaWithinTheStratificationBound) {
  TempDir dir;
  const Synthetic scene = synthetic_scene();
  CryptomatteLayer layer = CryptomatteLayer::create().value();
  const Rendered image = render(scene, layer, 8, 1);
  const std::string path = dir.file("discs.exr");
  ASSERT_TRUE(
      write_cryptomatte_exr(path, kWidth, kHeight, image.rgba, layer, image.crypto).has_value());
  const ExrContents exr = read_exr(path);
  for (const std::size_t disc : {3u, 4u}) {  // Root/Lan\xE7 and the unnamed root
    const Disc& d = scene.discs[disc];
    const std::vector<float> matte =
        extract_matte(exr, "CryptoObject", id_of(scene.paths[d.frame]));
    double sum = 0.0, worst_pixel = 0.0;
    int edge_strata = 0;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const double area = disc_box_area(d.centre, d.radius, x, x + 1.0, y, y + 1.0);
        const int edge = strata_on_the_edge(d, x, y);
        const float m = matte[static_cast<std::size_t>(y) * kWidth + x];
        ASSERT_LE(std::abs(m - area), edge / double{kSpp} + 1e-6)
            << scene.paths[d.frame] << " at (" << x << ", " << y << ")";
        sum += m;
        edge_strata += edge;
        worst_pixel = std::max(worst_pixel, std::abs(m - area));
      }
    }
    const double disc_area = std::numbers::pi * d.radius * d.radius;
    EXPECT_LE(std::abs(sum - disc_area), edge_strata / double{kSpp});
    RecordProperty("area_error_disc_" + std::to_string(disc), std::to_string(sum - disc_area));
    RecordProperty("worst_pixel_error_disc_" + std::to_string(disc), std::to_string(worst_pixel));
    RecordProperty("area_bound_disc_" + std::to_string(disc),
                   std::to_string(edge_strata / double{kSpp}));
    EXPECT_LT(std::abs(sum - disc_area), 0.02 * disc_area) << "the bound is not vacuous";
  }
  // The exact area itself, on a box holding the whole disc and on a quarter of it.
  EXPECT_NEAR(disc_box_area({0.0, 0.0}, 2.0, -3, 3, -3, 3), 4.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(disc_box_area({0.0, 0.0}, 2.0, 0, 3, 0, 3), std::numbers::pi, 1e-12);
  EXPECT_NEAR(disc_box_area({0.0, 0.0}, 2.0, -1, 1, -1, 1), 4.0, 1e-12);
}

// Images are a function of the samples alone: tiles of 16 on one worker and tiles of 8 on
// three give the same bits (README: never of thread count).
TEST(CryptomatteExr, RanksDoNotDependOnTilesOrThreads) {
  const Synthetic scene = synthetic_scene();
  CryptomatteLayer one = CryptomatteLayer::create().value();
  CryptomatteLayer three = CryptomatteLayer::create().value();
  const Rendered a = render(scene, one, 16, 1);
  const Rendered b = render(scene, three, 8, 3);
  ASSERT_EQ(a.crypto.pixels.size(), b.crypto.pixels.size());
  EXPECT_EQ(std::memcmp(a.crypto.pixels.data(), b.crypto.pixels.data(),
                        a.crypto.pixels.size() * sizeof(CryptomattePixel)),
            0);
  EXPECT_EQ(one.manifest_json(), three.manifest_json());
}

std::string run(const std::string& command, const TempDir& dir) {
  const std::string log = dir.file("tool.log");
  const std::string line = command + " > \"" + log + "\" 2>&1";
  EXPECT_EQ(std::system(line.c_str()), 0) << line << "\n" << read_bytes(log);
  return read_bytes(log);
}

// What users see: OIIO's iinfo and oiiotool list the channels as float (RGBA half) and show
// the four cryptomatte attributes.
TEST(CryptomatteExr, OiioToolsShowFloatChannelsAndTheMetadata) {
  TempDir dir;
  const Synthetic scene = synthetic_scene();
  CryptomatteLayer layer = CryptomatteLayer::create().value();
  const Rendered image = render(scene, layer, 16, 1);
  const std::string path = dir.file("discs.exr");
  ASSERT_TRUE(
      write_cryptomatte_exr(path, kWidth, kHeight, image.rgba, layer, image.crypto).has_value());
  for (const std::string& tool :
       {std::string(XANIM_IINFO) + " -v", std::string(XANIM_OIIOTOOL) + " --info -v"}) {
    const std::string out = run(tool + " \"" + path + "\"", dir);
    EXPECT_NE(out.find("40 x   28, 16 channel"), std::string::npos) << tool << "\n" << out;
    for (const char* rgba : {"R (half)", "G (half)", "B (half)", "A (half)"}) {
      EXPECT_NE(out.find(rgba), std::string::npos) << tool << ": " << rgba << "\n" << out;
    }
    for (const std::string& name : layer.channel_names()) {
      EXPECT_NE(out.find(name + " (float)"), std::string::npos) << tool << ": " << name;
    }
    EXPECT_NE(out.find("cryptomatte/3ae39a5/name: \"CryptoObject\""), std::string::npos) << out;
    EXPECT_NE(out.find("cryptomatte/3ae39a5/hash: \"MurmurHash3_32\""), std::string::npos);
    EXPECT_NE(out.find("cryptomatte/3ae39a5/conversion: \"uint32_to_float32\""), std::string::npos);
    // iinfo escapes the quotes inside the manifest string, oiiotool does not.
    const std::size_t manifest = out.find("cryptomatte/3ae39a5/manifest: \"{");
    ASSERT_NE(manifest, std::string::npos) << out;
    const std::string line = out.substr(manifest, out.find('\n', manifest) - manifest);
    for (const char* entry : {"00800000", "Root/Arm/Hand", "85bb8b9b", "Root/Lan\xef\xbf\xbd"}) {
      EXPECT_NE(line.find(entry), std::string::npos) << tool << ": " << entry << "\n" << line;
    }
  }
}

// --- Through the renderer ---------------------------------------------------------------------
//
// The renderer's own Cryptomatte (RenderSettings::aov_cryptomatte), written by write_exr:
//   Root/Ball   sphere r 0.5 at (-0.35, 0, 0.3)          opaque
//   Root/Box    unit cube turned 0.7 rad, at (0.4, 0, 0.4) opaque, overlapping the ball
//   Root/Veil   quad, half size 0.45, at (0.2, 0.25, -0.2) opacity 0.4, in front of both
//   (none)      sphere r 0.3 at (0.9, 0.55, 0)           opaque, no Cryptomatte id
// over a shadow-catching ground at y = -0.6 (not an object), seen from z = -3.5.
struct RenderedScene {
  Scene scene;
  Camera camera;
  std::vector<std::string> names;  // instance i's name ("" = not named)
};

RenderedScene crypto_scene() {
  Expected<Scene> made = Scene::create(test::shared_device());
  EXPECT_TRUE(made.has_value());
  Scene& scene = *made;
  MeshData veil = test::quad(0.45f);
  veil.materials = {Material{}};
  veil.materials[0].diffuse = glm::vec4(0.9f, 0.3f, 0.3f, 0.4f);
  veil.materials[0].alpha_blend = true;
  const MeshId ball = *scene.add_mesh(test::uv_sphere(0.5f, 24, 48));
  const MeshId box = *scene.add_mesh(test::cube());
  const MeshId quad = *scene.add_mesh(veil);
  const MeshId other = *scene.add_mesh(test::uv_sphere(0.3f, 16, 32));
  const glm::mat4 identity(1.0f);
  EXPECT_TRUE(scene.add_instance(ball, glm::translate(identity, {-0.35f, 0.0f, 0.3f}), 1));
  EXPECT_TRUE(scene.add_instance(
      box, glm::rotate(glm::translate(identity, {0.4f, 0.0f, 0.4f}), 0.7f, {1.0f, 1.0f, 0.0f}), 2));
  EXPECT_TRUE(scene.add_instance(quad, glm::translate(identity, {0.2f, 0.25f, -0.2f}), 3));
  EXPECT_TRUE(scene.add_instance(other, glm::translate(identity, {0.9f, 0.55f, 0.0f}), 4));
  RenderedScene out{std::move(scene), Camera{}, {"Root/Ball", "Root/Box", "Root/Veil", ""}};
  for (InstanceId i = 0; i < 3; ++i) {
    EXPECT_TRUE(out.scene.set_cryptomatte_id(i, cryptomatte_name_id_bits(out.names[i])));
  }
  EXPECT_TRUE(out.scene.commit().has_value());
  out.camera.from = glm::vec3(0.0f, 0.0f, -3.5f);
  out.camera.to = glm::vec3(0.0f);
  out.camera.vertical_fov_deg = 40.0f;
  return out;
}

RenderSettings crypto_settings(int spp) {
  RenderSettings s = test::plain_settings(48, 32, spp);
  s.ground.mode = GroundMode::shadow_catcher;
  s.ground.height = -0.6f;
  s.aov_cryptomatte = true;
  return s;
}

std::shared_ptr<const CryptomatteLayer> layer_of(const RenderedScene& r) {
  CryptomatteLayer layer = CryptomatteLayer::create().value();
  for (const std::string& name : r.names) {
    if (!name.empty()) layer.add(name);
  }
  return std::make_shared<const CryptomatteLayer>(std::move(layer));
}

// Scene::set_cryptomatte_id takes Cryptomatte ids or 0, for instances that exist.
TEST(CryptomatteRender, SceneRefusesBitsThatAreNoIdAndUnknownInstances) {
  RenderedScene r = crypto_scene();
  EXPECT_TRUE(r.scene.set_cryptomatte_id(3, 0).has_value());
  EXPECT_FALSE(r.scene.set_cryptomatte_id(4, cryptomatte_name_id_bits("x")).has_value());
  for (const uint32_t bad : {0x00000001u, 0x007fffffu, 0x7f800000u, 0xffc00000u}) {
    const Expected<void> s = r.scene.set_cryptomatte_id(0, bad);
    ASSERT_FALSE(s.has_value()) << cryptomatte_hex(bad);
    EXPECT_NE(s.error().message.find(cryptomatte_hex(bad)), std::string::npos) << s.error().message;
  }
  EXPECT_TRUE(r.scene.committed());  // ids are no Embree change
}

// The issue's test, through the renderer and the EXR writer: the matte a decoder extracts by
// name from the file equals that object's coverage from 1-spp id renders (trace_pixel traces
// sample s of a pixel alone, with single rays, and reports its object) within 1/spp at every
// pixel. The render uses the CPU's widest packets: where a packet and a single ray round a
// grazing hit differently, one sample may change object, hence 1/spp rather than 0.
TEST(CryptomatteRender, ExtractedMattesReproduceOneSampleIdRendersOfTheRenderer) {
  TempDir dir;
  const RenderedScene r = crypto_scene();
  const int spp = 9;
  const RenderSettings s = crypto_settings(spp);
  const Framebuffer fb = test::render_or_die(r.scene, r.camera, s, 2);
  ExrOptions options;
  options.cryptomatte = layer_of(r);
  const std::string path = dir.file("render.exr");
  const Expected<void> written = write_exr(path, fb, options);
  ASSERT_TRUE(written.has_value()) << written.error().message;

  const ExrContents exr = read_exr(path);
  ASSERT_EQ(exr.spec.nchannels, 4 + kCryptomatteChannels);
  const nlohmann::json manifest =
      nlohmann::json::parse(exr.spec.get_string_attribute("cryptomatte/3ae39a5/manifest"));
  EXPECT_EQ(manifest.size(), 3u);  // the unnamed instance is in no matte
  std::vector<std::vector<float>> mattes;
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(manifest.contains(r.names[i])) << manifest.dump();
    mattes.push_back(
        extract_matte(exr, "CryptoObject", hex_to_float(manifest[r.names[i]].get<std::string>())));
  }
  const float tolerance = 1.0f / static_cast<float>(spp);
  long exact = 0, pixels = 0;
  double covered[3] = {0.0, 0.0, 0.0};
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const Expected<std::vector<SampleTrace>> samples = trace_pixel(r.scene, r.camera, s, 2, x, y);
      ASSERT_TRUE(samples.has_value());
      ASSERT_EQ(samples->size(), static_cast<std::size_t>(spp));
      const std::size_t o = static_cast<std::size_t>(y) * s.width + x;
      float sum = 0.0f;
      for (std::size_t i = 0; i < 3; ++i) {
        const uint32_t bits = cryptomatte_name_id_bits(r.names[i]);
        int hits = 0;
        for (const SampleTrace& t : *samples) hits += t.cryptomatte_id_bits == bits ? 1 : 0;
        const float expected = static_cast<float>(hits) / static_cast<float>(spp);
        ASSERT_LE(std::abs(mattes[i][o] - expected), tolerance + 1e-6f)
            << r.names[i] << " at (" << x << ", " << y << ")";
        exact += std::abs(mattes[i][o] - expected) <= 1e-6f ? 1 : 0;
        covered[i] += expected;
        sum += mattes[i][o];
      }
      ++pixels;
      // The unnamed sphere and the ground's shadow have alpha but no matte.
      ASSERT_LE(sum, exr.at(x, y, exr.channel("A")) + 2e-3f) << x << ", " << y;
    }
  }
  RecordProperty("exact_matte_values", std::to_string(exact) + " of " + std::to_string(3 * pixels));
  EXPECT_GE(exact, 3 * pixels - 6);  // packets and single rays disagree on a few samples at most
  for (std::size_t i = 0; i < 3; ++i) EXPECT_GT(covered[i], 20.0) << r.names[i];  // all visible
}

// Cryptomatte ranks are as deterministic as the colour: any thread count and tile size gives
// the same bits (the per-thread accumulators are reused across tiles in whatever order).
TEST(CryptomatteRender, RanksAreBitIdenticalForAnyThreadCountAndTileSize) {
  const RenderedScene r = crypto_scene();
  RenderSettings s = crypto_settings(5);
  s.threads = 1;
  s.tile_size = 16;
  const Framebuffer reference = test::render_or_die(r.scene, r.camera, s, 9);
  for (const int threads : {2, 3}) {
    for (const int tile : {4, 8, 32}) {
      s.threads = threads;
      s.tile_size = tile;
      const Framebuffer fb = test::render_or_die(r.scene, r.camera, s, 9);
      ASSERT_EQ(fb.cryptomatte.pixels.size(), reference.cryptomatte.pixels.size());
      EXPECT_EQ(std::memcmp(fb.cryptomatte.pixels.data(), reference.cryptomatte.pixels.data(),
                            fb.cryptomatte.pixels.size() * sizeof(CryptomattePixel)),
                0)
          << threads << " threads, tile " << tile;
    }
  }
}

// No allocation per sample or per tile: a render's allocations do not grow with the samples
// (the accumulators are made once per worker thread and the tile scratch lives on the stack).
TEST(CryptomatteRender, AllocationsDoNotGrowWithSamples) {
  const RenderedScene r = crypto_scene();
  auto allocations = [&](int spp) {
    RenderSettings s = crypto_settings(spp);
    s.threads = 1;
    Framebuffer fb;
    (void)render(r.scene, r.camera, s, 0, fb);  // the framebuffer's own vectors
    const long before = test_support::allocations();
    EXPECT_TRUE(render(r.scene, r.camera, s, 0, fb).has_value());
    return test_support::allocations() - before;
  };
  const long few = allocations(2), many = allocations(36);
  EXPECT_EQ(few, many);
  RecordProperty("allocations_per_render", std::to_string(many));
}

// What users see, on a rendered frame with every AOV: iinfo lists the layer's channels as
// float and the four cryptomatte attributes and what Z means; oiiotool --ch keeps the
// channels it is asked for and the header with them, as a compositor's shuffle does.
TEST(CryptomatteRender, OiioToolsReadTheLayerAndItsMetadata) {
  TempDir dir;
  const RenderedScene r = crypto_scene();
  RenderSettings s = crypto_settings(4);
  s.aov_depth = s.aov_normal = true;
  const Framebuffer fb = test::render_or_die(r.scene, r.camera, s, 0);
  ExrOptions options;
  options.cryptomatte = layer_of(r);
  const std::string path = dir.file("frame.exr");
  ASSERT_TRUE(write_exr(path, fb, options).has_value());
  const std::string info = run(std::string(XANIM_IINFO) + " -v \"" + path + "\"", dir);
  EXPECT_NE(info.find("48 x   32, 20 channel"), std::string::npos) << info;
  for (const std::string& name : options.cryptomatte->channel_names()) {
    EXPECT_NE(info.find(name + " (float)"), std::string::npos) << name << "\n" << info;
  }
  EXPECT_NE(info.find("Z (float)"), std::string::npos) << info;
  EXPECT_NE(info.find("cryptomatte/3ae39a5/name: \"CryptoObject\""), std::string::npos) << info;
  EXPECT_NE(info.find("cryptomatte/3ae39a5/hash: \"MurmurHash3_32\""), std::string::npos);
  EXPECT_NE(info.find("cryptomatte/3ae39a5/conversion: \"uint32_to_float32\""), std::string::npos);
  EXPECT_NE(info.find("cryptomatte/3ae39a5/manifest: \"{"), std::string::npos) << info;
  EXPECT_NE(info.find("Root/Ball"), std::string::npos) << info;
  EXPECT_NE(info.find("xanim:Z: \"view-axis depth"), std::string::npos) << info;

  const std::string shuffled = dir.file("crypto00.exr");
  run(std::string(XANIM_OIIOTOOL) + " \"" + path +
          "\" --ch CryptoObject00.R,CryptoObject00.G,CryptoObject00.B,CryptoObject00.A -o \"" +
          shuffled + "\"",
      dir);
  const std::string sub = run(std::string(XANIM_IINFO) + " -v \"" + shuffled + "\"", dir);
  // Every channel float: iinfo says so once and lists the names alone.
  EXPECT_NE(sub.find("48 x   32, 4 channel, float openexr"), std::string::npos) << sub;
  EXPECT_NE(sub.find("channel list: CryptoObject00.R, CryptoObject00.G, CryptoObject00.B, "
                     "CryptoObject00.A"),
            std::string::npos)
      << sub;
  EXPECT_NE(sub.find("cryptomatte/3ae39a5/manifest"), std::string::npos) << sub;
  // The ids survive the round trip through oiiotool bit for bit.
  const ExrContents original = read_exr(path), copy = read_exr(shuffled);
  const int id = original.channel("CryptoObject00.R");
  long named = 0;
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 48; ++x) {
      const float a = original.at(x, y, id), b = copy.at(x, y, copy.channel("CryptoObject00.R"));
      ASSERT_EQ(cryptomatte_bits_from_id(a), cryptomatte_bits_from_id(b)) << x << ", " << y;
      named += a != 0.0f ? 1 : 0;
    }
  }
  EXPECT_GT(named, 100);
}
}  // namespace
}  // namespace xanim::render
