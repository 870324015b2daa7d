// SPDX-License-Identifier: MIT
// libxanim_oiio.so: render/'s uses of OpenImageIO, loaded on demand (render/internal/
// image_module.h says why). Self-contained: it links OpenImageIO and nothing of xanim's
// static libraries, and uses only header-only types from them.
#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/
#include <algorithm>
#include <exception>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include "render/internal/image_module.h"

namespace xanim::render::image_module {
namespace {

ReadStage read(const std::string& path, const ReadRequest& request, ImageFile& out,
               std::string& error) {
  OIIO::ImageSpec config;
  if (request.straight_alpha) config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    error = OIIO::geterror();
    return ReadStage::open;
  }
  const OIIO::ImageSpec& spec = in->spec();
  out.width = spec.width;
  out.height = spec.height;
  out.depth = spec.depth;
  out.channel_names = spec.channelnames;
  out.colorspace = spec.get_string_attribute("oiio:ColorSpace");
  out.integer_format = spec.format.basetype == OIIO::TypeDesc::UINT8 ||
                       spec.format.basetype == OIIO::TypeDesc::UINT16;
  out.unassociated_alpha = spec.get_int_attribute("oiio:UnassociatedAlpha", 0) != 0;
  const int64_t w = spec.width, h = spec.height, d = spec.depth;
  if (w <= 0 || h <= 0 || d <= 0 || spec.nchannels <= 0) return ReadStage::shape;
  if (request.max_pixels > 0 && w * h > request.max_pixels) return ReadStage::shape;
  for (const std::string& name : request.required_channels) {
    if (spec.channelindex(name) < 0) return ReadStage::channels;
  }
  try {
    out.pixels.resize(static_cast<size_t>(w * h * d * spec.nchannels));
  } catch (const std::exception& e) {
    error = e.what();
    return ReadStage::decode;
  }
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, out.pixels.data())) {
    error = in->geterror();
    return ReadStage::decode;
  }
  in->close();
  return ReadStage::ok;
}

bool write_srgb_png(const std::string& path, int width, int height, const unsigned char* rgba,
                    std::string& error) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) {
    error = OIIO::geterror();
    return false;
  }
  OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  // The bytes are already straight alpha; without this OIIO would divide by alpha again.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgba) || !out->close()) {
    error = out->geterror();
    return false;
  }
  return true;
}

bool write_rgb_png(const std::string& path, int width, int height, const float* rgb,
                   std::string& error) {
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buf(spec, const_cast<float*>(rgb));
  if (!buf.write(path, OIIO::TypeDesc::UINT8, "png")) {
    error = buf.geterror();
    return false;
  }
  return true;
}

bool draw_contact_sheet(const std::string& png_path, const ContactSheetLayout& l,
                        const std::vector<SheetFrame>& frames, const ContactSheetOptions& options,
                        int font_size, std::string& error) {
  const int w = frames[0].width, h = frames[0].height;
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
      error = "contact sheet: compositing frame ";
      error.append(std::to_string(i)).append(" failed: ").append(over.geterror());
      error.append(sheet.geterror());
      return false;
    }
    if (l.label_height > 0) {
      const OIIO::ROI band_roi(l.tile_x(ii), l.tile_x(ii) + l.tile_width, l.label_y(ii),
                               l.label_y(ii) + l.label_height, 0, 1, 0, 4);
      OIIO::ImageBufAlgo::fill(sheet, band, band_roi);
    }
  }
  OIIO::ImageBuf display = OIIO::ImageBufAlgo::colorconvert(sheet, "linear", "sRGB");
  if (display.has_error()) {
    error = "contact sheet: colour conversion failed: ";
    error.append(display.geterror());
    return false;
  }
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
        error = "contact sheet: drawing the label of frame ";
        error.append(std::to_string(i)).append(" failed: ").append(display.geterror());
        return false;
      }
    }
  }
  if (!display.write(png_path, OIIO::TypeDesc::UINT8, "png")) {
    error = "contact sheet: cannot write ";
    error.append(png_path).append(": ").append(display.geterror());
    return false;
  }
  return true;
}

int openimageio_version() {
  return OIIO::openimageio_version();
}

constexpr Functions kFunctions = {
    kAbiVersion, read, write_srgb_png, write_rgb_png, draw_contact_sheet, openimageio_version};

}  // namespace
}  // namespace xanim::render::image_module

extern "C" __attribute__((visibility("default"))) const xanim::render::image_module::Functions*
xanim_image_module_functions() {
  return &xanim::render::image_module::kFunctions;
}
