# Tests of scenes/playback/: the frame loop, frame ranges and lists, output patterns, overlays,
# motion blur's shutter, the up axis.
add_executable(xanim_playback_tests frame_loop_test.cpp output_pattern_test.cpp overlays_test.cpp
               shutter_test.cpp up_axis_test.cpp)
target_link_libraries(xanim_playback_tests PRIVATE xanim::playback GTest::gtest_main
                      xanim_warnings)
gtest_discover_tests(xanim_playback_tests PROPERTIES LABELS "scenes" DISCOVERY_TIMEOUT 60)
