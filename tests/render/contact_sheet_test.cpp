// SPDX-License-Identifier: MIT
// render/contact_sheet.h: grid geometry, compositing over the background, labels drawn in the
// label band, and clear errors for bad input.
#include "render/contact_sheet.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include <OpenImageIO/imagebuf.h>

namespace fs = std::filesystem;
using xanim::render::ContactSheetLayout;
using xanim::render::ContactSheetOptions;
using xanim::render::SheetFrame;

namespace {

SheetFrame solid(int w, int h, float r, float g, float b, float a, std::vector<std::string> label) {
  SheetFrame f;
  f.width = w;
  f.height = h;
  f.rgba.resize(static_cast<std::size_t>(w) * h * 4);
  for (std::size_t i = 0; i < f.rgba.size(); i += 4) {
    // Premultiplied, as the renderer writes it.
    f.rgba[i] = r * a;
    f.rgba[i + 1] = g * a;
    f.rgba[i + 2] = b * a;
    f.rgba[i + 3] = a;
  }
  f.label = std::move(label);
  return f;
}

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() /
                     ("xanim-contact-sheet-" + std::to_string(static_cast<long>(::getpid())));
  fs::create_directories(d);
  return d;
}

struct Png {
  int width = 0, height = 0;
  std::vector<unsigned char> px;  // RGBA8
  const unsigned char* at(int x, int y) const {
    return &px[(static_cast<std::size_t>(y) * width + x) * 4];
  }
};

Png read_png(const fs::path& path) {
  OIIO::ImageBuf in(path.string());
  EXPECT_TRUE(in.read(0, 0, true, OIIO::TypeDesc::UINT8)) << in.geterror();
  Png p;
  p.width = in.spec().width;
  p.height = in.spec().height;
  p.px.resize(static_cast<std::size_t>(p.width) * p.height * 4, 255);
  in.get_pixels(OIIO::ROI(0, p.width, 0, p.height, 0, 1, 0, 4), OIIO::TypeDesc::UINT8, p.px.data());
  return p;
}

// Pixels of a rectangle that differ from the colour at its top-left corner.
long differing(const Png& p, int x0, int y0, int x1, int y1) {
  const unsigned char* ref = p.at(x0, y0);
  long n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (std::memcmp(p.at(x, y), ref, 3) != 0) ++n;
  return n;
}

TEST(ContactSheet, GridSizeFollowsColumnsTileWidthAndGap) {
  ContactSheetOptions o;
  o.tile_width = 64;
  o.gap = 4;
  o.columns = 2;
  auto l = xanim::render::contact_sheet_layout(5, 32, 18, o);
  ASSERT_TRUE(l.has_value()) << l.error().message;
  EXPECT_EQ(l->columns, 2);
  EXPECT_EQ(l->rows, 3);
  EXPECT_EQ(l->tile_height, 36);
  EXPECT_EQ(l->width, 2 * (64 + 4) + 4);
  EXPECT_EQ(l->height, 3 * (36 + 4) + 4);
  // Automatic columns: 12 16:9 frames make a 4 × 3 sheet (closest to 16:9 overall).
  o.columns = 0;
  auto a = xanim::render::contact_sheet_layout(12, 160, 90, o);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->columns, 4);
  EXPECT_EQ(a->rows, 3);
  // More columns than frames: one row.
  o.columns = 10;
  auto one = xanim::render::contact_sheet_layout(3, 160, 90, o);
  ASSERT_TRUE(one.has_value());
  EXPECT_EQ(one->columns, 3);
  EXPECT_EQ(one->rows, 1);
}

