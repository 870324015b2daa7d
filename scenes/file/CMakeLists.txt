# xanim::scene_file: scene files (SCENE-AND-TIMELINE.md), their JSON reader, their setup on a
# loaded model, and timelines. No renderer; playback (the frame loop, the up axis) is
# scenes/playback's.
add_library(xanim_scene_file
  json.cpp json.h
  scene_file.cpp scene_file.h
  scene_setup.cpp scene_setup.h
  split_ranges.cpp split_ranges.h
  timeline.cpp timeline.h
)
add_library(xanim::scene_file ALIAS xanim_scene_file)
target_link_libraries(xanim_scene_file PUBLIC xanim::playback xanim::anim xanim::xfile
                      PRIVATE xanim_warnings)
