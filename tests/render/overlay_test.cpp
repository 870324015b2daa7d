// SPDX-License-Identifier: MIT
// render/overlay.h on frames made by hand: where a segment and a dot land (the camera's
// projection worked out here), their anti-aliased coverage, the depth test and its biases, the
// order independence, and every invalid input.
#include "render/overlay.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace xanim::render {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// The default camera (at -5 on Z looking at +Z) with a 90° vertical field: on an image of
// 64x64 a world point (x, y, z) lands at pixel (32 + 32·x/(z+5), 32 − 32·y/(z+5)).
Camera camera90() {
  Camera c;
  c.vertical_fov_deg = 90.0f;
  return c;
}

Framebuffer frame(int w, int h, float depth) {
  Framebuffer fb;
  fb.width = w;
  fb.height = h;
  fb.rgba.assign(static_cast<std::size_t>(w) * h, glm::vec4(0.0f));
  fb.depth.assign(fb.rgba.size(), depth);
  return fb;
}

float alpha(const Framebuffer& fb, int x, int y) {
  return fb.rgba[static_cast<std::size_t>(y) * fb.width + x].a;
}

TEST(Overlay, RefusesFramesAndLayersItCannotDraw) {
  const Camera cam = camera90();
  Framebuffer empty;
  OverlayLayer layer;
  EXPECT_FALSE(draw_overlay(empty, cam, layer));
  Framebuffer no_depth = frame(4, 4, 1.0f);
  no_depth.depth.clear();
  EXPECT_FALSE(draw_overlay(no_depth, cam, layer));  // depth-tested
  layer.depth_test = false;
  EXPECT_TRUE(draw_overlay(no_depth, cam, layer));
  Framebuffer fb = frame(4, 4, 1.0f);
  for (auto bad : {+[](OverlayLayer& l) { l.line_width_px = 0.0f; },
                   +[](OverlayLayer& l) { l.dot_radius_px = -1.0f; },
                   +[](OverlayLayer& l) { l.color = glm::vec3(-1.0f); },
                   +[](OverlayLayer& l) { l.depth_bias = NAN; },
                   +[](OverlayLayer& l) { l.depth_bias_px = -0.5f; }}) {
    OverlayLayer l;
    bad(l);
    EXPECT_FALSE(draw_overlay(fb, cam, l));
  }
  Camera broken;
  broken.to = broken.from;
  EXPECT_FALSE(draw_overlay(fb, broken, OverlayLayer{}));
}

TEST(Overlay, ADotLandsWhereTheProjectionSaysWithAnAntialiasedRim) {
  Framebuffer fb = frame(64, 64, kInf);
  OverlayLayer layer;
  layer.dots = {{0.5f, 0.25f, 0.0f}};  // → pixel (35.2, 30.4)
  layer.dot_radius_px = 2.0f;
  layer.color = glm::vec3(1.0f, 0.5f, 0.0f);
  ASSERT_TRUE(draw_overlay(fb, camera90(), layer));
  // The pixel whose centre is nearest (35.5, 30.5) is fully covered, and the coverage at each
  // pixel is clamp(2.5 − distance, 0, 1).
  double sx = 0, sy = 0, sum = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const float d = std::hypot(x + 0.5f - 35.2f, y + 0.5f - 30.4f);
      EXPECT_NEAR(alpha(fb, x, y), std::clamp(2.5f - d, 0.0f, 1.0f), 1e-4f) << x << "," << y;
      sx += alpha(fb, x, y) * (x + 0.5);
      sy += alpha(fb, x, y) * (y + 0.5);
      sum += alpha(fb, x, y);
    }
  }
  EXPECT_NEAR(sx / sum, 35.2, 0.05);
  EXPECT_NEAR(sy / sum, 30.4, 0.05);
  // Premultiplied colour over a transparent frame: the colour times the coverage.
  const glm::vec4 p = fb.rgba[30 * 64 + 35];
  EXPECT_FLOAT_EQ(p.a, 1.0f);
  EXPECT_FLOAT_EQ(p.g, 0.5f);
}

TEST(Overlay, ASegmentCoversTheProjectedLineAndComposesOverTheFrame) {
  Framebuffer fb = frame(64, 64, kInf);
  for (glm::vec4& p : fb.rgba) p = glm::vec4(0.2f, 0.2f, 0.2f, 1.0f);
  OverlayLayer layer;
  // y = 0 from x = -2.5 to 2.5 at z = 0: pixels 16 to 48 on the line y = 32 (between rows 31
  // and 32, so each of them is covered by clamp(1 − 0.5, 0, 1) = 0.5 with width 1).
  layer.segments = {{{-2.5f, 0.0f, 0.0f}, {2.5f, 0.0f, 0.0f}}};
  layer.color = glm::vec3(1.0f);
  ASSERT_TRUE(draw_overlay(fb, camera90(), layer));
  for (int x = 17; x < 47; ++x) {
    EXPECT_NEAR(fb.rgba[31 * 64 + x].r, 0.5f * 1.0f + 0.5f * 0.2f, 1e-5f);
    EXPECT_NEAR(fb.rgba[32 * 64 + x].r, 0.6f, 1e-5f);
    EXPECT_FLOAT_EQ(fb.rgba[30 * 64 + x].r, 0.2f);  // 1.5 px away: untouched
    EXPECT_FLOAT_EQ(fb.rgba[33 * 64 + x].r, 0.2f);
  }
  EXPECT_FLOAT_EQ(fb.rgba[31 * 64 + 10].r, 0.2f);  // beyond the end
}

