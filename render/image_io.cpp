// SPDX-License-Identifier: MIT
#include "render/image_io.h"

#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/
#include "render/internal/image_module.h"

#include "base/output_file.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <exception>
#include <filesystem>
#include <set>

#include <Imath/ImathMatrix.h>
#include <Imath/half.h>
#include <OpenEXR/ImfArray.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <glm/gtc/type_ptr.hpp>

#include "base/limits.h"
#include "render/burn_in.h"
#include "render/texture.h"

namespace xanim::render {
namespace fs = std::filesystem;
namespace {

Expected<void> check_frame(const Framebuffer& frame) {
  if (frame.width <= 0 || frame.height <= 0) return unexpected("frame has no pixels");
  const size_t n = static_cast<size_t>(frame.width) * frame.height;
  if (frame.rgba.size() != n) return unexpected("frame rgba size does not match its size");
  if (!frame.depth.empty() && frame.depth.size() != n) {
    return unexpected("frame depth AOV size does not match its size");
  }
  if (!frame.normal.empty() && frame.normal.size() != n) {
    return unexpected("frame normal AOV size does not match its size");
  }
  if (!frame.spp.empty() && frame.spp.size() != n) {
    return unexpected("frame spp AOV size does not match its size");
  }
  if (!frame.id.empty() && frame.id.size() != n) {
    return unexpected("frame id AOV size does not match its size");
  }
  if (!frame.cryptomatte.pixels.empty() &&
      (frame.cryptomatte.width != frame.width || frame.cryptomatte.height != frame.height ||
       frame.cryptomatte.pixels.size() != n)) {
    return unexpected("frame cryptomatte AOV size does not match its size");
  }
  return ok();
}

Imath::M44f to_imath(const glm::mat4& column_vector) {
  // glm stores column-major M; Imath stores row-major M^T (row-vector convention). Both are
  // the same 16 floats in the same order.
  Imath::M44f m;
  std::memcpy(&m.x[0][0], glm::value_ptr(column_vector), sizeof(float) * 16);
  return m;
}

Imf::Compression to_imf(ExrCompression c) {
  switch (c) {
    case ExrCompression::none:
      return Imf::NO_COMPRESSION;
    case ExrCompression::rle:
      return Imf::RLE_COMPRESSION;
    case ExrCompression::zips:
      return Imf::ZIPS_COMPRESSION;
    case ExrCompression::zip:
      return Imf::ZIP_COMPRESSION;
    case ExrCompression::piz:
      return Imf::PIZ_COMPRESSION;
    case ExrCompression::pxr24:
      return Imf::PXR24_COMPRESSION;
    case ExrCompression::b44:
      return Imf::B44_COMPRESSION;
    case ExrCompression::b44a:
      return Imf::B44A_COMPRESSION;
    case ExrCompression::dwaa:
      return Imf::DWAA_COMPRESSION;
    case ExrCompression::dwab:
      return Imf::DWAB_COMPRESSION;
  }
  return Imf::PIZ_COMPRESSION;
}

constexpr std::pair<const char*, ExrCompression> kCompressionNames[] = {
    {"none", ExrCompression::none}, {"rle", ExrCompression::rle},
    {"zips", ExrCompression::zips}, {"zip", ExrCompression::zip},
    {"piz", ExrCompression::piz},   {"pxr24", ExrCompression::pxr24},
    {"b44", ExrCompression::b44},   {"b44a", ExrCompression::b44a},
    {"dwaa", ExrCompression::dwaa}, {"dwab", ExrCompression::dwab},
};

Expected<void> validate_metadata(const Metadata& metadata) {
  static const std::set<std::string> kReserved = {"channels",
                                                  "compression",
                                                  "dataWindow",
                                                  "displayWindow",
                                                  "lineOrder",
                                                  "pixelAspectRatio",
                                                  "screenWindowCenter",
                                                  "screenWindowWidth",
                                                  "tiles",
                                                  "type",
                                                  "name",
                                                  "version",
                                                  "chunkCount",
                                                  "worldToCamera",
                                                  "worldToNDC",
                                                  "software",
                                                  "chromaticities",
                                                  "framesPerSecond",
                                                  kZMeaningAttribute};
  std::set<std::string> seen;
  for (const auto& [key, value] : metadata) {
    if (key.empty()) return unexpected("metadata key is empty");
    if (kReserved.count(key) || key.starts_with("cryptomatte/")) {
      return unexpected("metadata key \"" + key + "\" is reserved");
    }
    if (!seen.insert(key).second) {
      return unexpected("metadata key \"" + key + "\" appears twice");
    }
  }
  return ok();
}

unsigned char quantize(float v) {
  const float c = std::clamp(v, 0.0f, 1.0f);
  return static_cast<unsigned char>(std::lround(c * 255.0f));
}

}  // namespace

Expected<void> write_atomically(
    const std::string& path,
    const std::function<Expected<void>(const std::string& temporary_path)>& write) {
  Expected<std::string> temporary = temporary_path_for(path);
  if (!temporary.has_value()) return unexpected(temporary.error());
  Expected<void> s = write(*temporary);
  if (!s.has_value()) {
    remove_quietly(*temporary);
    return s;
  }
  return rename_into_place(*temporary, path);
}

bool keeps_float_bits(ExrCompression c) {
  switch (c) {
    case ExrCompression::pxr24:
    case ExrCompression::dwaa:
    case ExrCompression::dwab:
      return false;
    default:
      return true;
  }
}

std::optional<ExrCompression> exr_compression_named(std::string_view name) {
  for (const auto& [text, value] : kCompressionNames) {
    if (name == text) return value;
  }
  return std::nullopt;
}

std::string_view exr_compression_name(ExrCompression c) {
  for (const auto& [text, value] : kCompressionNames) {
    if (value == c) return text;
  }
  return "?";
}

ExrCompression default_exr_compression(int width, int height) {
  return static_cast<int64_t>(width) * height <= int64_t{640} * 360 ? ExrCompression::zip
                                                                    : ExrCompression::piz;
}

std::string exr_compression_names() {
  std::string names;
  for (const auto& [text, value] : kCompressionNames) {
    (void)value;
    names += (names.empty() ? "" : ", ") + std::string(text);
  }
  return names;
}

void set_camera_matrices(ExrOptions& options, const Camera& camera, int width, int height) {
  options.camera_from_world = camera_from_world(camera);
  options.ndc_from_world = ndc_from_world(camera, width, height);
}

Expected<void> write_exr(const std::string& path, const Framebuffer& frame,
                         const ExrOptions& options) {
  Expected<void> s = check_frame(frame);
  if (!s.has_value()) return unexpected(s.error().with_context("cannot write \"" + path + "\""));
  s = validate_metadata(options.metadata);
  if (!s.has_value()) return unexpected(s.error().with_context("cannot write \"" + path + "\""));
  const bool cryptomatte = !frame.cryptomatte.pixels.empty();
  if (cryptomatte && !options.cryptomatte) {
    return unexpected("cannot write \"" + path +
                      "\": the frame has Cryptomatte ranks but no layer names them");
  }
  if (cryptomatte && !keeps_float_bits(options.compression)) {
    return unexpected("cannot write \"" + path +
                      "\": " + std::string(exr_compression_name(options.compression)) +
                      " compression would change the Cryptomatte ids (32-bit float channels)");
  }
  const size_t n = static_cast<size_t>(frame.width) * frame.height;
  std::vector<Imath::half> rgba(4 * n);
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 4; ++c) rgba[4 * i + c] = Imath::half(frame.rgba[i][c]);
  }
  std::vector<Imath::half> normal(frame.normal.empty() ? 0 : 3 * n);
  for (size_t i = 0; i < frame.normal.size(); ++i) {
    for (int c = 0; c < 3; ++c) normal[3 * i + c] = Imath::half(frame.normal[i][c]);
  }
  return write_atomically(path, [&](const std::string& temporary) -> Expected<void> {
    try {
      Imf::Header header(frame.width, frame.height);
      header.compression() = to_imf(options.compression);
      // The renderer's RGB: linear, Rec.709 primaries, D65 (Imf::Chromaticities' default).
      Imf::addChromaticities(header, Imf::Chromaticities());
      if (options.frames_per_second) {
        Imf::addFramesPerSecond(
            header, Imf::Rational(options.frames_per_second->first,
                                  static_cast<unsigned>(options.frames_per_second->second)));
      }
      if (options.camera_from_world) {
        Imf::addWorldToCamera(header, to_imath(*options.camera_from_world));
      }
      if (options.ndc_from_world) Imf::addWorldToNDC(header, to_imath(*options.ndc_from_world));
      if (!options.software.empty()) {
        header.insert("software", Imf::StringAttribute(options.software));
      }
      for (const auto& [key, value] : options.metadata) {
        if (const auto* str = std::get_if<std::string>(&value)) {
          header.insert(key, Imf::StringAttribute(*str));
        } else if (const auto* d = std::get_if<double>(&value)) {
          header.insert(key, Imf::DoubleAttribute(*d));
        } else {
          header.insert(key, Imf::IntAttribute(std::get<int>(value)));
        }
      }
      Imf::FrameBuffer fb;
      const size_t row = static_cast<size_t>(frame.width);
      const char* names[4] = {"R", "G", "B", "A"};
      for (int c = 0; c < 4; ++c) {
        header.channels().insert(names[c], Imf::Channel(Imf::HALF));
        fb.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(rgba.data() + c),
                                       4 * sizeof(Imath::half), 4 * sizeof(Imath::half) * row));
      }
      if (!frame.depth.empty()) {
        header.insert(kZMeaningAttribute, Imf::StringAttribute(kZMeaning));
        header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
        fb.insert("Z", Imf::Slice(Imf::FLOAT,
                                  reinterpret_cast<char*>(const_cast<float*>(frame.depth.data())),
                                  sizeof(float), sizeof(float) * row));
      }
      if (!normal.empty()) {
        const char* nn[3] = {"N.X", "N.Y", "N.Z"};
        for (int c = 0; c < 3; ++c) {
          header.channels().insert(nn[c], Imf::Channel(Imf::HALF));
          fb.insert(nn[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(normal.data() + c),
                                      3 * sizeof(Imath::half), 3 * sizeof(Imath::half) * row));
        }
      }
      if (!frame.id.empty()) {
        header.channels().insert("id", Imf::Channel(Imf::UINT));
        fb.insert("id", Imf::Slice(Imf::UINT,
                                   reinterpret_cast<char*>(const_cast<uint32_t*>(frame.id.data())),
                                   sizeof(uint32_t), sizeof(uint32_t) * row));
      }
      if (!frame.spp.empty()) {
        header.channels().insert("spp", Imf::Channel(Imf::FLOAT));
        fb.insert("spp", Imf::Slice(Imf::FLOAT,
                                    reinterpret_cast<char*>(const_cast<float*>(frame.spp.data())),
                                    sizeof(float), sizeof(float) * row));
      }
      if (cryptomatte) {
        for (const auto& [key, value] : options.cryptomatte->metadata()) {
          header.insert(key, Imf::StringAttribute(value));
        }
        for (const CryptomatteExrChannel& channel :
             cryptomatte_exr_channels(*options.cryptomatte, frame.cryptomatte)) {
          header.channels().insert(channel.name, Imf::Channel(Imf::FLOAT));
          // Slice takes a non-const base for reading and writing alike; writing only reads.
          fb.insert(
              channel.name,
              Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(channel.base)),
                         channel.x_stride, channel.y_stride));
        }
      }
      Imf::OutputFile file(temporary.c_str(), header);
      file.setFrameBuffer(fb);
      file.writePixels(frame.height);
    } catch (const std::exception& e) {
      return unexpected("cannot write \"" + path + "\": " + e.what());
    }
    return ok();
  });
}

