# xanim::playback: how a loaded model is played back, whatever described the job (a scene file
# or the command line): frame ranges and lists, the frame loop shared by render and timeline
# (SCENE-AND-TIMELINE.md), motion blur's shutter, the frames' file names (output patterns), the
# model's up axis with its lying-model hint, and which overlays are drawn. On anim and base only:
# no file format, no renderer.
add_library(xanim_playback
  frame_loop.cpp frame_loop.h
  output_pattern.cpp output_pattern.h
  overlays.cpp overlays.h
  shutter.cpp shutter.h
  up_axis.cpp up_axis.h
)
add_library(xanim::playback ALIAS xanim_playback)
target_link_libraries(xanim_playback PUBLIC xanim::anim xanim::base PRIVATE xanim_warnings)
