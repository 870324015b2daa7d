# Tests of scenes/file/: the JSON reader, scene files, scene setup, timelines.
find_package(nlohmann_json REQUIRED)
add_executable(xanim_scene_file_tests
  json_test.cpp
  scene_file_test.cpp
  scene_setup_test.cpp
  scene_file_test_util.h
  timeline_test.cpp
)
target_link_libraries(xanim_scene_file_tests PRIVATE xanim::scene_file xanim::test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main xanim_warnings)
gtest_discover_tests(xanim_scene_file_tests PROPERTIES LABELS "scenes" DISCOVERY_TIMEOUT 60)
