// SPDX-License-Identifier: MIT
// Motion blur's shutter (scenes/playback/shutter.h): its values, its step times, and the poses
// taken on a clone so that the loop's controller, its callbacks and its events are exactly
// those of a render without blur.
#include "scenes/playback/shutter.h"

#include "anim/frame_hierarchy.h"
#include "anim/keyframed_set.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace xanim::scenes::playback {
namespace {

// --- values --------------------------------------------------------------------------------

TEST(Shutter, RejectsEveryBadValueNamingIt) {
  struct Bad {
    ShutterSpec spec;
    const char* says;
  };
  const double nan = std::nan("");
  for (const Bad& b : {Bad{{-0.1}, "shutter must be a number in [0, 1]"},
                       Bad{{1.5}, "shutter must be a number in [0, 1]"},
                       Bad{{nan}, "shutter must be a number in [0, 1]"},
                       Bad{{0.5, ShutterPosition::center, 1}, "motion steps"},
                       Bad{{0.5, ShutterPosition::center, 0}, "motion steps"},
                       Bad{{0.5, ShutterPosition::center, 130}, "[2, 129]"}}) {
    auto r = validate(b.spec);
    ASSERT_FALSE(r.has_value()) << b.says;
    EXPECT_NE(r.error().message.find(b.says), std::string::npos) << r.error().message;
  }
  EXPECT_TRUE(validate(ShutterSpec{}));  // off, the default
  EXPECT_TRUE(validate(ShutterSpec{1.0, ShutterPosition::end, 129}));
  EXPECT_FALSE(parse_shutter_position("centre"));
  EXPECT_FALSE(parse_shutter_position(""));
  for (ShutterPosition p : {ShutterPosition::start, ShutterPosition::center, ShutterPosition::end})
    EXPECT_EQ(parse_shutter_position(shutter_position_name(p)), p);
}

// fps 10 (Δ = 0.1 s), frame 2 at t = 0.2 s, shutter 0.5 (0.05 s), 3 steps:
//   center  0.175 ─ 0.2 ─ 0.225
//   start   0.2 ─ 0.225 ─ 0.25
//   end     0.15 ─ 0.175 ─ 0.2
TEST(Shutter, StepTimesSpanTheIntervalOfEachPosition) {
  const FrameLoopSpec timeline{10.0, 0.0, std::nullopt};
  auto times = [&](ShutterPosition p) {
    const ShutterSpec spec{0.5, p, 3};
    return std::vector<double>{shutter_time_s(timeline, spec, 2, 0),
                               shutter_time_s(timeline, spec, 2, 1),
                               shutter_time_s(timeline, spec, 2, 2)};
  };
  const std::vector<double> center = times(ShutterPosition::center);
  EXPECT_NEAR(center[0], 0.175, 1e-15);
  EXPECT_EQ(center[1], 0.2);  // the frame's own time exactly
  EXPECT_NEAR(center[2], 0.225, 1e-15);
  const std::vector<double> start = times(ShutterPosition::start);
  EXPECT_EQ(start[0], 0.2);
  EXPECT_NEAR(start[1], 0.225, 1e-15);
  EXPECT_NEAR(start[2], 0.25, 1e-15);
  const std::vector<double> end = times(ShutterPosition::end);
  EXPECT_NEAR(end[0], 0.15, 1e-15);
  EXPECT_NEAR(end[1], 0.175, 1e-15);
  EXPECT_EQ(end[2], 0.2);
  EXPECT_EQ(shutter_time_s(timeline, ShutterSpec{}, 2, 0), 0.2);  // closed: the instant
}

// --- poses on the clone --------------------------------------------------------------------

int cue = 0;

// One frame "box" driven by one set: x = t (0 → 10 over 10 s), with callback keys at `keys`.
struct Rig {
  anim::FrameHierarchy hierarchy;
  std::unique_ptr<anim::AnimationController> controller;

