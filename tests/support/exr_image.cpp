// SPDX-License-Identifier: MIT
#include "tests/support/exr_image.h"

#include <sstream>

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>

namespace xanim::test_support {

std::optional<ExrImage> read_exr(const std::filesystem::path& path, std::string* error) {
  try {
    Imf::InputFile file(path.string().c_str());
    const Imf::Header& h = file.header();
    const Imath::Box2i dw = h.dataWindow();
    ExrImage img;
    img.width = dw.max.x - dw.min.x + 1;
    img.height = dw.max.y - dw.min.y + 1;
    const std::size_t n = static_cast<std::size_t>(img.width) * img.height;
    for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
      img.channels.push_back(it.name());
    }
    for (auto it = h.begin(); it != h.end(); ++it) {
      const std::string name = it.name();
      if (auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) {
        img.attributes[name] = s->value();
      } else if (auto* i = dynamic_cast<const Imf::IntAttribute*>(&it.attribute())) {
        img.attributes[name] = std::to_string(i->value());
      } else if (auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&it.attribute())) {
        std::ostringstream text;
        text.precision(17);
        text << d->value();
        img.attributes[name] = text.str();
      }
      if (name == "worldToCamera") img.has_world_to_camera = true;
      if (name == "worldToNDC") img.has_world_to_ndc = true;
    }
    std::vector<float> planes[4];
    Imf::FrameBuffer fb;
    const char* names[4] = {"R", "G", "B", "A"};
    const std::size_t xs = sizeof(float), ys = sizeof(float) * img.width;
    auto base = [&](void* data, std::size_t elem) {
      return static_cast<char*>(data) - (dw.min.x * elem) - (dw.min.y * img.width * elem);
    };
    for (int c = 0; c < 4; ++c) {
      planes[c].assign(n, 0.0f);
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, base(planes[c].data(), xs), xs, ys));
    }
    const bool has_z = h.channels().findChannel("Z") != nullptr;
    const bool has_id = h.channels().findChannel("id") != nullptr;
    if (has_z) {
      img.z.assign(n, 0.0f);
      fb.insert("Z", Imf::Slice(Imf::FLOAT, base(img.z.data(), xs), xs, ys));
    }
    if (has_id) {
      img.id.assign(n, 0);
      fb.insert("id", Imf::Slice(Imf::UINT, base(img.id.data(), 4), 4, 4 * img.width));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    img.rgba.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 4; ++c) img.rgba[i][c] = planes[c][i];
    }
    return img;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return std::nullopt;
  }
}

double coverage(const ExrImage& image) {
  double sum = 0;
  for (const auto& p : image.rgba) sum += p[3];
  return sum;
}

glm::dvec2 alpha_centroid(const ExrImage& image) {
  double sx = 0, sy = 0, sa = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const double a = image.rgba[static_cast<std::size_t>(y) * image.width + x][3];
      sx += a * (x + 0.5);
      sy += a * (y + 0.5);
      sa += a;
    }
  }
  return sa > 0 ? glm::dvec2(sx / sa, sy / sa) : glm::dvec2(-1);
}

}  // namespace xanim::test_support
