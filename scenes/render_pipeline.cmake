# The model → render conversion and the `xanim render` pipeline (included by
# scenes/CMakeLists.txt). Needs the renderer and the .X loader.
if(TARGET xanim_render AND TARGET xanim_xfile)
  find_package(OpenEXR REQUIRED)
  add_library(xanim_render_pipeline
    ${CMAKE_CURRENT_LIST_DIR}/model_scene.cpp ${CMAKE_CURRENT_LIST_DIR}/model_scene.h
    ${CMAKE_CURRENT_LIST_DIR}/render_job.cpp ${CMAKE_CURRENT_LIST_DIR}/render_job.h
  )
  target_link_libraries(xanim_render_pipeline
    PUBLIC xanim_scenes xanim_xfile xanim_render
    PRIVATE OpenEXR::OpenEXR xanim_warnings)
  target_compile_definitions(xanim_render_pipeline PRIVATE XANIM_VERSION="${PROJECT_VERSION}")

  # Writes scenes/default/boxes.x (the README's first render) with the project's X writer:
  #   xanim_make_default_scene scenes/default/boxes.x
  add_executable(xanim_make_default_scene ${CMAKE_CURRENT_LIST_DIR}/default/make_default_scene.cpp)
  target_link_libraries(xanim_make_default_scene PRIVATE xanim_xfile xanim_warnings)
endif()
