// SPDX-License-Identifier: MIT
#include "render/frame_rate.h"

#include <charconv>
#include <cmath>

namespace xanim::render {
namespace {

// Built by appending: "\"" + string&& trips a g++ 12 -Wrestrict false positive.
std::string quoted(std::string_view text) {
  std::string out("\"");
  out += text;
  out += '"';
  return out;
}

// Parses the whole of `text` as a positive integer of at most 18 digits.
bool parse_positive(std::string_view text, int64_t& out) {
  if (text.empty() || text.size() > 18) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size() && out > 0;
}

}  // namespace

int64_t FrameRate::frame_start_ticks(int64_t index, int64_t ticks_per_second) const {
  // 128-bit intermediate: index * denominator * ticks can exceed 2^63 for long sequences at
  // rates such as 1/2147483647.
  const __int128 scaled = static_cast<__int128>(index) * denominator * ticks_per_second;
  return static_cast<int64_t>(scaled / numerator);
}

std::string FrameRate::to_string() const {
  if (denominator == 1) return std::to_string(numerator);
  return std::to_string(numerator) + "/" + std::to_string(denominator);
}

Expected<void> validate(const FrameRate& rate) {
  if (rate.numerator < 1 || rate.numerator > kMaxFrameRateTerm || rate.denominator < 1 ||
      rate.denominator > kMaxFrameRateTerm) {
    return unexpected("frame rate " + std::to_string(rate.numerator) + "/" +
                      std::to_string(rate.denominator) + " needs both terms in [1, " +
                      std::to_string(kMaxFrameRateTerm) + "]");
  }
  const double fps = rate.fps();
  if (!(fps >= kMinFps && fps <= kMaxFps)) {
    return unexpected("frame rate " + rate.to_string() + " is outside [1/600, 1000] fps");
  }
  return ok();
}

Expected<FrameRate> parse_frame_rate(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    return unexpected("frame rate " + quoted(text) + ": " + why);
  };
  FrameRate rate;
  if (const size_t slash = text.find('/'); slash != std::string_view::npos) {
    if (!parse_positive(text.substr(0, slash), rate.numerator) ||
        !parse_positive(text.substr(slash + 1), rate.denominator)) {
      return bad("expected N/D with positive integers N and D");
    }
  } else {
    // A decimal is taken exactly as digits over a power of ten, so "29.97" is 2997/100 and not
    // 30000/1001 (which has to be written as such).
    const size_t dot = text.find('.');
    const std::string_view whole = text.substr(0, dot);
    const std::string_view fraction =
        dot == std::string_view::npos ? std::string_view() : text.substr(dot + 1);
    std::string digits = std::string(whole) + std::string(fraction);
    while (digits.size() > 1 && digits.front() == '0') digits.erase(digits.begin());
    if (whole.empty() || (dot != std::string_view::npos && fraction.empty()) ||
        fraction.size() > 9 || !parse_positive(digits, rate.numerator)) {
      return bad("expected a positive number (30, 23.976) or a fraction (30000/1001)");
    }
    rate.denominator = 1;
    for (size_t i = 0; i < fraction.size(); ++i) rate.denominator *= 10;
  }
  if (auto valid = validate(rate); !valid) return unexpected(valid.error());
  return rate;
}

Expected<FrameRate> frame_rate_from_fps(double fps) {
  if (!std::isfinite(fps) || !(fps >= kMinFps && fps <= kMaxFps)) {
    return unexpected("frame rate " + std::to_string(fps) + " is outside [1/600, 1000] fps");
  }
  // Continued-fraction convergents are the best approximations with small denominators, so
  // the first one close enough has the smallest denominator that is.
  constexpr int64_t kMaxDenominator = 100000;
  int64_t p0 = 0, q0 = 1, p1 = 1, q1 = 0;
  double x = fps;
  for (int step = 0; step < 64; ++step) {
    const double a = std::floor(x);
    const int64_t ai = static_cast<int64_t>(a);
    const int64_t p2 = ai * p1 + p0, q2 = ai * q1 + q0;
    if (q2 > kMaxDenominator || p2 > kMaxFrameRateTerm) break;
    if (std::fabs(static_cast<double>(p2) / static_cast<double>(q2) - fps) <= 1e-12 * fps) {
      return FrameRate{p2, q2};
    }
    p0 = p1, q0 = q1, p1 = p2, q1 = q2;
    if (x - a <= 0.0) break;
    x = 1.0 / (x - a);
  }
  return unexpected("frame rate " + std::to_string(fps) +
                    " is no fraction with a denominator up to 100000; give it as N/D");
}

}  // namespace xanim::render