std::vector<unsigned char> to_srgb8(const Framebuffer& frame) {
  std::vector<unsigned char> out(frame.rgba.size() * 4);
  for (size_t i = 0; i < frame.rgba.size(); ++i) {
    const glm::vec4 p = frame.rgba[i];
    const float a = std::clamp(p.a, 0.0f, 1.0f);
    for (int c = 0; c < 3; ++c) {
      const float straight = a > 0.0f ? p[c] / a : 0.0f;
      out[4 * i + c] = quantize(linear_to_srgb(std::clamp(straight, 0.0f, 1.0f)));
    }
    out[4 * i + 3] = quantize(a);
  }
  return out;
}

Expected<Framebuffer> read_exr(const std::string& path) {
  // OpenEXR reports every problem (no file, not an EXR, truncated data) by throwing; nothing
  // escapes this function.
  try {
    Imf::RgbaInputFile file(path.c_str());
    const Imath::Box2i dw = file.dataWindow();
    const int width = dw.max.x - dw.min.x + 1, height = dw.max.y - dw.min.y + 1;
    Imf::Array2D<Imf::Rgba> pixels(height, width);
    // The frame buffer is addressed by absolute data-window coordinates, hence the offset.
    file.setFrameBuffer(&pixels[0][0] - dw.min.x - static_cast<std::ptrdiff_t>(dw.min.y) * width, 1,
                        width);
    file.readPixels(dw.min.y, dw.max.y);
    Framebuffer fb;
    fb.width = width;
    fb.height = height;
    fb.rgba.resize(static_cast<std::size_t>(width) * height);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const Imf::Rgba& p = pixels[y][x];
        fb.rgba[static_cast<std::size_t>(y) * width + x] = glm::vec4(p.r, p.g, p.b, p.a);
      }
    }
    return fb;
  } catch (const std::exception& e) {
    return unexpected("cannot read \"" + path + "\": " + e.what());
  }
}

