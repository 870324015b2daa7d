# The CLI's one error report (app/error_report.h), as a unit: it needs only base/.
add_executable(xanim_app_tests error_report_test.cpp ${PROJECT_SOURCE_DIR}/app/error_report.cpp)
target_link_libraries(xanim_app_tests PRIVATE xanim::base GTest::gtest_main xanim_warnings)
gtest_discover_tests(xanim_app_tests PROPERTIES LABELS "app" DISCOVERY_TIMEOUT 60)

# Tests of the `xanim` binary itself (exit codes, messages, files), run as a subprocess.
if(TARGET xanim AND TARGET xanim_xfile)
  find_package(OpenEXR REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(xanim_cli_tests
    cli_test.cpp
    compress_command_test.cpp
    readme_help_test.cpp
    render_command_test.cpp
    cli_test_util.h
  )
  target_link_libraries(xanim_cli_tests PRIVATE
    xanim::test_support xanim::test_support_exr OpenEXR::OpenEXR nlohmann_json::nlohmann_json
    glm::glm GTest::gtest_main xanim_warnings)
  target_compile_definitions(xanim_cli_tests PRIVATE
    XANIM_BINARY="$<TARGET_FILE:xanim>" XANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    XANIM_HAVE_RENDER=$<BOOL:$<TARGET_EXISTS:xanim_pipeline>>)
  add_dependencies(xanim_cli_tests xanim)
  gtest_discover_tests(xanim_cli_tests PROPERTIES LABELS "app" DISCOVERY_TIMEOUT 60)
endif()

# `xanim gallery` end to end (a folder of corpus files and bad files, ffprobe, headless
# Chromium): one ctest test for the suite, which renders its gallery once in SetUpTestSuite.
if(TARGET xanim AND TARGET xanim_gallery)
  add_executable(xanim_gallery_cli_tests gallery_command_test.cpp)
  target_link_libraries(xanim_gallery_cli_tests PRIVATE
    xanim::test_support xanim::test_support_browser nlohmann_json::nlohmann_json
    GTest::gtest_main xanim_warnings)
  target_compile_definitions(xanim_gallery_cli_tests PRIVATE XANIM_BINARY="$<TARGET_FILE:xanim>")
  add_dependencies(xanim_gallery_cli_tests xanim)
  add_test(NAME xanim_gallery_cli_tests COMMAND xanim_gallery_cli_tests)
  set_tests_properties(xanim_gallery_cli_tests PROPERTIES LABELS "app;browser" TIMEOUT 300)
endif()
