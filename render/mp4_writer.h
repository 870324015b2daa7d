// SPDX-License-Identifier: MIT
// H.264 MP4 previews, encoded while frames arrive, by the `ffmpeg` program (Debian's ffmpeg
// package, which links libx264) reading raw RGB frames from a socket.
//
// Why the program and not the FFmpeg libraries: libavformat + libavcodec + libswscale bring
// 134 shared libraries on Debian 12; an empty program linked with them starts in ~75 ms
// instead of ~4 ms (measured on the shared, loaded 2-core dev machine). Today OpenImageIO already
// loads that tree into every xanim process (its FFmpeg reader links it; OIIO's 260 libraries cost
// ~0.5 s per start), but issue 14 wants such trees out of the processes that do not need
// them, and linking them here would pin them there. The program costs two starts per movie
// (the encoder probe and the encoder, ~0.15 s each, beside minutes of rendering), runs its
// encoder threads outside our process, can be replaced in tests (a PATH without it, a build
// without libx264), and is the same FFmpeg the tests read the files back with (ffprobe).
// Errors name what to install.
//
// The file: H.264 High profile (libx264, constant quality `crf`), yuv420p with BT.709
// limited-range YUV (tagged so), the exact rational frame rate (r_frame_rate and
// avg_frame_rate are `rate`), +faststart (the moov box before mdat, so browsers start
// playing before the download ends), no audio. H.264 4:2:0 needs even sides: an odd width or
// height is padded by one column or row repeating the last one (nothing rendered is cut away,
// and the pad matches its neighbours, so it does not show as a line), so a 641x361 render
// becomes a 642x362 movie.
//
// Frames are display-encoded images (render/display.h) of the size given to open(). The
// file appears atomically (base/output_file.h) when close() succeeds. Not thread-safe: one
// thread at a time (e.g. render/writer_queue.h's worker) calls append/close, in frame order;
// append blocks while the encoder is behind, which is the back-pressure a WriterQueue needs.
#pragma once

#include <memory>
#include <string>

#include "base/expected.h"
#include "render/display.h"
#include "render/frame_rate.h"

namespace xanim::render {

struct Mp4Options {
  // x264 constant rate factor in [0, 51]; 18 is visually lossless for rendered frames.
  int crf = 18;
  // An x264 preset: ultrafast, superfast, veryfast, faster, fast, medium, slow, slower,
  // veryslow.
  std::string preset = "medium";
  // The encoder program: a name looked up on PATH, or a path containing '/'.
  std::string ffmpeg = "ffmpeg";
  // Encoder threads, [0, 64]; 0 lets x264 choose (about 1.5 per core).
  int threads = 0;
};

class Mp4Writer {
 public:
  // Checks the arguments, finds the program and that it has libx264, and starts it writing
  // to the temporary file. width, height in [1, 16384]; any valid FrameRate. Errors name the
  // path: a folder that does not exist, a path that is a folder, bad sizes or options,
  // "ffmpeg not found" and "ffmpeg has no libx264", each with what to install.
  static Expected<Mp4Writer> open(const std::string& path, int width, int height, FrameRate rate,
                                  const Mp4Options& options = {});

  Mp4Writer(Mp4Writer&&) noexcept;
  Mp4Writer& operator=(Mp4Writer&&) noexcept;
  // A writer destroyed before close() succeeded stops the encoder and removes its file.
  ~Mp4Writer();

  // Sends the next frame to the encoder. Errors: wrong size or pixel count, after close, after
  // an earlier failure, or the encoder failing (its message included; the file is abandoned).
  Expected<void> append(const Rgb8Image& frame);
  // Ends the stream, waits for the encoder to finish the file and renames it into place.
  // Errors: no frames (no file is written), closed twice, an earlier failure, the encoder's
  // failure (with its message), a rename error.
  Expected<void> close();

  int frame_count() const;
  // The movie's size: width and height rounded up to even.
  int encoded_width() const;
  int encoded_height() const;
  const std::string& path() const;

 private:
  struct Impl;
  explicit Mp4Writer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace xanim::render
