// SPDX-License-Identifier: MIT
// The preview movies of a render, fed frame by frame from the render loop: every file gets
// the same display-encoded frames (render/display.h: composited over the background, the
// display curve, sRGB), the format picked by the file's extension: ".gif" (GifEncoder) or
// ".mp4" (Mp4Writer).
//
// Hook-up: open before the first frame (so a bad path or a missing encoder stops the job
// before it renders), append each finished Framebuffer in frame order from one thread at a
// time, close after the last. Encoding overlaps rendering when append runs as a
// render/writer_queue.h job (that queue runs jobs one at a time in submission order, which is
// the order this class needs):
//   auto preview = std::make_shared<PreviewWriter>(std::move(PreviewWriter::open(...).value()));
//   queue.submit([fb = std::move(fb), preview] { return preview->append(fb); });
//   ... queue.drain(); preview->close();
// The MP4's encoder runs in its own process, so append only converts and hands the frame over
// (it blocks while the encoder is a frame or two behind); the GIF is encoded in append.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "base/expected.h"
#include "render/display.h"
#include "render/frame_rate.h"
#include "render/framebuffer.h"
#include "render/gif_encoder.h"
#include "render/mp4_writer.h"

namespace xanim::render {

struct PreviewOptions {
  DisplayOptions display;
  GifOptions gif;
  Mp4Options mp4;
};

// Whether `path`'s extension (case-insensitive) names a preview format: ".gif" or ".mp4".
bool is_preview_path(const std::string& path);

class PreviewWriter {
 public:
  // Opens every file in `paths` (non-empty, distinct, each ending in .gif or .mp4) for frames
  // of width x height at `rate`. Errors name the offending path (see GifEncoder::open and
  // Mp4Writer::open); on an error nothing is left behind.
  static Expected<PreviewWriter> open(const std::vector<std::string>& paths, int width, int height,
                                      FrameRate rate, const PreviewOptions& options = {});

  PreviewWriter(PreviewWriter&&) noexcept;
  PreviewWriter& operator=(PreviewWriter&&) noexcept;
  // Files not closed successfully are removed.
  ~PreviewWriter();

  // The next frame (premultiplied linear RGBA of the size given to open) to every file, with
  // the lines of `burn_in` drawn into the display image (render/burn_in.h; none: the frame as
  // it is). Errors: the frame's size, or the first encoder's error (each file still gets the
  // frame).
  Expected<void> append(const Framebuffer& frame, std::span<const std::string> burn_in = {});
  // Closes every file; the first error, if any (the other files are still closed).
  Expected<void> close();

  int frame_count() const;
  // The GIF's statistics, or null when no GIF is written.
  const GifStats* gif_stats() const;

 private:
  struct Impl;
  explicit PreviewWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace xanim::render
