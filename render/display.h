// SPDX-License-Identifier: MIT
// The display transform of preview outputs (GIF, MP4): a rendered frame in premultiplied
// scene-linear RGBA becomes 8-bit sRGB-encoded RGB as a viewer shows it. EXRs never pass
// through it; they stay scene-linear with alpha.
//
// Per pixel and channel, with c the premultiplied colour, a the alpha (clamped to [0, 1]),
// B the background and E = 2^exposure_stops:
//
//   x = E * (max(c, 0) + (1 - a) * B)           composite over the background, scene-linear
//   y = curve(x)                                the display curve below, y in [0, 1)
//   code = round(255 * srgb_encode(y))          IEC 61966-2-1 sRGB encoding
//
// The display curve is linear up to a knee and then a rational shoulder that approaches 1
// but never reaches it, so no finite value clips (knee k = 0.5):
//
//   curve(x) = x                                for x <= k
//   curve(x) = k + (1 - k) * u / (1 + u),       u = (x - k) / (1 - k), for x > k
//
// It is continuous with slope 1 at the knee (no visible kink) and strictly increasing. Below
// the knee nothing changes against a plain sRGB encoding: black stays 0 and 18 % mid grey
// stays code 118. A white Lambertian surface facing a key light of radiance 1 (render/
// renderer.h's shading model gives it x = 1) shows as code 225 (not clipped), the same with
// the default fill and sky (x ~ 1.45) as 235, x = 4 as 248, x = 16 as 253; code 254 starts at
// x ~ 18.8 and 255 only at x ~ 56. Why a fixed curve and not an exposure chosen from the scene: a
// per-frame exposure flickers as the subject turns, a per-sequence one needs every frame
// before the first can be encoded; the curve is a pure function of the pixel, so movies
// stream and two renders of the same scene match.
//
// The background is given as the 8-bit sRGB colour a viewer should see where nothing was
// rendered; it is taken back through the curve into scene-linear, so alpha 0 gives exactly
// that colour and partial coverage (antialiased edges, the shadow catcher's darkening) mixes
// in scene-linear light. Non-finite values count as 0.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "base/expected.h"
#include "render/framebuffer.h"

namespace xanim::render {

// An 8-bit sRGB-encoded RGB image, row-major from the top-left: pixel (x, y) is
// rgb[3 * (y * width + x) + channel].
struct Rgb8Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;

  friend bool operator==(const Rgb8Image&, const Rgb8Image&) = default;
};

// The knee of the display curve (see above).
inline constexpr float kDisplayKnee = 0.5f;

struct DisplayOptions {
  // What a viewer sees where the frame is transparent: a neutral mid grey by default, light
  // enough for dark materials and the ground shadow, dark enough for white ones.
  std::array<uint8_t, 3> background{128, 128, 128};
  // Scales the scene-linear colour by 2^exposure_stops before the curve; in [-16, 16].
  float exposure_stops = 0.0f;
};

// The display curve and its inverse (see above). display_curve(x) for x <= 0 (and NaN) is 0;
// display_curve_inverse(y) is defined for y in [0, 1) and +inf for y >= 1.
float display_curve(float x);
float display_curve_inverse(float y);
// IEC 61966-2-1 sRGB encoding of a linear value in [0, 1], and its inverse.
double srgb_encode(double linear);
double srgb_decode(double encoded);

// The transform with its tables built once; applying it is a pure function of the frame.
// Safe to use from several threads at once (it is immutable after create()).
class DisplayTransform {
 public:
  // Errors: exposure outside [-16, 16] or not finite.
  static Expected<DisplayTransform> create(const DisplayOptions& options = {});

  // The 8-bit code of one scene-linear channel value x (composited already), exactly
  // round(255 * srgb_encode(curve(E * x))) with ties rounding up.
  uint8_t encode(float x) const;
  // One pixel: premultiplied `rgba` composited over the background and encoded.
  std::array<uint8_t, 3> encode_pixel(const glm::vec4& rgba) const;
  // A whole frame. Errors: a frame without pixels or whose rgba size is not width * height.
  Expected<Rgb8Image> apply(const Framebuffer& frame) const;

  const DisplayOptions& options() const { return options_; }
  // The background in scene-linear units (before exposure), what alpha 0 composites to.
  const std::array<float, 3>& background_linear() const { return background_linear_; }

 private:
  DisplayTransform() = default;
  DisplayOptions options_;
  std::array<float, 3> background_linear_{};
  // thresholds_[i]: the smallest scene-linear value (exposure applied) whose code is i + 1.
  std::array<float, 255> thresholds_{};
  // The code of the smallest float of each bucket of floats with equal top 17 bits (sign,
  // exponent, 8 mantissa bits): a start that is at most one threshold short (see encode).
  std::vector<uint8_t> bucket_codes_;
};

// The transform as one pure call: DisplayTransform::create(options)->apply(frame).
Expected<Rgb8Image> to_display(const Framebuffer& frame, const DisplayOptions& options = {});

}  // namespace xanim::render
