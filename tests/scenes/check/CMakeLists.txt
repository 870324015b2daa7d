# Tests of scenes/check/: JUnit XML (checked with xmllint) and the controller-state comparison.
# The comparison of images is tests/render/image_compare_test.cpp's; the whole check, its report
# in headless Chromium and the README's CI recipe are tests/app/cli_test.cpp's (CliCheck).
add_executable(xanim_check_tests junit_test.cpp state_compare_test.cpp)
target_link_libraries(xanim_check_tests PRIVATE xanim::check xanim::test_support GTest::gtest_main
                      xanim_warnings)
gtest_discover_tests(xanim_check_tests PROPERTIES LABELS "scenes" DISCOVERY_TIMEOUT 60)
