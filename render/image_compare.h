// SPDX-License-Identifier: MIT
//
// Comparing two images channel by channel the way OpenImageIO's `ImageBufAlgo::compare` and its
// `idiff` program do, so that a threshold a user knows from idiff means the same here
// (`xanim check`, and the project's golden-image tests). Facts taken from OIIO 2.4, checked
// against the installed `idiff` (tests/render/image_compare_test.cpp runs it on the same files):
//
//   - For every pixel and channel, the error is |a − b|. A value is over a threshold T when the
//     error exceeds T and, if a relative threshold R > 0 is given, also exceeds R × (|a| + |b|)/2.
//   - `failed_pixels` counts pixels with at least one channel over `fail` (likewise `warned_pixels`
//     with `warn`); `max_error` is the largest error, with its pixel and channel.
//   - Verdict (idiff): PASS when at most `allow_failures` pixels failed (0 by default: a frame
//     with no failing pixel passes, whatever its warnings); else FAIL when more than
//     `fail_percent` % of the pixels failed or max_error > `hard_fail`; else WARN when more than
//     `warn_percent` % were over `warn` or max_error > `hard_warn`; else PASS. A warning is thus
//     a frame whose failing pixels stay within the fail limits.
//   - Non-finite values: a NaN matches a NaN and an infinity matches the same infinity (both
//     sides agree: not an error, as in OIIO). Where they disagree (a silhouette moved across a
//     `Z` = +inf background, a NaN appeared) OIIO sets max_error to +inf, which fails any
//     `hard_fail`; here such a pixel counts as failed and warned and is counted in
//     `nonfinite_mismatches`, and max_error stays the largest finite error, so `fail_percent`
//     decides about a silhouette's few pixels as it does for any other difference.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "base/expected.h"

namespace xanim::render {

// Pixel-interleaved float channels of one image, rows from the top.
struct ChannelImage {
  int width = 0;
  int height = 0;
  std::vector<std::string> channels;  // names, in the order of `values`
  std::vector<float> values;          // width × height × channels.size()
  float at(int x, int y, std::size_t c) const {
    return values[(static_cast<std::size_t>(y) * width + x) * channels.size() + c];
  }
};

// The channels of the image file `path` (any format OIIO reads; subimage 0) listed in
// `channels`, in that order; all of the file's channels when `channels` is empty. Fails naming the
// file when it cannot be read, or naming the channel and listing the file's channels when one
// is missing.
Expected<ChannelImage> read_channels(const std::string& path,
                                     const std::vector<std::string>& channels = {});

// The thresholds, with idiff's flag names. The fail defaults are the project's (OIIO's own
// testsuite values, tests/golden/README.md), not idiff's (fail 1e-6, no percentage, no hard
// limit), because a render compared on another machine may differ in the last bits; the warn
// defaults are idiff's, so a frame with failing pixels within the fail limits is a warning.
struct CompareThresholds {
  double fail = 0.004;
  double fail_relative = 0.0;  // 0: absolute threshold only
  double fail_percent = 0.02;  // of the pixels
  double hard_fail = 0.012;
  long allow_failures = 0;  // this many failed pixels never fail the image
  double warn = 1e-6;
  double warn_relative = 0.0;
  double warn_percent = 0.0;
  double hard_warn = std::numeric_limits<double>::infinity();
};

enum class CompareVerdict { pass, warn, fail };
const char* to_string(CompareVerdict verdict);  // "pass" | "warn" | "fail"

struct CompareResult {
  double mean_error = 0.0;  // over the finite (value, value) pairs compared
  double rms_error = 0.0;
  double max_error = 0.0;  // the largest finite error
  int max_x = 0, max_y = 0;
  std::size_t max_channel = 0;
  float max_fresh = 0.0f, max_ref = 0.0f;  // the two values there
  long failed_pixels = 0;
  long warned_pixels = 0;
  long nonfinite_mismatches = 0;  // pixels with a channel finite on one side only, or NaN on one
  double failed_percent = 0.0;
  double warned_percent = 0.0;
  CompareVerdict verdict = CompareVerdict::pass;
};

// `fresh` against `ref`. They must have the same size and the same channel names in the same
// order (a broken contract otherwise: the caller reports a mismatch as an error of its own).
CompareResult compare_images(const ChannelImage& fresh, const ChannelImage& ref,
                             const CompareThresholds& thresholds);

// "64x36 with R, G, B, A" against another: an error message naming both files when the sizes
// or the channel lists differ, else nothing.
Expected<void> check_comparable(const ChannelImage& fresh, const std::string& fresh_path,
                                const ChannelImage& ref, const std::string& ref_path);

// Report pictures, 8-bit sRGB PNGs. `display` shows premultiplied linear R, G, B, A (the first
// four channels when named R, G, B, A; a single channel as grey, scaled to its finite range)
// over an 8-pixel checkerboard so that alpha reads. `diff` shows |fresh − ref| × `scale` per
// pixel (the largest over the channels, alpha included, so a moved silhouette never hides), with
// non-finite mismatches in magenta.
Expected<void> write_display_png(const std::string& path, const ChannelImage& image);
Expected<void> write_diff_png(const std::string& path, const ChannelImage& fresh,
                              const ChannelImage& ref, float scale = 16.0f);

}  // namespace xanim::render
