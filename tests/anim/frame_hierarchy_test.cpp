// SPDX-License-Identifier: MIT
#include "anim/frame_hierarchy.h"

#include "anim/controller.h"
#include "anim/keyframed_set.h"
#include "tests/anim/anim_test_util.h"

#include <gtest/gtest.h>

#include <limits>
#include <span>
#include <vector>

namespace xanim::anim {
namespace {

using testing::fails_with_invalid_call;
using testing::mat_near;

Mat4 translation(double x, double y, double z) {
  Srt s;
  s.translation = Vec3(x, y, z);
  return matrix_from_srt(s);
}

TEST(FrameHierarchyBuild, RejectsNonFiniteMatrices) {
  FrameHierarchyBuilder b;
  Mat4 bad(1.0);
  bad[1][2] = std::numeric_limits<double>::quiet_NaN();
  b.add_frame(kNoFrame, "root", bad);
  EXPECT_TRUE(fails_with_invalid_call(b.build()));
}

TEST(FrameHierarchyBuild, EmptyBuilderGivesEmptyHierarchy) {
  auto h = FrameHierarchyBuilder().build();
  ASSERT_TRUE(h);
  EXPECT_TRUE(h->empty());
  EXPECT_EQ(h->named_count(), 0u);
  EXPECT_EQ(h->find("x"), kNoFrame);
}

//  Insertion order:          Stored order (parents first, depth-first, siblings in order):
//    0 root                    0 root
//    1  ├ a                    1  ├ a
//    2  ├ b                    2  │  └ a1
//    3  │  └ b1                3  ├ b
//    4  └ a1 (child of a)      4  │  └ b1
//    5 root2 (second root)     5 root2
TEST(FrameHierarchyBuild, StoresParentsFirstInSiblingOrder) {
  FrameHierarchyBuilder b;
  const std::size_t root = b.add_frame(kNoFrame, "root", Mat4(1.0));
  const std::size_t a = b.add_frame(root, "a", Mat4(1.0));
  const std::size_t bb = b.add_frame(root, "b", Mat4(1.0));
  b.add_frame(bb, "b1", Mat4(1.0));
  b.add_frame(a, "a1", Mat4(1.0));
  b.add_frame(kNoFrame, "root2", Mat4(1.0));
  b.attach_mesh(a, 7);
  std::vector<std::size_t> map;
  auto h = b.build(&map);
  ASSERT_TRUE(h);
  const char* expect[] = {"root", "a", "a1", "b", "b1", "root2"};
  ASSERT_EQ(h->size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(h->name(i), expect[i]);
    if (h->parent(i) != kNoFrame) {
      EXPECT_LT(h->parent(i), i);
    }
  }
  EXPECT_EQ(map[4], 2u);  // a1
  EXPECT_EQ(h->first_child(0), 1u);
  EXPECT_EQ(h->next_sibling(1), 3u);
  EXPECT_EQ(h->next_sibling(3), kNoFrame);
  EXPECT_EQ(h->next_sibling(0), 5u);  // roots are siblings
  ASSERT_EQ(h->roots().size(), 2u);
  EXPECT_EQ(h->meshes(1).size(), 1u);
  EXPECT_EQ(h->meshes(1)[0], 7u);
  EXPECT_EQ(h->find("b1"), 4u);
}

TEST(FrameHierarchyNames, CountsNamedAndFindsTheFirst) {
  FrameHierarchyBuilder b;
  const std::size_t root = b.add_frame(kNoFrame, "", Mat4(1.0));
  b.add_frame(root, "dup", translation(1, 0, 0));
  b.add_frame(root, "dup", translation(2, 0, 0));
  b.add_frame(root, "x", Mat4(1.0));
  auto h = b.build();
  ASSERT_TRUE(h);
  EXPECT_EQ(h->named_count(), 3u);  // D3DXFrameNumNamedMatrices counts duplicates
  EXPECT_EQ(h->find(""), kNoFrame);
  EXPECT_EQ(h->find("dup"), 1u);
}

TEST(FrameHierarchyWorldPass, ComposesParentsFirst) {
  FrameHierarchyBuilder b;
  const std::size_t root = b.add_frame(kNoFrame, "root", translation(1, 0, 0));
  const std::size_t child = b.add_frame(root, "child", translation(0, 2, 0));
  b.add_frame(child, "grandchild", translation(0, 0, 3));
  auto h = b.build();
  ASSERT_TRUE(h);
  std::vector<Mat4> world(2);
  EXPECT_TRUE(fails_with_invalid_call(h->compute_world_from_local(world)));  // too small
  world.assign(4, Mat4(5.0));
  ASSERT_TRUE(h->compute_world_from_local(world, translation(10, 0, 0)));
  EXPECT_TRUE(mat_near(world[2], translation(11, 2, 3), 1e-15));
  EXPECT_EQ(world[3], Mat4(5.0));  // extra entries untouched
}

TEST(FrameHierarchyWorldPass, OverAPoseOfTheCallersComposesParentsFirst) {
  FrameHierarchyBuilder b;
  const std::size_t root = b.add_frame(kNoFrame, "root", translation(1, 0, 0));
  b.add_frame(root, "child", translation(0, 2, 0));
  auto h = b.build();
  ASSERT_TRUE(h);
  const std::vector<Mat4> pose = {translation(0, 0, 4), translation(0, 5, 0)};
  std::vector<Mat4> world(1);
  EXPECT_TRUE(fails_with_invalid_call(h->compute_world_from_local(pose, world)));  // out short
  world.resize(2);
  EXPECT_TRUE(fails_with_invalid_call(
      h->compute_world_from_local(std::span<const Mat4>(pose.data(), 1), world)));  // in short
  ASSERT_TRUE(h->compute_world_from_local(pose, world, translation(10, 0, 0)));
  EXPECT_TRUE(mat_near(world[1], translation(10, 5, 4), 1e-15));
  EXPECT_EQ(h->parent_from_local(1), translation(0, 2, 0));  // the hierarchy's own: unused
}

// A pose kept apart from the hierarchy: a controller whose targets are cleared fills it by
// output name, the hierarchy's matrices stay as they are, and a frame no track drives keeps its
// matrix (SEMANTICS 3.4).
//   root (output, undriven) ── arm (output, driven: x 0 → 10 over 10 s) ── "" (no output)
TEST(FrameHierarchyFramePose, FillsTheFramesOfTheOutputsWithoutTouchingTheHierarchy) {
  FrameHierarchyBuilder b;
  const std::size_t root = b.add_frame(kNoFrame, "root", translation(1, 0, 0));
  const std::size_t arm = b.add_frame(root, "arm", translation(0, 2, 0));
  b.add_frame(arm, "", translation(0, 0, 3));
  auto h = b.build();
  ASSERT_TRUE(h);
  auto c = AnimationController::create({h->named_count(), 1, 1, 1});
  ASSERT_TRUE(c);
  AnimationController& controller = **c;
  ASSERT_TRUE(h->register_named_outputs(controller));
  auto set = KeyframedAnimationSet::create("move", 1.0, Playback::loop, 1);
  ASSERT_TRUE(set);
  const VectorKey keys[2] = {{0.0, Vec3(0.0)}, {10.0, Vec3(10, 0, 0)}};
  ASSERT_EQ((*set)->register_animation_srt_keys("arm", {}, {}, keys), D3dxStatus::ok);
  ASSERT_EQ(controller.register_animation_set(*set), D3dxStatus::ok);
  ASSERT_EQ(controller.set_track_animation_set(0, *set), D3dxStatus::ok);
  ASSERT_EQ(controller.set_track_enable(0, true), D3dxStatus::ok);
  controller.clear_output_targets();

  FramePose pose(*h, controller);
  ASSERT_EQ(pose.parent_from_local().size(), 3u);
  ASSERT_EQ(controller.advance_time(4.0), D3dxStatus::ok);
  ASSERT_TRUE(pose.update(controller));
  EXPECT_EQ(pose.parent_from_local()[0], translation(1, 0, 0));  // undriven: its own matrix
  EXPECT_TRUE(mat_near(pose.parent_from_local()[1], translation(4, 0, 0), 1e-12));
  EXPECT_EQ(pose.parent_from_local()[2], translation(0, 0, 3));  // no output
  EXPECT_EQ(h->parent_from_local(1), translation(0, 2, 0));      // the hierarchy is untouched
  std::vector<Mat4> world(3);
  ASSERT_TRUE(h->compute_world_from_local(pose.parent_from_local(), world));
  EXPECT_TRUE(mat_near(world[2], translation(5, 0, 3), 1e-12));

  // The pose was made for two outputs: a controller with another count is refused.
  auto other = AnimationController::create({1, 1, 1, 1});
  ASSERT_TRUE(other);
  EXPECT_TRUE(fails_with_invalid_call(pose.update(**other)));
}

TEST(FrameHierarchyRegisterNamedOutputs, RegistersEveryNamedFrameOnce) {
  FrameHierarchyBuilder b;
  const std::size_t root = b.add_frame(kNoFrame, "root", Mat4(1.0));
  b.add_frame(root, "", Mat4(1.0));
  b.add_frame(root, "arm", Mat4(1.0));
  b.add_frame(root, "arm", Mat4(1.0));
  auto h = b.build();
  ASSERT_TRUE(h);
  auto c = AnimationController::create({h->named_count(), 1, 1, 1});
  ASSERT_TRUE(c);
  std::size_t skipped = 0;
  ASSERT_TRUE(h->register_named_outputs(**c, &skipped));
  EXPECT_EQ(skipped, 1u);
  EXPECT_EQ((*c)->output_count(), 2u);
  EXPECT_EQ((*c)->output_name(0), "root");
  EXPECT_EQ((*c)->output_name(1), "arm");
}

TEST(FrameHierarchyRegisterNamedOutputs, FailsWhenTheControllerIsFull) {
  FrameHierarchyBuilder b;
  const std::size_t root = b.add_frame(kNoFrame, "root", Mat4(1.0));
  b.add_frame(root, "a", Mat4(1.0));
  auto h = b.build();
  ASSERT_TRUE(h);
  auto c = AnimationController::create({1, 1, 1, 1});
  ASSERT_TRUE(c);
  EXPECT_TRUE(fails_with_invalid_call(h->register_named_outputs(**c)));
  EXPECT_EQ((*c)->output_count(), 1u);
}

}  // namespace
}  // namespace xanim::anim
