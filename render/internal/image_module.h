// SPDX-License-Identifier: MIT
// PRIVATE to render/: the OpenImageIO module. Everything render/ does with OpenImageIO (reading
// textures and images of any format, writing PNGs, drawing contact sheets) lives in the shared
// module libxanim_oiio.so (render/oiio_module.cpp), which the first such call loads with dlopen.
//
// Why: OpenImageIO links about 260 shared libraries on Debian 12 (FFmpeg, OpenCV, DCMTK,
// OpenVDB, ...), whose loading and relocation cost about 0.4 s at every process start (every
// render, farm chunk and CI call), while most renders (no texture, EXR output only: OpenEXR is
// linked directly) never use it. Only the processes that need it pay for it, once.
//
// Plain data crosses the boundary (both sides are built together, by one compiler, against one
// libstdc++); every function reports failure by its result and a message, never by throwing.
#pragma once

#ifndef XANIM_RENDER_INTERNAL
#error "render/internal/ headers are private to render/"
#endif

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.h"
#include "render/contact_sheet.h"

namespace xanim::render::image_module {

// Bumped whenever Functions or a type it passes changes: a stale module is refused.
inline constexpr int kAbiVersion = 2;

// Subimage 0 of a file, as OpenImageIO reads it.
struct ImageFile {
  int width = 0, height = 0, depth = 1;
  std::vector<std::string> channel_names;  // one per channel, in file order
  std::vector<float> pixels;               // width x height x depth x channels, interleaved
  std::string colorspace;                  // OIIO's "oiio:ColorSpace" ("" when unknown)
  bool integer_format = false;             // stored as 8- or 16-bit unsigned integers
  bool unassociated_alpha = false;         // OIIO's "oiio:UnassociatedAlpha": colour is straight

  // The index of the first channel named `name`, -1 when there is none (OIIO's channelindex).
  int channel_index(std::string_view name) const {
    for (std::size_t c = 0; c < channel_names.size(); ++c) {
      if (channel_names[c] == name) return static_cast<int>(c);
    }
    return -1;
  }
};

struct ReadRequest {
  // Ask readers of straight-alpha formats (PNG, TGA) not to premultiply, as they otherwise do.
  bool straight_alpha = false;
  // More pixels (width x height) than this: ReadStage::shape, no pixel read (0: no limit).
  int64_t max_pixels = 0;
  // Channels that must exist: else ReadStage::channels, no pixel read.
  std::vector<std::string> required_channels;
};

// Where a read stopped. The header fields of ImageFile are set from `shape` on.
enum class ReadStage : int {
  ok = 0,
  open = 1,      // not a file OpenImageIO can open (the message is OIIO's, may be empty)
  shape = 2,     // no pixels (a side or the channel count is 0), or over max_pixels
  channels = 3,  // a required channel is missing
  decode = 4,    // the pixels could not be read (OIIO's message)
};

struct Functions {
  int abi_version;
  ReadStage (*read)(const std::string& path, const ReadRequest& request, ImageFile& out,
                    std::string& error);
  // An 8-bit PNG from interleaved sRGB-encoded RGBA bytes with straight alpha (tagged so).
  bool (*write_srgb_png)(const std::string& path, int width, int height, const unsigned char* rgba,
                         std::string& error);
  // An 8-bit PNG from interleaved float RGB in [0, 1] (display values, quantized by OIIO).
  bool (*write_rgb_png)(const std::string& path, int width, int height, const float* rgb,
                        std::string& error);
  // Draws the checked frames (one size, RGBA premultiplied linear) into `layout` and writes
  // `png_path`; the message is whole ("contact sheet: ...").
  bool (*draw_contact_sheet)(const std::string& png_path, const ContactSheetLayout& layout,
                             const std::vector<SheetFrame>& frames,
                             const ContactSheetOptions& options, int font_size, std::string& error);
  // The OpenImageIO library the module runs with: openimageio_version(), major * 10000 +
  // minor * 100 + patch.
  int (*openimageio_version)();
};

// The module's table, loaded by the first call (thread-safe) and kept for the process. The
// module is looked for at $XANIM_IMAGE_MODULE when set, then relative to the running program at
// ../lib/xanim/modules/ (the installed layout: `cmake --install`, the Debian package), then, for
// a program inside the build folder only, where the build put it, then beside the running
// program; the error names every place tried and why each failed.
Expected<const Functions*> functions();

}  // namespace xanim::render::image_module

// The module's one exported symbol.
extern "C" const xanim::render::image_module::Functions* xanim_image_module_functions();
