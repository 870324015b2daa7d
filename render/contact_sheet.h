// SPDX-License-Identifier: MIT
//
// Contact sheets: a grid of rendered frames, each tile labelled (frame number, time, the
// callbacks that fired), written as one 8-bit sRGB PNG for READMEs and reviews. Tiles are
// composited over a neutral background (frames carry alpha = coverage) and scaled to a given
// width; text is drawn by OpenImageIO (FreeType) with the DejaVu Sans font of Debian's
// fonts-dejavu-core.
#pragma once

#include <string>
#include <vector>

#include "base/expected.h"

namespace xanim::render {

// One frame of the sheet: premultiplied linear RGBA (as the renderer's EXRs hold it), row-major
// from the top-left pixel, 4 floats per pixel, and its label: one string per text line (may be
// empty; lines longer than the tile are clipped).
struct SheetFrame {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  // width · height · 4 values
  std::vector<std::string> label;
};

inline constexpr int kMaxSheetTileWidth = 8192;  // pixels

struct ContactSheetOptions {
  int columns = 0;       // 0: chosen so the sheet is about 16:9; otherwise ≥ 1
  int tile_width = 320;  // pixels, [16, kMaxSheetTileWidth]; the height keeps the frames' aspect
  int gap = 4;           // pixels between tiles and around the sheet, ≥ 0
  float background = 0.18f;  // linear grey behind the frames (and of the sheet), [0, 1]
  int font_size = 0;         // pixels; 0: derived from the tile width (at least 10)
  std::string font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
};

// Where everything went, for callers and tests. All in pixels of the written PNG.
struct ContactSheetLayout {
  int columns = 0;
  int rows = 0;
  int tile_width = 0;
  int tile_height = 0;   // the scaled frame, without the label band
  int label_height = 0;  // the band under each tile holding its label lines
  int gap = 0;
  int width = 0;  // of the sheet
  int height = 0;
  // The top-left corner of tile i (frame i, row-major), and of its label band.
  int tile_x(int i) const { return gap + (i % columns) * (tile_width + gap); }
  int tile_y(int i) const { return gap + (i / columns) * (tile_height + label_height + gap); }
  int label_y(int i) const { return tile_y(i) + tile_height; }
};

// The grid for `count` frames of width × height with these options (no drawing). Errors on
// count < 1, non-positive sizes and out-of-range options.
xanim::Expected<ContactSheetLayout> contact_sheet_layout(int count, int width, int height,
                                                         const ContactSheetOptions& options = {});

// Writes the sheet to `png_path` (replaced if it exists). Errors (returned, nothing thrown):
// no frames, frames of different sizes or with the wrong number of values, a missing font
// file, a PNG that cannot be written (the message names the path and the cause).
xanim::Expected<ContactSheetLayout> write_contact_sheet(const std::string& png_path,
                                                        const std::vector<SheetFrame>& frames,
                                                        const ContactSheetOptions& options = {});

// Reads the R, G, B, A channels of an image file (an xanim EXR; other channels are ignored,
// a missing A is opaque) into a SheetFrame with the given label.
xanim::Expected<SheetFrame> read_sheet_frame(const std::string& path,
                                             std::vector<std::string> label = {});

}  // namespace xanim::render
