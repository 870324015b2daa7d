# xanim::scene_file: scene files (SCENE-AND-TIMELINE.md), their JSON reader, their setup on a
# loaded model, and timelines. No renderer; playback (the frame loop, the up axis) is
# scenes/playback's.
add_library(xanim_scene_file
  bundled_scenes.cpp bundled_scenes.h
  json.cpp json.h
  scene_compress.cpp scene_compress.h
  scene_file.cpp scene_file.h
  scene_setup.cpp scene_setup.h
  split_ranges.cpp split_ranges.h
  timeline.cpp timeline.h
)
add_library(xanim::scene_file ALIAS xanim_scene_file)
target_link_libraries(xanim_scene_file PUBLIC xanim::playback xanim::anim xanim::xfile
                      PRIVATE xanim_warnings)
# Where the bundled scenes are (bundled_scenes.h): relative to the program when installed, the
# source tree's for the build folder's programs.
set_source_files_properties(bundled_scenes.cpp PROPERTIES COMPILE_DEFINITIONS
  "XANIM_DATA_FROM_BIN=\"${XANIM_DATA_FROM_BIN}\";XANIM_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";XANIM_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
