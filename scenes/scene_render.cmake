# `xanim render SCENE.json`: scene files as render jobs (needs the render pipeline).
if(TARGET xanim_render_pipeline AND TARGET xanim_scene_file)
  add_library(xanim_scene_render scene_render.cpp scene_render.h)
  target_link_libraries(xanim_scene_render PUBLIC xanim_scene_file xanim_render_pipeline
                        PRIVATE xanim_warnings)
endif()
