# Unit tests of the render library: one executable, one file per render/<file>.cpp.
find_package(OpenEXR REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

add_executable(xanim_render_tests
  camera_test.cpp
  contact_sheet_test.cpp
  device_test.cpp
  image_io_test.cpp
  mesh_test.cpp
  renderer_test.cpp
  sampling_test.cpp
  scene_test.cpp
  status_test.cpp
  test_scenes.cpp
  test_scenes.h
  texture_test.cpp
  writer_queue_test.cpp
)
target_link_libraries(xanim_render_tests PRIVATE
  xanim::render xanim::contact_sheet OpenEXR::OpenEXR PkgConfig::OIIO GTest::gtest GTest::gtest_main xanim_warnings)
gtest_discover_tests(xanim_render_tests
  PROPERTIES LABELS render
  DISCOVERY_TIMEOUT 60)

# Cryptomatte: checks its EXRs with the OIIO tools users run (openimageio-tools) and parses the
# manifest with nlohmann (an independent JSON reader).
find_package(nlohmann_json 3 REQUIRED)
find_program(XANIM_IINFO iinfo REQUIRED)
find_program(XANIM_OIIOTOOL oiiotool REQUIRED)
target_sources(xanim_render_tests PRIVATE cryptomatte_test.cpp)
target_link_libraries(xanim_render_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(xanim_render_tests PRIVATE
  XANIM_IINFO="${XANIM_IINFO}" XANIM_OIIOTOOL="${XANIM_OIIOTOOL}")
