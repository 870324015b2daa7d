# Unit tests of the render library: one executable, one file per render/<file>.cpp.
find_package(OpenEXR REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

add_executable(xanim_render_tests
  camera_test.cpp
  framing_test.cpp
  contact_sheet_test.cpp
  image_compare_test.cpp
  device_test.cpp
  exr_check_test.cpp
  image_io_test.cpp
  mesh_test.cpp
  overlay_test.cpp
  renderer_test.cpp
  sampling_test.cpp
  scene_test.cpp
  skinning_test.cpp
  render_test_util.cpp
  render_test_util.h
  texture_test.cpp
  writer_queue_test.cpp
)
# cryptomatte_test.cpp counts the binary's allocations (tests/support/allocation_count.h).
target_link_libraries(xanim_render_tests PRIVATE
  xanim::render xanim::test_support xanim::test_allocation_count OpenEXR::OpenEXR PkgConfig::OIIO
  GTest::gtest GTest::gtest_main xanim_warnings)
gtest_discover_tests(xanim_render_tests
  PROPERTIES LABELS render
  DISCOVERY_TIMEOUT 60)

# tile_loop.cpp's render_tile is compiled three times (x86-64-v4, v3 and the baseline) and the CPU
# picks one at load time, so a host runs only one of them. The renderer's shading, lighting and
# determinism tests run again under QEMU's user-mode emulator with CPUs that lack AVX-512
# (Haswell: the v3 clone, 8-wide packets) and AVX (Nehalem: the baseline clone, single rays).
find_program(XANIM_QEMU_X86_64 qemu-x86_64 REQUIRED)
set(xanim_clone_tests "RendererShading.*:RendererGround.*:RendererLighting.*:RendererAovs.*")
string(APPEND xanim_clone_tests ":RendererMaterials.*:RendererVertexColours.*:RendererRimLight.*")
string(APPEND xanim_clone_tests ":RendererTransparentShadows.*:RendererDeterminism.*")
# Motion blur: the ray-time lanes, camera motion per lane and determinism in each clone.
string(APPEND xanim_clone_tests ":RendererMotionBlur.TranslatingEdge*:RendererMotionBlur.Determ*")
string(APPEND xanim_clone_tests ":RendererMotionBlur.CameraSteps*")
foreach(cpu Haswell Nehalem)
  add_test(NAME RendererClones.${cpu}
    COMMAND ${XANIM_QEMU_X86_64} -cpu ${cpu} $<TARGET_FILE:xanim_render_tests>
            --gtest_filter=${xanim_clone_tests})
  set_tests_properties(RendererClones.${cpu} PROPERTIES LABELS render TIMEOUT 300)
endforeach()

# The preview movies (render/display, frame_rate, gif_encoder, mp4_writer, preview_writer): an
# executable of their own, since xanim::movie needs neither Embree nor OpenImageIO. The tests
# read the files with giflib and with the ffprobe/ffmpeg programs (the ffmpeg package).
find_package(GIF 5 REQUIRED)
add_executable(xanim_movie_tests
  burn_in_test.cpp
  display_test.cpp
  frame_rate_test.cpp
  gif_encoder_test.cpp
  movie_test_util.cpp
  movie_test_util.h
  mp4_writer_test.cpp
  preview_writer_test.cpp
)
target_link_libraries(xanim_movie_tests PRIVATE
  xanim::movie xanim::test_support GIF::GIF GTest::gtest GTest::gtest_main xanim_warnings)
gtest_discover_tests(xanim_movie_tests
  PROPERTIES LABELS render
  DISCOVERY_TIMEOUT 60)

# A measuring tool (not a test): encodes rendered EXRs to a preview GIF and MP4 with timings.
add_executable(xanim_movie_encode movie_encode_tool.cpp)
target_link_libraries(xanim_movie_encode PRIVATE xanim::movie OpenEXR::OpenEXR xanim_warnings)

# Cryptomatte: checks its EXRs with the OIIO tools users run (openimageio-tools) and parses the
# manifest with nlohmann (an independent JSON reader).
find_package(nlohmann_json 3 REQUIRED)
find_program(XANIM_IINFO iinfo REQUIRED)
find_program(XANIM_OIIOTOOL oiiotool REQUIRED)
target_sources(xanim_render_tests PRIVATE cryptomatte_test.cpp)
target_link_libraries(xanim_render_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(xanim_render_tests PRIVATE
  XANIM_IINFO="${XANIM_IINFO}" XANIM_OIIOTOOL="${XANIM_OIIOTOOL}")

# render/internal/ is private to render/: a file outside it that includes any of its headers must
# stop at that header's own #error (a test per header, found by glob, fails if its guard goes, even
# when a header it includes still has one).
file(GLOB xanim_render_internal_headers CONFIGURE_DEPENDS
     "${PROJECT_SOURCE_DIR}/render/internal/*.h")
foreach(header ${xanim_render_internal_headers})
  get_filename_component(name ${header} NAME_WE)
  add_test(NAME RenderInternalHeaderIsPrivate.${name}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -Wfatal-errors -I${PROJECT_SOURCE_DIR}
            -include render/internal/${name}.h -x c++ /dev/null)
  set_tests_properties(RenderInternalHeaderIsPrivate.${name} PROPERTIES
    PASS_REGULAR_EXPRESSION "${name}\\.h:[0-9]+:[0-9]+: error: #error .*headers are private to render/"
    LABELS render)
endforeach()
