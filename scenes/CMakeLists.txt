# scenes/: what joins the animation system, the .X loader and the renderer, one room per job:
#   playback/  frame ranges and lists, the frame loop, the frames' file names, the up axis
#   file/      scene files, their setup on a loaded model and timelines (no render)
#   pipeline/  model -> render scene, the render job and scene files as render jobs
#   bundled/   the bundled scenes' data and the generator of their models
#   page/      the behaviour page: a self-contained HTML folder documenting a timeline (no render)
#   farm/      frame chunks, render-farm batch scripts (Slurm), their submission and status
#   check/     image checks against references (xanim check, the golden tests): compare, report, JUnit
#   gallery/   `xanim gallery`: previews of every .X file of folders, index.html, gallery.json
add_subdirectory(playback)
if(XANIM_BUILD_XFILE)
  add_subdirectory(file)
  if(XANIM_BUILD_RENDER)
    add_subdirectory(pipeline)
    add_subdirectory(farm)
    add_subdirectory(check)
    add_subdirectory(gallery)
  endif()
  add_subdirectory(bundled)
  add_subdirectory(page)
endif()
