// SPDX-License-Identifier: MIT
//
// The golden-image cases: which bundled scene, which frames, and for every checked object the
// world position SEMANTICS predicts at that frame — computed here by hand from the numbers in
// the scene's README (scenes/<name>/README.md), never through the animation controller, so a
// reference image can never encode a controller bug.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace xanim::golden {

// One object of one frame: the hierarchy frame whose id-AOV mask is measured and the world
// point whose projection its mask centroid must match.
struct ObjectCheck {
  std::string frame_name;
  glm::dvec3 world{0.0};
  std::string why;  // the formula, for messages and the report
};

struct FrameCheck {
  long frame = 0;
  double time_s = 0.0;  // t_k of the scene's timeline (for the report)
  std::vector<ObjectCheck> objects;
};

struct Thresholds {
  // OIIO testsuite defaults: a value "fails" above `fail`; at most `fail_percent` % of the
  // pixels may fail; any value above `hard_fail` fails the frame at once.
  double fail = 0.004;
  double fail_percent = 0.02;
  double hard_fail = 0.012;
};

struct GoldenCase {
  std::string name;   // also the folder under tests/golden/ref/ and out/
  std::string scene;  // scenes/<scene>/scene.json
  std::vector<FrameCheck> frames;
  Thresholds thresholds;
  // Smoke cases have no reference and no analytic check: the frame must render and cover at
  // least `min_coverage` of the image (mean alpha).
  bool smoke = false;
  double min_coverage = 0.0;
  // Smoke cases whose model may be absent (tiny.x lives outside the repository).
  bool optional_model = false;
  // Motion blur (RenderJob::shutter, scenes/playback/shutter.h): 0 renders the instant.
  double shutter = 0.0;
  int motion_steps = 3;
  bool camera_blur = false;
};

// The render settings every case uses (kept small so the whole run stays well under a minute).
inline constexpr int kWidth = 160;
inline constexpr int kHeight = 90;
inline constexpr int kSpp = 4;

// Allowed distance between a mask centroid and the predicted projection (pixels).
inline constexpr double kCentroidTolerancePx = 1.0;

std::vector<GoldenCase> golden_cases();

}  // namespace xanim::golden
