# xanim::pipeline: a loaded model as a render scene, the render job (the frame loop, framing,
# outputs) and scene files as render jobs.
add_library(xanim_pipeline
  framing.cpp internal/render_job_parts.h
  job_outputs.cpp job_outputs.h
  job_overrides.cpp job_overrides.h
  model_scene.cpp model_scene.h
  output_dir.cpp
  render_job.cpp render_job.h
  scene_render.cpp scene_render.h
)
add_library(xanim::pipeline ALIAS xanim_pipeline)
target_link_libraries(xanim_pipeline
  PUBLIC xanim::playback xanim::scene_file xanim::xfile xanim::render
  PRIVATE xanim::movie xanim_warnings)
target_compile_definitions(xanim_pipeline PRIVATE XANIM_VERSION="${PROJECT_VERSION}")
