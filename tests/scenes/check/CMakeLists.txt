# Tests of scenes/check/: JUnit XML (checked with xmllint), the controller-state comparison,
# check.json (its command lines read back by bash) and the check as a whole (check_run, on
# .X models tests/support's xfile_text.h writes).
# The comparison of images is tests/render/image_compare_test.cpp's; the check as a user runs it
# and the README's CI recipe are tests/app/cli_test.cpp's (CliCheck).
add_executable(xanim_check_tests check_json_test.cpp check_run_test.cpp junit_test.cpp
  state_compare_test.cpp)
target_link_libraries(xanim_check_tests PRIVATE xanim::check xanim::scene_file xanim::test_support
                      GTest::gtest_main xanim_warnings)
gtest_discover_tests(xanim_check_tests PROPERTIES LABELS "scenes" DISCOVERY_TIMEOUT 60)

# The HTML report in headless Chromium (Debian's `chromium`, installed by scripts/bootstrap.sh),
# driven by the DevTools client of tests/support (devtools.h): one browser for the suite, so one
# ctest test.
find_package(nlohmann_json 3 REQUIRED)
add_executable(xanim_check_report_tests report_test.cpp)
target_link_libraries(xanim_check_report_tests PRIVATE xanim::check xanim::test_support
                      xanim::test_support_browser nlohmann_json::nlohmann_json GTest::gtest_main
                      Threads::Threads xanim_warnings)
add_test(NAME xanim_check_report_tests COMMAND xanim_check_report_tests)
set_tests_properties(xanim_check_report_tests PROPERTIES LABELS "scenes;browser" TIMEOUT 120)
