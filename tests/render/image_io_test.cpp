// SPDX-License-Identifier: MIT
#include "render/image_io.h"

#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <Imath/ImathMatrix.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "render_test_util.h"

namespace xanim::render {
namespace {

Framebuffer small_frame(bool aovs) {
  Framebuffer fb;
  fb.width = 4;
  fb.height = 2;
  for (int i = 0; i < 8; ++i) fb.rgba.emplace_back(0.125f * i, 0.5f, 1.0f, i % 2 ? 1.0f : 0.5f);
  if (aovs) {
    for (int i = 0; i < 8; ++i) {
      fb.depth.push_back(i == 3 ? INFINITY : 1.5f + i);
      fb.normal.emplace_back(0.0f, 1.0f, i == 0 ? -1.0f : 0.0f);
      fb.id.push_back(i == 5 ? kNoInstanceId : static_cast<uint32_t>(100 + i));
    }
  }
  return fb;
}

TEST(ImageIoValidity, UnwritableDestinationsFailClearlyAndLeaveNothing) {
  test::TempDir dir;
  const Framebuffer fb = small_frame(false);
  Expected<void> s = write_exr(dir.file("missing/sub/out.exr"), fb);
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find("does not exist"), std::string::npos) << s.error().message;

  { std::ofstream(dir.file("plain_file")) << "x"; }
  s = write_png(dir.file("plain_file/out.png"), fb);
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find("is not a folder"), std::string::npos) << s.error().message;

  std::filesystem::create_directory(dir.file("taken.exr"));
  s = write_exr(dir.file("taken.exr"), fb);
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find("is a folder"), std::string::npos) << s.error().message;

  EXPECT_FALSE(write_exr("", fb).has_value());
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"plain_file", "taken.exr"}));

  // /proc refuses new files even for root: the failure comes from the encoder opening the
  // temporary, after every up-front check passed.
  for (const std::string path : {"/proc/xanim_render_test.exr", "/proc/xanim_render_test.png"}) {
    s = path.back() == 'r' ? write_exr(path, fb) : write_png(path, fb);
    ASSERT_FALSE(s.has_value()) << path;
    EXPECT_NE(s.error().message.find(path), std::string::npos) << s.error().message;
    EXPECT_FALSE(std::filesystem::exists(path));
  }

  if (::geteuid() != 0) {
    // Permissions do not stop root, so this part only runs for ordinary users.
    std::filesystem::create_directory(dir.file("locked"));
    std::filesystem::permissions(dir.file("locked"), std::filesystem::perms::owner_read |
                                                         std::filesystem::perms::owner_exec);
    s = write_exr(dir.file("locked/out.exr"), fb);
    EXPECT_FALSE(s.has_value());
    EXPECT_NE(s.error().message.find("locked/out.exr"), std::string::npos) << s.error().message;
    std::filesystem::permissions(dir.file("locked"), std::filesystem::perms::owner_all);
    EXPECT_TRUE(std::filesystem::is_empty(dir.file("locked")));
  }
}

TEST(ImageIoValidity, BadFramesAndMetadataAreRejected) {
  test::TempDir dir;
  Framebuffer fb = small_frame(true);
  fb.depth.pop_back();
  EXPECT_NE(write_exr(dir.file("a.exr"), fb).error().message.find("depth"), std::string::npos);
  fb = small_frame(false);
  fb.width = 0;
  EXPECT_FALSE(write_png(dir.file("a.png"), fb).has_value());
  const auto bad_meta = [&](Metadata meta, const std::string& fragment) {
    ExrOptions o;
    o.metadata = std::move(meta);
    const Expected<void> st = write_exr(dir.file("a.exr"), small_frame(false), o);
    ASSERT_FALSE(st.has_value());
    EXPECT_NE(st.error().message.find(fragment), std::string::npos) << st.error().message;
  };
  bad_meta({{"", 1}}, "empty");
  bad_meta({{"channels", "x"}}, "reserved");
  bad_meta({{"worldToNDC", 1.0}}, "reserved");
  bad_meta({{"take", 1}, {"take", 2}}, "twice");
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ImageIoAtomic, FailedWriteRemovesTheTemporaryAndKeepsTheOldFile) {
  test::TempDir dir;
  const std::string path = dir.file("frame.exr");
  { std::ofstream(path) << "previous"; }
  std::string seen_temporary;
  const Expected<void> s = write_atomically(path, [&](const std::string& temporary) {
    seen_temporary = temporary;
    std::ofstream(temporary) << "half a fi";  // a partial file, then failure
    return unexpected("encoder gave up");
  });
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().message, "encoder gave up");
  // The temporary lived next to the target, hidden, with the same extension.
  EXPECT_EQ(std::filesystem::path(seen_temporary).parent_path(), dir.path());
  EXPECT_EQ(std::filesystem::path(seen_temporary).filename().string().front(), '.');
  EXPECT_EQ(std::filesystem::path(seen_temporary).extension(), ".exr");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"frame.exr"});
  EXPECT_EQ(test::read_bytes(path), "previous");
  // A successful write replaces the file and leaves no temporary behind.
  ASSERT_TRUE(write_exr(path, small_frame(false)).has_value());
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"frame.exr"});
  EXPECT_NE(test::read_bytes(path), "previous");
}

