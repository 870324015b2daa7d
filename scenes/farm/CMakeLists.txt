# xanim::farm: frame chunks for render farms, the Slurm batch scripts of a shot, submitting
# them, and the status of a farm job from the frames on disk and Slurm's records. Pure
# functions plus thin helpers that run Slurm's client programs; no daemon of its own.
find_package(nlohmann_json REQUIRED)
add_library(xanim_farm
  chunks.cpp chunks.h
  farm_job.cpp farm_job.h
  farm_status.cpp farm_status.h
  frame_state.cpp frame_state.h
  process.cpp process.h
  shell.cpp shell.h
  slurm.cpp slurm.h
)
add_library(xanim::farm ALIAS xanim_farm)
# playback for FrameRange and OutputPattern (the frame file names the render job writes),
# exr_check for judging frames on disk (render/exr_check.h: OpenEXR only, not the renderer).
# No renderer, no scene-file reader: a farm tool links what it reads and writes.
target_link_libraries(xanim_farm
  PUBLIC xanim::base xanim::playback xanim::exr_check
  PRIVATE nlohmann_json::nlohmann_json xanim_warnings)