  explicit Rig(std::vector<double> keys = {}, std::size_t tracks = 1) {
    anim::FrameHierarchyBuilder b;
    b.add_frame(anim::kNoFrame, "box", anim::Mat4(1.0));
    hierarchy = std::move(*b.build());
    controller = std::move(*anim::AnimationController::create({1, 1, tracks, 8}));
    EXPECT_TRUE(hierarchy.register_named_outputs(*controller));
    std::vector<anim::CallbackKey> callbacks;
    for (double k : keys) callbacks.push_back({k, &cue});
    auto set = std::move(
        *anim::KeyframedAnimationSet::create("s", 1.0, anim::Playback::loop, 4, callbacks));
    const anim::VectorKey t[2] = {{0.0, anim::Vec3(0.0)}, {10.0, anim::Vec3(10.0, 0.0, 0.0)}};
    EXPECT_EQ(set->register_animation_srt_keys("box", {}, {}, t), anim::D3dxStatus::ok);
    EXPECT_EQ(controller->register_animation_set(set), anim::D3dxStatus::ok);
    EXPECT_EQ(controller->set_track_animation_set(0, set), anim::D3dxStatus::ok);
    EXPECT_EQ(controller->set_track_enable(0, true), anim::D3dxStatus::ok);
  }
  double x() const { return hierarchy.parent_from_local(0)[3][0]; }
};

double x_of(std::span<const anim::Mat4> pose) {
  return pose[0][3][0];
}

struct Recorder final : anim::CallbackHandler {
  std::vector<double> times;
  void handle_callback(const anim::CallbackEvent& e) override { times.push_back(e.global_time_s); }
};

// fps 10, shutter 0.5 centred, 3 steps. Frame 3 (t = 0.3 s) is shot over [0.275, 0.325]:
//   x at the steps = 0.275, 0.3, 0.325 (x = t), the loop's controller at 0.3 s throughout.
TEST(ShutterSampler, PosesTheStepsOnAClone) {
  Rig rig;
  const FrameLoopSpec timeline{10.0, 0.0, std::nullopt};
  auto sampler = ShutterSampler::create(*rig.controller, rig.hierarchy, timeline,
                                        {0.5, ShutterPosition::center, 3});
  ASSERT_TRUE(sampler);
  ASSERT_TRUE((*sampler)->skip_to(2));
  ASSERT_TRUE((*sampler)->next());
  const double expected[3] = {0.275, 0.3, 0.325};
  for (int step : {2, 0, 1, 2}) {  // any order
    auto pose = (*sampler)->pose(step);
    ASSERT_TRUE(pose);
    EXPECT_NEAR(x_of(*pose), expected[step], 1e-12) << step;
  }
  EXPECT_EQ(rig.controller->time_s(), 0.3);
  EXPECT_NEAR(rig.x(), 0.3, 1e-12);  // the hierarchy is the loop's, untouched by the clones
  EXPECT_EQ(x_of(*(*sampler)->pose(1)), rig.x());  // the middle step is the frame's own pose
}

// Frame 0 at start 0 with a centred shutter opens before time 0: the fresh pose (x = 0).
TEST(ShutterSampler, TimesBeforeZeroShowTheFreshPose) {
  Rig rig;
  auto sampler = ShutterSampler::create(*rig.controller, rig.hierarchy, {10.0, 0.0, std::nullopt},
                                        {1.0, ShutterPosition::center, 3});
  ASSERT_TRUE(sampler);
  ASSERT_TRUE((*sampler)->next());
  EXPECT_EQ(x_of(*(*sampler)->pose(0)), 0.0);
  EXPECT_NEAR(x_of(*(*sampler)->pose(2)), 0.05, 1e-12);
}

// A callback key inside a shutter interval fires once, in the frame it belongs to, exactly as
// without blur. fps 10, shutter 1 centred: frame 2's interval [0.15, 0.25] holds the keys at
// 0.17 (frame 2's advance (0.1, 0.2]) and 0.23 (frame 3's (0.2, 0.3]).
//   frames      1 ──── 2 ──── 3
//   shutter 2      [0.15 ── 0.25]
//   keys              0.17  0.23
TEST(ShutterSampler, CallbacksInsideTheShutterFireOnceInTheirFrame) {
  auto run = [](bool blur) {
    Rig rig({0.17, 0.23});
    const ShutterSpec spec{blur ? 1.0 : 0.0, ShutterPosition::center, 5};
    auto sampler =
        ShutterSampler::create(*rig.controller, rig.hierarchy, {10.0, 0.0, std::nullopt}, spec);
    EXPECT_TRUE(sampler);
    std::vector<std::vector<double>> per_frame;
    for (int k = 0; k < 5; ++k) {
      Recorder r;
      EXPECT_TRUE((*sampler)->next(&r));
      for (int step = 0; step < spec.steps(); ++step) EXPECT_TRUE((*sampler)->pose(step));
      per_frame.push_back(r.times);
    }
    return per_frame;
  };
  const auto with_blur = run(true);
  EXPECT_EQ(with_blur, run(false));
  ASSERT_EQ(with_blur.size(), 5u);
  EXPECT_EQ(with_blur[2], std::vector<double>{0.17});
  EXPECT_EQ(with_blur[3], std::vector<double>{0.23});
}

// A sequencer event inside the shutter acts on the clone: a position jump to 5 s keyed at
// 0.22 s shows in frame 2's last step (0.25 s: x = 5 + 0.03), while the loop's controller
// meets it in frame 3's advance, as without blur.
TEST(ShutterSampler, AnEventInsideTheShutterActsOnTheClone) {
  Rig rig;
  ASSERT_NE(rig.controller->key_track_position(0, 5.0, 0.22), anim::kNullEvent);
  auto sampler = ShutterSampler::create(*rig.controller, rig.hierarchy, {10.0, 0.0, std::nullopt},
                                        {1.0, ShutterPosition::center, 3});
  ASSERT_TRUE(sampler);
  ASSERT_TRUE((*sampler)->skip_to(1));
  ASSERT_TRUE((*sampler)->next());
  EXPECT_NEAR(x_of(*(*sampler)->pose(0)), 0.15, 1e-12);
  EXPECT_NEAR(x_of(*(*sampler)->pose(2)), 5.03, 1e-12);
  EXPECT_NEAR(rig.x(), 0.2, 1e-12);
  anim::EventDesc desc;
  ASSERT_EQ(rig.controller->get_event_desc(rig.controller->event_handle(0), &desc),
            anim::D3dxStatus::ok);
  EXPECT_EQ(desc.state, anim::EventState::pending);
  ASSERT_TRUE((*sampler)->next());
  EXPECT_NEAR(rig.x(), 5.08, 1e-12);
}

// ResetTime as the loop does it: reset_time_at 0.25 s, fps 10, shutter 1 at the start. The loop
// resets before frame 4 (its global time 0.3 ≥ 0.25 then), so frame 3's later steps, reached
// from S_3, are played after a reset too, as the loop's next advance is; the track positions go
// on (SEMANTICS 4.6), so x = τ still.
//   frames    2 ─── 3 ─── 4        global time 0.2, 0.3, then 0 + 0.1 after the reset
//   shutter 3      [0.3 ─ 0.4]
TEST(ShutterSampler, StepsAfterTheFrameResetAsTheNextAdvanceWould) {
  Rig rig;
  auto sampler = ShutterSampler::create(*rig.controller, rig.hierarchy, {10.0, 0.0, 0.25},
                                        {1.0, ShutterPosition::start, 3});
  ASSERT_TRUE(sampler);
  ASSERT_TRUE((*sampler)->skip_to(2));
  ASSERT_TRUE((*sampler)->next());
  EXPECT_NEAR(x_of(*(*sampler)->pose(0)), 0.3, 1e-12);  // the frame's own pose
  EXPECT_NEAR(x_of(*(*sampler)->pose(2)), 0.4, 1e-12);  // ResetTime keeps positions: x goes on
  ASSERT_TRUE((*sampler)->next());                      // the loop resets before frame 4
  EXPECT_TRUE((*sampler)->loop().reset_before_current());
  EXPECT_NEAR(rig.x(), 0.4, 1e-12);
  EXPECT_NEAR(x_of(*(*sampler)->pose(2)), 0.5, 1e-12);
}

// A frame sampled alone equals the same frame sampled inside a range, bit for bit.
TEST(ShutterSampler, AFrameAloneEqualsTheSameFrameInARange) {
  auto poses = [](bool alone) {
    Rig rig({0.5});
    rig.controller->key_track_speed(0, 3.0, 0.41, 0.3, anim::Transition::ease_in_ease_out);
    auto sampler = ShutterSampler::create(*rig.controller, rig.hierarchy, {24.0, 0.1, std::nullopt},
                                          {0.75, ShutterPosition::center, 4});
    EXPECT_TRUE(sampler);
    std::vector<anim::Mat4> out;
    for (int k = 0; k <= 12; ++k) {
      if (alone && k < 12) {
        EXPECT_TRUE((*sampler)->skip_to(k));
        continue;
      }
      EXPECT_TRUE((*sampler)->next());
      if (k < 12) continue;
      for (int step = 0; step < 4; ++step) out.push_back((*(*sampler)->pose(step))[0]);
    }
    return out;
  };
  const auto alone = poses(true);
  ASSERT_EQ(alone.size(), 4u);
  EXPECT_EQ(alone, poses(false));
}

}  // namespace
}  // namespace xanim::scenes::playback