TEST(ImageIoExr, ReadsBackChannelsPixelsAndMetadata) {
  test::TempDir dir;
  const std::string path = dir.file("f.exr");
  const Framebuffer fb = small_frame(true);
  Camera cam;
  cam.from = glm::vec3(1, 2, -5);
  ExrOptions o;
  set_camera_matrices(o, cam, fb.width, fb.height);
  o.metadata = {{"xanim:frame", 12}, {"xanim:time_s", 0.5}, {"xanim:animation", "Walk"}};
  ASSERT_TRUE(write_exr(path, fb, o).has_value());

  Imf::InputFile in(path.c_str());
  const Imf::Header& h = in.header();
  std::vector<std::string> names;
  for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
    names.emplace_back(it.name());
  }
  EXPECT_EQ(names, (std::vector<std::string>{"A", "B", "G", "N.X", "N.Y", "N.Z", "R", "Z", "id"}));
  EXPECT_EQ(h.channels().findChannel("R")->type, Imf::HALF);
  EXPECT_EQ(h.channels().findChannel("Z")->type, Imf::FLOAT);
  EXPECT_EQ(h.channels().findChannel("id")->type, Imf::UINT);
  EXPECT_EQ(h.typedAttribute<Imf::IntAttribute>("xanim:frame").value(), 12);
  EXPECT_EQ(h.typedAttribute<Imf::DoubleAttribute>("xanim:time_s").value(), 0.5);
  EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("xanim:animation").value(), "Walk");
  EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("software").value(), "xanim");
  ASSERT_TRUE(Imf::hasWorldToCamera(h));
  ASSERT_TRUE(Imf::hasWorldToNDC(h));
  // Row-vector convention: a world point times worldToCamera gives the camera-space point.
  const Imath::V3f eye_in_camera = Imath::V3f(1, 2, -5) * Imf::worldToCamera(h);
  EXPECT_NEAR(eye_in_camera.length(), 0.0f, 1e-5f);
  const Imath::V3f target = Imath::V3f(0, 0, 0) * Imf::worldToCamera(h);
  EXPECT_NEAR(target.z, glm::length(cam.from), 1e-4f);
  const Imath::V3f ndc = Imath::V3f(0, 0, 0) * Imf::worldToNDC(h);  // divides by w
  EXPECT_NEAR(ndc.x, 0.5f, 1e-5f);
  EXPECT_NEAR(ndc.y, 0.5f, 1e-5f);

  std::vector<float> r(8), z(8);
  std::vector<uint32_t> id(8);
  Imf::FrameBuffer read;
  read.insert("R", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(r.data()), 4, 16));
  read.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(z.data()), 4, 16));
  read.insert("id", Imf::Slice(Imf::UINT, reinterpret_cast<char*>(id.data()), 4, 16));
  in.setFrameBuffer(read);
  in.readPixels(0, 1);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(r[i], fb.rgba[i].r);  // multiples of 1/8 are exact in half
    EXPECT_EQ(z[i], fb.depth[i]);
    EXPECT_EQ(id[i], fb.id[i]);
  }
}

