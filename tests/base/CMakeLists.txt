# Unit tests of the vocabulary (base/expected.h, base/json_text.h, base/markup_text.h,
# base/number_text.h, base/text_location.h, base/version.h).
add_executable(xanim_base_tests expected_test.cpp json_text_test.cpp markup_text_test.cpp
                                number_text_test.cpp text_location_test.cpp version_test.cpp)
target_compile_definitions(xanim_base_tests PRIVATE XANIM_TEST_PROJECT_VERSION="${PROJECT_VERSION}"
                                                   XANIM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(xanim_base_tests PRIVATE xanim::base GTest::gtest_main xanim_warnings)
gtest_discover_tests(xanim_base_tests PROPERTIES LABELS "base" DISCOVERY_TIMEOUT 60)
