# The layer that connects the animation system, the .X loader and the renderer: scene files,
# timelines, the shared frame loop, and model → render conversion. Bundled scenes live in
# scenes/<name>/ next to this code.
add_library(xanim_scenes
  frame_loop.cpp frame_loop.h
)
target_link_libraries(xanim_scenes PUBLIC xanim_anim PRIVATE xanim_warnings)

# Parts owned by separate work streams, each listing its own sources.
foreach(part scene_file render_pipeline generator scene_render contact_sheet)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
  endif()
endforeach()
