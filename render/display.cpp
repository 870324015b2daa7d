// SPDX-License-Identifier: MIT
#include "render/display.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

namespace xanim::render {
namespace {

// The curve in double: the tables are built from it, so codes do not depend on float
// rounding of intermediate steps.
double curve(double x) {
  if (!(x > 0.0)) return 0.0;
  const double k = kDisplayKnee;
  if (x <= k) return x;
  const double u = (x - k) / (1.0 - k);
  return k + (1.0 - k) * u / (1.0 + u);
}

double curve_inverse(double y) {
  if (!(y > 0.0)) return 0.0;
  const double k = kDisplayKnee;
  if (y <= k) return y;
  if (y >= 1.0) return std::numeric_limits<double>::infinity();
  const double v = (y - k) / (1.0 - k);
  return k + (1.0 - k) * v / (1.0 - v);
}

}  // namespace

float display_curve(float x) {
  return static_cast<float>(curve(x));
}
float display_curve_inverse(float y) {
  return static_cast<float>(curve_inverse(y));
}

double srgb_encode(double linear) {
  if (!(linear > 0.0)) return 0.0;
  if (linear >= 1.0) return 1.0;
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

double srgb_decode(double encoded) {
  if (!(encoded > 0.0)) return 0.0;
  if (encoded >= 1.0) return 1.0;
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

Expected<DisplayTransform> DisplayTransform::create(const DisplayOptions& options) {
  if (!(std::isfinite(options.exposure_stops) && std::fabs(options.exposure_stops) <= 16.0f)) {
    return unexpected("display exposure " + std::to_string(options.exposure_stops) +
                      " stops is outside [-16, 16]");
  }
  DisplayTransform t;
  t.options_ = options;
  const double scale = std::exp2(static_cast<double>(options.exposure_stops));
  // Code i + 1 starts where 255 * srgb_encode(curve(E x)) reaches i + 0.5. Comparing against
  // these thresholds is the exact rounding, and it costs a binary search instead of a pow.
  for (int i = 0; i < 255; ++i) {
    const double display = srgb_decode((i + 0.5) / 255.0);
    t.thresholds_[i] = static_cast<float>(curve_inverse(display) / scale);
  }
  // Exact (binary search) codes of each bucket's smallest float, for the fast path.
  t.bucket_codes_.resize(size_t{1} << 17);
  for (uint32_t bucket = 0; bucket < (uint32_t{1} << 17); ++bucket) {
    const uint32_t bits = bucket << 15;
    float x;
    std::memcpy(&x, &bits, sizeof x);
    t.bucket_codes_[bucket] =
        x > 0.0f
            ? static_cast<uint8_t>(std::upper_bound(t.thresholds_.begin(), t.thresholds_.end(), x) -
                                   t.thresholds_.begin())
            : 0;
  }
  for (int c = 0; c < 3; ++c) {
    const uint8_t code = options.background[c];
    // 255 has no finite preimage (the curve never reaches 1): take the lowest value that
    // encodes to 255, so transparent pixels still show exactly the background.
    t.background_linear_[c] =
        code == 255 ? t.thresholds_[254]
                    : static_cast<float>(curve_inverse(srgb_decode(code / 255.0)) / scale);
  }
  return t;
}

uint8_t DisplayTransform::encode(float x) const {
  // A bucket spans 2^-8 = 0.4 % of its value; neighbouring thresholds are >= 1 % apart (sRGB's
  // steepest relative step, near code 255, is 2.4 / 255), so at most one lies inside a bucket
  // and one step corrects the bucket's start. Negative values and NaN (sign bit or exponent
  // all ones) land in buckets of code 0 and fail every comparison.
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  int code = bucket_codes_[bits >> 15];
  while (code < 255 && x >= thresholds_[code]) ++code;
  return static_cast<uint8_t>(code);
}

std::array<uint8_t, 3> DisplayTransform::encode_pixel(const glm::vec4& rgba) const {
  // Non-finite alpha counts as 0 (the pixel shows the background).
  const float a = std::isfinite(rgba.a) ? std::clamp(rgba.a, 0.0f, 1.0f) : 0.0f;
  std::array<uint8_t, 3> out{};
  for (int c = 0; c < 3; ++c) {
    const float colour = std::isfinite(rgba[c]) && rgba[c] > 0.0f ? rgba[c] : 0.0f;
    out[c] = encode(colour + (1.0f - a) * background_linear_[c]);
  }
  return out;
}

Expected<Rgb8Image> DisplayTransform::apply(const Framebuffer& frame) const {
  if (frame.width <= 0 || frame.height <= 0) {
    return unexpected("display: the frame has no pixels (" + std::to_string(frame.width) + "x" +
                      std::to_string(frame.height) + ")");
  }
  const size_t n = static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height);
  if (frame.rgba.size() != n) {
    return unexpected("display: the frame holds " + std::to_string(frame.rgba.size()) +
                      " pixels, its size " + std::to_string(frame.width) + "x" +
                      std::to_string(frame.height) + " needs " + std::to_string(n));
  }
  Rgb8Image image;
  image.width = frame.width;
  image.height = frame.height;
  image.rgb.resize(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const std::array<uint8_t, 3> p = encode_pixel(frame.rgba[i]);
    std::copy(p.begin(), p.end(), image.rgb.begin() + static_cast<std::ptrdiff_t>(3 * i));
  }
  return image;
}

Expected<Rgb8Image> to_display(const Framebuffer& frame, const DisplayOptions& options) {
  auto transform = DisplayTransform::create(options);
  if (!transform) return unexpected(transform.error());
  return transform->apply(frame);
}

}  // namespace xanim::render