TEST(ContactSheet, WritesTheGridWithFramesOverTheBackgroundAndLabels) {
  const fs::path dir = temp_dir();
  std::vector<SheetFrame> frames;
  frames.push_back(solid(32, 18, 1, 0, 0, 1, {"frame 0", "t = 0.000 s"}));  // opaque red
  frames.push_back(solid(32, 18, 0, 0, 0, 0, {"", ""}));                    // transparent, no text
  frames.push_back(solid(32, 18, 0, 0, 1, 1, {"frame 2", "Explosion.wav"}));
  ContactSheetOptions o;
  o.tile_width = 96;
  o.columns = 2;
  const fs::path png = dir / "sheet.png";
  auto l = xanim::render::write_contact_sheet(png.string(), frames, o);
  ASSERT_TRUE(l.has_value()) << l.error().message;
  const Png p = read_png(png);
  EXPECT_EQ(p.width, l->width);
  EXPECT_EQ(p.height, l->height);
  EXPECT_EQ(l->columns, 2);
  EXPECT_EQ(l->rows, 2);
  ASSERT_GT(l->label_height, 0);

  // Tile 0 is red, tile 1 (transparent) shows the background grey, as the gap does.
  const unsigned char* red = p.at(l->tile_x(0) + 10, l->tile_y(0) + 10);
  EXPECT_GT(red[0], 200);
  EXPECT_LT(red[1], 30);
  const unsigned char* clear = p.at(l->tile_x(1) + 10, l->tile_y(1) + 10);
  const unsigned char* gap = p.at(1, 1);
  EXPECT_EQ(std::memcmp(clear, gap, 3), 0);
  EXPECT_NEAR(clear[0], 118, 3);  // linear 0.18 in sRGB
  const unsigned char* blue = p.at(l->tile_x(2) + 10, l->tile_y(2) + 10);
  EXPECT_GT(blue[2], 200);

  // Text in the label bands of tiles 0 and 2, none in tile 1's (its lines are empty).
  auto band = [&](int i) {
    return differing(p, l->tile_x(i), l->label_y(i), l->tile_x(i) + l->tile_width,
                     l->label_y(i) + l->label_height);
  };
  EXPECT_GT(band(0), 20);
  EXPECT_GT(band(2), 20);
  EXPECT_EQ(band(1), 0);
  fs::remove_all(dir);
}

TEST(ContactSheet, BadInputsAreClearErrors) {
  const fs::path dir = temp_dir();
  const std::string png = (dir / "bad.png").string();
  auto none = xanim::render::write_contact_sheet(png, {});
  ASSERT_FALSE(none.has_value());
  EXPECT_NE(none.error().message.find("no frames"), std::string::npos) << none.error().message;

  auto mixed = xanim::render::write_contact_sheet(
      png, {solid(32, 18, 1, 1, 1, 1, {}), solid(16, 9, 1, 1, 1, 1, {})});
  ASSERT_FALSE(mixed.has_value());
  EXPECT_NE(mixed.error().message.find("frame 1 is 16x9, frame 0 is 32x18"), std::string::npos)
      << mixed.error().message;

  SheetFrame short_data = solid(32, 18, 1, 1, 1, 1, {});
  short_data.rgba.pop_back();
  auto bad_size = xanim::render::write_contact_sheet(png, {short_data});
  ASSERT_FALSE(bad_size.has_value());
  EXPECT_NE(bad_size.error().message.find("values"), std::string::npos) << bad_size.error().message;

  const std::string unwritable = (dir / "missing" / "sheet.png").string();
  auto nowhere = xanim::render::write_contact_sheet(unwritable, {solid(32, 18, 1, 1, 1, 1, {"x"})});
  ASSERT_FALSE(nowhere.has_value());
  EXPECT_NE(nowhere.error().message.find(unwritable), std::string::npos) << nowhere.error().message;

  ContactSheetOptions o;
  o.font = (dir / "NoSuchFont.ttf").string();
  auto no_font = xanim::render::write_contact_sheet(png, {solid(32, 18, 1, 1, 1, 1, {"x"})}, o);
  ASSERT_FALSE(no_font.has_value());
  EXPECT_NE(no_font.error().message.find("font not found"), std::string::npos)
      << no_font.error().message;
  EXPECT_FALSE(fs::exists(png));

  ContactSheetOptions tiny;
  tiny.tile_width = 4;
  EXPECT_FALSE(xanim::render::contact_sheet_layout(1, 32, 18, tiny).has_value());
  fs::remove_all(dir);
}

}  // namespace
