// SPDX-License-Identifier: MIT
//
// `xanim render SCENE.json`: a scene file turned into a render job (render_job.h). The scene's
// timeline (fps, start, frames), reset_time_at, "camera" and "render" blocks fill the job; its
// sets, callbacks, controller, tracks and events are applied to the loaded model by the job's
// configure step (apply_scene). Command-line flags may then override any job field.
#pragma once

#include "anim/expected.h"
#include "scenes/render_job.h"
#include "scenes/scene_file.h"
#include "scenes/scene_setup.h"
#include "scenes/timeline.h"

#include <memory>
#include <vector>

namespace xanim::scenes {

class SceneRender {
 public:
  // The job for `spec`; fails only on values a job cannot take (validate(job) runs at render).
  static anim::Expected<std::unique_ptr<SceneRender>, anim::Error> create(
      SceneSpec spec, const SceneOverrides& overrides = {});

  RenderJob& job() { return job_; }
  const SceneSpec& spec() const { return spec_; }
  // Valid once the job has configured the model (during run_render_job).
  const SceneBindings& bindings() const { return *bindings_; }

 private:
  SceneRender() = default;
  SceneSpec spec_;
  SceneOverrides overrides_;
  std::shared_ptr<SceneBindings> bindings_;
  RenderJob job_;
};

}  // namespace xanim::scenes
