// SPDX-License-Identifier: MIT
#include "render/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace xanim::render {
namespace {

int derived_font_size(const ContactSheetOptions& options) {
  return options.font_size > 0 ? options.font_size : std::max(10, options.tile_width / 20);
}

// Lines in a label band: the longest label decides, so every row of the grid lines up.
int label_lines(const std::vector<SheetFrame>& frames) {
  std::size_t lines = 0;
  for (const SheetFrame& f : frames) lines = std::max(lines, f.label.size());
  return static_cast<int>(lines);
}

xanim::Expected<ContactSheetLayout> layout_with_lines(int count, int width, int height, int lines,
                                                      const ContactSheetOptions& o) {
  if (count < 1) return xanim::unexpected(std::string("contact sheet: no frames"));
  if (width < 1 || height < 1) {
    return xanim::unexpected(std::string("contact sheet: frames must be at least 1x1 pixels"));
  }
  if (o.columns < 0) return xanim::unexpected(std::string("contact sheet: columns must be >= 0"));
  if (o.tile_width < 16 || o.tile_width > kMaxSheetTileWidth) {
    return xanim::unexpected("contact sheet: tile width must be in [16, " +
                             std::to_string(kMaxSheetTileWidth) + "]");
  }
  if (o.gap < 0 || o.gap > 1024) {
    return xanim::unexpected(std::string("contact sheet: gap must be in [0, 1024]"));
  }
  if (!(o.background >= 0.0f && o.background <= 1.0f)) {
    return xanim::unexpected(std::string("contact sheet: background must be in [0, 1]"));
  }
  if (o.font_size < 0)
    return xanim::unexpected(std::string("contact sheet: font size must be >= 0"));

  ContactSheetLayout l;
  l.gap = o.gap;
  l.tile_width = o.tile_width;
  l.tile_height = std::max(
      1, static_cast<int>(std::lround(static_cast<double>(o.tile_width) * height / width)));
  const int line_height = derived_font_size(o) * 5 / 4;
  l.label_height = lines > 0 ? lines * line_height + line_height / 2 : 0;
  if (o.columns > 0) {
    l.columns = std::min(o.columns, count);
  } else {
    // The column count whose sheet is closest to 16:9 (ties: fewer columns).
    double best = 1e300;
    for (int c = 1; c <= count; ++c) {
      const int r = (count + c - 1) / c;
      const double w = c * (l.tile_width + o.gap) + o.gap;
      const double h = r * (l.tile_height + l.label_height + o.gap) + o.gap;
      const double err = std::abs(std::log((w / h) / (16.0 / 9.0)));
      if (err < best - 1e-12) {
        best = err;
        l.columns = c;
      }
    }
  }
  l.rows = (count + l.columns - 1) / l.columns;
  l.width = l.columns * (l.tile_width + o.gap) + o.gap;
  l.height = l.rows * (l.tile_height + l.label_height + o.gap) + o.gap;
  return l;
}

}  // namespace

xanim::Expected<ContactSheetLayout> contact_sheet_layout(int count, int width, int height,
                                                         const ContactSheetOptions& options) {
  return layout_with_lines(count, width, height, 0, options);
}

