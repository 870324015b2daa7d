// SPDX-License-Identifier: MIT
// render/burn_in.h: the timecode table, and the label's pixels (box, text, clipping, UTF-8).
#include "render/burn_in.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace xanim::render {
namespace {

TEST(BurnInTimecode, NonDropFrameAtTheRoundedRate) {
  struct Row {
    long frame;
    double fps;
    const char* timecode;
  };
  const Row rows[] = {
      {0, 30, "00:00:00:00"},
      {29, 30, "00:00:00:29"},
      {30, 30, "00:00:01:00"},
      {30 * 3600, 30, "01:00:00:00"},
      {30 * 3600 - 1, 30, "00:59:59:29"},
      {24, 24, "00:00:01:00"},
      {25 * 61 + 3, 25, "00:01:01:03"},
      // 30000/1001 counts 30 frames a second (non-drop): an hour of frames at 29.97 (107892)
      // shows 00:59:56:12, 3.6 s behind the clock.
      {29, 30000.0 / 1001.0, "00:00:00:29"},
      {30, 30000.0 / 1001.0, "00:00:01:00"},
      {107892, 30000.0 / 1001.0, "00:59:56:12"},
      {24, 24000.0 / 1001.0, "00:00:01:00"},
      {12, 12.5, "00:00:00:12"},  // 12.5 rounds to 13 frames a second
      {13, 12.5, "00:00:01:00"},
      {3, 0.5, "00:00:03:00"},                   // below one frame a second: base 1
      {30L * 3600 * 24 + 5, 30, "00:00:00:05"},  // hours wrap at 24
      {-4, 30, "00:00:00:00"},
  };
  for (const Row& r : rows) {
    EXPECT_EQ(smpte_timecode(r.frame, r.fps), r.timecode) << r.frame << " at " << r.fps;
  }
}

TEST(BurnInFont, CoversPrintableAsciiAndShowsEverythingElseAsAQuestionMark) {
  for (int c = 33; c < 127; ++c) {
    const uint8_t* rows = glyph_rows(static_cast<unsigned char>(c));
    int bits = 0;
    for (int y = 0; y < kGlyphHeight; ++y) {
      EXPECT_EQ(rows[y] & ~0x1f, 0) << c;  // five columns
      bits += rows[y];
    }
    EXPECT_GT(bits, 0) << "glyph " << c << " is empty";
  }
  EXPECT_EQ(glyph_rows('\t'), glyph_rows('?'));
  EXPECT_EQ(glyph_rows(200), glyph_rows('?'));
  // Distinct glyphs for the characters a label uses.
  const std::string used = "0123456789:. -_sframe";
  for (char a : used) {
    for (char b : used) {
      if (a == b) continue;
      EXPECT_NE(std::vector<uint8_t>(glyph_rows(a), glyph_rows(a) + kGlyphHeight),
                std::vector<uint8_t>(glyph_rows(b), glyph_rows(b) + kGlyphHeight))
          << a << " and " << b;
    }
  }
}

TEST(BurnInLabel, ADarkBoxInTheBottomLeftWithTheGlyphsInWhite) {
  const int w = 320, h = 180;
  std::vector<uint8_t> rgb(static_cast<std::size_t>(w) * h * 3, 128);
  const std::vector<std::string> lines = {"a.x", "10"};
  draw_label(rgb.data(), w, h, 3, lines);
  const LabelBox box = label_box(h, lines);
  EXPECT_EQ(box.scale, 1);
  EXPECT_EQ(box.x, kLabelMargin);
  EXPECT_EQ(box.width, 3 * kCellWidth - 1 + 2 * kLabelPadding);
  EXPECT_EQ(box.height, 2 * kCellHeight - 2 + 2 * kLabelPadding);
  EXPECT_EQ(box.y + box.height, h - kLabelMargin);
  auto at = [&](int x, int y) { return rgb[(static_cast<std::size_t>(y) * w + x) * 3]; };
  // Every pixel of the box is the box's or the text's; outside it nothing changed.
  int text = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool inside =
          x >= box.x && x < box.x + box.width && y >= box.y && y < box.y + box.height;
      if (!inside) {
        ASSERT_EQ(at(x, y), 128) << x << "," << y;
      } else {
        ASSERT_TRUE(at(x, y) == kLabelBox || at(x, y) == kLabelText) << x << "," << y;
        text += at(x, y) == kLabelText;
      }
    }
  }
  // The glyphs' own bits, each where its cell puts it: '1' of the second line, its top row.
  const uint8_t* one = glyph_rows('1');
  const int ox = box.x + kLabelPadding, oy = box.y + kLabelPadding + kCellHeight;
  for (int gx = 0; gx < kGlyphWidth; ++gx) {
    EXPECT_EQ(at(ox + gx, oy), ((one[0] >> (4 - gx)) & 1) ? kLabelText : kLabelBox) << gx;
  }
  int bits = 0;
  for (char c : std::string("a.x10")) {
    for (int y = 0; y < kGlyphHeight; ++y) bits += __builtin_popcount(glyph_rows(c)[y]);
  }
  EXPECT_EQ(text, bits);
}

TEST(BurnInLabel, ScalesWithTheHeightIsClippedAndDrawsUtf8AsOneQuestionMark) {
  EXPECT_EQ(label_scale(18), 1);
  EXPECT_EQ(label_scale(599), 1);
  EXPECT_EQ(label_scale(600), 2);
  EXPECT_EQ(label_scale(1080), 3);
  // A label wider and taller than a tiny image is cut at its edges, never written outside.
  const int w = 8, h = 6;
  std::vector<uint8_t> rgba(static_cast<std::size_t>(w) * h * 4 + 4, 7);
  draw_label(rgba.data(), w, h, 4, std::vector<std::string>{"a long label", "two"});
  EXPECT_EQ(rgba.back(), 7);                  // the guard bytes after the image
  EXPECT_EQ(rgba[(5 * w + 7) * 4 + 3], 7);    // the margin: untouched
  EXPECT_EQ(rgba[(1 * w + 5) * 4 + 3], 255);  // the box is opaque
  // "é" (two bytes) is one '?' cell: the box of "é" is one cell wide, as that of "?".
  EXPECT_EQ(label_box(180, std::vector<std::string>{"\xc3\xa9"}).width,
            label_box(180, std::vector<std::string>{"?"}).width);
  std::vector<uint8_t> a(320 * 180 * 3, 0), b(320 * 180 * 3, 0);
  draw_label(a.data(), 320, 180, 3, std::vector<std::string>{"\xc3\xa9x"});
  draw_label(b.data(), 320, 180, 3, std::vector<std::string>{"?x"});
  EXPECT_EQ(a, b);
  // No lines: nothing drawn.
  std::vector<uint8_t> c(320 * 180 * 3, 9);
  draw_label(c.data(), 320, 180, 3, {});
  EXPECT_EQ(c, std::vector<uint8_t>(320 * 180 * 3, 9));
}

}  // namespace
}  // namespace xanim::render
