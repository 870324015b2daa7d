// SPDX-License-Identifier: MIT
#include "render/texture.h"

#include <fstream>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "render_test_util.h"

namespace xanim::render {
namespace {

// Writes a 2x2 8-bit RGBA PNG: red, green / blue, white(alpha 128).
std::string write_test_png(const test::TempDir& dir) {
  const std::string path = dir.file("t.png");
  const unsigned char px[16] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 128};
  auto out = OIIO::ImageOutput::create(path);
  EXPECT_TRUE(out);
  OIIO::ImageSpec spec(2, 2, 4, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:UnassociatedAlpha", 1);
  EXPECT_TRUE(out->open(path, spec));
  EXPECT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px));
  EXPECT_TRUE(out->close());
  return path;
}

TEST(TextureValidity, ReportsMissingCorruptAndBadPixels) {
  Expected<Texture> t = Texture::load("/nonexistent/x.png");
  ASSERT_FALSE(t.has_value());
  EXPECT_NE(t.error().message.find("file not found"), std::string::npos) << t.error().message;
  test::TempDir dir;
  { std::ofstream(dir.file("bad.png")) << "this is not a png"; }
  t = Texture::load(dir.file("bad.png"));
  ASSERT_FALSE(t.has_value());
  EXPECT_NE(t.error().message.find("bad.png"), std::string::npos) << t.error().message;
  EXPECT_FALSE(Texture::load(dir.path().string()).has_value());  // a directory
  EXPECT_FALSE(Texture::from_pixels(0, 1, {}).has_value());
  EXPECT_FALSE(Texture::from_pixels(2, 2, std::vector<glm::vec4>(3)).has_value());
}

TEST(TextureLoad, DecodesSrgbAndKeepsAlphaLinear) {
  test::TempDir dir;
  Expected<Texture> t = Texture::load(write_test_png(dir));
  ASSERT_TRUE(t.has_value()) << t.error().message;
  EXPECT_EQ(t->width(), 2);
  EXPECT_EQ(t->height(), 2);
  EXPECT_EQ(t->texel(0, 0), glm::vec4(1, 0, 0, 1));
  EXPECT_EQ(t->texel(1, 0), glm::vec4(0, 1, 0, 1));
  EXPECT_EQ(t->texel(0, 1), glm::vec4(0, 0, 1, 1));
  EXPECT_NEAR(t->texel(1, 1).r, 1.0f, 1e-6f);
  EXPECT_NEAR(t->texel(1, 1).a, 128.0f / 255.0f, 1e-6f);
}

TEST(TextureSample, BilinearWrapsInBothDirections) {
  Expected<Texture> t = Texture::from_pixels(2, 1, {glm::vec4(0, 0, 0, 1), glm::vec4(1, 1, 1, 1)});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->sample({0.25f, 0.5f}).r, 0.0f);  // texel centres
  EXPECT_EQ(t->sample({0.75f, 0.5f}).r, 1.0f);
  EXPECT_NEAR(t->sample({0.5f, 0.5f}).r, 0.5f, 1e-6f);
  // u = 0 is halfway between the last and first texel once wrapped.
  EXPECT_NEAR(t->sample({0.0f, 0.5f}).r, 0.5f, 1e-6f);
  EXPECT_NEAR(t->sample({-0.75f, 7.5f}).r, 0.0f, 1e-5f);
  EXPECT_NEAR(t->sample({3.75f, -2.5f}).r, 1.0f, 1e-5f);
}

TEST(TextureSrgb, CurveRoundTrips) {
  for (float v : {0.0f, 0.001f, 0.04f, 0.2f, 0.5f, 1.0f}) {
    EXPECT_NEAR(linear_to_srgb(srgb_to_linear(v)), v, 1e-5f);
  }
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.2140f, 1e-4f);
}

}  // namespace
}  // namespace xanim::render
