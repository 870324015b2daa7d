// SPDX-License-Identifier: MIT
#include "render/texture.h"

#include <cmath>
#include <filesystem>
#include <memory>

#include <strings.h>

#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/
#include "render/internal/image_module.h"

namespace xanim::render {

float srgb_to_linear(float v) {
  if (v <= 0.04045f) return v / 12.92f;
  return std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float v) {
  if (v <= 0.0031308f) return v * 12.92f;
  return 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

Expected<Texture> Texture::from_pixels(int width, int height, std::vector<glm::vec4> pixels) {
  if (width <= 0 || height <= 0) {
    return unexpected("texture: size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is not positive");
  }
  if (pixels.size() != static_cast<size_t>(width) * static_cast<size_t>(height)) {
    return unexpected("texture: " + std::to_string(pixels.size()) + " pixels for " +
                      std::to_string(width) + "x" + std::to_string(height));
  }
  Texture t;
  t.width_ = width;
  t.height_ = height;
  t.pixels_ = std::move(pixels);
  for (const glm::vec4& p : t.pixels_) {
    if (p.a < 1.0f) {
      t.has_transparency_ = true;
      break;
    }
  }
  return t;
}

Expected<Texture> Texture::load(const std::string& path) {
  const std::string where = "texture \"" + path + "\"";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return unexpected(where + ": file not found");
  }
  Expected<const image_module::Functions*> module = image_module::functions();
  if (!module.has_value()) return unexpected(where + ": " + module.error().message);
  // Ask for straight alpha: readers of unassociated formats (PNG, TGA) would otherwise
  // premultiply, and in sRGB space at that.
  image_module::ReadRequest request;
  request.straight_alpha = true;
  request.max_pixels = int64_t{1} << 28;
  image_module::ImageFile image;
  std::string error;
  switch ((*module)->read(path, request, image, error)) {
    case image_module::ReadStage::ok:
      break;
    case image_module::ReadStage::open:
      return unexpected(where + ": cannot read: " + error);
    case image_module::ReadStage::shape:
    case image_module::ReadStage::channels:
      if (image.width <= 0 || image.height <= 0 || image.channel_names.empty()) {
        return unexpected(where + ": image has no pixels");
      }
      return unexpected(where + ": image is too large");
    case image_module::ReadStage::decode:
      return unexpected(where + ": cannot decode: " + error);
  }
  if (image.depth != 1) return unexpected(where + ": not a 2-D image (a volume)");
  const int64_t w = image.width, h = image.height;
  const int nc = static_cast<int>(image.channel_names.size());
  const std::vector<float>& raw = image.pixels;
  const bool srgb = strcasecmp(image.colorspace.c_str(), "sRGB") == 0 ||
                    (image.integer_format && strcasecmp(image.colorspace.c_str(), "linear") != 0);
  // Formats that store premultiplied colour (EXR) do not set this flag; we shade with straight
  // colour and use alpha as opacity, so divide it out.
  const bool premultiplied = nc == 2 || nc >= 4 ? !image.unassociated_alpha : false;
  std::vector<glm::vec4> pixels(static_cast<size_t>(w * h));
  for (size_t i = 0; i < pixels.size(); ++i) {
    const float* p = &raw[i * nc];
    glm::vec4 c;
    if (nc == 1) {
      c = glm::vec4(p[0], p[0], p[0], 1.0f);
    } else if (nc == 2) {
      c = glm::vec4(p[0], p[0], p[0], p[1]);
    } else if (nc == 3) {
      c = glm::vec4(p[0], p[1], p[2], 1.0f);
    } else {
      c = glm::vec4(p[0], p[1], p[2], p[3]);
    }
    if (premultiplied && c.a > 0.0f) {
      for (int k = 0; k < 3; ++k) c[k] /= c.a;
    }
    if (srgb) {
      for (int k = 0; k < 3; ++k) c[k] = srgb_to_linear(c[k]);
    }
    pixels[i] = c;
  }
  Expected<Texture> t = from_pixels(static_cast<int>(w), static_cast<int>(h), std::move(pixels));
  if (t.has_value()) t->path_ = path;
  return t;
}

glm::vec4 Texture::sample(glm::vec2 uv) const {
  // Texel centres sit at (i + 0.5) / size, so subtract half a texel before splitting into the
  // integer cell and the blend fractions.
  const float fx = uv.x * static_cast<float>(width_) - 0.5f;
  const float fy = uv.y * static_cast<float>(height_) - 0.5f;
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  const float tx = fx - x0f, ty = fy - y0f;
  // fmod keeps huge but finite coordinates from overflowing the int conversion.
  auto wrap = [](float v, int n) {
    float m = std::fmod(v, static_cast<float>(n));
    if (m < 0.0f) m += static_cast<float>(n);
    int i = static_cast<int>(m);
    return i >= n ? 0 : i;
  };
  const int x0 = wrap(x0f, width_), y0 = wrap(y0f, height_);
  const int x1 = x0 + 1 == width_ ? 0 : x0 + 1;
  const int y1 = y0 + 1 == height_ ? 0 : y0 + 1;
  const glm::vec4 top = texel(x0, y0) * (1.0f - tx) + texel(x1, y0) * tx;
  const glm::vec4 bottom = texel(x0, y1) * (1.0f - tx) + texel(x1, y1) * tx;
  return top * (1.0f - ty) + bottom * ty;
}

}  // namespace xanim::render
