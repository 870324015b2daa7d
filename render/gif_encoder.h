// SPDX-License-Identifier: MIT
// Animated GIF previews written with giflib, one frame at a time, with exact timing.
//
// Timing (GIF89a 23, Graphic Control Extension: delays in 1/100 s): frame i starts at
// T(i) = floor(100 * i / fps) cs (render/frame_rate.h), and its delay is T(next) - T(i), so
// the delays add up to the sequence's length to 1 cs: 3, 3, 4, 3, 3, 4 ... cs at 30 fps,
// 4, 4, 4, 4, 5 ... at 24 fps, 3, 3, 4, 3, 4, 3 ... at 30000/1001. Browsers show delays under
// 2 cs as 10 cs, so above 50 fps a frame that would start less than 2 cs after the last one
// written is dropped (its time goes to the frame before it); at 50 fps and below every frame
// is written. The last delay is at least 2 cs, which may make the total 1 cs long.
//
// Size: the first frame holds the whole image and sets the global colour table (median cut to
// 255 colours, or the frame's own colours when there are fewer; no dithering, which keeps
// flat regions flat and frames stable for the next point). Every later frame encodes only the
// rectangle of pixels that changed by more than `change_tolerance` from the colour they were
// last encoded from, with the unchanged pixels inside it transparent (index runs that LZW
// packs well) and disposal "do not dispose". A pixel thus never shows more than the
// tolerance plus the palette's error away from its frame. When the global table serves a
// frame's changed pixels badly (a colour the first frame did not have), that frame gets a
// local colour table of its own (GifPalette::automatic).
//
// The movie is composited over the display background (render/display.h) by the caller; the
// GIF has no transparent pixels of its own, since 1-bit transparency shows jagged edges on
// whatever page colour a viewer has. A NETSCAPE2.0 application extension makes it loop.
//
// Files appear atomically (base/output_file.h) when close() succeeds. Memory is bounded by
// three copies of one frame plus a colour cache. Not thread-safe: one thread at a time (e.g.
// render/writer_queue.h's worker) calls append/close, in frame order.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "base/expected.h"
#include "render/display.h"
#include "render/frame_rate.h"

namespace xanim::render {

// The spaceport (600 frames, 640x360, tolerance 3): global 2.99 MB but the ship's blue and
// red (hidden in the hangar in frame 0) show grey; per_frame 3.54 MB; automatic 3.45 MB with 504
// local tables and the colours right. Each local table costs 768 bytes.
enum class GifPalette {
  global,     // every frame uses the first frame's colour table
  per_frame,  // every frame after the first gets a table of its changed pixels' colours
  automatic,  // the global table; a local one where the global table's RMS error over the
              // changed pixels exceeds 3 codes and a local table at least halves it
};

struct GifOptions {
  // The NETSCAPE2.0 loop count: 0 loops forever; -1 writes no loop extension (plays once).
  // In [-1, 65535].
  int loop_count = 0;
  // A pixel is re-encoded when one of its channels differs by more than this (8-bit codes,
  // [0, 255]) from the colour it was last encoded from. 0 re-encodes every change; 3 (about
  // 1 % of the range) hides the sample noise of static parts: the 600-frame 640x360 spaceport
  // turntable is 5.7 MB at 0, 3.5 MB at 3, 2.7 MB at 6.
  int change_tolerance = 3;
  GifPalette palette = GifPalette::automatic;
};

// What an encoder wrote, for reports and tests.
struct GifStats {
  int frames_appended = 0;
  int frames_written = 0;  // GIF frames in the file (appended less dropped)
  int frames_dropped = 0;  // only above 50 fps, see above
  int local_palettes = 0;  // frames with a local colour table
  int64_t delay_sum_cs = 0;
  int64_t bytes = 0;  // the file's size, after close()
  // How far what a player shows is from the frames written: the mean absolute channel error in
  // 8-bit codes over every pixel of every written frame, and the largest frame's mean.
  double mean_abs_error = 0.0;
  double worst_frame_error = 0.0;
};

class GifEncoder {
 public:
  // Creates the temporary file. width, height in [1, 16384] (GIF allows 65535); any valid
  // FrameRate. Errors name the path: a folder that does not exist, a path that is a folder, a
  // file that cannot be created, bad sizes, rate or options.
  static Expected<GifEncoder> open(const std::string& path, int width, int height, FrameRate rate,
                                   const GifOptions& options = {});

  GifEncoder(GifEncoder&&) noexcept;
  GifEncoder& operator=(GifEncoder&&) noexcept;
  // An encoder destroyed before close() succeeded removes its temporary file.
  ~GifEncoder();

  // Appends the next frame (the display-encoded image, of the size given to open). A frame is
  // written when the next one arrives (its delay is known then), so the error of a failed
  // write may surface one call later. Errors: wrong size or pixel count, after close, after
  // an earlier failure, or a write error (which abandons the file).
  Expected<void> append(const Rgb8Image& frame);
  // Writes the last frame and the trailer and renames the file into place. Errors: no frame
  // appended, closed twice, an earlier failure, or a write or rename error.
  Expected<void> close();

  const GifStats& stats() const;
  const std::string& path() const;

 private:
  struct Impl;
  explicit GifEncoder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace xanim::render
