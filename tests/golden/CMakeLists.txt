# Golden-image tests of the bundled scenes and the contact-sheet tool (tests/golden/README.md).
# Needs the render pipeline.
if(TARGET xanim_pipeline)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

  # One executable and one ctest test for all cases: the report lists every case of a run, and
  # each case still renders in a child process of its own (CRASH is reported per case).
  add_executable(xanim_golden_tests
    golden_test.cpp
    golden_cases.cpp golden_cases.h
    golden_image.cpp golden_image.h
  )
  target_link_libraries(xanim_golden_tests PRIVATE xanim::pipeline xanim::check xanim::test_support PkgConfig::OIIO GTest::gtest
                        xanim_warnings)
  target_compile_definitions(xanim_golden_tests PRIVATE XANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME golden COMMAND xanim_golden_tests)
  set_tests_properties(golden PROPERTIES LABELS "golden" TIMEOUT 300)

  # docs/spaceport-contact-sheet.png:
  #   xanim_make_contact_sheet scenes/bundled/spaceport/scene.json docs/spaceport-contact-sheet.png
  add_executable(xanim_make_contact_sheet tools/make_contact_sheet.cpp)
  target_link_libraries(xanim_make_contact_sheet PRIVATE xanim::pipeline xanim_warnings)
endif()
