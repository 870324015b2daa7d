// SPDX-License-Identifier: MIT
#include "anim/file_controller.h"

#include "anim/keyframed_set.h"
#include "tests/anim/anim_test_util.h"

#include <gtest/gtest.h>

namespace xanim::anim {
namespace {

using testing::fails_with_invalid_call;
using testing::translation_set;

FrameHierarchy hierarchy() {
  FrameHierarchyBuilder b;
  const std::size_t root = b.add_frame(kNoFrame, "root", Mat4(1.0));
  b.add_frame(root, "", Mat4(1.0));
  b.add_frame(root, "box", Mat4(1.0));
  return *b.build();
}

TEST(FileController, RejectsNoSetsAndNullSets) {
  FrameHierarchy h = hierarchy();
  EXPECT_TRUE(fails_with_invalid_call(make_file_controller(h, {})));
  const std::shared_ptr<AnimationSet> null_set;
  EXPECT_TRUE(fails_with_invalid_call(make_file_controller(h, {&null_set, 1})));
}

// SEMANTICS 5.2: outputs = named frames, sets = the file's, 2 tracks, 30 events, the last set on
// track 0 enabled, track 1 empty and disabled.
TEST(FileController, MatchesWhatD3dxLoadMeshHierarchyFromXCreates) {
  FrameHierarchy h = hierarchy();
  const std::shared_ptr<AnimationSet> sets[] = {
      translation_set("Walk", "box", Vec3(0.0), Vec3(1, 0, 0), 1.0),
      translation_set("Run", "box", Vec3(0.0), Vec3(2, 0, 0), 1.0)};
  auto c = make_file_controller(h, sets);
  ASSERT_TRUE(c);
  AnimationController& ctl = **c;
  EXPECT_EQ(ctl.maxima().outputs, 2u);
  EXPECT_EQ(ctl.maxima().sets, 2u);
  EXPECT_EQ(ctl.maxima().tracks, 2u);
  EXPECT_EQ(ctl.maxima().events, 30u);
  EXPECT_EQ(ctl.output_count(), 2u);
  EXPECT_EQ(ctl.animation_set_count(), 2u);
  EXPECT_EQ(ctl.track_animation_set(0), sets[1]);
  EXPECT_EQ(ctl.track_animation_set(1), nullptr);
  TrackDesc d0, d1;
  ASSERT_EQ(ctl.get_track_desc(0, &d0), D3dxStatus::ok);
  ASSERT_EQ(ctl.get_track_desc(1, &d1), D3dxStatus::ok);
  EXPECT_TRUE(d0.enable);
  EXPECT_FALSE(d1.enable);
  // It animates the hierarchy's own matrices.
  ASSERT_EQ(ctl.advance_time(0.5), D3dxStatus::ok);
  EXPECT_NEAR(h.parent_from_local(h.find("box"))[3][0], 1.0, 1e-12);
}

}  // namespace
}  // namespace xanim::anim
