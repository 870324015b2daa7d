// SPDX-License-Identifier: MIT
// "No allocation inside AdvanceTime (nor pose_outputs) once the controller is set up": every
// allocation of this test binary is counted (tests/support/allocation_count.h, in the
// AddressSanitizer build too), and a busy advance (ramps, jumps, enables, callbacks, two tracks
// blending, several loops per step) must not move the count.
#include "anim/controller.h"

#include "tests/anim/anim_test_util.h"
#include "tests/support/allocation_count.h"

#include <gtest/gtest.h>

#include <span>
#include <vector>

namespace xanim::anim {
namespace {

using test_support::allocations;
using testing::Rig;
using testing::translation_set;

// Counts callbacks without allocating.
struct Counter final : CallbackHandler {
  long count = 0;
  void handle_callback(const CallbackEvent&) override { ++count; }
};

int cue_a = 1, cue_b = 2;

// The count the test below relies on moves: an allocation the optimiser cannot drop (the
// pointer escapes into a volatile) is counted once.
std::vector<int>* volatile g_escaped = nullptr;
TEST(AllocationCount, CountsEachAllocation) {
  const long before = allocations();
  auto* v = new std::vector<int>();
  g_escaped = v;
  EXPECT_EQ(allocations(), before + 1);
  delete g_escaped;
}

TEST(ControllerAllocation, DoesNotAllocateOnceSetUp) {
  Rig rig({4, 4, 3, 32});
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 2.0, Playback::loop,
                              {{0.5, &cue_a}, {1.5, &cue_b}}));
  rig.play(1,
           translation_set("B", "box", Vec3(0.0), Vec3(-10, 0, 0), 3.0, Playback::pingpong,
                           {{1.0, &cue_a}}),
           0.5, Priority::high);
  for (int i = 0; i < 8; ++i) {
    ASSERT_NE(rig->key_track_speed(0, i % 2 ? -1.0 : 2.0, 1.0 + i, 0.5, Transition::linear),
              kNullEvent);
    ASSERT_NE(rig->key_track_weight(1, 0.25 * (i % 4), 1.25 + i, 0.5, Transition::ease_in_ease_out),
              kNullEvent);
    ASSERT_NE(rig->key_track_position(0, 0.75 * i, 1.5 + i), kNullEvent);
    ASSERT_NE(rig->key_priority_blend(0.125 * i, 1.75 + i, 0.25, Transition::linear), kNullEvent);
  }
  Counter counter;
  Srt pose[1];
  Mat4 matrices[1];
  ASSERT_EQ(rig->advance_time(0.0, &counter), D3dxStatus::ok);  // first advance: bindings resolved
  const long before = allocations();
  for (int i = 0; i < 200; ++i) {
    ASSERT_EQ(rig->advance_time(i % 10 == 0 ? 3.7 : 0.05, &counter), D3dxStatus::ok);
    // Posing into caller-owned storage works in the controller's scratch too.
    ASSERT_EQ(rig->pose_outputs(std::span<Srt>(pose)), D3dxStatus::ok);
    ASSERT_EQ(rig->pose_outputs(std::span<Mat4>(matrices)), D3dxStatus::ok);
    if (i == 100) {
      ASSERT_EQ(rig->reset_time(), D3dxStatus::ok);
    }
  }
  EXPECT_EQ(allocations() - before, 0);
  EXPECT_GT(counter.count, 50);  // the advances did real work
}

// A clone brought back to its original's state once per frame, then played ahead through a
// few shutter steps (scenes/playback/shutter.h), allocates nothing either.
TEST(ControllerAllocation, CopyStateDoesNotAllocate) {
  Rig rig({4, 4, 3, 32});
  rig.play(0, translation_set("A", "box", Vec3(0.0), Vec3(10, 0, 0), 2.0, Playback::loop,
                              {{0.5, &cue_a}}));
  for (int i = 0; i < 8; ++i) {
    ASSERT_NE(rig->key_track_weight(0, 0.25 * (i % 4), 1.25 + i, 0.5, Transition::linear),
              kNullEvent);
  }
  auto made = rig->clone(rig->maxima());
  ASSERT_TRUE(made);
  AnimationController& clone = **made;
  clone.clear_output_targets();
  Srt pose[1];
  ASSERT_EQ(rig->advance_time(0.0), D3dxStatus::ok);
  ASSERT_EQ(clone.advance_time(0.0), D3dxStatus::ok);
  const long before = allocations();
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(rig->advance_time(1.0 / 30.0), D3dxStatus::ok);
    ASSERT_EQ(clone.copy_state_from(*rig), D3dxStatus::ok);
    for (int step = 0; step < 3; ++step) {
      ASSERT_EQ(clone.advance_time(1.0 / 180.0), D3dxStatus::ok);
      ASSERT_EQ(clone.pose_outputs(std::span<Srt>(pose)), D3dxStatus::ok);
    }
  }
  EXPECT_EQ(allocations() - before, 0);
}

}  // namespace
}  // namespace xanim::anim
