// SPDX-License-Identifier: MIT
// Random animation clips for the compressed-set tests, the fuzzer's seeds and the benchmarks
// (header-only, anim/ types only): a random frame hierarchy and a keyframed set driving its
// frames, reproducible from a seed. Values are floats (as .X files hold them), so a lossless
// compression must give them back exactly.
#pragma once

#include "anim/frame_hierarchy.h"
#include "anim/keyframed_set.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace xanim::test_support {

struct RandomClipOptions {
  std::uint32_t seed = 1;
  int frames = 8;     // hierarchy size; the set animates most of them
  int max_keys = 24;  // per channel, ≥ 2
  double ticks_per_second = 4800.0;
  double key_step_ticks = 160.0;  // mean spacing (keys are integer ticks, as in .X files)
  double bone_length = 1.0;       // mean distance from a frame to its parent
};

struct RandomClip {
  anim::FrameHierarchy hierarchy;
  std::shared_ptr<anim::KeyframedAnimationSet> set;
};

inline float random_float(std::mt19937& rng, double lo, double hi) {
  return static_cast<float>(std::uniform_real_distribution<double>(lo, hi)(rng));
}

// Frame i's parent is a random earlier frame; each animated frame gets a rotation channel (a
// random walk, sometimes constant), and sometimes translation and scale channels (sometimes
// constant, sometimes empty). Key times are sorted integer ticks with random gaps; channels of one
// animation have their own times.
inline RandomClip random_clip(const RandomClipOptions& o) {
  std::mt19937 rng(o.seed);
  using anim::Mat4;
  using anim::Quat;
  using anim::Vec3;
  anim::FrameHierarchyBuilder b;
  std::vector<std::size_t> ids;
  std::vector<Vec3> offsets;
  for (int f = 0; f < o.frames; ++f) {
    const std::size_t parent =
        f == 0 ? anim::kNoFrame
               : ids[std::uniform_int_distribution<std::size_t>(0, ids.size() - 1)(rng)];
    Vec3 offset(random_float(rng, -1, 1), random_float(rng, -1, 1), random_float(rng, -1, 1));
    offset = f == 0 ? Vec3(0.0)
                    : glm::normalize(offset) * o.bone_length *
                          static_cast<double>(random_float(rng, 0.5, 1.5));
    offsets.push_back(offset);
    ids.push_back(
        b.add_frame(parent, "frame" + std::to_string(f), glm::translate(Mat4(1.0), offset)));
  }
  RandomClip clip;
  auto built = b.build();
  clip.hierarchy = std::move(*built);
  auto set =
      anim::KeyframedAnimationSet::create("clip" + std::to_string(o.seed), o.ticks_per_second,
                                          anim::Playback::loop, static_cast<std::size_t>(o.frames));
  clip.set = *set;
  auto times = [&](int n) {
    std::vector<double> t;
    double at = std::floor(random_float(rng, 0, 2) * o.key_step_ticks);
    for (int k = 0; k < n; ++k) {
      t.push_back(at);
      at += std::max(1.0, std::floor(random_float(rng, 0.3, 1.7) * o.key_step_ticks));
    }
    return t;
  };
  for (int f = 0; f < o.frames; ++f) {
    if (f > 0 && std::uniform_int_distribution<int>(0, 7)(rng) == 0) continue;  // not animated
    std::vector<anim::VectorKey> scale;
    std::vector<anim::QuaternionKey> rotation;
    std::vector<anim::VectorKey> translation;
    const int n = std::uniform_int_distribution<int>(2, o.max_keys)(rng);
    // Rotation: a random walk of small turns about random axes.
    const bool constant_rotation = std::uniform_int_distribution<int>(0, 4)(rng) == 0;
    Quat q = glm::angleAxis(static_cast<double>(random_float(rng, -3, 3)),
                            glm::normalize(Vec3(random_float(rng, -1, 1), random_float(rng, -1, 1),
                                                random_float(rng, -1, 1)) +
                                           Vec3(0, 0, 1e-3)));
    for (double t : times(n)) {
      if (!constant_rotation) {
        const Vec3 axis = glm::normalize(
            Vec3(random_float(rng, -1, 1), random_float(rng, -1, 1), random_float(rng, -1, 1)) +
            Vec3(1e-3, 0, 0));
        q = glm::normalize(q *
                           glm::angleAxis(static_cast<double>(random_float(rng, 0, 0.25)), axis));
      }
      const Quat stored(static_cast<float>(q.w), static_cast<float>(q.x), static_cast<float>(q.y),
                        static_cast<float>(q.z));
      rotation.push_back({t, stored});
    }
    const int kind = std::uniform_int_distribution<int>(0, 2)(rng);
    // Translation: none (the root only: a frame's animation replaces its bind matrix), constant
    // at the bone offset, or moving about it.
    if (kind > 0 || f > 0) {
      Vec3 p = offsets[static_cast<std::size_t>(f)];
      for (double t : times(kind < 2 ? 1 : n)) {
        p += Vec3(random_float(rng, -0.05, 0.05), random_float(rng, -0.05, 0.05),
                  random_float(rng, -0.05, 0.05)) *
             o.bone_length;
        translation.push_back(
            {t, Vec3(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z))});
      }
    }
    if (std::uniform_int_distribution<int>(0, 3)(rng) == 0) {  // scale near 1
      for (double t : times(std::uniform_int_distribution<int>(1, 4)(rng))) {
        scale.push_back({t, Vec3(random_float(rng, 0.9, 1.1), random_float(rng, 0.9, 1.1),
                                 random_float(rng, 0.9, 1.1))});
      }
    }
    (void)clip.set->register_animation_srt_keys("frame" + std::to_string(f), scale, rotation,
                                                translation);
  }
  return clip;
}

}  // namespace xanim::test_support
