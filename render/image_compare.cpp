// SPDX-License-Identifier: MIT
#include "render/image_compare.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/
#include "render/internal/image_module.h"

namespace xanim::render {

const char* to_string(CompareVerdict verdict) {
  switch (verdict) {
    case CompareVerdict::pass:
      return "pass";
    case CompareVerdict::warn:
      return "warn";
    case CompareVerdict::fail:
      return "fail";
  }
  return "?";
}

Expected<ChannelImage> read_channels(const std::string& path,
                                     const std::vector<std::string>& channels) {
  Expected<const image_module::Functions*> module = image_module::functions();
  if (!module.has_value()) return unexpected(path + ": cannot read: " + module.error().message);
  image_module::ReadRequest request;
  request.required_channels = channels;
  image_module::ImageFile file;
  std::string error;
  const image_module::ReadStage stage = (*module)->read(path, request, file, error);
  if (stage == image_module::ReadStage::open) {
    if (error.empty()) error = "not an image file OpenImageIO can read";
    return unexpected(path + ": cannot read: " + error);
  }
  if (stage == image_module::ReadStage::shape || file.depth != 1) {
    return unexpected(path + ": not a 2-D image");
  }
  ChannelImage image;
  image.width = file.width;
  image.height = file.height;
  // Each channel asked for is looked up by name, and a missing one is an error that lists what
  // the file has, never a comparison of fewer values.
  image.channels = channels.empty() ? file.channel_names : channels;
  std::vector<std::size_t> index;
  for (const std::string& name : image.channels) {
    const int found = file.channel_index(name);
    if (found < 0) {
      std::string have;
      for (const std::string& n : file.channel_names) have += (have.empty() ? "" : ", ") + n;
      return unexpected(path + ": no channel '" + name + "' (the file has " + have + ")");
    }
    index.push_back(static_cast<std::size_t>(found));
  }
  if (stage != image_module::ReadStage::ok) {
    return unexpected(path + ": cannot read the pixels: " + error);
  }
  const std::size_t pixels = static_cast<std::size_t>(file.width) * file.height;
  const std::size_t nchannels = file.channel_names.size();
  const std::size_t n = index.size();
  image.values.resize(pixels * n);
  for (std::size_t p = 0; p < pixels; ++p) {
    for (std::size_t c = 0; c < n; ++c)
      image.values[p * n + c] = file.pixels[p * nchannels + index[c]];
  }
  return image;
}

Expected<void> check_comparable(const ChannelImage& fresh, const std::string& fresh_path,
                                const ChannelImage& ref, const std::string& ref_path) {
  auto describe = [](const ChannelImage& i) {
    std::string s = std::to_string(i.width) + "x" + std::to_string(i.height) + " with ";
    for (std::size_t c = 0; c < i.channels.size(); ++c) s += (c ? ", " : "") + i.channels[c];
    return s;
  };
  // Channel order included: two images with the same channels in another order are not compared
  // value by value, since each position would pair different channels.
  if (fresh.width != ref.width || fresh.height != ref.height || fresh.channels != ref.channels) {
    return unexpected(fresh_path + " is " + describe(fresh) + " but the reference " + ref_path +
                      " is " + describe(ref));
  }
  return ok();
}

namespace {

// Over the threshold in idiff's sense: the comparisons are written so that a NaN error is over.
bool over(double error, double absolute, double relative, double a, double b) {
  if (error <= absolute) return false;
  if (relative > 0.0 && error <= relative * 0.5 * (std::abs(a) + std::abs(b))) return false;
  return true;
}

// Both sides agree on a non-finite value: a NaN against a NaN, an infinity against itself.
bool agree_nonfinite(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) || (std::isinf(a) && a == b);
}

// idiff's order: within allow_failures nothing else is looked at (so a frame without a failing
// pixel is never a warning), then the fail limits, then the warn limits.
CompareVerdict verdict_of(const CompareResult& r, const CompareThresholds& t, long pixels) {
  if (r.failed_pixels <= t.allow_failures) return CompareVerdict::pass;
  if (static_cast<double>(r.failed_pixels) > t.fail_percent / 100.0 * pixels ||
      r.max_error > t.hard_fail) {
    return CompareVerdict::fail;
  }
  if (static_cast<double>(r.warned_pixels) > t.warn_percent / 100.0 * pixels ||
      r.max_error > t.hard_warn) {
    return CompareVerdict::warn;
  }
  return CompareVerdict::pass;
}

}  // namespace

