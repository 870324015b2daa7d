// SPDX-License-Identifier: MIT
#include "anim/animation_set.h"

#include <algorithm>
#include <cmath>

namespace xanim::anim {

namespace {

// x mod period in [0, period). fmod is exact; only the shift of a negative remainder can round up
// to `period`, and the true value is then just below it.
double wrap(double x, double period) {
  double r = std::fmod(x, period);
  if (r < 0.0) r += period;
  if (r >= period) r = std::nextafter(period, 0.0);
  return r;
}

}  // namespace

double periodic_position(Playback playback, double period_s, double position_s) {
  // SEMANTICS 1.3: P = 0 (every key at one time, as Testwuson.X's Wuson_Bind) gives p = 0 in every
  // mode, and is tested first because fmod by 0 is NaN.
  if (!(period_s > 0.0)) return 0.0;
  switch (playback) {
    case Playback::loop:
      return wrap(position_s, period_s);
    case Playback::once:
      return std::clamp(position_s, 0.0, period_s);
    case Playback::pingpong: {
      const double q = wrap(position_s, 2.0 * period_s);
      // SEMANTICS 1.3: q ≤ P is the forward half, so P itself is reached before the way back;
      // negative positions mirror by the same formula.
      return q <= period_s ? q : 2.0 * period_s - q;
    }
  }
  return 0.0;
}

double reset_position(Playback playback, double period_s, double position_s) {
  // SEMANTICS 4.6: ONCE keeps min(x, P), so a track that ran past its end stays at the end pose
  // after ResetTime; LOOP and PINGPONG wrap by P and 2P, which keeps both the pose and, for
  // PINGPONG, the direction.
  if (playback == Playback::once) return std::min(position_s, std::max(period_s, 0.0));
  if (!(period_s > 0.0)) return 0.0;
  return wrap(position_s, playback == Playback::loop ? period_s : 2.0 * period_s);
}

void AnimationSet::sample_many(double periodic_position_s, std::span<const std::int64_t> animations,
                               std::span<Srt> out, std::span<SampleHint> hints,
                               std::span<std::uint8_t> valid) const {
  for (std::size_t i = 0; i < animations.size(); ++i) {
    valid[i] = animations[i] >= 0 &&
               sample_srt_hinted(periodic_position_s, static_cast<std::size_t>(animations[i]),
                                 &out[i], &hints[i]) == D3dxStatus::ok;
  }
}

D3dxStatus AnimationSet::next_callback_occurrence(CallbackCursor from, Direction direction,
                                                  CallbackOccurrence* out) const {
  if (out == nullptr) return D3dxStatus::invalid_call;
  CallbackSearch flags = CallbackSearch::none;
  if (direction == Direction::forward) {
    // The generic path maps the cursor onto GetCallback's flags (SEMANTICS 2.2), which can only
    // include or exclude every key at the position; a set that has ordinals of its own
    // (KeyframedAnimationSet) overrides this to step between keys at one position.
    if (from.ordinal != CallbackCursor::before_all_at(0).ordinal) {
      flags = CallbackSearch::excluding_initial_position;
    }
  } else {
    flags = CallbackSearch::behind_initial_position;
    if (from.ordinal != CallbackCursor::after_all_at(0).ordinal) {
      flags = flags | CallbackSearch::excluding_initial_position;
    }
  }
  double position = 0.0;
  void* payload = nullptr;
  const D3dxStatus s = next_callback(from.position_s, flags, &position, &payload);
  if (s != D3dxStatus::ok) return s;
  *out = {position, 0, payload};
  return D3dxStatus::ok;
}

}  // namespace xanim::anim
