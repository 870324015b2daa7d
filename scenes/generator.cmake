# The bundled scenes' model generator (included by scenes/CMakeLists.txt): builds the models of
# scenes/<name>/<name>.x in code and saves them with the project's X writer. The generated files
# are committed; tests/scenes/bundled.cmake checks that this program reproduces them.
#   xanim_make_scenes scenes            (from the repository root)
if(TARGET xanim_xfile)
  add_library(xanim_scene_models STATIC
    ${CMAKE_CURRENT_LIST_DIR}/generator/mesh_builder.cpp ${CMAKE_CURRENT_LIST_DIR}/generator/mesh_builder.h
    ${CMAKE_CURRENT_LIST_DIR}/generator/scene_models.cpp ${CMAKE_CURRENT_LIST_DIR}/generator/scene_models.h
  )
  target_include_directories(xanim_scene_models PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(xanim_scene_models PUBLIC xanim_xfile PRIVATE xanim_warnings)

  add_executable(xanim_make_scenes ${CMAKE_CURRENT_LIST_DIR}/generator/make_scenes.cpp)
  target_link_libraries(xanim_make_scenes PRIVATE xanim_scene_models xanim_xfile xanim_warnings)
endif()
