// SPDX-License-Identifier: MIT
// The preview display transform (render/display.h). Expected codes are computed by hand from
// the formulas in the header: code = round(255 * srgb(curve(x))), sRGB per IEC 61966-2-1.
#include "render/display.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

namespace xanim::render {
namespace {

Framebuffer one_pixel(glm::vec4 rgba) {
  Framebuffer fb;
  fb.width = 1;
  fb.height = 1;
  fb.rgba = {rgba};
  return fb;
}

std::array<uint8_t, 3> show(glm::vec4 rgba, const DisplayOptions& options = {}) {
  auto image = to_display(one_pixel(rgba), options);
  EXPECT_TRUE(image.has_value());
  if (!image) return {};
  return {image->rgb[0], image->rgb[1], image->rgb[2]};
}

TEST(Display, RejectsFramesWithoutPixelsOrWithTheWrongPixelCount) {
  Framebuffer empty;
  auto r = to_display(empty);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "display: the frame has no pixels (0x0)");
  Framebuffer short_frame;
  short_frame.width = 2;
  short_frame.height = 2;
  short_frame.rgba.resize(3);
  r = to_display(short_frame);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "display: the frame holds 3 pixels, its size 2x2 needs 4");
}

TEST(Display, RejectsExposureOutsideItsRange) {
  for (float stops : {16.5f, -17.0f, std::numeric_limits<float>::quiet_NaN(),
                      std::numeric_limits<float>::infinity()}) {
    DisplayOptions options;
    options.exposure_stops = stops;
    EXPECT_FALSE(DisplayTransform::create(options)) << stops;
  }
  DisplayOptions edge;
  edge.exposure_stops = -16.0f;
  EXPECT_TRUE(DisplayTransform::create(edge));
}

TEST(Display, BlackIsZeroAndMidGreyIsTheSrgbCode) {
  EXPECT_EQ(show({0, 0, 0, 1}), (std::array<uint8_t, 3>{0, 0, 0}));
  // 0.18 is below the knee: 255 * (1.055 * 0.18^(1/2.4) - 0.055) = 117.65.
  EXPECT_EQ(show({0.18f, 0.18f, 0.18f, 1}), (std::array<uint8_t, 3>{118, 118, 118}));
}

TEST(Display, WhiteLambertianAtKeyRadianceOneIsNotClipped) {
  // x = 1: u = (1 - 0.5) / 0.5 = 1, curve = 0.5 + 0.5 * 1/2 = 0.75, sRGB 0.8808 -> 224.6.
  EXPECT_EQ(show({1, 1, 1, 1}), (std::array<uint8_t, 3>{225, 225, 225}));
  // With the default fill (0.2) and sky (0.25): x = 1.45 -> curve 0.8276 -> 234.6.
  EXPECT_EQ(show({1.45f, 1.45f, 1.45f, 1})[0], 235);
}

TEST(Display, ValuesFarAboveOneStayBelowWhiteAndInOrder) {
  // 2 -> 240.4, 4 -> 247.9, 8 -> 251.5, 16 -> 253.2 (header: 254 from 18.8, 255 from 56).
  EXPECT_EQ(show({2, 4, 8, 1}), (std::array<uint8_t, 3>{240, 248, 251}));
  EXPECT_EQ(show({16, 16, 16, 1})[0], 253);
  auto transform = DisplayTransform::create();
  ASSERT_TRUE(transform);
  EXPECT_EQ(transform->encode(50.0f), 254);
  EXPECT_EQ(transform->encode(60.0f), 255);
  EXPECT_EQ(transform->encode(std::numeric_limits<float>::max()), 255);
  // Monotone over the whole range, and every code is reached.
  int previous = 0;
  std::array<bool, 256> reached{};
  for (double x = 0.0; x < 100.0; x = x * 1.0005 + 1e-6) {
    const int code = transform->encode(static_cast<float>(x));
    EXPECT_GE(code, previous) << x;
    previous = code;
    reached[code] = true;
  }
  for (int code = 0; code < 256; ++code) EXPECT_TRUE(reached[code]) << code;
}

TEST(Display, TablesRoundExactlyAsTheFormula) {
  auto transform = DisplayTransform::create();
  ASSERT_TRUE(transform);
  for (int i = 0; i <= 20000; ++i) {
    const float x = 3.0f * static_cast<float>(i) / 20000.0f;
    const double exact = 255.0 * srgb_encode(display_curve(x));
    // Values within 1e-4 of a half code could go either way in float; none of them here.
    if (std::fabs(exact - std::floor(exact) - 0.5) < 1e-4) continue;
    EXPECT_EQ(transform->encode(x), static_cast<int>(std::lround(exact))) << x;
  }
  // Every 4099th float from 1e-6 to 200 (the fast path starts from buckets of 2^15 floats).
  for (uint32_t bits = 0x358637bdu; bits < 0x43480000u; bits += 4099) {
    float x;
    std::memcpy(&x, &bits, sizeof x);
    const double exact = 255.0 * srgb_encode(display_curve(x));
    if (std::fabs(exact - std::floor(exact) - 0.5) < 1e-4) continue;
    ASSERT_EQ(transform->encode(x), static_cast<int>(std::lround(exact))) << x;
  }
}

