# Tests of scenes/pipeline/: the model -> render conversion and the render job.
find_package(OpenEXR REQUIRED)
add_executable(xanim_pipeline_tests
  job_overrides_test.cpp
  model_scene_test.cpp
  render_job_test.cpp
  pipeline_test_util.cpp pipeline_test_util.h
)
target_link_libraries(xanim_pipeline_tests PRIVATE
  xanim::pipeline xanim::test_support OpenEXR::OpenEXR GTest::gtest_main xanim_warnings)
gtest_discover_tests(xanim_pipeline_tests PROPERTIES LABELS "scenes;render" DISCOVERY_TIMEOUT 60)