TEST(Overlay, TheDepthTestHidesWhatIsBehindTheSurfaceUnlessXray) {
  // A surface at view depth 4 over the left half, nothing over the right half.
  Framebuffer fb = frame(64, 64, kInf);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 32; ++x) fb.depth[y * 64 + x] = 4.0f;
  }
  OverlayLayer layer;
  layer.dots = {{-1.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}};  // depth 5: behind it on the left
  Framebuffer tested = fb;
  ASSERT_TRUE(draw_overlay(tested, camera90(), layer));
  EXPECT_EQ(alpha(tested, 25, 32), 0.0f);  // (25.6, 32)
  EXPECT_GT(alpha(tested, 38, 32), 0.9f);  // (38.4, 32)
  // A bias of 1 world unit (or of enough pixel footprints: 5 · 2/64 per pixel) lets it through.
  for (auto bias : {+[](OverlayLayer& l) { l.depth_bias = 1.0f; },
                    +[](OverlayLayer& l) { l.depth_bias_px = 32.0f; }}) {
    OverlayLayer biased = layer;
    bias(biased);
    Framebuffer b = fb;
    ASSERT_TRUE(draw_overlay(b, camera90(), biased));
    EXPECT_GT(alpha(b, 25, 32), 0.9f);
  }
  OverlayLayer xray = layer;
  xray.depth_test = false;
  Framebuffer x = fb;
  x.depth.clear();
  ASSERT_TRUE(draw_overlay(x, camera90(), xray));
  EXPECT_GT(alpha(x, 25, 32), 0.9f);
}

TEST(Overlay, DepthAlongASegmentIsPerspectiveCorrect) {
  // From (0, 0, -4) (depth 1) to (0, 4, 3) (depth 8) — seen from the eye, 1/z is linear along
  // the image line, so the point of the segment at pixel row y has a known depth; a surface at
  // depth 2 everywhere hides exactly the part deeper than 2.
  Framebuffer fb = frame(64, 64, 2.0f);
  OverlayLayer layer;
  layer.segments = {{{0.0f, 0.0f, -4.0f}, {0.0f, 4.0f, 3.0f}}};
  ASSERT_TRUE(draw_overlay(fb, camera90(), layer));
  // Image: from (32, 32) at depth 1 to (32, 32 − 32·4/8 = 16) at depth 8. Depth 2 is where
  // 1/z = 1/2 = (1 − s)·1 + s/8, s = 4/7: row 32 − 16·4/7 = 22.86.
  EXPECT_GT(alpha(fb, 31, 26), 0.4f);
  EXPECT_EQ(alpha(fb, 31, 20), 0.0f);
  EXPECT_EQ(alpha(fb, 32, 20), 0.0f);
}

TEST(Overlay, ThePixelsDoNotDependOnTheOrderOfSegments) {
  OverlayLayer a;
  a.segments = {{{-2, -1, 0}, {2, 1, 0}}, {{-2, 1, 0}, {2, -1, 0}}, {{0, -2, 1}, {0, 2, -1}}};
  a.dots = {{0, 0, 0}, {1, 1, 1}};
  OverlayLayer b = a;
  std::reverse(b.segments.begin(), b.segments.end());
  std::reverse(b.dots.begin(), b.dots.end());
  Framebuffer fa = frame(48, 32, 4.8f), fb = frame(48, 32, 4.8f);
  ASSERT_TRUE(draw_overlay(fa, camera90(), a));
  ASSERT_TRUE(draw_overlay(fb, camera90(), b));
  for (std::size_t i = 0; i < fa.rgba.size(); ++i) ASSERT_EQ(fa.rgba[i], fb.rgba[i]) << i;
}

TEST(Overlay, WhatIsBehindTheEyeIsNotDrawnAndASegmentThroughItIsClipped) {
  Framebuffer fb = frame(64, 64, kInf);
  OverlayLayer layer;
  layer.dots = {{0, 0, -6}};                                              // behind the eye
  layer.segments = {{{1, 0, -10}, {1, 0, -6}}};                           // wholly behind
  layer.segments.push_back({{0.0f, -1.0f, -7.0f}, {0.0f, -1.0f, 5.0f}});  // crosses the eye
  layer.dots.push_back({NAN, 0, 0});
  ASSERT_TRUE(draw_overlay(fb, camera90(), layer));
  // The crossing segment, clipped at the near distance, runs from the bottom edge up to
  // (32, 32 + 32/10 = 35.2) at depth 10.
  EXPECT_GT(alpha(fb, 31, 40), 0.4f);
  EXPECT_GT(alpha(fb, 31, 63), 0.4f);
  EXPECT_EQ(alpha(fb, 31, 30), 0.0f);
  EXPECT_EQ(alpha(fb, 40, 20), 0.0f);
}

}  // namespace
}  // namespace xanim::render
