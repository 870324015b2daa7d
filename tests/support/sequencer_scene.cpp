// SPDX-License-Identifier: MIT
#include "tests/support/sequencer_scene.h"

#include <algorithm>
#include <cmath>

namespace xanim::test_support::sequencer_scene {

namespace {
constexpr double kEnabled[][2] = {{0, 20}, {30, 70}, {100, 160}, {180, 200}};
}  // namespace

bool ship_enabled(double g_s) {
  // Closed at 200: the 180 s enable still holds at the last frame of the cycle.
  return g_s < 20 || (g_s >= 30 && g_s < 70) || (g_s >= 100 && g_s < 160) || g_s >= 180;
}

double ship_position_s(double g_s) {
  double position_s = 0.0;
  for (const auto& on : kEnabled) position_s += std::clamp(g_s - on[0], 0.0, on[1] - on[0]);
  return position_s;
}

glm::dvec3 ship_flight(double periodic_position_s) {
  const glm::dvec3 far(160, 40, 80);
  if (periodic_position_s <= 2) return glm::dvec3(0.0);
  if (periodic_position_s >= 18) return far;
  return far * ((periodic_position_s - 2) / 16);
}

double probe_drift_speed(double g_s) {
  if (g_s <= 40) return 1;
  if (g_s <= 50) return 1 + (g_s - 40) / 10;
  if (g_s <= 120) return 2;
  if (g_s <= 130) {
    const double s = (g_s - 120) / 10;
    return 2 - (3 * s * s - 2 * s * s * s);
  }
  return 1;
}

double probe_drift_position_s(double g_s) {
  // The integrals of probe_drift_speed: τ + τ²/20 over the linear ramp, and over the eased one
  // 2τ − 10(s³ − s⁴/2) with s = τ/10 (the integral of 2 − (3s² − 2s³)).
  if (g_s <= 40) return g_s;
  if (g_s <= 50) {
    const double tau = g_s - 40;
    return 40 + tau + tau * tau / 20;
  }
  if (g_s <= 120) return 55 + 2 * (g_s - 50);
  if (g_s <= 130) {
    const double tau = g_s - 120, s = tau / 10;
    return 195 + 2 * tau - 10 * (s * s * s - s * s * s * s / 2);
  }
  return 210 + (g_s - 130);
}

double probe_lift_weight(double g_s) {
  if (g_s <= 60) return 0;
  if (g_s <= 70) return (g_s - 60) / 10;
  if (g_s <= 140) return 1;
  if (g_s <= 150) {
    const double s = (g_s - 140) / 10;
    return 1 - (3 * s * s - 2 * s * s * s);
  }
  return 0;
}

glm::dvec3 probe_world(double g_s) {
  const double p = std::fmod(probe_drift_position_s(g_s), 20.0);
  const double x = p <= 10 ? -60 + 12 * p : 60 - 12 * (p - 10);
  const glm::dvec3 drift(x, -30, -40), lift(0, 30, -40);
  const double w = probe_lift_weight(g_s);
  return drift + (lift - drift) * (w / (1 + w));
}

}  // namespace xanim::test_support::sequencer_scene
