// SPDX-License-Identifier: MIT
//
// From a scene spec to a playing controller: loads the model, applies the ticks override,
// splits, playback types and callback keys to its sets, builds the controller (SEMANTICS 5.2
// with the scene's maxima), sets up the tracks and keys the sequencer's events in file order.
#pragma once

#include "anim/controller.h"
#include "anim/keyframed_set.h"
#include "anim/xfile/animation_files.h"
#include "anim/xfile/model.h"
#include "base/expected.h"
#include "scenes/file/scene_compress.h"
#include "scenes/file/scene_file.h"
#include "scenes/playback/frame_loop.h"

#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace xanim::scenes::file {

// What a scene's callback key carries: its payload points at one of these.
struct CallbackLabel {
  std::string set;
  std::string label;
};

// A mixed output as the mixer wrote it (S, R, T; R as GetSRT returns it, SEMANTICS 1.5).
struct OutputSrt {
  std::string name;
  std::size_t frame = 0;  // the hierarchy frame it drives
  anim::Srt srt;
};

// What the scene's controller refers to, and how to play it. Must outlive the controller: its
// callback payloads and S/R/T outputs point into the deques (whose elements never move).
struct SceneBindings {
  // Labels of the scene's callback keys.
  std::deque<CallbackLabel> labels;
  // One per controller output, in output order; the controller writes S, R, T here as well as the
  // hierarchy's matrix. Outputs no track has animated hold the frame's own transform.
  std::deque<OutputSrt> outputs;
  // The sets compressed after the set-up ("compress", --compress; scene_compress.h), in order.
  std::deque<CompressedSetRecord> compressed;
  playback::FrameLoopSpec loop;
  long first_frame = 0;
  long last_frame = 0;
};

struct PreparedScene : SceneBindings {
  SceneSpec spec;
  anim::xfile::Model model;  // model.controller is the scene's controller (writes the hierarchy)
  // model.warnings from this index on came from the animation files (scene_animation_files).
  std::size_t animation_file_warnings_begin = 0;

  anim::AnimationController& controller() { return *model.controller; }
};

// Overrides from the command line: each wins over the scene field that sets the same value
// (README "xanim render"; a render job's flags reach these through scenes/pipeline/scene_render.h).
struct SceneOverrides {
  std::optional<double> fps;
  std::optional<double> start_s;  // the time of frame 0 (the scene's "timeline.start")
  std::optional<long> first_frame, last_frame;
  // Replaces every set's (LoadOptions), the scene's "ticks_per_second" and its animation files'
  // own "ticks_per_second" included.
  std::optional<double> ticks_per_second;
  // The command line's --anim files, added after the scene file's "animation_files".
  std::vector<anim::xfile::AnimationFile> animation_files;
  // --set: this set (by name, "" for an unnamed one) alone on track 0 once the scene is set up
  // (select_set), so it may name a set the scene splits off or gives callback keys. Refused with
  // a scene that has "tracks" (check_scene_overrides).
  std::optional<std::string> set;
  // --allow-unbound: the scene file's animation files may bind nothing too
  // (AnimationFile::allow_unbound; the command line's entries carry their own).
  bool allow_unbound = false;
  // --compress SET=LOSSINESS: merged with the scene's "compress" entries (a flag replaces the
  // entry for its set) and applied by prepare_scene after everything else, --set included.
  std::vector<CompressRequest> compress;
};

// Nothing, or the first override that contradicts what the scene scripts, as a usage error
// naming the scene's field with file:line:column: `set` with the scene's "tracks" (they, and the
// events that address them, script every track; --set would replace track 0 behind their back):
//   scene.json:12:3: tracks: --set Walk conflicts with the scene's tracks (track 0 plays "Run");
//   drop --set or edit the tracks
// Every other override simply wins. apply_scene checks this first; a render job checks it when
// it is made, before anything is loaded.
xanim::Expected<void> check_scene_overrides(const SceneSpec& spec, const SceneOverrides& overrides);

// The animation files of a scene: its "animation_files" (resolved against the scene file's
// folder; errors put the scene file, line, column and field first; their "ticks_per_second"
// dropped when the overrides' ticks_per_second replaces every set's), then the overrides'.
std::vector<anim::xfile::AnimationFile> scene_animation_files(const SceneSpec& spec,
                                                              const SceneOverrides& overrides);

// The load options of a scene's model and animation files: the overrides' ticks per second, and
// the scene's "ticks_per_second" for sets whose file has none.
anim::xfile::LoadOptions scene_load_options(const SceneSpec& spec, const SceneOverrides& overrides);

// Applies a scene to a model already loaded from spec.model: replaces model.controller by the
// scene's (then puts overrides.set alone on track 0) and fills `bindings`. Nothing, or an error
// as prepare_scene's (a usage error for check_scene_overrides').
xanim::Expected<void> apply_scene(const SceneSpec& spec, const SceneOverrides& overrides,
                                  anim::xfile::Model& model, SceneBindings& bindings);

// Loads spec.model, adds the animation files (scene_animation_files), sets everything up
// (apply_scene) and compresses the scene's "compress" sets with the overrides' merged in
// (merge_compress_requests, compress_sets; records in PreparedScene::compressed). Errors name the scene file, line, column
// and field
// ("scene.json:14:9: tracks[0].set: no animation set named "Run" (the model has: Walk, Jog)").
xanim::Expected<PreparedScene> prepare_scene(SceneSpec spec, const SceneOverrides& overrides = {});

// A scene for a bare model (`xanim timeline MODEL.x`): the file's controller as loaded.
xanim::Expected<PreparedScene> prepare_model(const std::filesystem::path& model,
                                             const SceneOverrides& overrides = {});

// What a verb's input names: a scene file (is_scene_file_name) read and prepared, else a bare
// model (prepare_model). Errors as load_scene_file's and prepare_scene's.
xanim::Expected<PreparedScene> prepare_input(const std::filesystem::path& input,
                                             const SceneOverrides& overrides = {});

// The longest period (seconds) of the sets on the controller's enabled tracks; 0 when no track
// is enabled. The default length of a timeline (frames 0 .. ceil(period · fps), the frame at the
// period's end included) and of a render job (round(period · fps) frames, that frame left out).
double longest_enabled_period(const anim::AnimationController& controller);

// How `xanim info` and every message print a set without a name; `--set` takes it too.
inline constexpr const char* kUnnamedSetName = "(unnamed)";

// Puts the set named `name` alone on track 0 of model.controller: enabled, weight 1, speed 1,
// position 0; the other tracks are emptied and disabled (the --set of render, page, timeline and
// check). "" or kUnnamedSetName selects the (first) unnamed set, unless a set is really named
// "(unnamed)"; with several sets of one name, the first. Errors name model.source_name: an
// unknown set (anim::no_set_named, listing the model's sets as info prints them; a model
// without sets has none), or a track that cannot be changed.
xanim::Expected<void> select_set(anim::xfile::Model& model, const std::string& name);

// A copy of `source` with another ticks per second and extra callback keys (the set's own keys
// first). Used for the scene's "ticks_per_second" and "callbacks"; exposed for tests.
std::shared_ptr<anim::KeyframedAnimationSet> copy_set(const anim::KeyframedAnimationSet& source,
                                                      double ticks_per_second,
                                                      std::span<const anim::CallbackKey> extra);

}  // namespace xanim::scenes::file
