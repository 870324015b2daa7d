// SPDX-License-Identifier: MIT
//
// PRIVATE to anim/: the controller's shared machinery. Not part of the library's API; only the
// controller's own .cpp files include it (each defines XANIM_ANIM_INTERNAL first, as ozz's
// OZZ_INCLUDE_PRIVATE_HEADER), and it refuses to compile anywhere else.
#pragma once

#ifndef XANIM_ANIM_INTERNAL
#error "anim/internal/ headers are private to anim/: include anim/controller.h instead"
#endif

#include "anim/controller.h"

#include <algorithm>
#include <cmath>

namespace xanim::anim::internal {

// SEMANTICS 4.3: the transition shapes h(s) and their integrals H(s) = ∫₀ˢ h, used to integrate a
// track's position exactly under a speed ramp.
inline double shape(Transition transition, double s) {
  return transition == Transition::linear ? s : s * s * (3.0 - 2.0 * s);
}
inline double shape_integral(Transition transition, double s) {
  return transition == Transition::linear ? 0.5 * s * s : s * s * s * (1.0 - 0.5 * s);
}

inline bool finite(double v) {
  return std::isfinite(v);
}

template <class Ramp>
inline double ramp_end(const Ramp& r) {
  return r.start + r.duration;
}

template <class Ramp>
inline double ramp_value(const Ramp& r, double t) {
  const double s = std::clamp((t - r.start) / r.duration, 0.0, 1.0);
  if (s >= 1.0) return r.to;
  return r.from + (r.to - r.from) * shape(r.transition, s);
}

// ∫ speed over [a, b] for a ramp active on the whole of [a, b].
template <class Ramp>
inline double ramp_integral(const Ramp& r, double a, double b) {
  const double sa = std::clamp((a - r.start) / r.duration, 0.0, 1.0);
  const double sb = std::clamp((b - r.start) / r.duration, 0.0, 1.0);
  return r.from * (b - a) +
         (r.to - r.from) * r.duration *
             (shape_integral(r.transition, sb) - shape_integral(r.transition, sa));
}

}  // namespace xanim::anim::internal
