// SPDX-License-Identifier: MIT
// The frame loop shared by `render` and `timeline` (SCENE-AND-TIMELINE.md "The frame loop").
#include "scenes/file/frame_loop.h"

#include "anim/keyframed_set.h"

#include <gtest/gtest.h>

#include <limits>

namespace xanim::scenes {
namespace {

std::unique_ptr<anim::AnimationController> controller_with_one_track() {
  auto c = std::move(*anim::AnimationController::create({1, 1, 1, 4}));
  auto set = std::move(*anim::KeyframedAnimationSet::create("s", 1.0, anim::Playback::loop, 1));
  const anim::VectorKey t[2] = {{0.0, anim::Vec3(0.0)}, {10.0, anim::Vec3(1.0)}};
  EXPECT_EQ(set->register_animation_srt_keys("x", {}, {}, t), anim::D3dxStatus::ok);
  EXPECT_EQ(c->register_animation_set(set), anim::D3dxStatus::ok);
  EXPECT_EQ(c->set_track_animation_set(0, set), anim::D3dxStatus::ok);
  EXPECT_EQ(c->set_track_enable(0, true), anim::D3dxStatus::ok);
  return c;
}

TEST(FrameLoopValidate, RejectsBadSpecs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(validate({0.0, 0.0, {}}));
  EXPECT_FALSE(validate({-30.0, 0.0, {}}));
  EXPECT_FALSE(validate({nan, 0.0, {}}));
  EXPECT_FALSE(validate({30.0, -1.0, {}}));
  EXPECT_FALSE(validate({30.0, 0.0, 0.0}));
  EXPECT_TRUE(validate({30.0, 0.5, 200.0}));
}

// SCENE-AND-TIMELINE.md "The frame loop": t_k = start + k / fps; the first advance is t_0 − 0.
TEST(FrameLoop, AdvancesToEachFrameTime) {
  auto c = controller_with_one_track();
  FrameLoop loop(*c, {4.0, 1.0, {}});
  EXPECT_EQ(loop.frame(), -1);
  ASSERT_TRUE(loop.next());
  EXPECT_EQ(loop.frame(), 0);
  EXPECT_EQ(c->time_s(), 1.0);
  for (int k = 1; k <= 1000; ++k) ASSERT_TRUE(loop.next());
  EXPECT_DOUBLE_EQ(c->time_s(), 1.0 + 1000 / 4.0);
  EXPECT_EQ(loop.time_s(), 1.0 + 1000 / 4.0);
}

// SCENE-AND-TIMELINE.md "The frame loop" (the chapter's pattern, chapter 10.9): ResetTime before
// an advance once global time has reached the reset time.
TEST(FrameLoop, ResetsBeforeTheAdvanceThatFollowsTheResetTime) {
  auto c = controller_with_one_track();
  FrameLoop loop(*c, {1.0, 0.0, 3.0});
  for (int k = 0; k <= 3; ++k) {
    ASSERT_TRUE(loop.next());
    EXPECT_FALSE(loop.reset_before_current());
  }
  EXPECT_EQ(c->time_s(), 3.0);
  ASSERT_TRUE(loop.next());  // frame 4: reset at 3, then advance 1
  EXPECT_TRUE(loop.reset_before_current());
  EXPECT_EQ(c->time_s(), 1.0);
}

// SCENE-AND-TIMELINE.md "The frame loop": frames before the range are advanced, not skipped:
// the state at frame k is the same as after stepping to it.
TEST(FrameLoop, SkipToEqualsStepping) {
  auto a = controller_with_one_track();
  auto b = controller_with_one_track();
  FrameLoop la(*a, {24.0, 0.0, 5.0});
  FrameLoop lb(*b, {24.0, 0.0, 5.0});
  ASSERT_TRUE(la.skip_to(200));
  for (int k = 0; k <= 200; ++k) ASSERT_TRUE(lb.next());
  anim::TrackDesc da, db;
  ASSERT_EQ(a->get_track_desc(0, &da), anim::D3dxStatus::ok);
  ASSERT_EQ(b->get_track_desc(0, &db), anim::D3dxStatus::ok);
  EXPECT_EQ(da.position_s, db.position_s);
  EXPECT_EQ(a->time_s(), b->time_s());
}

}  // namespace
}  // namespace xanim::scenes
