// SPDX-License-Identifier: MIT
//
// `xanim render SCENE.json`: a scene file turned into a render job (render_job.h). The scene's
// timeline (fps, start, frames), reset_time_at, "camera" and "render" blocks fill the job; its
// sets, callbacks, controller, tracks and events are applied to the loaded model by the job's
// configure step (apply_scene).
//
// This is where the command line's flags meet the scene file, for every verb that renders or
// plans a render (render, page, check, chunks, farm; `timeline`, which has no renderer, meets
// it through SceneOverrides and check_scene_overrides, scene_setup.h, which this applies too).
// The rule, one for every flag a scene file can also set:
//   - A flag wins over the scene field that sets the same value: --fps, --start, --frames (and
//     --duration, which replaces the scene's frames), --ticks-per-second (over the scene's
//     "ticks_per_second" and its animation files' own), --up-axis, --set on a scene without
//     "tracks", every camera flag over its "camera" field, every output and quality flag over
//     its "render" field. What is played, recorded (timeline.json, the EXRs' xanim:timeline,
//     the page) and rendered all follow the flag.
//   - --camera-from replaces the scene's automatic camera: its turntable, azimuth and
//     elevation are dropped (its "to" and "up", if given, stay unless flags replace them).
//   - A flag that cannot win without contradicting what the scene scripts is refused, a usage
//     error naming the scene's field with file:line:column: --set with the scene's "tracks"
//     (check_scene_overrides), and --turntable, --azimuth, --elevation or --margin with the
//     scene's explicit camera ("camera.from": they would be ignored).
//   - --camera-to and --up need an explicit camera, a flag's or the scene's.
#pragma once

#include "base/expected.h"
#include "scenes/file/scene_file.h"
#include "scenes/file/scene_setup.h"
#include "scenes/file/timeline.h"
#include "scenes/pipeline/job_overrides.h"
#include "scenes/pipeline/render_job.h"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace xanim::scenes::pipeline {

// Records the timeline of a render (SCENE-AND-TIMELINE.md) and stores each frame's JSON in its
// EXR as `xanim:timeline`. `bindings` (optional, not owned) resolves a scene's callback labels.
class TimelineHook final : public FrameHook {
 public:
  TimelineHook(const file::SceneBindings* bindings, double fps, double start_s);
  anim::CallbackHandler* callbacks_for(long frame) override;
  void after_advance(long frame, double time_s, const anim::xfile::Model& model,
                     render::Metadata& metadata) override;
  const file::Timeline& timeline() const { return timeline_; }

 private:
  const file::SceneBindings* bindings_;
  file::SceneBindings empty_;
  std::optional<file::CallbackCollector> collector_;
  file::Timeline timeline_;
};

// Writes the command line's `flags` into `job` by the rule above; `scene` (optional, not
// owned) is the scene file the job came from, already applied to `job`. Nothing, or a usage
// error (`job` may then be partly changed).
xanim::Expected<void> apply_flags(const JobOverrides& flags, RenderJob& job,
                                  const file::SceneSpec* scene = nullptr);

// The name a render's outputs take when neither a flag nor the scene names them
// (out/<name>.####.exr): a scene file called scene.json is named after its folder (the bundled
// scenes' scenes/bundled/spaceport/scene.json → "spaceport"; a relative path's folder as the
// file system resolves it; "scene" at the root), any other scene file or model after its own
// stem, so shots/a.json and shots/b.json write out/a.… and out/b.….
std::string default_output_name(const std::filesystem::path& input);

class SceneRender {
 public:
  // The job for `spec` with the command line's `flags` merged in (apply_flags) and the
  // command line's animation files added after the scene's. Fails on a flag the rule refuses
  // (a usage error), else only on values a job cannot take (validate(job) runs at render).
  // `allow_unbound` (--allow-unbound) lets the scene file's own animation files bind nothing too
  // (SceneOverrides::allow_unbound); the command line's entries carry their own.
  static xanim::Expected<std::unique_ptr<SceneRender>> create(
      file::SceneSpec spec, const JobOverrides& flags = {},
      std::vector<anim::xfile::AnimationFile> animation_files = {}, bool allow_unbound = false);

  RenderJob& job() { return job_; }
  // What the scene file itself set in the job (its timeline, camera and render blocks).
  const JobOverrides& from_scene() const { return from_scene_; }
  const file::SceneSpec& spec() const { return spec_; }
  // Valid once the job has configured the model (during run_render_job).
  const file::SceneBindings& bindings() const { return *bindings_; }
  // The timeline of the frames rendered so far (set as the job's hook; its fps and start are
  // the merged job's).
  const TimelineHook& timeline_hook() const { return *hook_; }
  // What the job's configure step passes to apply_scene: the merged fps and start, the flags'
  // ticks per second and the animation files (not the set, which the job applies itself).
  const file::SceneOverrides& controller_overrides() const { return overrides_; }

 private:
  SceneRender() = default;
  file::SceneSpec spec_;
  file::SceneOverrides overrides_;
  JobOverrides from_scene_;
  std::shared_ptr<file::SceneBindings> bindings_;
  std::unique_ptr<TimelineHook> hook_;
  RenderJob job_;
};

}  // namespace xanim::scenes::pipeline
