// SPDX-License-Identifier: MIT
#include "movie_test_util.h"

#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace xanim::render::testing {
namespace fs = std::filesystem;

Rgb8Image synthetic_frame(int width, int height, int k, int step, bool few_colours) {
  Rgb8Image image;
  image.width = width;
  image.height = height;
  image.rgb.resize(3 * static_cast<size_t>(width) * height);
  const int band_top = height / 2, band_bottom = height / 2 + height / 4;
  const int square = std::max(2, height / 6);
  const int sx = (k * step) % std::max(1, width - square), sy = height / 8;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      uint8_t* p = &image.rgb[3 * (static_cast<size_t>(y) * width + x)];
      if (x >= sx && x < sx + square && y >= sy && y < sy + square) {
        p[0] = 220, p[1] = 60, p[2] = 30;  // the moving square
      } else if (y >= band_top && y < band_bottom) {
        // A static smooth gradient: red along x, blue along y.
        int r = 255 * x / std::max(1, width - 1);
        int b = 255 * (y - band_top) / std::max(1, band_bottom - band_top - 1);
        if (few_colours) r = r / 16 * 16, b = b / 64 * 64;
        p[0] = static_cast<uint8_t>(r), p[1] = 90, p[2] = static_cast<uint8_t>(b);
      } else if (x < width / 3) {
        p[0] = 40, p[1] = 70, p[2] = 120;
      } else {
        p[0] = p[1] = p[2] = 128;
      }
    }
  }
  return image;
}

Framebuffer shaded_frame(int width, int height, int k) {
  Framebuffer fb;
  fb.width = width, fb.height = height;
  fb.rgba.assign(static_cast<size_t>(width) * height, glm::vec4(0.0f));
  const glm::vec3 albedo(0.8f, 0.5f, 0.3f);
  const glm::vec3 to_light = glm::normalize(glm::vec3(-0.5f, 0.7f, 0.6f));
  const float radius = 0.35f * static_cast<float>(height);
  const float cx = 0.3f * static_cast<float>(width) + static_cast<float>(k);
  const float cy = 0.5f * static_cast<float>(height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      glm::vec4 sum(0.0f);
      for (int s = 0; s < 16; ++s) {
        const float px = static_cast<float>(x) + (static_cast<float>(s % 4) + 0.5f) / 4.0f;
        const float py = static_cast<float>(y) + (static_cast<float>(s / 4) + 0.5f) / 4.0f;
        const float dx = (px - cx) / radius, dy = (cy - py) / radius;
        const float r2 = dx * dx + dy * dy;
        if (r2 >= 1.0f) continue;
        const glm::vec3 n(dx, dy, std::sqrt(1.0f - r2));
        const float lit = std::max(0.0f, glm::dot(n, to_light)) + 0.25f;
        sum += glm::vec4(albedo * lit, 1.0f);
      }
      fb.rgba[static_cast<size_t>(y) * width + x] = sum / 16.0f;
    }
  }
  return fb;
}

bool flat_at(const Rgb8Image& image, int x, int y) {
  const uint8_t* c = &image.rgb[3 * (static_cast<size_t>(y) * image.width + x)];
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= image.width || ny >= image.height) continue;
      if (std::memcmp(c, &image.rgb[3 * (static_cast<size_t>(ny) * image.width + nx)], 3) != 0) {
        return false;
      }
    }
  }
  return true;
}

double mean_error(const Rgb8Image& a, const Rgb8Image& b, bool flat_only) {
  double sum = 0.0;
  size_t count = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      if (flat_only && !flat_at(a, x, y)) continue;
      const size_t i = 3 * (static_cast<size_t>(y) * a.width + x);
      for (int c = 0; c < 3; ++c) sum += std::abs(int(a.rgb[i + c]) - int(b.rgb[i + c]));
      count += 3;
    }
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

std::optional<DecodedGif> decode_gif(const std::string& path, std::string* error) {
  const auto fail = [&](const std::string& why) -> std::optional<DecodedGif> {
    if (error) *error = why;
    return std::nullopt;
  };
  int code = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &code);
  if (!gif) return fail("open: " + std::string(GifErrorString(code)));
  if (DGifSlurp(gif) != GIF_OK) {
    const std::string why = GifErrorString(gif->Error);
    DGifCloseFile(gif, &code);
    return fail("slurp: " + why);
  }
  DecodedGif out;
  out.width = gif->SWidth;
  out.height = gif->SHeight;
  {
    std::ifstream in(path, std::ios::binary);
    char version[6] = {};
    in.read(version, 6);
    out.version.assign(version, 6);
  }
  Rgb8Image canvas;
  canvas.width = out.width;
  canvas.height = out.height;
  // Before the first frame the screen shows the background colour; our files cover it.
  canvas.rgb.assign(3 * static_cast<size_t>(out.width) * out.height, 0);
  std::string problem;
  for (int f = 0; f < gif->ImageCount && problem.empty(); ++f) {
    const SavedImage& image = gif->SavedImages[f];
    GifFrame frame;
    for (int e = 0; e < image.ExtensionBlockCount; ++e) {
      const ExtensionBlock& block = image.ExtensionBlocks[e];
      if (block.Function == APPLICATION_EXT_FUNC_CODE && block.ByteCount == 11 &&
          std::memcmp(block.Bytes, "NETSCAPE2.0", 11) == 0 && e + 1 < image.ExtensionBlockCount) {
        const ExtensionBlock& sub = image.ExtensionBlocks[e + 1];
        if (sub.ByteCount == 3 && sub.Bytes[0] == 1) {
          out.loop_count = sub.Bytes[1] | (sub.Bytes[2] << 8);
        }
      }
    }
    GraphicsControlBlock gcb;
    if (DGifSavedExtensionToGCB(gif, f, &gcb) == GIF_OK) {
      frame.delay_cs = gcb.DelayTime;
      frame.transparent = gcb.TransparentColor;
      frame.disposal = gcb.DisposalMode;
    }
    if (frame.disposal > DISPOSE_DO_NOT) problem = "frame " + std::to_string(f) + ": disposal";
    const GifImageDesc& desc = image.ImageDesc;
    frame.left = desc.Left, frame.top = desc.Top, frame.width = desc.Width,
    frame.height = desc.Height;
    frame.local_palette = desc.ColorMap != nullptr;
    const ColorMapObject* map = desc.ColorMap ? desc.ColorMap : gif->SColorMap;
    if (!map) problem = "frame " + std::to_string(f) + ": no colour table";
    if (desc.Left + desc.Width > out.width || desc.Top + desc.Height > out.height) {
      problem = "frame " + std::to_string(f) + ": rectangle outside the screen";
    }
    if (desc.Interlace) problem = "frame " + std::to_string(f) + ": interlaced";
    if (!problem.empty()) break;
    for (int y = 0; y < desc.Height; ++y) {
      for (int x = 0; x < desc.Width; ++x) {
        const int index = image.RasterBits[static_cast<size_t>(y) * desc.Width + x];
        if (index == frame.transparent) continue;
        if (index >= map->ColorCount) {
          problem = "frame " + std::to_string(f) + ": index outside the table";
          break;
        }
        uint8_t* p =
            &canvas.rgb[3 * (static_cast<size_t>(desc.Top + y) * out.width + desc.Left + x)];
        p[0] = map->Colors[index].Red, p[1] = map->Colors[index].Green,
        p[2] = map->Colors[index].Blue;
      }
    }
    frame.canvas = canvas;
    out.frames.push_back(std::move(frame));
  }
  DGifCloseFile(gif, &code);
  if (!problem.empty()) return fail(problem);
  return out;
}

}  // namespace xanim::render::testing
