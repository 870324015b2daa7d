// SPDX-License-Identifier: MIT
//
// Scene files (SCENE-AND-TIMELINE.md): JSON with comments that scripts what the chapter's
// application code does by hand — which sets go on which tracks, the mixer, the sequencer's
// events, callback keys — and how the result is filmed. Parsing checks every field's name and
// type; errors name the file, line, column and field ("scene.json:12:5: events[3].duration:
// expected a number ≥ 0"). What can only be checked against the model (set names, capacities) is
// checked by prepare_scene (scene_setup.h), with the same kind of message.
#pragma once

#include "anim/animation_set.h"
#include "anim/controller.h"
#include "anim/math.h"
#include "base/expected.h"
#include "scenes/file/json.h"
#include "scenes/playback/overlays.h"
#include "scenes/playback/shutter.h"
#include "scenes/playback/up_axis.h"

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace xanim::scenes::file {

// "sets": { "<name>": { "playback": …, "from": …, "start_s": …, "end_s": … } }
struct SetSpec {
  std::string name;
  SourcePos pos;
  std::string field;  // "sets.<name>", for messages
  std::optional<anim::Playback> playback;
  // A split (Lab 10.2): the range [start_s, end_s] of set `from` becomes this set.
  std::optional<std::string> from;
  double start_s = 0.0;
  double end_s = 0.0;
};

// "callbacks": { "<set>": [ { "time_s": … | "ticks": …, "label": … } ] }
struct CallbackSpec {
  std::string set;
  SourcePos pos;
  std::string field;  // "callbacks.<set>[i]"
  double time = 0.0;
  bool in_ticks = false;  // `time` is ticks ("ticks") rather than seconds ("time_s")
  std::string label;
};

// "tracks": [ { "track": …, "set": …, "enable": …, "weight": …, "speed": …, "position": …,
//               "priority": "low" | "high" } ]
struct TrackSpec {
  std::size_t track = 0;
  SourcePos pos;
  std::string field;               // "tracks[i]"
  std::optional<std::string> set;  // null in the file: no set
  bool set_given = false;
  std::optional<bool> enable;
  std::optional<double> weight;
  std::optional<double> speed;
  std::optional<double> position_s;
  std::optional<anim::Priority> priority;
};

// "events": [ { "type": "enable" | "position" | "speed" | "weight" | "priority_blend", … } ]
struct EventSpec {
  anim::EventType type = anim::EventType::track_enable;
  SourcePos pos;
  std::string field;  // "events[i]"
  std::size_t track = 0;
  double value = 0.0;  // speed, weight, position or blend
  bool enable = false;
  double start_s = 0.0;
  double duration_s = 0.0;
  anim::Transition transition = anim::Transition::linear;
};

struct ControllerSpec {
  SourcePos pos;
  std::optional<std::size_t> max_tracks, max_events, max_sets, max_outputs;
  std::optional<double> priority_blend;
};

struct TimelineSpec {
  double fps = 30.0;
  double start_s = 0.0;
  // "frames": "A-B" (inclusive) or a count N (frames 0 … N−1).
  std::optional<long> first_frame, last_frame;
};

// "camera": the render command's camera flags.
struct CameraSpec {
  std::optional<double> turntable_deg;
  // "azimuth": the automatic camera's start azimuth, [-360, 360] (0 = front, from -Z; a 3ds Max
  // export turned by "up_axis": "+Z" shows its front at 180).
  std::optional<double> azimuth_deg;
  std::optional<double> elevation_deg;
  std::optional<double> fov_deg;
  std::optional<anim::Vec3> from, to, up;
};

// "render": the render command's output and quality flags. Sizes and spp are checked against
// the renderer's limits (base/limits.h) here, so that a bad value is refused with its place.
struct RenderSpec {
  std::optional<int> width, height;  // [1, kMaxImageSide]
  std::optional<int> spp;            // [1, kMaxSpp]
  // "sampler": "sobol" | "stratified" (render::sampling::parse_sampler's names, as --sampler;
  // this library knows no renderer, so it checks the name and keeps the text).
  std::optional<std::string> sampler;
  std::optional<int> threads;      // [0, 1024], 0: all cores
  std::optional<std::string> out;  // relative to the scene file's folder
  std::optional<bool> aovs;
  std::optional<bool> png;
  // "preview": one movie path or a list of them (.mp4 / .gif), relative to the scene file's
  // folder.
  std::optional<std::vector<std::string>> previews;
  std::optional<bool> ground;
  // "alpha_blend": material alpha as transparency (Direct3D 9's alpha blending; off by default).
  std::optional<bool> alpha_blend;
  // Motion blur (scenes/playback/shutter.h): "shutter" a fraction of the frame interval in
  // [0, 1] (0 = off), "shutter_position" "start" | "center" | "end", "motion_steps" a whole
  // number in [2, kMaxMotionSteps], "camera_blur" true to blur the turntable camera too.
  std::optional<double> shutter;
  std::optional<playback::ShutterPosition> shutter_position;
  std::optional<int> motion_steps;
  std::optional<bool> camera_blur;
  // "noise_threshold": adaptive sampling's noise threshold, finite and >= 0 (0 = off;
  // render::RenderSettings::noise_threshold), as --noise-threshold.
  std::optional<float> noise_threshold;
  // "overlay": one list of overlay names, or an array of them (scenes/playback/overlays.h:
  // "skeleton", "skeleton-xray", "wireframe", "none"), as --overlay takes them.
  std::optional<playback::Overlays> overlays;
  // "burn_in": the label in the display images (PNGs, movies), as --burn-in.
  std::optional<bool> burn_in;
};

// "animation_files": [ { "file": "walk.x", "ticks_per_second": 30 } ]: clip files whose sets
// are registered after the model's own, in this order (anim/xfile/animation_files.h).
struct AnimationFileSpec {
  std::filesystem::path file;              // resolved against the scene file's folder
  std::optional<double> ticks_per_second;  // > 0: replaces every set's of this file
  SourcePos pos;
  std::string field;  // "animation_files[i]"
};

// "compress": [ { "set": "Walk", "lossiness": 0.4 } ] or [ { "set": "Walk", "error": 0.01 } ]:
// as the SDK's MultiAnimation sample does after its set-up, the keyframed set is compressed
// (anim::compress with the model's hierarchy, so the bound holds for the world pose), a
// compressed set is created from the buffer with the set's callback keys and registered in the
// keyframed set's place (every track that played it plays the compressed one). Exactly one of
// `lossiness` ([0, 1], mapped to a world-space bound by anim/compressed_set.h) and `error` (the
// bound itself, model units, > 0). At most one entry per set (checked when parsed).
struct CompressSpec {
  std::string set;
  SourcePos pos;      // the entry's
  SourcePos set_pos;  // its "set" value's
  std::string field;  // "compress[i]"
  std::optional<double> lossiness;
  std::optional<double> error;
};

struct SceneSpec {
  std::filesystem::path file;      // the scene file, as given
  std::filesystem::path base_dir;  // relative paths in the file resolve against this
  std::filesystem::path model;     // resolved against the scene file's folder
  SourcePos model_pos;
  std::optional<double> ticks_per_second;
  std::vector<AnimationFileSpec> animation_files;
  ControllerSpec controller;
  bool has_controller = false;
  std::vector<SetSpec> sets;
  std::vector<CallbackSpec> callbacks;
  std::optional<std::vector<TrackSpec>> tracks;
  std::vector<EventSpec> events;
  std::vector<CompressSpec> compress;
  std::optional<double> reset_time_at_s;
  std::optional<playback::UpAxis> up_axis;  // "up_axis": "+Y" | "-Y" | "+Z" | "-Z" | "+X" | "-X"
  TimelineSpec timeline;
  CameraSpec camera;
  RenderSpec render;
  // Where each field given in the file starts (its key), by its name in messages: "tracks",
  // "camera.from", "render.size", "tracks[0].set", … Fields not given are absent.
  std::map<std::string, SourcePos, std::less<>> field_pos;

  // The position of `field` when the file gives it, else nullopt.
  std::optional<SourcePos> pos_of(std::string_view field) const;
};

// Parses scene text. `name` stands for the file in messages; relative paths resolve against
// `base_dir`.
xanim::Expected<SceneSpec> parse_scene(std::string_view text, std::string_view name,
                                       const std::filesystem::path& base_dir);

// Reads and parses a scene file.
xanim::Expected<SceneSpec> load_scene_file(const std::filesystem::path& path);

// Whether the verbs take `input` for a scene file rather than an .X model: its name ends in
// ".json" (as typed: "shot.JSON" is a model's name).
bool is_scene_file_name(const std::filesystem::path& input);

// The form every scene error takes: "<field>: <what>" at the scene file, line and column
// (to_string:
// "<file>:<line>:<column>: <field>: <what>").
xanim::Error scene_error(const SceneSpec& spec, SourcePos pos, std::string_view field,
                         std::string_view what);

}  // namespace xanim::scenes::file
