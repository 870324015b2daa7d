# Tests of scenes/gallery/: finding the files, the entries and their JSON, the index page's
# markup, one file's work against a fake `xanim` (a bash script: timeouts, crashes, failures,
# the sets chosen, what a rerun reuses). The real program is tested end to end by
# tests/app/gallery_command_test.cpp.
find_package(nlohmann_json REQUIRED)
add_executable(xanim_gallery_tests
  file_work_test.cpp
  gallery_compare_test.cpp
  gallery_files_test.cpp
  index_page_test.cpp
)
target_link_libraries(xanim_gallery_tests PRIVATE
  xanim::gallery xanim::test_support nlohmann_json::nlohmann_json GTest::gtest_main
  xanim_warnings)
gtest_discover_tests(xanim_gallery_tests PROPERTIES LABELS "gallery" DISCOVERY_TIMEOUT 60)
