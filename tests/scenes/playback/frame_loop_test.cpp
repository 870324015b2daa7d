// SPDX-License-Identifier: MIT
// The frame loop shared by `render` and `timeline` (SCENE-AND-TIMELINE.md "The frame loop").
#include "scenes/playback/frame_loop.h"

#include "anim/keyframed_set.h"

#include <gtest/gtest.h>

#include <limits>

namespace xanim::scenes::playback {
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

// --- frame lists (Blender's 1,5,9-12, Nuke's and oiiotool's 0-100x5) ---------------------------

TEST(ParseFrameList, RejectsEveryMalformedItemNamingIt) {
  struct Bad {
    const char* text;
    const char* says;
  };
  for (const Bad& b :
       {Bad{"", "no frames"}, Bad{"1,,2", "'': an empty item"}, Bad{"1,", "'': an empty item"},
        Bad{",1", "'': an empty item"}, Bad{"1,x", "'x': expected A-BxN"},
        Bad{"5-2", "'5-2': inverted"}, Bad{"-3", "'-3': frame numbers must be >= 0"},
        Bad{"0-10x0", "the step must be at least 1"}, Bad{"0-10x-2", "the step must be at least 1"},
        Bad{"7x2", "a step needs a range"}, Bad{"1.5", "'1.5': expected A-B"},
        Bad{"0-99999999999", "more than"}, Bad{"a-b", "'a-b': expected A-B"}}) {
    auto r = parse_frame_list(b.text);
    ASSERT_FALSE(r.has_value()) << b.text;
    EXPECT_NE(r.error().message.find(b.says), std::string::npos)
        << b.text << ": " << r.error().message;
    EXPECT_EQ(r.error().message.rfind("frame list '" + std::string(b.text) + "'", 0), 0u)
        << r.error().message;
  }
}

TEST(ParseFrameList, ListsRangesAndSteps) {
  using V = std::vector<long>;
  EXPECT_EQ(*parse_frame_list("7"), V{7});
  EXPECT_EQ(*parse_frame_list("3-6"), (V{3, 4, 5, 6}));
  EXPECT_EQ(*parse_frame_list("1,5,9-12"), (V{1, 5, 9, 10, 11, 12}));
  EXPECT_EQ(*parse_frame_list("1, 5, 9-12"), (V{1, 5, 9, 10, 11, 12}));
  // 0-100x5: 0, 5, …, 100 (21 frames); a step that does not land on B stops before it.
  const V steps = *parse_frame_list("0-100x5");
  ASSERT_EQ(steps.size(), 21u);
  EXPECT_EQ(steps.front(), 0);
  EXPECT_EQ(steps.back(), 100);
  EXPECT_EQ(*parse_frame_list("1-10x4"), (V{1, 5, 9}));
  EXPECT_EQ(*parse_frame_list("4-4x3"), V{4});
  // Sorted, each frame once.
  EXPECT_EQ(*parse_frame_list("9,1,5,1-2"), (V{1, 2, 5, 9}));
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
}  // namespace xanim::scenes::playback
