// SPDX-License-Identifier: MIT
//
// `xanim timeline`: the frame-by-frame state of a scene's controller (SCENE-AND-TIMELINE.md), as
// JSON (the documented schema: an interface other tools rely on), CSV (one row per frame and
// track) or an SVG plot of weight, speed and periodic position against time.
#pragma once

#include "anim/controller.h"
#include "base/expected.h"
#include "scenes/file/scene_setup.h"

#include <optional>
#include <string>
#include <vector>

namespace xanim::scenes::file {

struct TrackState {
  std::size_t track = 0;
  std::optional<std::string> set;  // nullopt: empty track
  bool enable = false;
  double weight = 1.0;
  double speed = 1.0;
  anim::Priority priority = anim::Priority::low;
  double position_s = 0.0;
  std::optional<double> periodic_position_s;  // nullopt: empty track
};

struct CallbackRecord {
  std::size_t track = 0;
  std::string set;
  std::optional<std::string> label;  // nullopt: a key of the model's own (opaque payload)
  double global_time_s = 0.0;
  double position_s = 0.0;
};

struct EventRecord {
  anim::EventHandle handle = anim::kNullEvent;
  anim::EventDesc desc;
};

struct FrameRecord {
  long frame = 0;
  double time_s = 0.0;         // t_k
  double global_time_s = 0.0;  // GetTime() after the advance
  double priority_blend = 0.5;
  bool reset_before = false;  // ResetTime ran before this frame's advance
  std::vector<TrackState> tracks;
  std::vector<CallbackRecord> callbacks;  // fired during the advance that produced this frame
  std::vector<EventRecord> events;        // every registered event after the advance
  std::vector<OutputSrt> outputs;         // only when recorded with outputs
};

// Captures a controller's state now (after an advance), with the callbacks it fired; outputs
// (when asked) come from `bindings`.
FrameRecord capture_frame(const anim::AnimationController& controller,
                          const SceneBindings& bindings, long frame, double time_s,
                          std::vector<CallbackRecord> callbacks, bool with_outputs);
FrameRecord capture_frame(const PreparedScene& scene, long frame, double time_s,
                          std::vector<CallbackRecord> callbacks, bool with_outputs);

// Collects callbacks during one advance, resolving the labels of a scene's callback keys (keys
// of the model's own have no label).
class CallbackCollector final : public anim::CallbackHandler {
 public:
  explicit CallbackCollector(const SceneBindings& bindings) : bindings_(&bindings) {}
  void handle_callback(const anim::CallbackEvent& e) override;
  std::vector<CallbackRecord> take() { return std::move(records_); }

 private:
  const SceneBindings* bindings_;
  std::vector<CallbackRecord> records_;
};

struct Timeline {
  double fps = 30.0;
  double start_s = 0.0;
  std::vector<FrameRecord> frames;
};

// Plays frames first_frame … last_frame of the scene (earlier frames are simulated, not
// recorded) on its controller, which must be fresh.
xanim::Expected<Timeline> record_timeline(PreparedScene& scene, bool with_outputs);

// The documented JSON (SCENE-AND-TIMELINE.md; schema xanim-timeline/1,
// scenes/file/TIMELINE-JSON.md); numbers round-trip doubles.
std::string timeline_json(const Timeline& timeline, bool with_outputs);
// One frame's object, as stored in EXR metadata (`xanim:timeline`).
std::string frame_json(const FrameRecord& frame, bool with_outputs);
// One row per (frame, track): frame,time,global_time,priority_blend,track,set,enable,weight,
// speed,priority,position,periodic_position,callbacks (labels fired on that track, ';'-joined).
std::string timeline_csv(const Timeline& timeline);
// Weight, speed and periodic position of every track against time, event start/end marks,
// callback ticks, labelled axes.
std::string timeline_svg(const Timeline& timeline);

std::string_view to_string(anim::EventType type);    // "speed", "weight", … (the scene names)
std::string_view to_string(anim::EventState state);  // "pending" | "running" | "completed"

}  // namespace xanim::scenes::file
