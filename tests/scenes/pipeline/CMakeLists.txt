# Tests of scenes/pipeline/: the model -> render conversion and the render job.
find_package(OpenEXR REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
add_executable(xanim_pipeline_tests
  command_job_test.cpp
  job_framing_test.cpp
  job_outputs_test.cpp
  job_overrides_test.cpp
  model_scene_test.cpp
  overlay_layers_test.cpp
  render_job_test.cpp
  scene_render_test.cpp
  pipeline_test_util.h
)
target_link_libraries(xanim_pipeline_tests PRIVATE
  xanim::pipeline xanim::test_support xanim::test_support_exr OpenEXR::OpenEXR PkgConfig::OIIO
  nlohmann_json::nlohmann_json GTest::gtest_main xanim_warnings)
# Outputs are checked with the OIIO tools users run (openimageio-tools).
find_program(XANIM_IINFO iinfo REQUIRED)
find_program(XANIM_OIIOTOOL oiiotool REQUIRED)
target_compile_definitions(xanim_pipeline_tests PRIVATE
  XANIM_IINFO="${XANIM_IINFO}" XANIM_OIIOTOOL="${XANIM_OIIOTOOL}")
gtest_discover_tests(xanim_pipeline_tests PROPERTIES LABELS "scenes;render" DISCOVERY_TIMEOUT 60)

# scenes/pipeline/internal/ is private to scenes/pipeline/: a file outside it that includes
# render_job_parts.h must stop at the header's #error (the test fails if the guard goes).
add_test(NAME PipelineInternalHeaderIsPrivate
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}
          -include scenes/pipeline/internal/render_job_parts.h -x c++ /dev/null)
set_tests_properties(PipelineInternalHeaderIsPrivate PROPERTIES
  PASS_REGULAR_EXPRESSION "headers are private to scenes/pipeline/" LABELS "scenes;render")
