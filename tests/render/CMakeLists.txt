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
  test_scenes.cpp
  test_scenes.h
  texture_test.cpp
  writer_queue_test.cpp
)
target_link_libraries(xanim_render_tests PRIVATE
  xanim::render xanim::contact_sheet xanim::test_support OpenEXR::OpenEXR PkgConfig::OIIO GTest::gtest GTest::gtest_main xanim_warnings)
gtest_discover_tests(xanim_render_tests
  PROPERTIES LABELS render
  DISCOVERY_TIMEOUT 60)