Expected<void> write_png(const std::string& path, const Framebuffer& frame,
                         std::span<const std::string> burn_in) {
  Expected<void> s = check_frame(frame);
  if (!s.has_value()) return unexpected(s.error().with_context("cannot write \"" + path + "\""));
  Expected<const image_module::Functions*> module = image_module::functions();
  if (!module.has_value()) {
    return unexpected("cannot write \"" + path + "\": " + module.error().message);
  }
  std::vector<unsigned char> pixels = to_srgb8(frame);
  draw_label(pixels.data(), frame.width, frame.height, 4, burn_in);
  return write_atomically(path, [&](const std::string& temporary) -> Expected<void> {
    std::string error;
    if (!(*module)->write_srgb_png(temporary, frame.width, frame.height, pixels.data(), error)) {
      return unexpected("cannot write \"" + path + "\": " + error);
    }
    return ok();
  });
}

void round_to_exr_precision(Framebuffer& frame) {
  // The same conversion write_exr applies (Imath's round-to-nearest-even), so a frame fed to a
  // preview straight from the renderer equals the frame read back from its EXR.
  for (glm::vec4& p : frame.rgba) {
    for (int c = 0; c < 4; ++c) p[c] = static_cast<float>(Imath::half(p[c]));
  }
}

}  // namespace xanim::render
