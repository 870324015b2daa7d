# Tests of the scenes layer; each work stream lists its own sources in its own .cmake file.
add_executable(xanim_scenes_tests frame_loop_test.cpp)
target_link_libraries(xanim_scenes_tests PRIVATE xanim_scenes GTest::gtest_main xanim_warnings)
gtest_discover_tests(xanim_scenes_tests PROPERTIES LABELS "scenes" DISCOVERY_TIMEOUT 60)

foreach(part scene_file render_pipeline bundled)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
  endif()
endforeach()
