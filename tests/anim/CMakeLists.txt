add_executable(xanim_anim_tests
  animation_set_test.cpp
  controller_test.cpp
  controller_sequencer_test.cpp
  controller_callbacks_test.cpp
  controller_pose_test.cpp
  controller_step_independence_test.cpp
  chapter_examples_test.cpp
  compressed_set_test.cpp
  compression_error_test.cpp
  controller_allocation_test.cpp
  file_controller_test.cpp
  frame_hierarchy_test.cpp
  keyframed_set_test.cpp
  key_reduction_test.cpp
  math_test.cpp
  anim_test_util.h
)
# controller_allocation_test.cpp counts the binary's allocations (tests/support/allocation_count.h).
target_link_libraries(xanim_anim_tests PRIVATE
  xanim_anim xanim::test_allocation_count xanim::test_support GTest::gtest_main xanim_warnings)
gtest_discover_tests(xanim_anim_tests PROPERTIES LABELS "anim" DISCOVERY_TIMEOUT 60)
