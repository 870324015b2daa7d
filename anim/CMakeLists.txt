# xanim::anim: the D3DX9 animation system (sets, controller, frame hierarchy, D3DX math interop).
# Knows nothing of files, renderers or images.
add_library(xanim_anim
  animation_set.cpp animation_set.h
  controller.cpp controller.h
  controller_sequencer.cpp controller_mixer.cpp controller_callbacks.cpp
  internal/controller_core.h
  file_controller.cpp file_controller.h
  frame_hierarchy.cpp frame_hierarchy.h
  keyframed_set.cpp keyframed_set.h
  compressed_set.cpp compressed_set.h compress.cpp
  compression_error.cpp compression_error.h
  internal/compressed_format.h
  internal/animation_lookup.h
  keys.h
  math.cpp math.h
  names.h
  key_reduction.cpp key_reduction.h
  d3dx_status.h
)
add_library(xanim::anim ALIAS xanim_anim)
target_include_directories(xanim_anim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xanim_anim PUBLIC xanim::base glm::glm PRIVATE xanim_warnings)
target_compile_features(xanim_anim PUBLIC cxx_std_20)

if(XANIM_BUILD_XFILE)
  add_subdirectory(xfile)
endif()
