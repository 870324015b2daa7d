// SPDX-License-Identifier: MIT
#define XANIM_ANIM_INTERNAL  // anim/internal/ is private to anim/
#include "anim/internal/controller_core.h"

#include <algorithm>

namespace xanim::anim {

using namespace internal;

namespace {

// Resets a flag on scope exit, so a handler that throws cannot leave the controller locked.
class ScopedFlag {
 public:
  explicit ScopedFlag(bool& flag) : flag_(flag) { flag_ = true; }
  ~ScopedFlag() { flag_ = false; }
  ScopedFlag(const ScopedFlag&) = delete;
  ScopedFlag& operator=(const ScopedFlag&) = delete;

 private:
  bool& flag_;
};

}  // namespace

// --- Callbacks ---------------------------------------------------------------------------------
//
// Each piece of the advance is a stretch where one track's position moved as a known function of
// global time (constant speed, or a speed ramp). A speed ramp can change sign once, so a piece is
// at most two monotone parts. Keys crossed are (x0, x1] moving forward and [x1, x0) moving
// backward (SEMANTICS 2.3): the start is excluded unless the piece starts after a jump, and a
// turning point is fired by the part that reaches it. Pieces of the same stretch (one per moving
// track) are merged by global time, ties by track order.

// The same closed form the sequencer moved the track with (ramp_integral from the piece's start),
// so a key's crossing time is computed on the very function that produced the positions, and the
// piece's ends are returned exactly.
double ControllerCore::position_at(const Piece& p, double tau) {
  if (tau <= p.t0) return p.x0;
  if (tau >= p.t1) return p.x1;
  if (!p.ramp) return p.x0 + p.v * (tau - p.t0);
  return p.x0 + ramp_integral(p.speed_ramp, p.t0, tau);
}

double ControllerCore::speed_at(const Piece& p, double tau) {
  return p.ramp ? ramp_value(p.speed_ramp, tau) : p.v;
}

// Why invert the position function: a key crossed inside a step reports the global time it was
// crossed (SEMANTICS 2.3, 2.4), not the step's end, so callbacks do not depend on how the caller
// cut time (4.2). Constant speed inverts exactly. Under a ramp the position is a cubic (linear
// shape) or a quartic (ease-in-out) in time; its closed-form roots are badly conditioned near a
// turn, while the part is monotone, so bisection converges to the last representable double (the
// loop stops when the midpoint stops moving; 200 halvings bound it). A key at either end of the
// part returns that end's time bit for bit, so a key at a breakpoint gets the breakpoint's time.
// The global time in [ta, tb] at which a monotone part reaches `target`, exact at the ends.
double ControllerCore::time_of(const Piece& p, double ta, double xa, double tb, double xb,
                               double target) {
  if (target == xa) return ta;
  if (target == xb) return tb;
  if (!p.ramp) {
    const double tau = p.t0 + (target - p.x0) / p.v;
    return std::clamp(tau, ta, tb);
  }
  const bool increasing = xb > xa;
  double lo = ta, hi = tb;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    const double x = position_at(p, mid);
    if ((x < target) == increasing) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

void ControllerCore::start_generator(Generator& g, const Piece& p) {
  g = Generator{};
  g.piece = &p;
  g.part_count = 0;
  // A track that does not move crosses no key; it can only fire the key it jumped onto (2.3), which
  // the stationary part's include_start carries.
  const bool stationary = p.t1 <= p.t0 || (!p.ramp && p.v == 0.0) ||
                          (p.ramp && p.speed_ramp.from == 0.0 && p.speed_ramp.to == 0.0);
  if (stationary) {
    if (p.include_start) {
      g.parts[0] = {p.t0, p.x0, p.t0, p.x0, Part::stationary, true};
      g.part_count = 1;
    }
  } else {
    const double v0 = speed_at(p, p.t0);
    const double v1 = speed_at(p, p.t1);
    double t_turn = p.t1;
    // Why a ramp through zero is split at its turn: with speed going from +1 to −1 the track moves
    // forward, stops and comes back over the same positions, so keys between the turn and the end
    // are crossed twice, once each way, and the direction decides which end of a part is excluded
    // ((x0, x1] forward, [x1, x0) backward: 2.3). Cut at the turn, each part is monotone; the
    // turning position is fired by the first part, which reaches it, and excluded by the second,
    // which starts there. The ramp's shape is monotone in time, so the speed changes sign at most
    // once per piece and two parts always suffice.
    if ((v0 > 0.0 && v1 < 0.0) || (v0 < 0.0 && v1 > 0.0)) {
      // The ramp's shape is monotone, so speed crosses zero once: find it by bisection.
      double lo = p.t0, hi = p.t1;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        if ((speed_at(p, mid) > 0.0) == (v0 > 0.0)) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      t_turn = 0.5 * (lo + hi);
    }
    // A ramp that starts at speed 0 moves the way its end speed points, so the direction is read
    // from v1 when v0 is zero.
    const double dir0 = v0 != 0.0 ? v0 : v1;
    if (t_turn < p.t1) {
      const double x_turn = position_at(p, t_turn);
      g.parts[0] = {
          p.t0,           p.x0, t_turn, x_turn, dir0 > 0.0 ? Part::forward : Part::backward,
          p.include_start};
      g.parts[1] = {t_turn, x_turn, p.t1, p.x1, dir0 > 0.0 ? Part::backward : Part::forward,
                    false};
      g.part_count = 2;
    } else {
      g.parts[0] = {p.t0,           p.x0, p.t1, p.x1, dir0 > 0.0 ? Part::forward : Part::backward,
                    p.include_start};
      g.part_count = 1;
    }
  }
  g.part = 0;
  g.fresh_part = true;
  advance_generator(g);
}

void ControllerCore::advance_generator(Generator& g) {
  g.has_next = false;
  while (g.part < g.part_count) {
    const Part& part = g.parts[g.part];
    const Piece& p = *g.piece;
    const bool backward = part.direction == Part::backward;
    // The cursor is a (position, ordinal) pair: several keys at one position each fire once, in key
    // order, and a part that starts on a key includes it (after a jump) or excludes it (it fired at
    // the end of the previous part or step) by starting before or after all keys there.
    if (g.fresh_part) {
      if (part.direction == Part::stationary || !backward) {
        g.cursor = part.include_start ? CallbackCursor::before_all_at(part.xa)
                                      : CallbackCursor::after_all_at(part.xa);
      } else {
        g.cursor = part.include_start ? CallbackCursor::after_all_at(part.xa)
                                      : CallbackCursor::before_all_at(part.xa);
      }
      g.fresh_part = false;
    }
    CallbackOccurrence occ;
    const D3dxStatus s = p.set->next_callback_occurrence(
        g.cursor, backward ? Direction::backward : Direction::forward, &occ);
    bool inside = false;
    if (s == D3dxStatus::ok) {
      switch (part.direction) {
        // A stationary part fires only keys exactly at its position; forward and backward parts
        // take every key up to their far end, which is included (2.3).
        case Part::stationary:
          inside = occ.position_s == part.xa;
          break;
        case Part::forward:
          inside = occ.position_s <= part.xb;
          break;
        case Part::backward:
          inside = occ.position_s >= part.xb;
          break;
      }
    }
    if (inside) {
      g.cursor = {occ.position_s, occ.ordinal};
      g.next = occ;
      g.next_time = part.direction == Part::stationary
                        ? part.ta
                        : time_of(p, part.ta, part.xa, part.tb, part.xb, occ.position_s);
      g.has_next = true;
      return;
    }
    ++g.part;
    g.fresh_part = true;
  }
}

void ControllerCore::deliver_callbacks(CallbackHandler& handler) {
  // While handlers run, pieces_ and generators_ are being walked: advance_time, reset_time, clone
  // and set (un)registration would rebuild or invalidate them, so they refuse (controller.h);
  // queries and track/event setters only touch state the next advance reads.
  ScopedFlag guard(in_callback_);
  std::size_t i = 0;
  while (i < pieces_.size()) {
    // One stretch: consecutive pieces with the same global time span.
    std::size_t j = i;
    while (j < pieces_.size() && pieces_[j].t0 == pieces_[i].t0 && pieces_[j].t1 == pieces_[i].t1) {
      ++j;
    }
    // integrate() pushes one piece per playing track for each stretch, in track order, so a
    // stretch's pieces are contiguous and their keys interleave only with each other: merging
    // stretch by stretch keeps the delivery in global-time order (2.3) without sorting every piece
    // of the advance.
    const std::size_t count = j - i;
    for (std::size_t k = 0; k < count; ++k) start_generator(generators_[k], pieces_[i + k]);
    // Merge the stretch's tracks by global time, ties by track order (the strict < keeps the lower
    // track). A linear scan over the generators: there are maxima.tracks of them, a few, where a
    // heap would cost more than it saves.
    for (;;) {
      std::size_t best = count;
      for (std::size_t k = 0; k < count; ++k) {
        if (generators_[k].has_next &&
            (best == count || generators_[k].next_time < generators_[best].next_time)) {
          best = k;
        }
      }
      if (best == count) break;
      Generator& g = generators_[best];
      CallbackEvent ev;
      ev.track = g.piece->track;
      ev.set = g.piece->set;
      ev.payload = g.next.payload;
      ev.global_time_s = g.next_time;
      ev.position_s = g.next.position_s;
      handler.handle_callback(ev);
      advance_generator(g);
    }
    i = j;
  }
}

}  // namespace xanim::anim
