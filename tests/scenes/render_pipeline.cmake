# Tests of the model → render conversion and the render pipeline (scenes/render_pipeline.cmake).
if(TARGET xanim_render AND TARGET xanim_xfile AND TARGET xanim_render_pipeline)
  find_package(OpenEXR REQUIRED)
  add_executable(xanim_render_pipeline_tests
    model_scene_test.cpp
    render_job_test.cpp
    pipeline_test_util.cpp pipeline_test_util.h
  )
  target_link_libraries(xanim_render_pipeline_tests PRIVATE
    xanim_render_pipeline OpenEXR::OpenEXR GTest::gtest_main xanim_warnings)
  target_compile_definitions(xanim_render_pipeline_tests PRIVATE
    XANIM_XFILE_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/xfiles")
  gtest_discover_tests(xanim_render_pipeline_tests
    PROPERTIES LABELS "scenes;render" DISCOVERY_TIMEOUT 60)
endif()
