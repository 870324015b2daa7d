// SPDX-License-Identifier: MIT
//
// AnimationController: ID3DXAnimationController. Owns every piece of changing animation state:
// global time, the mixer's tracks, the sequencer's events and the callback bookkeeping. Sets are
// shared (std::shared_ptr) and only read while advancing.
//
// Time units: global time, track positions, event starts and durations are seconds (double).
//
// What AdvanceTime computes (SEMANTICS 3, 4): within (T0, T0 + dt] events are applied at their
// exact start times in keying order, each enabled track's position advances by the exact
// integral of its speed (speed ramps included), callback keys crossed are reported with their
// exact global time and track position, and at the end every registered output animated by an
// enabled track is rewritten from the mix at T0 + dt. Results do not depend on how an interval
// is cut into steps (SEMANTICS 4.2).
#pragma once

#include "anim/animation_set.h"
#include "anim/d3dx_status.h"
#include "anim/math.h"
#include "base/expected.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace xanim::anim {

namespace internal {
class ControllerCore;
}

// D3DXPRIORITY_TYPE.
enum class Priority { low = 0, high = 1 };

// D3DXEVENT_TYPE.
enum class EventType {
  track_speed = 0,
  track_weight = 1,
  track_position = 2,
  track_enable = 3,
  priority_blend = 4
};

// D3DXTRANSITION_TYPE (SEMANTICS 4.3).
enum class Transition { linear = 0, ease_in_ease_out = 1 };

// D3DXEVENTHANDLE. 0 is the null handle; handles are never reused (SEMANTICS 4.5).
using EventHandle = std::uint64_t;
inline constexpr EventHandle kNullEvent = 0;

// The four capacities fixed at creation (D3DXCreateAnimationController). All must be > 0.
struct ControllerMaxima {
  std::size_t outputs = 0;
  std::size_t sets = 0;
  std::size_t tracks = 0;
  std::size_t events = 0;
};

// D3DXTRACK_DESC.
struct TrackDesc {
  Priority priority = Priority::low;
  double weight = 1.0;
  double speed = 1.0;
  double position_s = 0.0;
  bool enable = false;
};

enum class EventState { pending, running, completed };

// D3DXEVENT_DESC, plus the event's state. `value` holds the new speed, weight, position (s) or
// priority blend; `enable` the new enable state. `track` is 0 for priority-blend events.
struct EventDesc {
  EventType type = EventType::track_speed;
  std::size_t track = 0;
  double start_s = 0.0;
  double duration_s = 0.0;
  Transition transition = Transition::linear;
  double value = 0.0;
  bool enable = false;
  EventState state = EventState::pending;
};

// Where the mixer writes an output. Any pointer may be null (that part is not written); the
// caller owns the memory and keeps it alive while registered (RegisterAnimationOutput).
// `parent_from_local` receives matrix_from_srt of the mixed transform.
struct OutputTargets {
  Mat4* parent_from_local = nullptr;
  Vec3* scale = nullptr;
  Quat* rotation = nullptr;
  Vec3* translation = nullptr;
};

// One callback key crossed during an advance (SEMANTICS 2.3, 2.4).
struct CallbackEvent {
  std::size_t track = 0;
  const AnimationSet* set = nullptr;
  void* payload = nullptr;
  double global_time_s = 0.0;  // the exact global time the key was crossed
  double position_s = 0.0;     // the track position of the key
};

// ID3DXAnimationCallbackHandler. Called after the pose of the advance has been written, once per
// crossed key, in time order (ties: track order, then key order). From inside the handler every
// query and the track/event setters may be used; advance_time, reset_time, clone and set
// (un)registration return invalid_call.
class CallbackHandler {
 public:
  virtual ~CallbackHandler() = default;
  virtual void handle_callback(const CallbackEvent& event) = 0;
};

class AnimationController {
 public:
  // D3DXCreateAnimationController. invalid_call when any maximum is 0 (SEMANTICS 5.1). All
  // storage is allocated here: advance_time never allocates.
  static Expected<std::unique_ptr<AnimationController>> create(ControllerMaxima maxima);

  // CloneAnimationController (SEMANTICS 5.3): copies outputs, tracks, events (same handles),
  // priority blend and times; the sets are shared, not copied. invalid_call when a maximum is 0
  // or below what is in use.
  Expected<std::unique_ptr<AnimationController>> clone(ControllerMaxima maxima) const;