TEST(Display, CurveIsIdentityBelowTheKneeAndSmoothAtIt) {
  EXPECT_EQ(display_curve(0.25f), 0.25f);
  EXPECT_EQ(display_curve(kDisplayKnee), kDisplayKnee);
  const float h = 1e-3f;
  const float slope = (display_curve(kDisplayKnee + h) - display_curve(kDisplayKnee)) / h;
  EXPECT_NEAR(slope, 1.0f, 2e-3f);
  EXPECT_EQ(display_curve(-1.0f), 0.0f);
  EXPECT_EQ(display_curve(std::numeric_limits<float>::quiet_NaN()), 0.0f);
  for (float y : {0.1f, 0.5f, 0.6f, 0.9f, 0.999f}) {
    EXPECT_NEAR(display_curve(display_curve_inverse(y)), y, 1e-6f) << y;
  }
  EXPECT_TRUE(std::isinf(display_curve_inverse(1.0f)));
}

TEST(Display, AlphaZeroShowsExactlyTheBackground) {
  for (const std::array<uint8_t, 3> background :
       {std::array<uint8_t, 3>{128, 128, 128}, std::array<uint8_t, 3>{0, 0, 0},
        std::array<uint8_t, 3>{255, 255, 255}, std::array<uint8_t, 3>{10, 200, 77},
        std::array<uint8_t, 3>{254, 1, 250}}) {
    for (float stops : {0.0f, 2.5f, -3.0f}) {
      DisplayOptions options;
      options.background = background;
      options.exposure_stops = stops;
      EXPECT_EQ(show({0, 0, 0, 0}, options), background) << int(background[0]) << " " << stops;
    }
  }
}

TEST(Display, HalfCoverageMixesInSceneLinearLight) {
  // Premultiplied 0.1 at alpha 0.5 over grey 128 (linear 0.21586, below the knee):
  // x = 0.1 + 0.5 * 0.21586 = 0.20793 -> 125.8.
  EXPECT_EQ(show({0.1f, 0.1f, 0.1f, 0.5f}), (std::array<uint8_t, 3>{126, 126, 126}));
  // White at half coverage: x = 0.5 + 0.10793 = 0.60793, above the knee -> 201.7.
  EXPECT_EQ(show({0.5f, 0.5f, 0.5f, 0.5f})[0], 202);
  // The shadow catcher's black at alpha 0.6 over grey: x = 0.4 * 0.21586 = 0.086344 -> 82.9.
  EXPECT_EQ(show({0, 0, 0, 0.6f})[0], 83);
}

TEST(Display, ExposureScalesBeforeTheCurve) {
  DisplayOptions plus_one;
  plus_one.exposure_stops = 1.0f;
  EXPECT_EQ(show({0.09f, 0.09f, 0.09f, 1}, plus_one)[0], 118);
  EXPECT_EQ(show({0.5f, 0.5f, 0.5f, 1}, plus_one)[0], 225);
}

TEST(Display, NonFiniteAndNegativeValuesCountAsZero) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(show({nan, -1.0f, inf, 1}), (std::array<uint8_t, 3>{0, 0, 0}));
  // Non-finite alpha shows the background.
  EXPECT_EQ(show({0, 0, 0, nan}), (std::array<uint8_t, 3>{128, 128, 128}));
  // Alpha above 1 is taken as 1 (no negative background).
  EXPECT_EQ(show({0, 0, 0, 2}), (std::array<uint8_t, 3>{0, 0, 0}));
}

TEST(Display, FramesAreRowMajorRgb) {
  Framebuffer fb;
  fb.width = 2;
  fb.height = 2;
  fb.rgba = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 0.18f, 0, 1}, {0, 0, 0, 0}};
  auto image = to_display(fb);
  ASSERT_TRUE(image);
  EXPECT_EQ(image->width, 2);
  EXPECT_EQ(image->height, 2);
  EXPECT_EQ(image->rgb, (std::vector<uint8_t>{0, 0, 0, 225, 0, 0, 0, 118, 0, 128, 128, 128}));
}

}  // namespace
}  // namespace xanim::render
