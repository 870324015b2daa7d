// SPDX-License-Identifier: MIT
#include "scenes/playback/frame_loop.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>

namespace xanim::scenes::playback {

xanim::Expected<void> validate(const FrameLoopSpec& spec) {
  if (!std::isfinite(spec.fps) || !(spec.fps > 0.0)) {
    return xanim::unexpected("fps must be a number > 0");
  }
  if (!std::isfinite(spec.start_s) || spec.start_s < 0.0) {
    return xanim::unexpected("start must be a number >= 0");
  }
  if (spec.reset_time_at_s &&
      (!std::isfinite(*spec.reset_time_at_s) || !(*spec.reset_time_at_s > 0.0))) {
    return xanim::unexpected("reset_time_at must be a number > 0");
  }
  return xanim::ok();
}

xanim::Expected<FrameRange> parse_frame_range(std::string_view text) {
  auto bad = [&](const std::string& why) {
    return xanim::unexpected("frame range '" + std::string(text) + "': " + why);
  };
  auto number = [](std::string_view s, long* out) {
    if (s.empty()) return false;
    const auto [end, err] = std::from_chars(s.data(), s.data() + s.size(), *out);
    return err == std::errc() && end == s.data() + s.size();
  };
  FrameRange r;
  const std::size_t dash = text.find('-', 1);
  if (dash == std::string_view::npos) {
    if (!number(text, &r.first)) return bad("expected A-B or A with whole frame numbers");
    r.last = r.first;
  } else if (!number(text.substr(0, dash), &r.first) || !number(text.substr(dash + 1), &r.last)) {
    return bad("expected A-B or A with whole frame numbers");
  }
  if (r.first < 0 || r.last < 0) return bad("frame numbers must be >= 0");
  if (r.last < r.first) return bad("inverted (the last frame is before the first): no frames");
  return r;
}

xanim::Expected<std::vector<long>> parse_frame_list(std::string_view text) {
  auto bad = [&](std::string_view item, const std::string& why) {
    return xanim::unexpected("frame list '" + std::string(text) + "': '" + std::string(item) +
                             "': " + why);
  };
  auto number = [](std::string_view s, long* out) {
    if (s.empty()) return false;
    const auto [end, err] = std::from_chars(s.data(), s.data() + s.size(), *out);
    return err == std::errc() && end == s.data() + s.size();
  };
  if (text.empty()) return xanim::unexpected("frame list '': no frames");
  std::vector<long> frames;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t comma = text.find(',', begin);
    if (comma == std::string_view::npos) comma = text.size();
    std::string_view item = text.substr(begin, comma - begin);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    if (item.empty()) return bad(item, "an empty item (two commas, or one at an end)");
    long step = 1;
    std::string_view range_text = item;
    if (const std::size_t x = item.find('x'); x != std::string_view::npos) {
      if (!number(item.substr(x + 1), &step)) return bad(item, "expected A-BxN with a whole step");
      if (step < 1) return bad(item, "the step must be at least 1");
      range_text = item.substr(0, x);
      if (range_text.find('-', 1) == std::string_view::npos) {
        return bad(item, "a step needs a range (A-BxN)");
      }
    }
    auto range = parse_frame_range(range_text);
    if (!range) {
      // parse_frame_range's reason, without its own quoting of the text.
      const std::string& m = range.error().message;
      return bad(item, m.substr(m.find("': ") == std::string::npos ? 0 : m.find("': ") + 3));
    }
    const long count = (range->last - range->first) / step + 1;
    if (count > kMaxListedFrames - static_cast<long>(frames.size())) {
      return bad(item, "more than " + std::to_string(kMaxListedFrames) + " frames in the list");
    }
    for (long k = range->first; k <= range->last; k += step) {
      frames.push_back(k);
      if (range->last - k < step) break;  // never overflow past LONG_MAX
    }
    begin = comma + 1;
    if (comma == text.size()) break;
  }
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

double frame_time_s(const FrameLoopSpec& spec, long frame) {
  return spec.start_s + static_cast<double>(frame) / spec.fps;
}

FrameLoop::FrameLoop(anim::AnimationController& controller, FrameLoopSpec spec)
    : controller_(controller), spec_(spec) {
  assert(validate(spec_));
}

xanim::Expected<void> FrameLoop::next(anim::CallbackHandler* handler) {
  reset_ = false;
  const std::string next_frame = std::to_string(frame_ + 1);
  if (spec_.reset_time_at_s && controller_.time_s() >= *spec_.reset_time_at_s) {
    if (const anim::D3dxStatus s = controller_.reset_time(); s != anim::D3dxStatus::ok) {
      return xanim::unexpected("the controller refused to reset before frame " + next_frame + " (" +
                               std::string(anim::to_string(s)) + ")");
    }
    reset_ = true;
  }
  const double t = frame_time_s(spec_, frame_ + 1);
  // Steps come from t_k − t_{k−1} of directly computed times, so rounding never accumulates.
  const anim::D3dxStatus s = controller_.advance_time(std::max(t - previous_s_, 0.0), handler);
  if (s != anim::D3dxStatus::ok) {
    return xanim::unexpected("the controller refused to advance to frame " + next_frame + " (" +
                             std::string(anim::to_string(s)) + ")");
  }
  previous_s_ = t;
  ++frame_;
  return xanim::ok();
}

xanim::Expected<void> FrameLoop::skip_to(long frame) {
  assert(frame >= frame_);
  while (frame_ < frame) {
    if (auto advanced = next(nullptr); !advanced) return advanced;
  }
  return xanim::ok();
}

}  // namespace xanim::scenes::playback
