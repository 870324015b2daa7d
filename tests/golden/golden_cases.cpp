// SPDX-License-Identifier: MIT
//
// Predictions by hand. Objects are chosen so that the id-AOV mask centroid is the projection of
// the predicted point to well under a pixel:
// - only meshes that are point-symmetric about their frame origin (cubes, spheres, the ship's
//   octahedron + wing, the probe's sphere + antenna, the bar), so the silhouette's centroid is
//   the projected origin up to perspective; these objects are at most ~12 units across and
//   ≥ 160 units from the camera, where the perspective shift of a silhouette centroid is of
//   order (size / distance)² × (its offset from the image centre), below 0.1 px at 160 × 90;
// - never a rod with a ball at its end (pingpong's Pendulum*, callbacks' Hand): the ball hides
//   a piece of the rod and moves its mask centroid by about a pixel;
// - only frames where nothing covers the object (checked in the rendered frames: the measured
//   errors are printed by the test and listed in the report).
#include "tests/golden/golden_cases.h"

#include "tests/support/sequencer_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace xanim::golden {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// --- blending (README: x = 0 for t < 10 s, −42.857·f after; the bar at (0, 45, 0)) ---------
FrameCheck blending(long k) {
  const double t = k / 8.0;
  const double f = std::fmod(t, 10.0) / 10.0;
  // Normalised weighted average of +100f (weight 1, then 0.4) and −100f (weight 1).
  const double w0 = t < 10.0 ? 1.0 : 0.4;
  const double x = (w0 * 100.0 * f + 1.0 * (-100.0 * f)) / (w0 + 1.0);
  return {k,
          t,
          {{"Cube", {x, 0, 0}, "x = (w0·100f − 100f)/(w0 + 1), f = " + fmt(f)},
           {"Bar", {0, 45, 0}, "held at (0, 45, 0)"}}};
}

// --- priority (README: x = 100 − 200·b) ---------------------------------------------------------
FrameCheck priority(long k) {
  const double t = k / 8.0;
  double b = 0.25;
  if (t >= 3.0) b = 0.5;
  if (t >= 6.0) b = 0.75;
  if (t >= 9.0) b = 0.0;
  if (t >= 10.0) b = std::min(1.0, (t - 10.0) / 4.0);
  return {k, t, {{"Cube", {100.0 - 200.0 * b, 0, 0}, "x = 100 − 200·b, b = " + fmt(b)}}};
}

// --- pingpong (README: θ(p) = −45° + 45°·p; bobs at pivot + (30 sin θ, −30 cos θ, 0)) -------
FrameCheck pingpong(long k) {
  const double t = k / 8.0;
  const double p_loop = std::fmod(t, 2.0);
  const double p_once = std::min(t, 2.0);
  const double q = std::fmod(t, 4.0);
  const double p_pp = q <= 2.0 ? q : 4.0 - q;
  FrameCheck c{k, t, {}};
  const struct {
    const char* name;
    double pivot_x;
    double p;
  } pendulums[] = {
      {"BobLoop", -40.0, p_loop}, {"BobOnce", 0.0, p_once}, {"BobPingpong", 40.0, p_pp}};
  for (const auto& pd : pendulums) {
    const double theta = (-45.0 + 45.0 * pd.p) * kDeg;
    c.objects.push_back({pd.name,
                         {pd.pivot_x + 30.0 * std::sin(theta), 40.0 - 30.0 * std::cos(theta), 0.0},
                         "p = " + fmt(pd.p) + " s, θ = " + fmt(theta / kDeg) + "°"});
  }
  return c;
}

// --- sequencer (README: ship, probe; frame k ≤ 200 at g = k, later g = k − 200) ---------------
FrameCheck sequencer(long k) {
  namespace seq = test_support::sequencer_scene;
  const bool second = k > 200;
  const double g = second ? k - 200.0 : static_cast<double>(k);
  // After the reset the positions go on from their 200 s values (140 and 280, both whole
  // multiples of the 20 s periods), and the 180 s enable still holds until the re-armed 20 s
  // disable: the ship's track runs 0-20 of the second cycle as well.
  const double ship_pos = (second ? 140.0 : 0.0) + seq::ship_position_s(g);
  const double p_ship = std::fmod(ship_pos, 20.0);
  const double probe_pos = (second ? 280.0 : 0.0) + seq::probe_drift_position_s(g);
  const double p_probe = std::fmod(probe_pos, 20.0);
  const double w = seq::probe_lift_weight(g);
  return {k,
          g,
          {{"Ship", seq::ship_flight(p_ship), "g = " + fmt(g) + ", p = " + fmt(p_ship)},
           {"Probe", seq::probe_world(g),
            "X = " + fmt(probe_pos) + ", p = " + fmt(p_probe) + ", w = " + fmt(w)}}};
}