// read_exr: every failure names the file; a missing A reads as opaque; AOVs are dropped.
TEST(ImageIoExrRead, BadFilesNameTheFile) {
  test::TempDir dir;
  auto missing = read_exr(dir.file("none.exr"));
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("cannot read \"" + dir.file("none.exr") + "\""),
            std::string::npos)
      << missing.error().message;
  { std::ofstream(dir.file("text.exr")) << "not an image"; }
  auto text = read_exr(dir.file("text.exr"));
  ASSERT_FALSE(text.has_value());
  EXPECT_NE(text.error().message.find(dir.file("text.exr")), std::string::npos)
      << text.error().message;
  // A truncated EXR: the header survives, the pixels do not.
  ASSERT_TRUE(write_exr(dir.file("whole.exr"), small_frame(false)).has_value());
  const std::string bytes = test::read_bytes(dir.file("whole.exr"));
  { std::ofstream(dir.file("cut.exr"), std::ios::binary) << bytes.substr(0, bytes.size() / 2); }
  auto cut = read_exr(dir.file("cut.exr"));
  ASSERT_FALSE(cut.has_value());
  EXPECT_NE(cut.error().message.find(dir.file("cut.exr")), std::string::npos)
      << cut.error().message;
}

TEST(ImageIoExrRead, ReadsBackWhatWriteExrWrote) {
  test::TempDir dir;
  // Every value is a multiple of 1/8 in [0, 1]: exact in half, so the round trip is exact.
  const Framebuffer fb = small_frame(true);
  ASSERT_TRUE(write_exr(dir.file("f.exr"), fb).has_value());
  auto back = read_exr(dir.file("f.exr"));
  ASSERT_TRUE(back.has_value()) << back.error().message;
  EXPECT_EQ(back->width, 4);
  EXPECT_EQ(back->height, 2);
  ASSERT_EQ(back->rgba.size(), fb.rgba.size());
  for (std::size_t i = 0; i < fb.rgba.size(); ++i) EXPECT_EQ(back->rgba[i], fb.rgba[i]) << i;
  EXPECT_TRUE(back->depth.empty() && back->normal.empty() && back->id.empty());

  // No alpha channel: opaque. Written with OpenImageIO, an independent writer.
  const std::string rgb = dir.file("rgb.exr");
  {
    auto out = OIIO::ImageOutput::create(rgb);
    ASSERT_TRUE(out);
    const float pixels[2 * 3] = {0.25f, 0.5f, 0.75f, 1.0f, 0.0f, 0.125f};
    ASSERT_TRUE(out->open(rgb, OIIO::ImageSpec(2, 1, 3, OIIO::TypeDesc::HALF)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels));
    ASSERT_TRUE(out->close());
  }
  auto opaque = read_exr(rgb);
  ASSERT_TRUE(opaque.has_value()) << opaque.error().message;
  ASSERT_EQ(opaque->rgba.size(), 2u);
  EXPECT_EQ(opaque->rgba[0], glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
  EXPECT_EQ(opaque->rgba[1], glm::vec4(1.0f, 0.0f, 0.125f, 1.0f));
}

TEST(ImageIoExr, IdenticalFramesGiveIdenticalFiles) {
  test::TempDir dir;
  ASSERT_TRUE(write_exr(dir.file("a.exr"), small_frame(true)).has_value());
  ASSERT_TRUE(write_exr(dir.file("b.exr"), small_frame(true)).has_value());
  EXPECT_EQ(test::read_bytes(dir.file("a.exr")), test::read_bytes(dir.file("b.exr")));
}

TEST(ImageIoPng, WritesStraightAlphaSrgb) {
  test::TempDir dir;
  Framebuffer fb;
  fb.width = 3;
  fb.height = 1;
  fb.rgba = {{0.25f, 0.25f, 0.25f, 0.5f}, {1.0f, 0.0f, 0.0f, 1.0f}, {2.0f, 0.0f, 0.0f, 0.0f}};
  ASSERT_TRUE(write_png(dir.file("p.png"), fb).has_value());
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(dir.file("p.png"), &config);
  ASSERT_TRUE(in);
  ASSERT_EQ(in->spec().nchannels, 4);
  unsigned char px[12];
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, px));
  // 0.25 premultiplied by 0.5 is 0.5 straight, 0.7354 in sRGB.
  EXPECT_EQ(px[0], 188);
  EXPECT_EQ(px[3], 128);
  EXPECT_EQ(px[4], 255);
  EXPECT_EQ(px[5], 0);
  EXPECT_EQ(px[7], 255);
  EXPECT_EQ(px[8], 0);  // nothing visible where alpha is 0
  EXPECT_EQ(px[11], 0);
}

