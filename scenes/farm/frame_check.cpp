// SPDX-License-Identifier: MIT
#include "scenes/farm/frame_check.h"

#include <algorithm>
#include <filesystem>
#include <system_error>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

namespace xanim::farm {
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

}  // namespace

FrameCheck check_frame(long frame, const std::string& path, ExrCheck mode) {
  FrameCheck check;
  check.frame = frame;
  check.path = path;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) {
    check.state = FrameState::missing;
    return check;
  }
  check.state = FrameState::incomplete;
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
    const Imath::Box2i dw = file.header().dataWindow();
    if (mode == ExrCheck::full) {
      read_lines(file, dw.min.y, dw.max.y);
    } else {
      // The offset table can be whole while the data it points to was cut off: reading the
      // last scan line finds a cut at the end, the usual damage of an interrupted copy.
      read_lines(file, dw.max.y, dw.max.y);
    }
    check.state = FrameState::complete;
  } catch (const std::exception& e) {
    check.problem = e.what();
  }
  return check;
}

const char* to_string(FrameState state) {
  switch (state) {
    case FrameState::complete:
      return "complete";
    case FrameState::missing:
      return "missing";
    case FrameState::incomplete:
      return "incomplete";
  }
  return "?";
}

}  // namespace xanim::farm
