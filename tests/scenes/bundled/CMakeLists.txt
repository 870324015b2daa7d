# Tests of the bundled scenes (scenes/bundled/<name>/): the generator reproduces the committed
# models, the models load cleanly, every scene's timeline matches expected/<name>.timeline.json
# (regenerate with XANIM_UPDATE_GOLDEN=1), and each scene's README facts hold.
find_package(nlohmann_json REQUIRED)
add_executable(xanim_bundled_scenes_tests
  bundled_scenes_test.cpp
  bundled_json_diff.cpp bundled_json_diff.h
)
target_link_libraries(xanim_bundled_scenes_tests PRIVATE xanim::scene_file xanim::test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main xanim_warnings)
target_compile_definitions(xanim_bundled_scenes_tests PRIVATE
                           XANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           XANIM_MAKE_SCENES="$<TARGET_FILE:xanim_make_scenes>")
add_dependencies(xanim_bundled_scenes_tests xanim_make_scenes)
gtest_discover_tests(xanim_bundled_scenes_tests PROPERTIES LABELS "scenes" DISCOVERY_TIMEOUT 60)
