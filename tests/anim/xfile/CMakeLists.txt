add_executable(xanim_xfile_tests
  test_util.h
  source_test.cpp
  tokenizer_test.cpp
  tokenizer_scan_test.cpp
  parser_test.cpp
  loader_test.cpp
  loader_corpus_test.cpp
  writer_test.cpp
  info_test.cpp
  split_test.cpp
  animation_files_test.cpp
  file_checks_test.cpp
  compress_corpus_test.cpp
)
# The shared corpus (tests skip without it), temp folders and .X encoders: tests/support.
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(xanim_xfile_tests PRIVATE xanim_xfile xanim::test_support
                      xanim::test_support_xfile nlohmann_json::nlohmann_json GTest::gtest_main
                      xanim_warnings)
target_compile_definitions(xanim_xfile_tests PRIVATE
  XANIM_XFILE_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  XANIM_XFILE_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  XANIM_BUNDLED_DIR="${PROJECT_SOURCE_DIR}/scenes/bundled")
gtest_discover_tests(xanim_xfile_tests PROPERTIES LABELS "anim" DISCOVERY_TIMEOUT 60)

# Assimp reads every .X file we write (assimp_readback_test.cpp): linked into this test only.
# Without Debian's libassimp-dev the test is reported as skipped, never dropped.
find_package(assimp CONFIG QUIET)
if(TARGET assimp::assimp)
  add_executable(xanim_xfile_assimp_tests assimp_readback_test.cpp test_util.h)
  target_link_libraries(xanim_xfile_assimp_tests PRIVATE xanim_xfile assimp::assimp
                        xanim::test_support xanim::test_support_xfile GTest::gtest_main
                        xanim_warnings)
  target_compile_definitions(xanim_xfile_assimp_tests PRIVATE
    XANIM_XFILE_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
    XANIM_BUNDLED_DIR="${PROJECT_SOURCE_DIR}/scenes/bundled")
  # Under LeakSanitizer: a leak inside libassimp itself is suppressed (assimp.lsan.supp says which).
  # DISCOVERY_TIMEOUT goes first: after it, words are no longer read as PROPERTIES, so an
  # ENVIRONMENT written after it was dropped without a word and the suppression never applied.
  gtest_discover_tests(xanim_xfile_assimp_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "anim"
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/assimp.lsan.supp")
else()
  message(WARNING "xanim: Assimp not found (libassimp-dev): the Assimp read-back test is SKIPPED")
  add_test(NAME xfile_assimp_readback
           COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: Assimp not found (install libassimp-dev)")
  set_tests_properties(xfile_assimp_readback PROPERTIES LABELS "anim"
                       SKIP_REGULAR_EXPRESSION "SKIPPED:")
endif()