CompareResult compare_images(const ChannelImage& fresh, const ChannelImage& ref,
                             const CompareThresholds& t) {
  assert(fresh.width == ref.width && fresh.height == ref.height && fresh.channels == ref.channels);
  CompareResult r;
  const std::size_t nc = fresh.channels.size();
  const long pixels = static_cast<long>(fresh.width) * fresh.height;
  double sum = 0.0, sum_sq = 0.0;
  long values = 0;
  for (int y = 0; y < fresh.height; ++y) {
    for (int x = 0; x < fresh.width; ++x) {
      bool failed = false, warned = false, mismatch = false;
      for (std::size_t c = 0; c < nc; ++c) {
        const float a = fresh.at(x, y, c), b = ref.at(x, y, c);
        // Non-finite values stay out of the error sums (one infinity would make every mean
        // infinite) and count as failing only when the two sides disagree: a NaN in both images is
        // the same image.
        if (!std::isfinite(a) || !std::isfinite(b)) {
          if (!agree_nonfinite(a, b)) mismatch = true;
          continue;
        }
        // In double: two large floats' difference can overflow a float, and the sums of many small
        // errors would lose their low digits.
        const double e = std::abs(static_cast<double>(a) - static_cast<double>(b));
        sum += e;
        sum_sq += e * e;
        ++values;
        if (e > r.max_error) {
          r.max_error = e;
          r.max_x = x;
          r.max_y = y;
          r.max_channel = c;
          r.max_fresh = a;
          r.max_ref = b;
        }
        failed = failed || over(e, t.fail, t.fail_relative, a, b);
        warned = warned || over(e, t.warn, t.warn_relative, a, b);
      }
      if (mismatch) ++r.nonfinite_mismatches;
      // Counted per pixel, not per value, as idiff does: the fail and warn percentages are of
      // pixels, whatever the channel count.
      if (failed || mismatch) ++r.failed_pixels;
      if (warned || mismatch) ++r.warned_pixels;
    }
  }
  if (values > 0) {
    r.mean_error = sum / static_cast<double>(values);
    r.rms_error = std::sqrt(sum_sq / static_cast<double>(values));
  }
  if (pixels > 0) {
    r.failed_percent = 100.0 * static_cast<double>(r.failed_pixels) / static_cast<double>(pixels);
    r.warned_percent = 100.0 * static_cast<double>(r.warned_pixels) / static_cast<double>(pixels);
  }
  r.verdict = verdict_of(r, t, pixels);
  return r;
}

namespace {

Expected<void> write_rgb8(const std::string& path, int w, int h, const std::vector<float>& rgb) {
  Expected<const image_module::Functions*> module = image_module::functions();
  if (!module.has_value())
    return unexpected("cannot write " + path + ": " + module.error().message);
  std::string error;
  if (!(*module)->write_rgb_png(path, w, h, rgb.data(), error)) {
    return unexpected("cannot write " + path + ": " + error);
  }
  return ok();
}

float to_srgb(float v) {
  if (!(v > 0.0f)) return 0.0f;  // NaN too
  v = std::min(v, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

// R, G, B, A by name, or −1.
std::array<int, 4> rgba_index(const ChannelImage& image) {
  std::array<int, 4> index{-1, -1, -1, -1};
  const char* names[4] = {"R", "G", "B", "A"};
  for (std::size_t c = 0; c < image.channels.size(); ++c) {
    for (int k = 0; k < 4; ++k) {
      if (image.channels[c] == names[k]) index[k] = static_cast<int>(c);
    }
  }
  return index;
}

}  // namespace

Expected<void> write_display_png(const std::string& path, const ChannelImage& image) {
  const std::array<int, 4> rgba = rgba_index(image);
  const bool colour = rgba[0] >= 0 && rgba[1] >= 0 && rgba[2] >= 0;
  // Without colour channels the first channel is shown as grey over its finite range.
  float lo = 0.0f, hi = 1.0f;
  if (!colour && !image.channels.empty()) {
    lo = std::numeric_limits<float>::infinity();
    hi = -lo;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        const float v = image.at(x, y, 0);
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      }
    }
    if (!(hi > lo)) hi = lo + 1.0f;
  }
  std::vector<float> out(static_cast<std::size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      float* px = &out[(static_cast<std::size_t>(y) * image.width + x) * 3];
      if (image.channels.empty()) continue;
      if (!colour) {
        const float v = image.at(x, y, 0);
        const float g = std::isfinite(v) ? (v - lo) / (hi - lo) : 1.0f;
        px[0] = px[1] = px[2] = to_srgb(g);
        continue;
      }
      // An 8-pixel checkerboard behind the premultiplied colour, in linear light.
      // A checkerboard rather than black or white, so that a reviewer can tell a transparent pixel
      // from a dark or a light one.
      const float checker = ((x / 8 + y / 8) % 2) ? 0.18f : 0.32f;
      const float a = rgba[3] >= 0 ? image.at(x, y, static_cast<std::size_t>(rgba[3])) : 1.0f;
      for (int c = 0; c < 3; ++c) {
        px[c] = to_srgb(image.at(x, y, static_cast<std::size_t>(rgba[c])) + (1.0f - a) * checker);
      }
    }
  }
  return write_rgb8(path, image.width, image.height, out);
}

Expected<void> write_diff_png(const std::string& path, const ChannelImage& fresh,
                              const ChannelImage& ref, float scale) {
  assert(fresh.width == ref.width && fresh.height == ref.height && fresh.channels == ref.channels);
  std::vector<float> out(static_cast<std::size_t>(fresh.width) * fresh.height * 3);
  for (int y = 0; y < fresh.height; ++y) {
    for (int x = 0; x < fresh.width; ++x) {
      float* px = &out[(static_cast<std::size_t>(y) * fresh.width + x) * 3];
      float worst = 0.0f;
      bool mismatch = false;
      for (std::size_t c = 0; c < fresh.channels.size(); ++c) {
        const float a = fresh.at(x, y, c), b = ref.at(x, y, c);
        if (!std::isfinite(a) || !std::isfinite(b)) {
          mismatch = mismatch || !agree_nonfinite(a, b);
          continue;
        }
        worst = std::max(worst, std::abs(a - b));
      }
      if (mismatch) {
        // Magenta, a colour no grey difference can reach: a value finite on one side only stands
        // out, however small the other errors.
        px[0] = 1.0f, px[1] = 0.0f, px[2] = 1.0f;
      } else {
        px[0] = px[1] = px[2] = std::min(1.0f, scale * worst);
      }
    }
  }
  return write_rgb8(path, fresh.width, fresh.height, out);
}

}  // namespace xanim::render
