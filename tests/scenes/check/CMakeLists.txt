# Tests of scenes/check/: JUnit XML (checked with xmllint), the controller-state comparison and
# check.json (its command lines read back by bash).
# The comparison of images is tests/render/image_compare_test.cpp's; the whole check and the
# README's CI recipe are tests/app/cli_test.cpp's (CliCheck).
add_executable(xanim_check_tests check_json_test.cpp junit_test.cpp state_compare_test.cpp)
target_link_libraries(xanim_check_tests PRIVATE xanim::check xanim::scene_file xanim::test_support GTest::gtest_main
                      xanim_warnings)
gtest_discover_tests(xanim_check_tests PROPERTIES LABELS "scenes" DISCOVERY_TIMEOUT 60)

