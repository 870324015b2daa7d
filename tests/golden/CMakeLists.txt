# Golden-image tests of the bundled scenes, the contact sheet's tests and the contact-sheet tool
# (tests/golden/README.md). Needs the scene render job.
if(TARGET xanim_scene_render)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

  # One executable and one ctest test for all cases: the report lists every case of a run, and
  # each case still renders in a child process of its own (CRASH is reported per case).
  add_executable(xanim_golden_tests
    golden_test.cpp
    golden_cases.cpp golden_cases.h
    golden_image.cpp golden_image.h
    golden_report.cpp golden_report.h
  )
  target_link_libraries(xanim_golden_tests PRIVATE xanim_scene_render PkgConfig::OIIO GTest::gtest
                        xanim_warnings)
  target_compile_definitions(xanim_golden_tests PRIVATE XANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME golden COMMAND xanim_golden_tests)
  set_tests_properties(golden PROPERTIES LABELS "golden" TIMEOUT 300)

  # The contact sheet library is defined by scenes/contact_sheet.cmake; until
  # scenes/CMakeLists.txt includes it, it is included from here.
  if(NOT TARGET xanim_contact_sheet AND EXISTS ${PROJECT_SOURCE_DIR}/scenes/contact_sheet.cmake)
    include(${PROJECT_SOURCE_DIR}/scenes/contact_sheet.cmake)
  endif()
  if(TARGET xanim_contact_sheet)
    add_executable(xanim_contact_sheet_tests contact_sheet_test.cpp)
    target_link_libraries(xanim_contact_sheet_tests PRIVATE xanim_contact_sheet PkgConfig::OIIO
                          GTest::gtest_main xanim_warnings)
    gtest_discover_tests(xanim_contact_sheet_tests PROPERTIES LABELS "golden" DISCOVERY_TIMEOUT 60)

    # docs/spaceport-contact-sheet.png:
    #   xanim_make_contact_sheet scenes/spaceport/scene.json docs/spaceport-contact-sheet.png
    add_executable(xanim_make_contact_sheet tools/make_contact_sheet.cpp)
    target_link_libraries(xanim_make_contact_sheet PRIVATE xanim_contact_sheet xanim_scene_render
                          xanim_warnings)
  endif()
endif()
