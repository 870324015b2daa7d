// SPDX-License-Identifier: MIT
// The bundled `sequencer` scene (scenes/bundled/sequencer/README.md, chapter 10.9's ship
// schedule) computed by hand from its README's numbers, never through the animation controller:
// the oracle both the timeline test (tests/scenes/bundled) and the golden-image test
// (tests/golden) check the controller against, so the two cannot drift apart.
//
// Every function takes the global time g of one 200 s cycle, 0 ≤ g ≤ 200 s (the scene resets
// the global time before the first advance at g ≥ 200 s, SEMANTICS 4.6; every track's position
// is then a whole multiple of its period, so the second cycle repeats the first). Positions are
// track positions in seconds (SEMANTICS 1.3); world positions are in the model's units.
#pragma once

#include <glm/vec3.hpp>

namespace xanim::test_support::sequencer_scene {

// Ship, track 1 (20 s set): enabled on [0, 20), [30, 70), [100, 160) and [180, 200].
bool ship_enabled(double g_s);

// Track 1's position: it grows by 1 per second only while enabled (SEMANTICS 4.2).
double ship_position_s(double g_s);

// The ship's world position at periodic position p of its flight (0 ≤ p < 20 s): docked at the
// origin for p ≤ 2, then in a straight line to (160, 40, 80), reached at p = 18.
glm::dvec3 ship_flight(double periodic_position_s);

// Probe, track 2 (`ProbeDrift`): speed 1, a linear ramp to 2 over 40-50 s, an ease-in/out ramp
// back to 1 over 120-130 s (SEMANTICS 4.3), and the position X(g) that integrates it.
double probe_drift_speed(double g_s);
double probe_drift_position_s(double g_s);

// Probe, track 3 (`ProbeLift`): weight 0, a linear ramp to 1 over 60-70 s, an ease-in/out ramp
// back to 0 over 140-150 s.
double probe_lift_weight(double g_s);

// The probe's world position: the drift (x = −60 + 12p for p ≤ 10, 60 − 12(p − 10) after,
// p = X mod 20; y = −30, z = −40) blended with the lift's (0, 30, −40) by weights 1 and w
// (SEMANTICS 3.3): drift + (lift − drift)·w/(1 + w).
glm::dvec3 probe_world(double g_s);

}  // namespace xanim::test_support::sequencer_scene
