# Tests of scenes/page/: the page writer (its inputs, files and data), and the page itself in
# headless Chromium (Debian's `chromium`, installed by scripts/bootstrap.sh) for the bundled
# sequencer and callbacks scenes, whose frames the browser test renders (160x90, 1 spp).
find_package(nlohmann_json REQUIRED)
add_executable(xanim_page_tests page_writer_test.cpp)
target_link_libraries(xanim_page_tests PRIVATE xanim::page xanim::test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main xanim_warnings)
target_compile_definitions(xanim_page_tests PRIVATE XANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(xanim_page_tests PROPERTIES LABELS "scenes;page" DISCOVERY_TIMEOUT 60)

if(TARGET xanim_pipeline)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
  add_executable(xanim_page_browser_tests
    page_browser_test.cpp
    static_server.cpp static_server.h
  )
  target_link_libraries(xanim_page_browser_tests PRIVATE xanim::page xanim::pipeline
                        xanim::test_support xanim::test_support_browser xanim::test_support_xfile
                        PkgConfig::OIIO nlohmann_json::nlohmann_json GTest::gtest_main
                        Threads::Threads xanim_warnings)
  target_compile_definitions(xanim_page_browser_tests PRIVATE
                             XANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # One browser for the whole suite (started once in SetUpTestSuite): run the suite as one
  # test rather than one Chromium per discovered test.
  add_test(NAME xanim_page_browser_tests COMMAND xanim_page_browser_tests)
  set_tests_properties(xanim_page_browser_tests PROPERTIES LABELS "scenes;page;browser"
                       TIMEOUT 300)
endif()

# The range editor (issue 27) end to end: the xanim binary writes the page, Chromium drives it,
# the binary runs the command it shows, Assimp reads the result (one browser, one ctest test).
find_package(assimp CONFIG QUIET)
if(TARGET xanim_pipeline AND TARGET xanim AND TARGET assimp::assimp)
  add_executable(xanim_split_browser_tests split_editor_browser_test.cpp)
  target_link_libraries(xanim_split_browser_tests PRIVATE xanim::test_support
                        xanim::test_support_browser xanim::test_support_xfile assimp::assimp
                        PkgConfig::OIIO nlohmann_json::nlohmann_json GTest::gtest_main
                        Threads::Threads xanim_warnings)
  target_compile_definitions(xanim_split_browser_tests PRIVATE
                             XANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             XANIM_BINARY="$<TARGET_FILE:xanim>")
  add_dependencies(xanim_split_browser_tests xanim)
  add_test(NAME xanim_split_browser_tests COMMAND xanim_split_browser_tests)
  set_tests_properties(xanim_split_browser_tests PROPERTIES LABELS "scenes;page;browser"
                       TIMEOUT 120)
endif()
