// SPDX-License-Identifier: MIT
//
// How far a candidate animation set (a compressed one, or a keyframed set with keys removed) is
// from the original: the metric of animation-compression practice (ACL's "virtual vertices").
//
// For every output, six virtual vertices sit at ±shell_distance along the output's local x, y
// and z axes (its joint at the origin). Each vertex is transformed by the original's and by the
// candidate's pose at one time; the output's error at that time is the largest distance between
// the two images of one vertex. With a hierarchy the outputs are the hierarchy's frames and the
// poses are world poses (root at the identity), so errors accumulate down each chain: animation
// `a` drives the first frame named like it (as register_named_outputs binds it), a frame no
// animation drives keeps its bind matrix (parent_from_local) in both poses. Without a hierarchy
// the outputs are the original's animations and each local transform (matrix_from_srt of its
// sample) is compared on its own. The candidate's animations are found by name.
//
// Where it is measured (the "grid"): every distinct key time of the original (every S, R and T
// key of every animation), the period's end, and `subdivisions − 1` evenly spaced times inside
// each interval between consecutive grid key times — with the default 4, four times the key
// rate. A compressed set's keys are a subset of its original's key times, so the grid holds
// every key of either set. A set with no keys is measured at time 0 only.
//
// Model size H (model_size): the largest side of the axis-aligned box around the bind-pose
// joints (every frame's origin in world space, from the hierarchy's own matrices); without a
// hierarchy, of the box around the origin and every translation key of every animation (bone
// offsets, a lower bound of the size). The reference precision is H / 18000 and the shell
// distance H / 60: ACL's 0.01 cm at 3 cm for a 180 cm human.
#pragma once

#include "anim/animation_set.h"
#include "anim/frame_hierarchy.h"
#include "anim/keyframed_set.h"
#include "base/expected.h"

#include <cstddef>
#include <string>
#include <vector>

namespace xanim::anim {

// H in model units, > 0 (1 when every joint and translation sits at the origin, so that
// the defaults below stay usable for a set that never moves anything).
double model_size(const KeyframedAnimationSet& set, const FrameHierarchy* hierarchy);

inline constexpr double kPrecisionPerModelSize = 1.0 / 18000.0;
inline constexpr double kShellPerModelSize = 1.0 / 60.0;

// The reference precision (H / 18000) and shell distance (H / 60) for a model of size H.
inline double default_precision(double model_size) {
  return model_size * kPrecisionPerModelSize;
}
inline double default_shell_distance(double model_size) {
  return model_size * kShellPerModelSize;
}

struct ErrorMeasureOptions {
  // Model units, > 0 and finite.
  double shell_distance = 1.0;
  // Null: each animation's local transform on its own. Not owned; must outlive the call.
  const FrameHierarchy* hierarchy = nullptr;
  // Grid times per interval between consecutive key times (≥ 1; 1 = key times only).
  int subdivisions = 4;
  // Keep the per-output time series (ErrorReport::series); false keeps only the statistics.
  bool keep_series = true;
};

// One output's error over the grid, in model units.
struct OutputError {
  std::string name;         // frame name (hierarchy) or animation name
  double max = 0.0;         // the largest error at any grid time
  double p99 = 0.0;         // 99th percentile over the grid times (nearest rank)
  double max_time_s = 0.0;  // where `max` is reached (the first such time)
  bool animated = false;    // with a hierarchy: whether any animation drives this frame
};

struct ErrorReport {
  // Over every output and grid time.
  double max = 0.0;
  double p99 = 0.0;  // 99th percentile over all (output, time) samples (nearest rank)
  double max_time_s = 0.0;
  std::size_t max_output = 0;  // index into `outputs` of the largest error
  std::vector<OutputError> outputs;
  // The grid (seconds, ascending) and, when keep_series, errors[output][time index].
  std::vector<double> times_s;
  std::vector<std::vector<double>> errors;
};

// The error of `candidate` against `original` over the grid. An error ("invalid_call: ...")
// when the options are out of range, or when an animation of the original has no animation of
// the same name in the candidate. Allocates (it is a measurement, not a sampling path).
Expected<ErrorReport> measure_error(const KeyframedAnimationSet& original,
                                    const AnimationSet& candidate,
                                    const ErrorMeasureOptions& options);

// The grid described above, in seconds, ascending, without duplicates.
std::vector<double> error_grid_s(const KeyframedAnimationSet& original, int subdivisions = 4);

}  // namespace xanim::anim