// The conventions compositors read (OpenEXR standard attributes): framesPerSecond as a
// rational, the Rec.709/D65 chromaticities, and the compression asked for; checked with
// OpenEXR and with OIIO's iinfo, which users run.
TEST(ImageIoConventions, FramesPerSecondChromaticitiesAndCompression) {
  EXPECT_EQ(exr_compression_named("dwab"), ExrCompression::dwab);
  EXPECT_FALSE(exr_compression_named("zip2").has_value());
  EXPECT_EQ(exr_compression_names(), "none, rle, zips, zip, piz, pxr24, b44, b44a, dwaa, dwab");
  test::TempDir dir;
  ExrOptions options;
  options.frames_per_second = std::pair<int, int>(30000, 1001);
  options.compression = ExrCompression::dwaa;
  ASSERT_TRUE(write_exr(dir.file("c.exr"), small_frame(true), options).has_value());
  Imf::InputFile in(dir.file("c.exr").c_str());
  const Imf::Header& h = in.header();
  ASSERT_TRUE(Imf::hasFramesPerSecond(h));
  EXPECT_EQ(Imf::framesPerSecond(h).n, 30000);
  EXPECT_EQ(Imf::framesPerSecond(h).d, 1001u);
  ASSERT_TRUE(Imf::hasChromaticities(h));
  const Imf::Chromaticities c = Imf::chromaticities(h);
  EXPECT_NEAR(c.red.x, 0.64f, 1e-6f);
  EXPECT_NEAR(c.green.y, 0.60f, 1e-6f);
  EXPECT_NEAR(c.white.x, 0.3127f, 1e-6f);
  EXPECT_EQ(h.compression(), Imf::DWAA_COMPRESSION);
  const std::string info =
      test::shell_output(std::string(XANIM_IINFO) + " -v '" + dir.file("c.exr") + "' 2>&1");
  EXPECT_NE(info.find("framesPerSecond: 30000/1001"), std::string::npos) << info;
  EXPECT_NE(info.find("chromaticities"), std::string::npos) << info;
  EXPECT_NE(info.find("dwaa"), std::string::npos) << info;
  // Both names are the writer's own: metadata cannot overwrite them.
  ExrOptions clash;
  clash.metadata = {{"framesPerSecond", 24.0}};
  EXPECT_FALSE(write_exr(dir.file("d.exr"), small_frame(false), clash).has_value());
}

