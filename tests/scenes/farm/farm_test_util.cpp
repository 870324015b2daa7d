// SPDX-License-Identifier: MIT
#include "farm_test_util.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <ImfArray.h>
#include <ImfDoubleAttribute.h>
#include <ImfIntAttribute.h>
#include <ImfRgbaFile.h>
#include <ImfStringAttribute.h>

namespace xanim::scenes::farm::test {

namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

std::string read_file(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_script(const fs::path& path, const std::string& text) {
  write_file(path, text);
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
}

void write_test_exr(const std::string& path, int width, int height, int seed,
                    const render::Metadata& attributes) {
  Imf::Header header(width, height);
  header.compression() = Imf::PIZ_COMPRESSION;
  for (const auto& [name, value] : attributes) {
    if (const auto* s = std::get_if<std::string>(&value)) {
      header.insert(name, Imf::StringAttribute(*s));
    } else if (const auto* d = std::get_if<double>(&value)) {
      header.insert(name, Imf::DoubleAttribute(*d));
    } else {
      header.insert(name, Imf::IntAttribute(std::get<int>(value)));
    }
  }
  Imf::RgbaOutputFile file(path.c_str(), header, Imf::WRITE_RGBA);
  std::vector<Imf::Rgba> pixels(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      // Varied values, so that PIZ cannot shrink the file to almost nothing and a truncation
      // always cuts pixel data.
      const float v = static_cast<float>((x * 7 + y * 13 + seed * 31) % 97) / 97.0f;
      pixels[static_cast<std::size_t>(y) * width + x] = Imf::Rgba(v, 1.0f - v, v * v, 1.0f);
    }
  }
  file.setFrameBuffer(pixels.data(), 1, width);
  file.writePixels(height);
}

}  // namespace xanim::scenes::farm::test
