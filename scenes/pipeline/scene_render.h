// SPDX-License-Identifier: MIT
//
// `xanim render SCENE.json`: a scene file turned into a render job (render_job.h). The scene's
// timeline (fps, start, frames), reset_time_at, "camera" and "render" blocks fill the job; its
// sets, callbacks, controller, tracks and events are applied to the loaded model by the job's
// configure step (apply_scene). Command-line flags may then override any job field.
#pragma once

#include "base/expected.h"
#include "scenes/file/scene_file.h"
#include "scenes/file/scene_setup.h"
#include "scenes/file/timeline.h"
#include "scenes/pipeline/job_overrides.h"
#include "scenes/pipeline/render_job.h"

#include <memory>
#include <optional>
#include <vector>

namespace xanim::scenes {

// Records the timeline of a render (SCENE-AND-TIMELINE.md) and stores each frame's JSON in its
// EXR as `xanim:timeline`. `bindings` (optional, not owned) resolves a scene's callback labels.
class TimelineHook final : public FrameHook {
 public:
  TimelineHook(const SceneBindings* bindings, double fps, double start_s);
  anim::CallbackHandler* callbacks_for(long frame) override;
  void after_advance(long frame, double time_s, const anim::xfile::Model& model,
                     render::Metadata& metadata) override;
  const Timeline& timeline() const { return timeline_; }

 private:
  const SceneBindings* bindings_;
  SceneBindings empty_;
  std::optional<CallbackCollector> collector_;
  Timeline timeline_;
};

class SceneRender {
 public:
  // The job for `spec`; fails only on values a job cannot take (validate(job) runs at render).
  static xanim::Expected<std::unique_ptr<SceneRender>> create(SceneSpec spec,
                                                              const SceneOverrides& overrides = {});

  RenderJob& job() { return job_; }
  // What the scene file itself set in the job (its timeline, camera and render blocks).
  const JobOverrides& from_scene() const { return from_scene_; }
  const SceneSpec& spec() const { return spec_; }
  // Valid once the job has configured the model (during run_render_job).
  const SceneBindings& bindings() const { return *bindings_; }
  // The timeline of the frames rendered so far (set as the job's hook).
  const TimelineHook& timeline_hook() const { return *hook_; }

 private:
  SceneRender() = default;
  SceneSpec spec_;
  SceneOverrides overrides_;
  JobOverrides from_scene_;
  std::shared_ptr<SceneBindings> bindings_;
  std::unique_ptr<TimelineHook> hook_;
  RenderJob job_;
};

}  // namespace xanim::scenes
