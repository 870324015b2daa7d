# Helpers shared by the test suites, so that no suite carries its own copy (a folder's own helpers
# are tests/<folder>/<binary>_test_util.{h,cpp}, after the test binary they serve). Split by what
# each piece needs, so that an anim-only test binary (the ASan build has no render/) never links
# more than it uses:
#   xanim::test_support          std, GoogleTest, glm: temporary folders and whole files
#                                (files.h), the shared .X corpus (corpus.h), the bundled sequencer
#                                scene computed by hand (sequencer_scene.h), programs run as a
#                                user runs them (cli_run.h), .X files written as text from a small
#                                description (xfile_text.h), the UV sphere (uv_sphere.h,
#                                header-only: the benchmarks include it too)
#   xanim::test_allocation_count the binary's allocations counted (allocation_count.h); it
#                                replaces the binary's operator new, so a binary opts in
#   xanim::test_support_xfile    + zlib: binary .X tokens and MSZIP compression (xfile_bytes.h),
#                                for the .X tests and the fuzzer's seed writer
#   xanim::test_support_exr      + OpenEXR: EXRs read back (exr_image.h)
#   xanim::test_support_browser  + nlohmann-json: headless Chromium over the DevTools protocol
#                                (devtools.h), for the behaviour page's and the check report's tests
# Headers are included as "tests/support/<name>.h".
add_library(xanim_test_support STATIC
  cli_run.cpp cli_run.h
  corpus.cpp corpus.h
  files.cpp files.h
  sequencer_scene.cpp sequencer_scene.h
  random_clip.h
  uv_sphere.h
  xfile_text.cpp xfile_text.h
)
add_library(xanim::test_support ALIAS xanim_test_support)
target_include_directories(xanim_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xanim_test_support PUBLIC GTest::gtest glm::glm PRIVATE xanim_warnings)
target_compile_features(xanim_test_support PUBLIC cxx_std_20)

# The third-party corpus lives beside the repository (never copied into it); the one place that
# names it for the tests. Whether it is there is decided here, at configure time, and compiled
# in: without it its tests skip with a message; with it they must find every file they need
# (corpus.h), and TestCorpus.FoundWhereConfigured fails when the folder found here has gone, or
# has appeared since (configure again: the tests were built to skip).
cmake_path(SET xanim_test_corpus_dir NORMALIZE "${PROJECT_SOURCE_DIR}/../shared/xfiles")
if(IS_DIRECTORY "${xanim_test_corpus_dir}")
  set(xanim_test_corpus_found 1)
  message(STATUS "xanim: the shared .X corpus is at ${xanim_test_corpus_dir}: its tests run")
else()
  set(xanim_test_corpus_found 0)
  message(STATUS "xanim: no shared .X corpus at ${xanim_test_corpus_dir}: its tests will skip")
endif()
target_compile_definitions(xanim_test_support PRIVATE
  XANIM_TEST_CORPUS_DIR="${xanim_test_corpus_dir}"
  XANIM_TEST_CORPUS_FOUND=${xanim_test_corpus_found})
add_test(NAME TestCorpus.FoundWhereConfigured
  COMMAND ${CMAKE_COMMAND} -DCORPUS_DIR=${xanim_test_corpus_dir}
          -DCORPUS_FOUND=${xanim_test_corpus_found} -P ${CMAKE_CURRENT_SOURCE_DIR}/corpus_check.cmake)
set_tests_properties(TestCorpus.FoundWhereConfigured PROPERTIES LABELS "support")

add_library(xanim_test_allocation_count OBJECT allocation_count.cpp allocation_count.h)
add_library(xanim::test_allocation_count ALIAS xanim_test_allocation_count)
target_include_directories(xanim_test_allocation_count PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xanim_test_allocation_count PRIVATE xanim_warnings)
target_compile_features(xanim_test_allocation_count PUBLIC cxx_std_20)

if(XANIM_BUILD_XFILE)
  find_package(ZLIB REQUIRED)
  add_library(xanim_test_support_xfile STATIC xfile_bytes.cpp xfile_bytes.h)
  add_library(xanim::test_support_xfile ALIAS xanim_test_support_xfile)
  target_include_directories(xanim_test_support_xfile PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(xanim_test_support_xfile PRIVATE ZLIB::ZLIB xanim_warnings)
  target_compile_features(xanim_test_support_xfile PUBLIC cxx_std_20)

  # The suites that use these (pipeline, CLI, page, check) exist only with the .X loader.
  find_package(OpenEXR REQUIRED)
  add_library(xanim_test_support_exr STATIC exr_image.cpp exr_image.h)
  add_library(xanim::test_support_exr ALIAS xanim_test_support_exr)
  target_link_libraries(xanim_test_support_exr
    PUBLIC xanim::test_support PRIVATE OpenEXR::OpenEXR xanim_warnings)

  find_package(nlohmann_json 3 REQUIRED)
  add_library(xanim_test_support_browser STATIC devtools.cpp devtools.h)
  add_library(xanim::test_support_browser ALIAS xanim_test_support_browser)
  target_include_directories(xanim_test_support_browser PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(xanim_test_support_browser
    PUBLIC xanim::base nlohmann_json::nlohmann_json PRIVATE Threads::Threads xanim_warnings)
  target_compile_features(xanim_test_support_browser PUBLIC cxx_std_20)
endif()
