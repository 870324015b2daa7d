# Scene files, their setup on a loaded model, and timelines (needs the .X loader).
if(TARGET xanim_xfile)
  add_library(xanim_scene_file
    json.cpp json.h
    scene_file.cpp scene_file.h
    scene_setup.cpp scene_setup.h
    timeline.cpp timeline.h
  )
  target_link_libraries(xanim_scene_file PUBLIC xanim_scenes xanim_xfile PRIVATE xanim_warnings)
endif()
