// SPDX-License-Identifier: MIT
// Helpers of the animation tests (xanim_anim_tests): comparisons, then small sets and
// controllers for the controller tests.
#pragma once

#include "anim/controller.h"
#include "anim/keyframed_set.h"
#include "anim/math.h"
#include "base/expected.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace xanim::anim::testing {

// SEMANTICS 6 for the factories and the frame hierarchy, which return Expected: the call failed
// with what D3DX reports as D3DERR_INVALIDCALL, named at the front of the message.
template <class T>
::testing::AssertionResult fails_with_invalid_call(const Expected<T>& result) {
  if (result.has_value()) return ::testing::AssertionFailure() << "succeeded";
  if (result.error().message.starts_with("invalid_call: ")) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "failed otherwise: " << result.error().message;
}

inline ::testing::AssertionResult vec_near(const Vec3& a, const Vec3& b, double tol) {
  const double d = glm::length(a - b);
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << a.x << ", " << a.y << ", " << a.z << ") vs ("
                                       << b.x << ", " << b.y << ", " << b.z << "), |d| = " << d;
}

// Equal as rotations: q and −q are the same rotation.
inline ::testing::AssertionResult rotation_near(const Quat& a, const Quat& b, double tol) {
  const double d = std::min(glm::length(glm::dvec4(a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w)),
                            glm::length(glm::dvec4(a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w)));
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "(x " << a.x << ", y " << a.y << ", z " << a.z << ", w " << a.w << ") vs (x " << b.x
         << ", y " << b.y << ", z " << b.z << ", w " << b.w << "), |d| = " << d;
}

inline ::testing::AssertionResult mat_near(const Mat4& a, const Mat4& b, double tol) {
  double worst = 0.0;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) worst = std::max(worst, std::abs(a[c][r] - b[c][r]));
  }
  if (worst <= tol) return ::testing::AssertionSuccess();
  auto failure = ::testing::AssertionFailure() << "max |d| = " << worst << "\n";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) failure << a[c][r] << (c < 3 ? " " : " | ");
    for (int c = 0; c < 4; ++c) failure << b[c][r] << " ";
    failure << "\n";
  }
  return failure;
}

// Rotation of `angle_rad` about a unit axis, in the GetSRT convention (math.h): the rotation the
// frame matrix applies.
inline Quat axis_angle(const Vec3& axis, double angle_rad) {
  return glm::angleAxis(angle_rad, glm::normalize(axis));
}

// --- Sets and controllers -----------------------------------------------------------------
// Sets use 1 tick per second, so key times read as seconds.

// One animation on `output`: translation `from` at 0 s → `to` at `period_s` (linear).
inline std::shared_ptr<KeyframedAnimationSet> translation_set(
    const std::string& name, const std::string& output, const Vec3& from, const Vec3& to,
    double period_s, Playback playback = Playback::loop, std::vector<CallbackKey> callbacks = {}) {
  auto set = KeyframedAnimationSet::create(name, 1.0, playback, 4, callbacks);
  EXPECT_TRUE(set);
  const VectorKey t[2] = {{0.0, from}, {period_s, to}};
  EXPECT_EQ((*set)->register_animation_srt_keys(output, {}, {}, t), D3dxStatus::ok);
  return *set;
}

// One animation on `output` holding a constant transform, over a period of `period_s`.
inline std::shared_ptr<KeyframedAnimationSet> constant_set(const std::string& name,
                                                           const std::string& output,
                                                           const Srt& srt, double period_s = 1.0) {
  auto set = KeyframedAnimationSet::create(name, 1.0, Playback::loop, 4);
  EXPECT_TRUE(set);
  const VectorKey s[2] = {{0.0, srt.scale}, {period_s, srt.scale}};
  // Stored rotation keys are conjugates of the rotation GetSRT returns (SEMANTICS 1.5).
  const QuaternionKey r[2] = {{0.0, glm::conjugate(srt.rotation)},
                              {period_s, glm::conjugate(srt.rotation)}};
  const VectorKey t[2] = {{0.0, srt.translation}, {period_s, srt.translation}};
  EXPECT_EQ((*set)->register_animation_srt_keys(output, s, r, t), D3dxStatus::ok);
  return *set;
}

inline Srt translated(double x, double y = 0.0, double z = 0.0) {
  Srt s;
  s.translation = Vec3(x, y, z);
  return s;
}

// A controller with one output "box" written to `box` (all four targets).
struct Rig {
  std::unique_ptr<AnimationController> controller;
  Mat4 matrix{1.0};
  Vec3 scale{1.0};
  Quat rotation{1, 0, 0, 0};
  Vec3 translation{0.0};

  explicit Rig(ControllerMaxima maxima = {4, 8, 4, 30}) {
    auto c = AnimationController::create(maxima);
    EXPECT_TRUE(c);
    controller = std::move(*c);
    EXPECT_EQ(controller->register_output("box", {&matrix, &scale, &rotation, &translation}),
              D3dxStatus::ok);
  }
  AnimationController& operator*() { return *controller; }
  AnimationController* operator->() { return controller.get(); }

  // Registers `set`, puts it on `track` and enables the track.
  void play(std::size_t track, const std::shared_ptr<AnimationSet>& set, double weight = 1.0,
            Priority priority = Priority::low) {
    if (controller->animation_set_by_name(set->name()) != set) {
      EXPECT_EQ(controller->register_animation_set(set), D3dxStatus::ok);
    }
    EXPECT_EQ(controller->set_track_animation_set(track, set), D3dxStatus::ok);
    EXPECT_EQ(controller->set_track_enable(track, true), D3dxStatus::ok);
    EXPECT_EQ(controller->set_track_weight(track, weight), D3dxStatus::ok);
    EXPECT_EQ(controller->set_track_priority(track, priority), D3dxStatus::ok);
  }

  // advance_time, then checks that the mix posed into caller-owned spans
  // (AnimationController::pose_outputs) is, bit for bit, what the registered pointers received.
  // The spans start from the registered values, since an output nothing drives keeps its value
  // in both (SEMANTICS 3.4).
  D3dxStatus advance(double dt_s, CallbackHandler* handler = nullptr) {
    const D3dxStatus s = controller->advance_time(dt_s, handler);
    Srt srt[1];
    srt[0] = {scale, rotation, translation};
    Mat4 m[1] = {matrix};
    EXPECT_EQ(controller->pose_outputs(std::span<Srt>(srt)), D3dxStatus::ok);
    EXPECT_EQ(controller->pose_outputs(std::span<Mat4>(m)), D3dxStatus::ok);
    EXPECT_TRUE(srt[0].scale == scale && srt[0].rotation == rotation &&
                srt[0].translation == translation)
        << "the span's pose differs from the registered targets at " << controller->time_s();
    EXPECT_TRUE(m[0] == matrix) << "the span's matrix differs from the registered one at "
                                << controller->time_s();
    return s;
  }

  double position(std::size_t track) {
    TrackDesc d;
    EXPECT_EQ(controller->get_track_desc(track, &d), D3dxStatus::ok);
    return d.position_s;
  }
  bool enabled(std::size_t track) {
    TrackDesc d;
    EXPECT_EQ(controller->get_track_desc(track, &d), D3dxStatus::ok);
    return d.enable;
  }
};

// Records every callback.
struct Recorder final : CallbackHandler {
  std::vector<CallbackEvent> events;
  void handle_callback(const CallbackEvent& e) override { events.push_back(e); }
};

}  // namespace xanim::anim::testing
