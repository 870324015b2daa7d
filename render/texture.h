// SPDX-License-Identifier: MIT
// Diffuse textures: loading through OpenImageIO and filtered lookup.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "base/expected.h"

namespace xanim::render {

// An immutable linear-RGBA float image. Safe to share between threads once built.
class Texture {
 public:
  // Loads the first subimage of any file OpenImageIO reads. 1 channel is grey, 2 grey+alpha,
  // 3 RGB, 4 or more RGBA (extra channels ignored). 8- and 16-bit integer images, and images
  // tagged sRGB, are decoded from sRGB to linear; float images are taken as linear. Alpha is
  // never decoded. Errors: missing or unreadable file, undecodable data, zero size, or more
  // than 2^28 pixels.
  static Expected<Texture> load(const std::string& path);

  // Builds a texture from linear, straight (not premultiplied) RGBA pixels, row-major from the
  // top-left. Errors when width or height is not positive or the pixel count does not match.
  static Expected<Texture> from_pixels(int width, int height, std::vector<glm::vec4> pixels);

  int width() const { return width_; }
  int height() const { return height_; }
  const std::string& path() const { return path_; }
  // True when some texel's alpha is below 1 (the texture can make a surface see-through).
  bool has_transparency() const { return has_transparency_; }

  // Bilinear lookup with wrapping in both directions. uv (0,0) is the top-left corner of the
  // image and (1,1) the bottom-right (D3D convention); any finite uv is valid.
  glm::vec4 sample(glm::vec2 uv) const;

  // The stored texel at integer coordinates (0 <= x < width, 0 <= y < height).
  const glm::vec4& texel(int x, int y) const {
    return pixels_[static_cast<size_t>(y) * width_ + x];
  }

 private:
  Texture() = default;
  int width_ = 0;
  int height_ = 0;
  std::string path_;
  bool has_transparency_ = false;
  std::vector<glm::vec4> pixels_;
};

// sRGB transfer functions on one channel value (the IEC 61966-2-1 piecewise curve).
float srgb_to_linear(float v);
float linear_to_srgb(float v);

}  // namespace xanim::render