// --- callbacks (README: t = 0.125 + k/4; track position x(t); tip at pivot + 40·(sin, cos)) --
double cue_position(double t) {
  if (t <= 50.0) return t;
  if (t <= 60.0) {
    const double tau = t - 50.0;
    return 50.0 + tau + tau * tau / 20.0;
  }
  if (t <= 90.0) return 65.0 + 2.0 * (t - 60.0);
  return 125.0 + 0.5 * (t - 90.0);
}
FrameCheck callbacks(long k) {
  const double t = 0.125 + k / 4.0;
  const double x = std::fmod(cue_position(t), 40.0);
  const double a = 9.0 * x * kDeg;
  return {k,
          t,
          {{"HandTip",
            {40.0 * std::sin(a), 40.0 * std::cos(a), -2.0},
            "x' = " + fmt(x) + " s, angle " + fmt(9.0 * x) + "° clockwise from 12"}}};
}

// --- spaceport (README: the ship's keys; the domes turn about their centres) ---------------------
// Blurred with a centred shutter, a symmetric smear of linear motion keeps its centroid at the
// frame time's position, and a dome spinning about its centre keeps it at the centre.
FrameCheck spaceport(long k) {
  const double t = k / 30.0;
  auto lerp = [](const glm::dvec3& a, const glm::dvec3& b, double s) { return a + (b - a) * s; };
  glm::dvec3 ship(0, 3, 15);
  if (t >= 5.0 && t < 8.0) ship = lerp({0, 3, 15}, {0, 3, -15}, (t - 5.0) / 3.0);
  if (t >= 8.0 && t < 10.0) ship = lerp({0, 3, -15}, {0, 9, -22}, (t - 8.0) / 2.0);
  if (t >= 10.0 && t < 18.0) ship = lerp({0, 9, -22}, {0, 33, -70}, (t - 10.0) / 8.0);
  if (t >= 18.0) ship = {0, 33, -70};
  return {k,
          t,
          {{"Ship", ship, "t = " + fmt(t) + " s on the ship's keys"},
           {"RadarDomeA", {-30, 24, 22}, "turning about its centre"},
           {"RadarDomeB", {30, 18, 28}, "turning about its centre"}}};
}

}  // namespace

std::vector<GoldenCase> golden_cases() {
  std::vector<GoldenCase> cases;
  // blending: the cancelled translations (t = 5 s), the 0.4 weight mid-loop and at its end.
  cases.push_back({"blending", "blending", {blending(40), blending(120), blending(159)}, {}});
  // priority: the initial 0.25 blend, an instant step (0.75), b = 0 and the ramp half way in.
  cases.push_back(
      {"priority", "priority", {priority(12), priority(60), priority(76), priority(92)}, {}});
  // pingpong: 2.5 s (the README's example), 3.5 s (PINGPONG on its way back), 6 s (LOOP's wrap).
  cases.push_back({"pingpong", "pingpong", {pingpong(20), pingpong(28), pingpong(48)}, {}});
  // sequencer: first flight, after the 30 s re-enable during the weight ramp, the eased speed
  // ramp, and frame 265 (= 65 s after the reset: the second cycle repeats the first).
  cases.push_back({"sequencer",
                   "sequencer",
                   {sequencer(10), sequencer(65), sequencer(125), sequencer(265)},
                   {}});
  // callbacks: before the ramp, inside the speed ramp, at speed 2, at speed 0.5.
  cases.push_back({"callbacks",
                   "callbacks",
                   {callbacks(39), callbacks(230), callbacks(340), callbacks(500)},
                   {}});
  // spaceport with motion blur (issue 22): a full centred shutter with the turntable blurred
  // too, as the ship climbs away (12 s and 15 s, 6.7 units/s, seen from the side and from
  // behind the runway), the domes turning 3° and 2.4° a frame.
  GoldenCase blur{"spaceport_blur", "spaceport", {spaceport(360), spaceport(450)}, {}};
  blur.shutter = 1.0;
  blur.motion_steps = 4;
  blur.camera_blur = true;
  cases.push_back(blur);
  // Smoke renders of the other bundled scenes: they render headless and show something.
  GoldenCase spaceport{"spaceport", "spaceport", {{0, 0.0, {}}, {300, 10.0, {}}}, {}};
  spaceport.smoke = true;
  spaceport.min_coverage = 0.05;
  cases.push_back(spaceport);
  GoldenCase tiny{"tiny", "tiny", {{0, 0.0, {}}}, {}};
  tiny.smoke = true;
  tiny.min_coverage = 0.02;
  tiny.optional_model = true;
  cases.push_back(tiny);
  return cases;
}

}  // namespace xanim::golden
