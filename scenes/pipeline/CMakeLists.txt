# xanim::pipeline: a loaded model as a render scene, the render job (the frame loop, framing,
# outputs), scene files as render jobs, and a verb's request as a job with what it writes after
# the frames (command_job.h: timeline.json, the contact sheet, the behaviour page).
add_library(xanim_pipeline
  command_job.cpp command_job.h
  job_framing.cpp internal/render_job_parts.h
  job_outputs.cpp job_outputs.h
  job_overrides.cpp job_overrides.h
  model_scene.cpp model_scene.h
  overlay_layers.cpp overlay_layers.h
  output_dir.cpp
  render_job.cpp render_job.h
  scene_render.cpp scene_render.h
)
add_library(xanim::pipeline ALIAS xanim_pipeline)
target_link_libraries(xanim_pipeline
  PUBLIC xanim::playback xanim::scene_file xanim::xfile xanim::render xanim::page
  PRIVATE xanim::movie xanim_warnings)