  // Makes this controller's animation state equal to `source`'s: global time, tracks (sets,
  // enables, weights, speeds, positions, priorities, pending jumps), events (slots, handles,
  // keying order, states), running ramps and the priority blend, so that advancing either one
  // by the same steps gives the same poses bit for bit. For a clone that must start again from
  // its original's state, once per frame (the shutter samples of motion blur,
  // scenes/playback/shutter.h), without clone()'s allocations: never allocates. Output targets
  // are not copied (each keeps its own; a clone that cleared them stays cleared). invalid_call,
  // nothing changed, when the maxima differ, the outputs differ (names, in order) or the sets
  // differ (the same objects, in order) — as between a controller and a clone of it with the
  // same maxima until either registers or unregisters something —, or from inside a callback
  // of this controller.
  D3dxStatus copy_state_from(const AnimationController& source);

  ~AnimationController();
  AnimationController(const AnimationController&) = delete;
  AnimationController& operator=(const AnimationController&) = delete;

  const ControllerMaxima& maxima() const;  // GetMaxNum*

  // --- Outputs ----------------------------------------------------------------------------------

  // RegisterAnimationOutput. invalid_call for an empty or already registered name, all-null
  // targets, or when the output capacity is full.
  D3dxStatus register_output(std::string_view name, const OutputTargets& targets);
  // not_found for an unknown name.
  D3dxStatus unregister_output(std::string_view name);
  std::size_t output_count() const;
  std::string_view output_name(std::size_t output) const;  // "" when out of range

  // Forgets where every output is written: the outputs stay registered by name (so bindings and
  // the mix are unchanged) but advance_time writes through no pointer any more; read the pose
  // with pose_outputs. For a clone that must not write into its original's storage (clone()
  // copies the targets, SEMANTICS 5.3). Allowed from inside a callback.
  void clear_output_targets();

  // --- Poses into caller-owned storage ----------------------------------------------------------
  // The mixer as a pure function of the controller's state (SEMANTICS 3.3, 3.4), for callers
  // that own their pose storage (as ozz's blending job writes into the caller's span): out[o]
  // receives the mix of output o (output_name(o)) for every output that an enabled track of
  // weight > 0 animates; every other entry is left as the caller filled it (3.4: an output
  // nothing drives keeps its value). Right after advance_time the entries written are exactly
  // what the registered targets received, unless a setter ran since (in a callback handler,
  // say). Changes no state and writes through no registered target. invalid_call (nothing
  // written) when `out` holds fewer than output_count() entries; entries past output_count()
  // are left untouched. Allowed from inside a callback. Never allocates. Works in the
  // controller's scratch, so two threads must not pose the same controller at once (a clone is
  // independent).
  D3dxStatus pose_outputs(std::span<Srt> local) const;
  // The same as parent_from_local matrices: matrix_from_srt of each mix, what
  // OutputTargets::parent_from_local receives.
  D3dxStatus pose_outputs(std::span<Mat4> parent_from_local) const;

  // --- Animation sets ---------------------------------------------------------------------------

  // RegisterAnimationSet. invalid_call for null, a set already registered, or a full table.
  D3dxStatus register_animation_set(std::shared_ptr<AnimationSet> set);
  // UnregisterAnimationSet: removes it from the table (later sets move down one index) and from
  // every track that holds it. not_found when it is not registered.
  D3dxStatus unregister_animation_set(const AnimationSet* set);
  std::size_t animation_set_count() const;  // GetNumAnimationSets
  // GetAnimationSet / GetAnimationSetByName (first match). Null when out of range / not found;
  // the status forms say why.
  std::shared_ptr<AnimationSet> animation_set(std::size_t index) const;
  std::shared_ptr<AnimationSet> animation_set_by_name(std::string_view name) const;
  D3dxStatus get_animation_set(std::size_t index, std::shared_ptr<AnimationSet>* out) const;
  D3dxStatus get_animation_set_by_name(std::string_view name,
                                       std::shared_ptr<AnimationSet>* out) const;

  // --- Tracks (the mixer)
  // ------------------------------------------------------------------------- A new track has no
  // set, is disabled, weight 1, speed 1, position 0, priority low (SEMANTICS 3.1). Every setter
  // fails with invalid_call for a track ≥ maxima().tracks or a non-finite value, changing nothing.
  // Setters act at the current global time; a ramp that is running on the same property keeps
  // driving it on the next advance.