// What each of OpenEXR's compressions does to 32-bit FLOAT channels, found by writing and
// reading back with OpenEXR itself (not by reading its documentation): random Cryptomatte ids
// and coverages in channels named as the layer names them, and a Z. keeps_float_bits must be
// true exactly for the compressions that return every bit, since write_exr and the render job
// refuse the others for Cryptomatte.
TEST(ImageIoConventions, KeepsFloatBitsIsWhatOpenExrDoesToFloatChannels) {
  test::TempDir dir;
  const int w = 64, h = 64;  // whole 8 x 8 DCT blocks for DWA
  const char* names[] = {"CryptoObject00.R", "CryptoObject00.G", "CryptoObject00.A", "Z"};
  std::vector<float> values[4];
  uint32_t state = 12345u;
  auto next = [&state] {
    state = state * 1664525u + 1013904223u;
    return state;
  };
  for (int i = 0; i < w * h; ++i) {
    values[0].push_back(cryptomatte_id_from_bits(cryptomatte_id_bits(next())));
    values[1].push_back(static_cast<float>(next() >> 8) / 16777216.0f);
    values[2].push_back(static_cast<float>(next() >> 8) / 16777216.0f);
    values[3].push_back(1.0f + static_cast<float>(next() >> 8) / 1677721.6f);
  }
  std::vector<half> colour(static_cast<size_t>(w) * h, half(0.5f));
  for (const auto& [name, compression] : {std::pair{"none", ExrCompression::none},
                                          {"rle", ExrCompression::rle},
                                          {"zips", ExrCompression::zips},
                                          {"zip", ExrCompression::zip},
                                          {"piz", ExrCompression::piz},
                                          {"pxr24", ExrCompression::pxr24},
                                          {"b44", ExrCompression::b44},
                                          {"b44a", ExrCompression::b44a},
                                          {"dwaa", ExrCompression::dwaa},
                                          {"dwab", ExrCompression::dwab}}) {
    const std::string path = dir.file(std::string(name) + ".exr");
    Imf::Compression imf = Imf::NO_COMPRESSION;
    {
      // The writer's own mapping, read back from a one-pixel file.
      ExrOptions options;
      options.compression = compression;
      ASSERT_TRUE(write_exr(path, small_frame(false), options).has_value());
      imf = Imf::InputFile(path.c_str()).header().compression();
    }
    {
      Imf::Header header(w, h);
      header.compression() = imf;
      Imf::FrameBuffer fb;
      header.channels().insert("R", Imf::Channel(Imf::HALF));
      fb.insert("R", Imf::Slice(Imf::HALF, reinterpret_cast<char*>(colour.data()), sizeof(half),
                                sizeof(half) * w));
      for (int c = 0; c < 4; ++c) {
        header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
        fb.insert(names[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(values[c].data()),
                                       sizeof(float), sizeof(float) * w));
      }
      Imf::OutputFile out(path.c_str(), header);
      out.setFrameBuffer(fb);
      out.writePixels(h);
    }
    bool changed[4] = {false, false, false, false};
    {
      Imf::InputFile in(path.c_str());
      std::vector<float> back[4];
      Imf::FrameBuffer fb;
      for (int c = 0; c < 4; ++c) {
        back[c].assign(static_cast<size_t>(w) * h, 0.0f);
        fb.insert(names[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(back[c].data()),
                                       sizeof(float), sizeof(float) * w));
      }
      in.setFrameBuffer(fb);
      in.readPixels(0, h - 1);
      for (int c = 0; c < 4; ++c) {
        changed[c] = std::memcmp(back[c].data(), values[c].data(), back[c].size() * 4) != 0;
      }
    }
    const bool any = changed[0] || changed[1] || changed[2] || changed[3];
    EXPECT_EQ(keeps_float_bits(compression), !any) << name;
    // The header's account of each (image_io.h): pxr24 rounds every float channel; DWA only
    // those ending in R, G, B (or Y); B44 touches no float channel.
    if (compression == ExrCompression::pxr24) {
      EXPECT_TRUE(changed[0] && changed[1] && changed[2] && changed[3]) << name;
    }
    if (compression == ExrCompression::dwaa || compression == ExrCompression::dwab) {
      EXPECT_TRUE(changed[0] && changed[1]) << name;
      EXPECT_FALSE(changed[2] || changed[3]) << name;
    }
    RecordProperty(std::string("float_channels_changed_") + name,
                   std::to_string(changed[0]) + std::to_string(changed[1]) +
                       std::to_string(changed[2]) + std::to_string(changed[3]));
  }
}

Framebuffer crypto_frame() {
  Framebuffer fb = small_frame(true);
  fb.cryptomatte.resize(fb.width, fb.height);
  fb.cryptomatte.pixels[2].ranks[0] = {cryptomatte_id_from_bits(cryptomatte_name_id_bits("a")),
                                       1.0f};
  return fb;
}

