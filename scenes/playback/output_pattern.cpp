// SPDX-License-Identifier: MIT
//
// Output patterns (output_pattern.h): a frame number to its file name and back.
#include "scenes/playback/output_pattern.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

namespace xanim::scenes::playback {

namespace fs = std::filesystem;

xanim::Expected<OutputPattern> OutputPattern::parse(std::string pattern) {
  auto bad = [&](const std::string& why) { return unexpected("--out " + pattern + ": " + why); };
  const std::string ext = ".exr";
  if (pattern.size() <= ext.size() ||
      !std::equal(ext.rbegin(), ext.rend(), pattern.rbegin(), [](char a, char b) {
        return a == std::tolower(static_cast<unsigned char>(b));
      })) {
    return bad("must end in .exr");
  }
  if (fs::path(pattern).filename().string().size() <= ext.size()) return bad("has no file name");
  OutputPattern out;
  out.pattern_ = pattern;
  const std::string body = pattern.substr(0, pattern.size() - ext.size());
  std::size_t begin = std::string::npos, length = 0;
  // '#' runs.
  for (std::size_t i = 0; i < body.size(); ++i) {
    if (body[i] != '#') continue;
    if (begin != std::string::npos) return bad("more than one frame number placeholder");
    begin = i;
    while (i < body.size() && body[i] == '#') ++i;
    length = i - begin;
    out.width_ = static_cast<int>(length);
  }
  // printf forms: %d, %0Nd.
  for (std::size_t i = body.find('%'); i != std::string::npos; i = body.find('%', i + 1)) {
    std::size_t j = i + 1;
    int width = 0;
    while (j < body.size() && std::isdigit(static_cast<unsigned char>(body[j]))) {
      width = width * 10 + (body[j] - '0');
      ++j;
    }
    if (j >= body.size() || body[j] != 'd') return bad("only %d or %0Nd placeholders are allowed");
    if (begin != std::string::npos) return bad("more than one frame number placeholder");
    if (width > 18) return bad("placeholder width above 18");
    begin = i;
    length = j + 1 - i;
    out.width_ = std::max(width, 1);
    i = j;
  }
  if (begin == std::string::npos) {
    out.prefix_ = body;
  } else {
    out.prefix_ = body.substr(0, begin);
    out.suffix_ = body.substr(begin + length);
    // One output folder for the whole range: it is created and checked before rendering.
    if (out.suffix_.find('/') != std::string::npos) {
      return bad("the frame number must be in the file name, not in a folder name");
    }
  }
  return out;
}

std::optional<long> OutputPattern::frame_of(const std::string& file_name) const {
  if (width_ == 0) return std::nullopt;
  // ("out/" has the empty file name.)
  const std::string lead = std::filesystem::path(prefix_).filename().string();
  const std::string tail = suffix_ + ".exr";
  if (file_name.size() < lead.size() + tail.size() + static_cast<std::size_t>(width_)) {
    return std::nullopt;
  }
  if (file_name.compare(0, lead.size(), lead) != 0 ||
      file_name.compare(file_name.size() - tail.size(), tail.size(), tail) != 0) {
    return std::nullopt;
  }
  const std::string digits =
      file_name.substr(lead.size(), file_name.size() - lead.size() - tail.size());
  if (digits.size() > 18 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  const long frame = std::stol(digits);
  // Only the spelling exr_path gives that frame (no extra leading zeros).
  if (std::filesystem::path(exr_path(frame)).filename().string() != file_name) return std::nullopt;
  return frame;
}

std::string OutputPattern::exr_path(long frame) const {
  if (width_ == 0) return pattern_;
  char digits[32];
  std::snprintf(digits, sizeof digits, "%0*ld", width_, frame);
  return prefix_ + digits + suffix_ + ".exr";
}

std::string OutputPattern::png_path(long frame) const {
  std::string p = exr_path(frame);
  return p.substr(0, p.size() - 4) + ".png";
}

}  // namespace xanim::scenes::playback