xanim::Expected<ContactSheetLayout> write_contact_sheet(const std::string& png_path,
                                                        const std::vector<SheetFrame>& frames,
                                                        const ContactSheetOptions& options) {
  if (frames.empty()) return xanim::unexpected(std::string("contact sheet: no frames"));
  const int w = frames[0].width, h = frames[0].height;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const SheetFrame& f = frames[i];
    if (f.width != w || f.height != h) {
      std::string m = "contact sheet: frame ";
      m.append(std::to_string(i)).append(" is ").append(std::to_string(f.width)).append("x");
      m.append(std::to_string(f.height)).append(", frame 0 is ").append(std::to_string(w));
      m.append("x").append(std::to_string(h)).append(" (all frames must have one size)");
      return xanim::unexpected(std::move(m));
    }
    if (f.width < 1 || f.height < 1 ||
        f.rgba.size() != static_cast<std::size_t>(f.width) * f.height * 4) {
      std::string m = "contact sheet: frame ";
      m.append(std::to_string(i)).append(" has ").append(std::to_string(f.rgba.size()));
      m.append(" values, expected width x height x 4");
      return xanim::unexpected(std::move(m));
    }
  }
  auto layout =
      layout_with_lines(static_cast<int>(frames.size()), w, h, label_lines(frames), options);
  if (!layout) return layout;
  const ContactSheetLayout& l = *layout;

  std::error_code ec;
  if (!std::filesystem::is_regular_file(options.font, ec)) {
    std::string m = "contact sheet: font not found: ";
    m.append(options.font).append(" (install Debian's fonts-dejavu-core)");
    return xanim::unexpected(std::move(m));
  }
  const std::filesystem::path out(png_path);
  const std::filesystem::path dir = out.has_parent_path() ? out.parent_path() : ".";
  if (!std::filesystem::is_directory(dir, ec)) {
    std::string m = "contact sheet: cannot write ";
    m.append(png_path).append(": no such directory ").append(dir.string());
    return xanim::unexpected(std::move(m));
  }

  // The sheet is composed in linear light and converted to sRGB once; the text is drawn
  // afterwards so its anti-aliasing is in display space, as FreeType intends.
  const OIIO::ImageSpec sheet_spec(l.width, l.height, 4, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf sheet(sheet_spec);
  const float bg[4] = {options.background, options.background, options.background, 1.0f};
  OIIO::ImageBufAlgo::fill(sheet, bg);
  // The label bands are darker than the background so light text reads on them.
  const float band[4] = {0.02f, 0.02f, 0.02f, 1.0f};

  const OIIO::ImageSpec frame_spec(w, h, 4, OIIO::TypeDesc::FLOAT);
  const OIIO::ROI tile_roi(0, l.tile_width, 0, l.tile_height, 0, 1, 0, 4);
  OIIO::ImageBuf tile_bg(OIIO::ImageSpec(l.tile_width, l.tile_height, 4, OIIO::TypeDesc::FLOAT));
  OIIO::ImageBufAlgo::fill(tile_bg, bg);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const int ii = static_cast<int>(i);
    OIIO::ImageBuf src(frame_spec, const_cast<float*>(frames[i].rgba.data()));
    OIIO::ImageBuf scaled = OIIO::ImageBufAlgo::resize(src, "", 0.0f, tile_roi);
    OIIO::ImageBuf over = OIIO::ImageBufAlgo::over(scaled, tile_bg);
    if (over.has_error() ||
        !OIIO::ImageBufAlgo::paste(sheet, l.tile_x(ii), l.tile_y(ii), 0, 0, over)) {
      std::string m = "contact sheet: compositing frame ";
      m.append(std::to_string(i)).append(" failed: ").append(over.geterror());
      m.append(sheet.geterror());
      return xanim::unexpected(std::move(m));
    }
    if (l.label_height > 0) {
      const OIIO::ROI band_roi(l.tile_x(ii), l.tile_x(ii) + l.tile_width, l.label_y(ii),
                               l.label_y(ii) + l.label_height, 0, 1, 0, 4);
      OIIO::ImageBufAlgo::fill(sheet, band, band_roi);
    }
  }
  OIIO::ImageBuf display = OIIO::ImageBufAlgo::colorconvert(sheet, "linear", "sRGB");
  if (display.has_error()) {
    std::string m = "contact sheet: colour conversion failed: ";
    m.append(display.geterror());
    return xanim::unexpected(std::move(m));
  }
  const int font_size = derived_font_size(options);
  const int line_height = font_size * 5 / 4;
  const float text[4] = {0.92f, 0.92f, 0.92f, 1.0f};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const int ii = static_cast<int>(i);
    // Clip every line to its own band so a long label never spills into the next tile.
    const OIIO::ROI band_roi(l.tile_x(ii), l.tile_x(ii) + l.tile_width, l.label_y(ii),
                             l.label_y(ii) + l.label_height, 0, 1, 0, 4);
    for (std::size_t line = 0; line < frames[i].label.size(); ++line) {
      if (frames[i].label[line].empty()) continue;
      const int x = l.tile_x(ii) + std::max(2, font_size / 3);
      const int y = l.label_y(ii) + line_height / 4 + (static_cast<int>(line) + 1) * line_height -
                    line_height / 5;
      if (!OIIO::ImageBufAlgo::render_text(display, x, y, frames[i].label[line], font_size,
                                           options.font, text, OIIO::ImageBufAlgo::TextAlignX::Left,
                                           OIIO::ImageBufAlgo::TextAlignY::Baseline, 0, band_roi)) {
        std::string m = "contact sheet: drawing the label of frame ";
        m.append(std::to_string(i)).append(" failed: ").append(display.geterror());
        return xanim::unexpected(std::move(m));
      }
    }
  }
  if (!display.write(png_path, OIIO::TypeDesc::UINT8, "png")) {
    std::string m = "contact sheet: cannot write ";
    m.append(png_path).append(": ").append(display.geterror());
    return xanim::unexpected(std::move(m));
  }
  return layout;
}

xanim::Expected<SheetFrame> read_sheet_frame(const std::string& path,
                                             std::vector<std::string> label) {
  OIIO::ImageBuf in(path);
  if (!in.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    std::string m = "contact sheet: cannot read ";
    m.append(path).append(": ").append(in.geterror());
    return xanim::unexpected(std::move(m));
  }
  const OIIO::ImageSpec& spec = in.spec();
  const int r = spec.channelindex("R"), g = spec.channelindex("G"), b = spec.channelindex("B");
  const int a = spec.channelindex("A");
  if (r < 0 || g < 0 || b < 0) {
    std::string m = "contact sheet: ";
    m.append(path).append(" has no R, G, B channels");
    return xanim::unexpected(std::move(m));
  }
  // A missing alpha channel is opaque: -1 in the order with a fill value of 1.
  const int order[4] = {r, g, b, a};
  const float fill[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  OIIO::ImageBuf rgba = OIIO::ImageBufAlgo::channels(in, 4, order, fill);
  if (rgba.has_error()) {
    std::string m = "contact sheet: ";
    m.append(path).append(": ").append(rgba.geterror());
    return xanim::unexpected(std::move(m));
  }
  SheetFrame f;
  f.width = spec.width;
  f.height = spec.height;
  f.rgba.resize(static_cast<std::size_t>(f.width) * f.height * 4);
  rgba.get_pixels(OIIO::ROI(spec.x, spec.x + spec.width, spec.y, spec.y + spec.height, 0, 1, 0, 4),
                  OIIO::TypeDesc::FLOAT, f.rgba.data());
  f.label = std::move(label);
  return f;
}

}  // namespace xanim::render
