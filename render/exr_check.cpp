// SPDX-License-Identifier: MIT
#include "render/exr_check.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <system_error>

#include <OpenEXR/ImfAttribute.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfStringAttribute.h>

namespace xanim::render {
namespace {

namespace fs = std::filesystem;

std::size_t bytes_of(Imf::PixelType type) {
  return type == Imf::HALF ? 2 : 4;
}

// Reads scan lines y_begin..y_end of every channel in bands, so that checking a 4K frame with
// many channels needs a few MB, not the whole image.
void read_lines(Imf::InputFile& file, int y_begin, int y_end) {
  const Imath::Box2i dw = file.header().dataWindow();
  const long width = static_cast<long>(dw.max.x) - dw.min.x + 1;
  constexpr int kBand = 32;
  const Imf::ChannelList& channels = file.header().channels();
  std::vector<std::vector<char>> storage;
  for (auto it = channels.begin(); it != channels.end(); ++it) {
    storage.emplace_back(bytes_of(it.channel().type) * static_cast<std::size_t>(width) * kBand);
  }
  for (int y0 = y_begin; y0 <= y_end; y0 += kBand) {
    const int y1 = std::min(y_end, y0 + kBand - 1);
    Imf::FrameBuffer fb;
    std::size_t i = 0;
    for (auto it = channels.begin(); it != channels.end(); ++it, ++i) {
      const Imf::Channel& c = it.channel();
      // Subsampled channels (chroma of YCA files; xanim writes none) are addressed by x / xs,
      // which this band layout does not follow; they are decoded with their lines anyway,
      // because OpenEXR decompresses whole line blocks, so damage there still shows.
      if (c.xSampling != 1 || c.ySampling != 1) continue;
      const std::size_t x_stride = bytes_of(c.type);
      const std::size_t y_stride = x_stride * static_cast<std::size_t>(width);
      // OpenEXR addresses a slice as base + x * xStride + y * yStride with absolute x, y: shift
      // the base so that (dw.min.x, y0) lands on the band's first byte. The pointer is only
      // ever offset back into the band by OpenEXR, so it is computed in integers.
      const std::intptr_t base = reinterpret_cast<std::intptr_t>(storage[i].data()) -
                                 static_cast<std::intptr_t>(dw.min.x) * x_stride -
                                 static_cast<std::intptr_t>(y0) * y_stride;
      fb.insert(it.name(), Imf::Slice(c.type, reinterpret_cast<char*>(base), x_stride, y_stride,
                                      c.xSampling, c.ySampling));
    }
    file.setFrameBuffer(fb);
    file.readPixels(y0, y1);
  }
}

std::string describe(const MetadataValue& value) {
  if (const auto* s = std::get_if<std::string>(&value)) return "\"" + *s + "\"";
  if (const auto* i = std::get_if<int>(&value)) return std::to_string(*i);
  // The shortest text that reads back as the same double.
  char text[32];
  const auto [end, error] = std::to_chars(text, text + sizeof text, std::get<double>(value));
  return error == std::errc() ? std::string(text, end) : "?";
}

// The value of the attribute as a MetadataValue, or nothing when its type is none of ours.
std::optional<MetadataValue> value_of(const Imf::Attribute& attribute) {
  if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&attribute)) return s->value();
  if (const auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&attribute)) return d->value();
  if (const auto* i = dynamic_cast<const Imf::IntAttribute*>(&attribute)) return i->value();
  return std::nullopt;
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

// The first way the header differs from `identity`, or "".
std::string identity_difference(const Imf::Header& header, const ExrIdentity& identity) {
  const Imath::Box2i dw = header.dataWindow();
  const long width = static_cast<long>(dw.max.x) - dw.min.x + 1;
  const long height = static_cast<long>(dw.max.y) - dw.min.y + 1;
  if (width != identity.width || height != identity.height) {
    return "it is " + std::to_string(width) + "x" + std::to_string(height) +
           ", this job's frames are " + std::to_string(identity.width) + "x" +
           std::to_string(identity.height);
  }
  for (const ExpectedAttribute& expected : identity.attributes) {
    const auto it = header.find(expected.name);
    const Imf::Attribute* found = it == header.end() ? nullptr : &it.attribute();
    if (!expected.value) {
      if (!found) continue;
      const std::optional<MetadataValue> there = value_of(*found);
      return "it has " + expected.name + (there ? " " + describe(*there) : "") +
             ", this job has none";
    }
    if (!found) {
      return "it has no " + expected.name + ", this job's is " + describe(*expected.value);
    }
    const std::optional<MetadataValue> there = value_of(*found);
    if (!there || there->index() != expected.value->index()) {
      return expected.name + " is of type " + found->typeName() + " there, not " +
             (std::holds_alternative<std::string>(*expected.value) ? "string"
              : std::holds_alternative<int>(*expected.value)       ? "int"
                                                                   : "double");
    }
    if (*there == *expected.value) continue;
    if (expected.is_path &&
        same_file(std::get<std::string>(*there), std::get<std::string>(*expected.value))) {
      continue;
    }
    return expected.name + " is " + describe(*there) + " there, " + describe(*expected.value) +
           " in this job";
  }
  return "";
}

}  // namespace

ExrFileCheck check_exr_file(const std::string& path, ExrCheckDepth depth,
                            const ExrIdentity* identity) {
  ExrFileCheck check;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) return check;  // missing
  check.state = ExrFileState::damaged;
  if (!fs::is_regular_file(status)) {
    check.problem = "not a regular file";
    return check;
  }
  try {
    Imf::InputFile file(path.c_str());
    if (!file.isComplete()) {
      check.problem = "some scan lines are missing (truncated file)";
      return check;
    }
    // Another job's frame is rendered again whatever state its pixels are in, so its header
    // decides before any pixel is read.
    if (identity) {
      if (std::string difference = identity_difference(file.header(), *identity);
          !difference.empty()) {
        check.state = ExrFileState::other_job;
        check.problem = std::move(difference);
        return check;
      }
    }
    const Imath::Box2i dw = file.header().dataWindow();
    if (depth == ExrCheckDepth::full) {
      read_lines(file, dw.min.y, dw.max.y);
    } else if (file.header().hasTileDescription()) {
      read_lines(file, dw.max.y, dw.max.y);
    } else {
      // The offset table can be whole while the data it points to was cut off (the usual
      // damage of an interrupted copy): the blocks of the first and the last scan line, one of
      // them the last in the file whatever the line order, are read raw — without decoding
      // them, which costs a PIZ frame milliseconds.
      for (int y : {dw.min.y, dw.max.y}) {
        const char* data = nullptr;
        int size = 0;
        file.rawPixelData(y, data, size);
      }
    }
    check.state = ExrFileState::complete;
  } catch (const std::exception& e) {
    check.problem = e.what();
  }
  return check;
}

const char* to_string(ExrFileState state) {
  switch (state) {
    case ExrFileState::complete:
      return "complete";
    case ExrFileState::missing:
      return "missing";
    case ExrFileState::damaged:
      return "damaged";
    case ExrFileState::other_job:
      return "another job's";
  }
  return "?";
}

}  // namespace xanim::render
