// SPDX-License-Identifier: MIT
// An exact frame rate (a rational number of frames per second) for movie outputs, and the
// frame start times movie containers need.
//
// Movie formats keep time as integers: GIF in 1/100 s per frame, MP4 in ticks of a track time
// base. A rate kept as a double cannot give 29.97 (30000/1001) exactly, so every writer here
// takes a FrameRate; `frame_rate_from_fps` recovers the rational a double came from.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "base/expected.h"

namespace xanim::render {

struct FrameRate {
  // Frames per second = numerator / denominator; both in [1, kMaxFrameRateTerm], the fraction
  // need not be reduced (30000/1001 and 60/2 are fine), and the rate is in
  // [kMinFps, kMaxFps].
  int64_t numerator = 30;
  int64_t denominator = 1;

  double fps() const { return static_cast<double>(numerator) / static_cast<double>(denominator); }

  // The start of frame `index` (>= 0) in units of 1 / `ticks_per_second` s, rounded down:
  // floor(index * denominator * ticks_per_second / numerator), in exact integer arithmetic.
  // So the frames' durations (differences of successive starts) add up to the sequence's
  // length to less than one tick, e.g. 3, 3, 4, 3, 3, 4 cs at 30 fps in 1/100 s.
  int64_t frame_start_ticks(int64_t index, int64_t ticks_per_second) const;

  // "30000/1001", or "30" when the denominator is 1 (what ffmpeg's -framerate accepts).
  std::string to_string() const;

  friend bool operator==(const FrameRate&, const FrameRate&) = default;
};

// ffmpeg's AVRational holds int terms.
inline constexpr int64_t kMaxFrameRateTerm = 2147483647;
// One frame in ~11 minutes (GIF's longest delay is 655.35 s) up to 1000 fps.
inline constexpr double kMinFps = 1.0 / 600.0;
inline constexpr double kMaxFps = 1000.0;

// Checks the ranges stated on FrameRate; the error names the rate.
Expected<void> validate(const FrameRate& rate);

// Parses "30", "23.976" (a decimal, taken exactly: 2997/125) or "30000/1001" (a fraction of
// two positive integers). Errors name the text.
Expected<FrameRate> parse_frame_rate(std::string_view text);

// The rational a double frame rate stands for: the fraction with the smallest denominator
// (at most 100,000) within 1e-12 relative of `fps` (a double computed as p / q is within
// 1e-16), e.g. 30.0 -> 30/1, 30000.0 / 1001.0 -> 30000/1001, 23.976 -> 2997/125. Errors for a
// non-finite rate, one outside [kMinFps, kMaxFps], or one no such fraction matches (pi).
Expected<FrameRate> frame_rate_from_fps(double fps);

}  // namespace xanim::render
