// SPDX-License-Identifier: MIT
#include "tests/golden/golden_image.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

namespace xanim::golden {

Expected<void> read_exr(const std::string& path, ExrFrame& out) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::string m = "cannot open ";
    m.append(path).append(": ").append(OIIO::geterror());
    return unexpected(m);
  }
  const OIIO::ImageSpec spec = in->spec();
  out = ExrFrame{};
  out.width = spec.width;
  out.height = spec.height;
  const int r = spec.channelindex("R"), g = spec.channelindex("G"), b = spec.channelindex("B"),
            a = spec.channelindex("A"), id = spec.channelindex("id");
  if (r < 0 || g < 0 || b < 0 || a < 0) {
    std::string m = path;
    m.append(": no R, G, B, A channels");
    return unexpected(m);
  }
  std::vector<float> all(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data())) {
    std::string m = "cannot read ";
    m.append(path).append(": ").append(in->geterror());
    return unexpected(m);
  }
  const std::size_t n = static_cast<std::size_t>(spec.width) * spec.height;
  out.rgba.resize(n * 4);
  for (std::size_t i = 0; i < n; ++i) {
    const float* px = &all[i * spec.nchannels];
    out.rgba[i * 4 + 0] = px[r];
    out.rgba[i * 4 + 1] = px[g];
    out.rgba[i * 4 + 2] = px[b];
    out.rgba[i * 4 + 3] = px[a];
  }
  if (id >= 0) {
    // Read the uint channel on its own: through float it would lose ids above 2^24 and the
    // "no instance" value 0xffffffff.
    out.id.resize(n);
    if (!in->read_image(0, 0, id, id + 1, OIIO::TypeDesc::UINT32, out.id.data())) {
      std::string m = "cannot read the id channel of ";
      m.append(path).append(": ").append(in->geterror());
      return unexpected(m);
    }
  }
  // OpenEXR's worldToNDC arrives as OIIO's "worldtoNDC" (a row-vector matrix: the same 16
  // floats in memory as GLM's column-vector form).
  const OIIO::ParamValue* p = spec.find_attribute("worldtoNDC", OIIO::TypeDesc::TypeMatrix44);
  if (p) {
    glm::mat4 m;
    std::memcpy(&m[0][0], p->data(), sizeof(float) * 16);
    out.ndc_from_world = m;
  }
  return ok();
}

glm::dvec2 project(const glm::mat4& ndc_from_world, int width, int height, const glm::dvec3& p) {
  const glm::dvec4 h = glm::dmat4(ndc_from_world) * glm::dvec4(p, 1.0);
  return {h.x / h.w * width, h.y / h.w * height};
}

Mask id_mask(const ExrFrame& frame, uint32_t id) {
  Mask m;
  glm::dvec2 sum{0.0};
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      if (frame.id[static_cast<std::size_t>(y) * frame.width + x] != id) continue;
      ++m.pixels;
      sum += glm::dvec2(x + 0.5, y + 0.5);
    }
  }
  if (m.pixels > 0) m.centroid = sum / static_cast<double>(m.pixels);
  return m;
}

double coverage(const ExrFrame& frame) {
  double sum = 0.0;
  const std::size_t n = frame.rgba.size() / 4;
  for (std::size_t i = 0; i < n; ++i) sum += frame.rgba[i * 4 + 3];
  return n ? sum / static_cast<double>(n) : 0.0;
}

Comparison compare(const ExrFrame& fresh, const ExrFrame& ref, const Thresholds& th) {
  Comparison c;
  const std::size_t n = fresh.rgba.size() / 4;
  for (std::size_t i = 0; i < n; ++i) {
    double worst = 0.0;
    for (int ch = 0; ch < 4; ++ch) {
      const double a = fresh.rgba[i * 4 + ch], b = ref.rgba[i * 4 + ch];
      // A NaN on either side is the largest possible error, never a pass.
      const double e = std::isfinite(a) && std::isfinite(b)
                           ? std::abs(a - b)
                           : std::numeric_limits<double>::infinity();
      worst = std::max(worst, e);
    }
    if (worst > c.max_error) {
      c.max_error = worst;
      c.max_x = static_cast<int>(i % fresh.width);
      c.max_y = static_cast<int>(i / fresh.width);
    }
    if (worst > th.fail) ++c.failed_pixels;
  }
  c.failed_percent =
      n ? 100.0 * static_cast<double>(c.failed_pixels) / static_cast<double>(n) : 0.0;
  c.pass = c.max_error <= th.hard_fail && c.failed_percent <= th.fail_percent;
  return c;
}

namespace {

Expected<void> write_rgba8(const std::string& path, int w, int h,
                           const std::vector<float>& srgb_rgba) {
  OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buf(spec, const_cast<float*>(srgb_rgba.data()));
  if (!buf.write(path, OIIO::TypeDesc::UINT8, "png")) {
    std::string m = "cannot write ";
    m.append(path).append(": ").append(buf.geterror());
    return unexpected(m);
  }
  return ok();
}

double to_srgb(double v) {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

}  // namespace

Expected<void> write_display_png(const std::string& path, const ExrFrame& f) {
  std::vector<float> out(f.rgba.size());
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * f.width + x) * 4;
      // An 8-pixel checkerboard behind the premultiplied frame, in linear light.
      const float checker = ((x / 8 + y / 8) % 2) ? 0.18f : 0.32f;
      const float a = f.rgba[i + 3];
      for (int c = 0; c < 3; ++c) {
        out[i + c] = static_cast<float>(to_srgb(f.rgba[i + c] + (1.0f - a) * checker));
      }
      out[i + 3] = 1.0f;
    }
  }
  return write_rgba8(path, f.width, f.height, out);
}

Expected<void> write_diff_png(const std::string& path, const ExrFrame& a, const ExrFrame& b) {
  std::vector<float> out(a.rgba.size());
  for (std::size_t i = 0; i < a.rgba.size() / 4; ++i) {
    for (int c = 0; c < 3; ++c) {
      // Alpha differences show in every channel too: a moved silhouette must not hide.
      const float d = std::max(std::abs(a.rgba[i * 4 + c] - b.rgba[i * 4 + c]),
                               std::abs(a.rgba[i * 4 + 3] - b.rgba[i * 4 + 3]));
      out[i * 4 + c] = std::min(1.0f, 16.0f * d);
    }
    out[i * 4 + 3] = 1.0f;
  }
  return write_rgba8(path, a.width, a.height, out);
}

}  // namespace xanim::golden
