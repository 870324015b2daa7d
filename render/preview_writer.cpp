// SPDX-License-Identifier: MIT
#include "render/preview_writer.h"

#include "render/burn_in.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>
#include <set>

namespace xanim::render {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

bool is_preview_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".gif" || ext == ".mp4";
}

struct PreviewWriter::Impl {
  std::optional<DisplayTransform> display;
  std::vector<GifEncoder> gifs;
  std::vector<Mp4Writer> mp4s;
  int width = 0, height = 0;
  int frames = 0;
};

PreviewWriter::PreviewWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PreviewWriter::PreviewWriter(PreviewWriter&&) noexcept = default;
PreviewWriter& PreviewWriter::operator=(PreviewWriter&&) noexcept = default;
PreviewWriter::~PreviewWriter() = default;

int PreviewWriter::frame_count() const {
  return impl_->frames;
}
const GifStats* PreviewWriter::gif_stats() const {
  return impl_->gifs.empty() ? nullptr : &impl_->gifs.front().stats();
}

Expected<PreviewWriter> PreviewWriter::open(const std::vector<std::string>& paths, int width,
                                            int height, FrameRate rate,
                                            const PreviewOptions& options) {
  if (paths.empty()) return unexpected("preview: no file to write");
  std::set<std::string> seen;
  for (const std::string& path : paths) {
    if (!is_preview_path(path)) {
      return unexpected("preview \"" + path + "\": the extension picks the format, .gif or .mp4");
    }
    if (!seen.insert(std::filesystem::path(path).lexically_normal().string()).second) {
      return unexpected("preview \"" + path + "\" is given twice");
    }
  }
  auto display = DisplayTransform::create(options.display);
  if (!display) return unexpected(display.error().with_context("preview"));
  auto impl = std::make_unique<Impl>();
  impl->display = std::move(display).value();
  impl->width = width;
  impl->height = height;
  // Encoders opened so far are destroyed (their temporaries removed) if a later one fails.
  for (const std::string& path : paths) {
    if (lower_extension(path) == ".gif") {
      auto gif = GifEncoder::open(path, width, height, rate, options.gif);
      if (!gif) return unexpected(gif.error());
      impl->gifs.push_back(std::move(gif).value());
    } else {
      auto mp4 = Mp4Writer::open(path, width, height, rate, options.mp4);
      if (!mp4) return unexpected(mp4.error());
      impl->mp4s.push_back(std::move(mp4).value());
    }
  }
  return PreviewWriter(std::move(impl));
}

Expected<void> PreviewWriter::append(const Framebuffer& frame,
                                     std::span<const std::string> burn_in) {
  Impl& p = *impl_;
  const std::string where = "preview frame " + std::to_string(p.frames);
  if (frame.width != p.width || frame.height != p.height) {
    return unexpected(where + " is " + std::to_string(frame.width) + "x" +
                      std::to_string(frame.height) + ", the preview is " + std::to_string(p.width) +
                      "x" + std::to_string(p.height));
  }
  auto image = p.display->apply(frame);
  if (!image) return unexpected(image.error().with_context(where));
  draw_label(image->rgb.data(), image->width, image->height, 3, burn_in);
  Expected<void> first;
  const auto keep = [&](Expected<void> r) {
    if (!r && first) first = std::move(r);
  };
  // The MP4 first: its encoder then works in its own process while the GIF encodes here.
  for (Mp4Writer& mp4 : p.mp4s) keep(mp4.append(*image));
  for (GifEncoder& gif : p.gifs) keep(gif.append(*image));
  ++p.frames;
  return first;
}

Expected<void> PreviewWriter::close() {
  Expected<void> first;
  const auto keep = [&](Expected<void> r) {
    if (!r && first) first = std::move(r);
  };
  for (GifEncoder& gif : impl_->gifs) keep(gif.close());
  for (Mp4Writer& mp4 : impl_->mp4s) keep(mp4.close());
  return first;
}

}  // namespace xanim::render
