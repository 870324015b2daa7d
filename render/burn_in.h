// SPDX-License-Identifier: MIT
// Burn-in labels: lines of text drawn into the display images of a render (preview movies and
// PNGs; never into EXRs, which stay the scene-linear render), and the SMPTE timecode they show.
//
// The text is drawn with the project's own 5x7 bitmap font (printable ASCII; a character outside
// it, such as a UTF-8 name's, shows as '?'), each glyph in a 6x9 cell at an integer scale
// (label_scale: 1 up to 599 pixels of image height, 2 from 600, 3 from 900, ...), white on a
// dark opaque backing box in the bottom-left corner: the box is kLabelMargin · scale pixels from
// the left and bottom edges and holds the lines with kLabelPadding · scale pixels of padding.
// Text and box are clipped to the image (a line longer than the image is cut, not wrapped). No
// anti-aliasing: a pixel is the font's bit, so a label reads the same in every viewer, and the
// drawing is a pure function of the image size and the text. At 320x180 a line holds 52
// characters.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace xanim::render {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7;
inline constexpr int kCellWidth = 6, kCellHeight = 9;       // a glyph and its spacing
inline constexpr int kLabelMargin = 4, kLabelPadding = 2;   // pixels at scale 1
inline constexpr uint8_t kLabelBox = 16, kLabelText = 255;  // 8-bit codes

// The font's rows for byte `c` (top row first; bit 4 is the leftmost column); '?' for bytes
// outside printable ASCII.
const uint8_t* glyph_rows(unsigned char c);

// The integer scale of labels on an image `height` pixels high: max(1, height / 300).
int label_scale(int height);

// The label's box on an image `height` pixels high (pixels, top-left origin), before clipping.
struct LabelBox {
  int x = 0, y = 0, width = 0, height = 0;
  int scale = 1;
};
LabelBox label_box(int height, std::span<const std::string> lines);

// Draws `lines` into an 8-bit image of `channels` (3: RGB, 4: RGBA with straight alpha, where
// the box and text are opaque) interleaved bytes per pixel, row-major from the top-left. No
// lines: nothing is drawn.
void draw_label(uint8_t* pixels, int width, int height, int channels,
                std::span<const std::string> lines);

// SMPTE timecode "hh:mm:ss:ff" of frame `frame` (>= 0) counted non-drop-frame at the nominal
// integer rate of `fps` (> 0): round(fps), at least 1 — 30 for 29.97 (30000/1001), 24 for 23.976.
// So at a fractional rate the timecode runs 0.1 % behind the clock (an hour of 29.97 frames shows
// 00:59:56:12), as non-drop-frame timecode does in every editor; the label shows the exact time
// in seconds beside it. Hours wrap at 24 like a timecode generator's.
std::string smpte_timecode(long frame, double fps);

}  // namespace xanim::render