  // SetTrackAnimationSet: `set` must be registered (or null to empty the track). The first
  // advance after an assignment fires a callback key exactly at the track's position (2.3).
  D3dxStatus set_track_animation_set(std::size_t track, const std::shared_ptr<AnimationSet>& set);
  D3dxStatus set_track_animation_set(std::size_t track, std::size_t set_index);
  std::shared_ptr<AnimationSet> track_animation_set(std::size_t track) const;  // null if none
  D3dxStatus set_track_enable(std::size_t track, bool enable);
  D3dxStatus set_track_weight(std::size_t track, double weight);
  D3dxStatus set_track_speed(std::size_t track, double speed);
  // A jump: a callback key exactly at the new position fires on the next advance (2.3).
  D3dxStatus set_track_position(std::size_t track, double position_s);
  D3dxStatus set_track_priority(std::size_t track, Priority priority);
  D3dxStatus set_track_desc(std::size_t track, const TrackDesc& desc);
  D3dxStatus get_track_desc(std::size_t track, TrackDesc* out) const;

  // SetPriorityBlend / GetPriorityBlend: the share of the LOW group, in [0, 1] (SEMANTICS 3.4).
  // A new controller has 0.5.
  D3dxStatus set_priority_blend(double blend);
  double priority_blend() const;

  // --- Time
  // -----------------------------------------------------------------------------------------

  // AdvanceTime. invalid_call (nothing changes) when dt is negative or not finite, or when
  // called from a callback. `handler` may be null (callbacks are then not reported, which costs
  // nothing).
  D3dxStatus advance_time(double dt_s, CallbackHandler* handler = nullptr);
  double time_s() const;  // GetTime
  // ResetTime (SEMANTICS 4.6).
  D3dxStatus reset_time();

  // --- The sequencer (SEMANTICS 4.3–4.5) --------------------------------------------------------
  // Keying returns kNullEvent for a bad track, a non-finite value or time, a negative duration,
  // a blend outside [0, 1], or when every event slot is taken.

  EventHandle key_track_speed(std::size_t track, double speed, double start_s, double duration_s,
                              Transition transition);
  EventHandle key_track_weight(std::size_t track, double weight, double start_s, double duration_s,
                               Transition transition);
  EventHandle key_track_position(std::size_t track, double position_s, double start_s);
  EventHandle key_track_enable(std::size_t track, bool enable, double start_s);
  EventHandle key_priority_blend(double blend, double start_s, double duration_s,
                                 Transition transition);

  // UnkeyEvent: not_found for an unknown handle. A running ramp that is unkeyed leaves its
  // property at its current value.
  D3dxStatus unkey_event(EventHandle event);
  D3dxStatus unkey_all_track_events(std::size_t track);  // invalid_call for a bad track
  D3dxStatus unkey_all_priority_blends();

  // ValidateEvent: ok while pending or running; invalid_call once completed; not_found when
  // unknown or unkeyed.
  D3dxStatus validate_event(EventHandle event) const;

  // GetCurrentTrackEvent / GetCurrentPriorityBlend: the ramp running at the current global time
  // (start ≤ T < start + duration) for that track and type, else kNullEvent. Instantaneous types
  // (position, enable) and priority_blend on a track are never current.
  EventHandle current_track_event(std::size_t track, EventType type) const;
  EventHandle current_priority_blend() const;

  // GetUpcomingTrackEvent / GetUpcomingPriorityBlend: the next event (by start time, then keying
  // order) after `after`; with kNullEvent, the first whose start is > the current global time.
  // kNullEvent when there is none, or `after` is unknown or of another track.
  EventHandle upcoming_track_event(std::size_t track, EventHandle after) const;
  EventHandle upcoming_priority_blend(EventHandle after) const;

  // GetEventDesc: not_found for an unknown handle, invalid_call for a null out.
  D3dxStatus get_event_desc(EventHandle event, EventDesc* out) const;

  // Every registered event's handle, in keying order (for reports and timelines).
  std::size_t event_count() const;
  EventHandle event_handle(std::size_t i) const;

 private:
  explicit AnimationController(std::unique_ptr<internal::ControllerCore> core);
  // Every table and scratch buffer, allocated by create(): anim/internal/controller_core.h.
  std::unique_ptr<internal::ControllerCore> core_;
};

}  // namespace xanim::anim