// Cryptomatte ranks need their layer (for the names) and a compression that keeps float bits;
// the writer checks both before it creates any file. The layer's names may not be faked by
// caller metadata, nor the Z description.
TEST(ImageIoValidity, CryptomatteNeedsALayerAndALosslessFloatCompression) {
  test::TempDir dir;
  CryptomatteLayer layer = CryptomatteLayer::create().value();
  layer.add("a");
  ExrOptions options;
  Expected<void> s = write_exr(dir.file("x.exr"), crypto_frame(), options);
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find("no layer"), std::string::npos) << s.error().message;
  options.cryptomatte = std::make_shared<const CryptomatteLayer>(layer);
  for (const ExrCompression lossy :
       {ExrCompression::pxr24, ExrCompression::dwaa, ExrCompression::dwab}) {
    options.compression = lossy;
    s = write_exr(dir.file("x.exr"), crypto_frame(), options);
    ASSERT_FALSE(s.has_value());
    EXPECT_NE(s.error().message.find(std::string(exr_compression_name(lossy)) + " compression"),
              std::string::npos)
        << s.error().message;
    EXPECT_NE(s.error().message.find("Cryptomatte ids"), std::string::npos) << s.error().message;
  }
  Framebuffer wrong = crypto_frame();
  wrong.cryptomatte.resize(3, 2);
  options.compression = ExrCompression::b44;  // lossy on half colour only: allowed
  EXPECT_FALSE(write_exr(dir.file("x.exr"), wrong, options).has_value());
  for (const char* key : {"cryptomatte/3ae39a5/manifest", "cryptomatte/", "xanim:Z"}) {
    ExrOptions clash = options;
    clash.metadata = {{key, std::string("{}")}};
    EXPECT_FALSE(write_exr(dir.file("x.exr"), crypto_frame(), clash).has_value()) << key;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  ASSERT_TRUE(write_exr(dir.file("x.exr"), crypto_frame(), options).has_value());
  Imf::InputFile in(dir.file("x.exr").c_str());
  const auto* manifest =
      in.header().findTypedAttribute<Imf::StringAttribute>("cryptomatte/3ae39a5/manifest");
  ASSERT_NE(manifest, nullptr);
  EXPECT_EQ(manifest->value(), layer.manifest_json());
  const auto* z = in.header().findTypedAttribute<Imf::StringAttribute>(kZMeaningAttribute);
  ASSERT_NE(z, nullptr);
  EXPECT_EQ(z->value(), kZMeaning);
  EXPECT_NE(in.header().channels().findChannel("CryptoObject02.A"), nullptr);
  // No Z, no description of it.
  ASSERT_TRUE(write_exr(dir.file("y.exr"), small_frame(false)).has_value());
  EXPECT_EQ(Imf::InputFile(dir.file("y.exr").c_str())
                .header()
                .findTypedAttribute<Imf::StringAttribute>(kZMeaningAttribute),
            nullptr);
}

// write_exr stores half; round_to_exr_precision gives exactly what read_exr returns.
TEST(ImageIoRounding, RoundedFrameEqualsTheFrameReadBack) {
  test::TempDir dir;
  Framebuffer fb = small_frame(true);
  const float odd[] = {0.1f, 1.0f / 3.0f, 65519.0f, 70000.0f, -2.5e-8f, 1e-3f, 0.7777f, 4.2e4f};
  for (std::size_t i = 0; i < fb.rgba.size(); ++i) {
    fb.rgba[i] = glm::vec4(odd[i % 8], odd[(i + 1) % 8], odd[(i + 3) % 8], 0.5f + 0.01f * i);
  }
  ASSERT_TRUE(write_exr(dir.file("r.exr"), fb).has_value());
  Expected<Framebuffer> back = read_exr(dir.file("r.exr"));
  ASSERT_TRUE(back.has_value()) << back.error().message;
  const std::vector<float> depth = fb.depth;
  round_to_exr_precision(fb);
  ASSERT_EQ(back->rgba.size(), fb.rgba.size());
  for (std::size_t i = 0; i < fb.rgba.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(std::bit_cast<uint32_t>(back->rgba[i][c]), std::bit_cast<uint32_t>(fb.rgba[i][c]))
          << "pixel " << i << " channel " << c;
    }
  }
  EXPECT_NE(fb.rgba[0].x, 0.1f);          // 0.1 is not a half
  EXPECT_TRUE(std::isinf(fb.rgba[3].x));  // 70000 is beyond half's 65504
  EXPECT_EQ(fb.depth, depth);             // AOVs untouched
}

}  // namespace
}  // namespace xanim::render
