// SPDX-License-Identifier: MIT
#include "render/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>

#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/
#include "render/internal/image_module.h"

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

  Expected<const image_module::Functions*> module = image_module::functions();
  if (!module.has_value()) {
    return xanim::unexpected("contact sheet: " + module.error().message);
  }
  std::string error;
  if (!(*module)->draw_contact_sheet(png_path, l, frames, options, derived_font_size(options),
                                     error)) {
    return xanim::unexpected(std::move(error));
  }
  return layout;
}

xanim::Expected<SheetFrame> read_sheet_frame(const std::string& path,
                                             std::vector<std::string> label) {
  Expected<const image_module::Functions*> module = image_module::functions();
  if (!module.has_value()) {
    return xanim::unexpected("contact sheet: cannot read " + path + ": " + module.error().message);
  }
  image_module::ImageFile file;
  std::string error;
  const image_module::ReadStage stage = (*module)->read(path, {}, file, error);
  if (stage != image_module::ReadStage::ok || file.depth != 1) {
    if (error.empty())
      error = stage == image_module::ReadStage::open ? "not an image file OpenImageIO can read"
                                                     : "not a 2-D image with pixels";
    std::string m = "contact sheet: cannot read ";
    m.append(path).append(": ").append(error);
    return xanim::unexpected(std::move(m));
  }
  const int order[4] = {file.channel_index("R"), file.channel_index("G"), file.channel_index("B"),
                        file.channel_index("A")};
  if (order[0] < 0 || order[1] < 0 || order[2] < 0) {
    std::string m = "contact sheet: ";
    m.append(path).append(" has no R, G, B channels");
    return xanim::unexpected(std::move(m));
  }
  SheetFrame f;
  f.width = file.width;
  f.height = file.height;
  const std::size_t pixels = static_cast<std::size_t>(f.width) * f.height;
  const std::size_t nc = file.channel_names.size();
  f.rgba.resize(pixels * 4);
  for (std::size_t p = 0; p < pixels; ++p) {
    for (int c = 0; c < 4; ++c) {
      // A missing alpha channel is opaque.
      f.rgba[p * 4 + c] =
          order[c] >= 0 ? file.pixels[p * nc + static_cast<std::size_t>(order[c])] : 1.0f;
    }
  }
  f.label = std::move(label);
  return f;
}

}  // namespace xanim::render
