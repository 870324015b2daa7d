# xanim::scene_file: scene files (SCENE-AND-TIMELINE.md), their JSON reader, their setup on a
# loaded model, the frame loop shared by render and timeline, and timelines. No renderer.
add_library(xanim_scene_file
  frame_loop.cpp frame_loop.h
  json.cpp json.h
  scene_file.cpp scene_file.h
  scene_setup.cpp scene_setup.h
  timeline.cpp timeline.h
  up_axis.cpp up_axis.h
)
add_library(xanim::scene_file ALIAS xanim_scene_file)
target_link_libraries(xanim_scene_file PUBLIC xanim::anim xanim::xfile PRIVATE xanim_warnings)
