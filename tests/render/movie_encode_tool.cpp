// SPDX-License-Identifier: MIT
// A measuring tool, not a test: encodes rendered EXR frames (premultiplied linear RGBA) into a
// preview GIF and MP4 and prints sizes and times per stage. Used to choose the GIF options and
// to report the spaceport's numbers:
//   xanim_movie_encode [--fps 30] [--tolerance 3] [--palette auto|global|per-frame]
//                      [--preset medium] [--crf 18] [--no-mp4] [--no-gif] [--raw FILE]
//                      OUT_STEM FRAME.exr...
// writes OUT_STEM.gif and OUT_STEM.mp4.
#include <OpenEXR/ImfArray.h>
#include <OpenEXR/ImfRgbaFile.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "render/display.h"
#include "render/gif_encoder.h"
#include "render/mp4_writer.h"

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool read_exr(const std::string& path, xanim::render::Framebuffer& fb) {
  try {
    Imf::RgbaInputFile file(path.c_str());
    const Imath::Box2i dw = file.dataWindow();
    const int width = dw.max.x - dw.min.x + 1, height = dw.max.y - dw.min.y + 1;
    Imf::Array2D<Imf::Rgba> pixels(height, width);
    file.setFrameBuffer(&pixels[0][0] - dw.min.x - dw.min.y * width, 1, width);
    file.readPixels(dw.min.y, dw.max.y);
    fb.width = width, fb.height = height;
    fb.rgba.resize(static_cast<size_t>(width) * height);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const Imf::Rgba& p = pixels[y][x];
        fb.rgba[static_cast<size_t>(y) * width + x] = glm::vec4(p.r, p.g, p.b, p.a);
      }
    }
    return true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), e.what());
    return false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace xanim::render;
  FrameRate rate{30, 1};
  GifOptions gif_options;
  Mp4Options mp4_options;
  bool want_gif = true, want_mp4 = true;
  std::string raw_path;  // --raw FILE: the display frames as raw rgb24, for ffmpeg's psnr filter
  std::vector<std::string> args(argv + 1, argv + argc);
  size_t i = 0;
  for (; i < args.size() && args[i].rfind("--", 0) == 0; ++i) {
    const std::string& a = args[i];
    const std::string value = i + 1 < args.size() ? args[i + 1] : "";
    if (a == "--fps") {
      auto r = parse_frame_rate(value);
      if (!r) return std::fprintf(stderr, "%s\n", r.error().message.c_str()), 2;
      rate = *r, ++i;
    } else if (a == "--tolerance") {
      gif_options.change_tolerance = std::stoi(value), ++i;
    } else if (a == "--palette") {
      gif_options.palette = value == "global"      ? GifPalette::global
                            : value == "per-frame" ? GifPalette::per_frame
                                                   : GifPalette::automatic;
      ++i;
    } else if (a == "--preset") {
      mp4_options.preset = value, ++i;
    } else if (a == "--crf") {
      mp4_options.crf = std::stoi(value), ++i;
    } else if (a == "--raw") {
      raw_path = value, ++i;
    } else if (a == "--no-gif") {
      want_gif = false;
    } else if (a == "--no-mp4") {
      want_mp4 = false;
    } else {
      return std::fprintf(stderr, "unknown option %s\n", a.c_str()), 2;
    }
  }
  if (args.size() < i + 2) {
    std::fprintf(stderr, "usage: xanim_movie_encode [options] OUT_STEM FRAME.exr...\n");
    return 2;
  }
  const std::string stem = args[i++];
  const std::vector<std::string> frames(args.begin() + static_cast<std::ptrdiff_t>(i), args.end());

  Framebuffer fb;
  if (!read_exr(frames[0], fb)) return 1;
  auto display = DisplayTransform::create();
  std::optional<GifEncoder> gif;
  std::optional<Mp4Writer> mp4;
  auto start = Clock::now();
  if (want_gif) {
    auto g = GifEncoder::open(stem + ".gif", fb.width, fb.height, rate, gif_options);
    if (!g) return std::fprintf(stderr, "%s\n", g.error().message.c_str()), 1;
    gif.emplace(std::move(g).value());
  }
  if (want_mp4) {
    auto m = Mp4Writer::open(stem + ".mp4", fb.width, fb.height, rate, mp4_options);
    if (!m) return std::fprintf(stderr, "%s\n", m.error().message.c_str()), 1;
    mp4.emplace(std::move(m).value());
  }
  const double open_s = seconds_since(start);
  FILE* raw = raw_path.empty() ? nullptr : std::fopen(raw_path.c_str(), "wb");
  double read_s = 0, display_s = 0, gif_s = 0, mp4_s = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    start = Clock::now();
    if (k > 0 && !read_exr(frames[k], fb)) return 1;
    read_s += seconds_since(start);
    start = Clock::now();
    auto image = display->apply(fb);
    if (!image) return std::fprintf(stderr, "%s\n", image.error().message.c_str()), 1;
    display_s += seconds_since(start);
    if (raw) std::fwrite(image->rgb.data(), 1, image->rgb.size(), raw);
    if (mp4) {
      start = Clock::now();
      if (auto r = mp4->append(*image); !r)
        return std::fprintf(stderr, "%s\n", r.error().message.c_str()), 1;
      mp4_s += seconds_since(start);
    }
    if (gif) {
      start = Clock::now();
      if (auto r = gif->append(*image); !r)
        return std::fprintf(stderr, "%s\n", r.error().message.c_str()), 1;
      gif_s += seconds_since(start);
    }
  }
  double gif_close_s = 0, mp4_close_s = 0;
  if (gif) {
    start = Clock::now();
    if (auto r = gif->close(); !r)
      return std::fprintf(stderr, "%s\n", r.error().message.c_str()), 1;
    gif_close_s = seconds_since(start);
  }
  if (mp4) {
    start = Clock::now();
    if (auto r = mp4->close(); !r)
      return std::fprintf(stderr, "%s\n", r.error().message.c_str()), 1;
    mp4_close_s = seconds_since(start);
  }
  if (raw) std::fclose(raw);
  const double n = static_cast<double>(frames.size());
  std::printf("frames %zu  %dx%d  rate %s\n", frames.size(), fb.width, fb.height,
              rate.to_string().c_str());
  std::printf("open %.3f s  read %.2f ms/frame  display %.2f ms/frame\n", open_s, 1e3 * read_s / n,
              1e3 * display_s / n);
  if (gif) {
    const GifStats& s = gif->stats();
    std::printf(
        "gif %lld bytes  written %d dropped %d local palettes %d  delay sum %lld cs  "
        "append %.2f ms/frame  close %.3f s  error mean %.2f worst frame %.2f\n",
        static_cast<long long>(s.bytes), s.frames_written, s.frames_dropped, s.local_palettes,
        static_cast<long long>(s.delay_sum_cs), 1e3 * gif_s / n, gif_close_s, s.mean_abs_error,
        s.worst_frame_error);
  }
  if (mp4) {
    std::printf("mp4 %lld bytes  append %.2f ms/frame (blocked on the encoder)  close %.3f s\n",
                static_cast<long long>(std::filesystem::file_size(stem + ".mp4")), 1e3 * mp4_s / n,
                mp4_close_s);
  }
  return 0;
}
