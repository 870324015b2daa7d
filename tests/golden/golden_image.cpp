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

}  // namespace xanim::golden
