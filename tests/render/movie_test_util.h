// SPDX-License-Identifier: MIT
// Helpers of the movie tests (xanim_movie_tests): scratch folders, synthetic frames, running the
// programs users read movies with (ffprobe, ffmpeg) and decoding GIFs with giflib.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "render/display.h"
#include "render/framebuffer.h"
#include "tests/support/cli_run.h"
#include "tests/support/files.h"

namespace xanim::render::testing {

// A fresh empty folder per test, removed with its contents at the end (tests/support/files.h).
using test_support::TempDir;

// A shell command's standard output, byte for byte, and its exit status (tests/support/cli_run.h).
using test_support::shell_output;

// Frame k of a synthetic preview: a static two-tone background with a horizontal band of a
// smooth gradient (many colours), and a flat square moving right by `step` pixels per frame.
// With `few_colours` the gradient has 16 steps, so the whole sequence has < 256 colours.
Rgb8Image synthetic_frame(int width, int height, int k, int step = 2, bool few_colours = false);

// Frame k of a synthetic render as the renderer would give it (premultiplied linear RGBA,
// transparent background): a shaded clay-coloured sphere, antialiased (4x4 samples), moving
// right by one pixel per frame, lit by a key at radiance 1 and a sky of 0.25.
Framebuffer shaded_frame(int width, int height, int k);

// Whether pixel (x, y) of `image` and its 8 neighbours have one colour.
bool flat_at(const Rgb8Image& image, int x, int y);

// Mean absolute channel difference of a and b (same size), in 8-bit codes, over every pixel
// or over the pixels flat in `a`.
double mean_error(const Rgb8Image& a, const Rgb8Image& b, bool flat_only);

struct GifFrame {
  int left = 0, top = 0, width = 0, height = 0;  // the image descriptor's rectangle
  int delay_cs = 0;
  int transparent = -1;
  int disposal = 0;
  bool local_palette = false;
  Rgb8Image canvas;  // the screen after this frame, as a player shows it
};

struct DecodedGif {
  int width = 0, height = 0;
  std::optional<int> loop_count;  // NETSCAPE2.0, when present
  std::vector<GifFrame> frames;
  std::string version;  // "GIF89a"
};

// Decodes with giflib (DGifSlurp) and composes the frames as GIF89a 23 says for the disposal
// methods 0 and 1 (the only ones our writer uses; others fail the decode).
std::optional<DecodedGif> decode_gif(const std::string& path, std::string* error = nullptr);

}  // namespace xanim::render::testing
