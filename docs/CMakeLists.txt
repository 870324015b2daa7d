# `cmake --build build --target docs`: the behaviour page of every bundled scene (issue 9), written
# into docs/scenes/<name>/ of the source tree (ignored by git: at 320x180 the eight pages hold
# about 65 MB of frames, EXR and PNG, too much to commit; three minutes on two cores). Open
# docs/scenes/<name>/index.html.
# `tiny` needs ../shared/xfiles and is left out when it is absent.
if(TARGET xanim_pipeline)
  set(xanim_doc_scenes blending callbacks clips pingpong priority sequencer spaceport)
  if(EXISTS "${PROJECT_SOURCE_DIR}/../shared/xfiles/dxsdk/tiny.x")
    list(APPEND xanim_doc_scenes tiny)
  endif()
  set(xanim_doc_commands)
  foreach(name IN LISTS xanim_doc_scenes)
    set(dir "${PROJECT_SOURCE_DIR}/docs/scenes/${name}")
    list(APPEND xanim_doc_commands
      COMMAND "${CMAKE_COMMAND}" -E rm -rf "${dir}"
      COMMAND xanim page "${PROJECT_SOURCE_DIR}/scenes/bundled/${name}/scene.json" -o "${dir}"
              --size 320x180 --spp 4 --quiet)
  endforeach()
  add_custom_target(docs ${xanim_doc_commands}
    COMMENT "Writing the bundled scenes' behaviour pages into docs/scenes/"
    VERBATIM)
endif()
