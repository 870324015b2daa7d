// SPDX-License-Identifier: MIT
//
// PRIVATE to anim/: the controller's shared machinery. Not part of the library's API; only the
// controller's own .cpp files include it (each defines XANIM_ANIM_INTERNAL first, as ozz's
// OZZ_INCLUDE_PRIVATE_HEADER), and it refuses to compile anywhere else.
#pragma once

#ifndef XANIM_ANIM_INTERNAL
#error "anim/internal/ headers are private to anim/: include anim/controller.h instead"
#endif

#include "anim/controller.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace xanim::anim::internal {

// SEMANTICS 4.3: the transition shapes h(s) and their integrals H(s) = ∫₀ˢ h, used to integrate a
// track's position exactly under a speed ramp.
inline double shape(Transition transition, double s) {
  return transition == Transition::linear ? s : s * s * (3.0 - 2.0 * s);
}
inline double shape_integral(Transition transition, double s) {
  return transition == Transition::linear ? 0.5 * s * s : s * s * s * (1.0 - 0.5 * s);
}

inline bool finite(double v) {
  return std::isfinite(v);
}

template <class Ramp>
inline double ramp_end(const Ramp& r) {
  return r.start + r.duration;
}

template <class Ramp>
// s is clamped and s ≥ 1 returns `to` itself, so a finished ramp leaves its property at exactly
// the keyed value (SEMANTICS 4.3), not at from + (to − from)·1 with its rounding.
inline double ramp_value(const Ramp& r, double t) {
  const double s = std::clamp((t - r.start) / r.duration, 0.0, 1.0);
  if (s >= 1.0) return r.to;
  return r.from + (r.to - r.from) * shape(r.transition, s);
}

// Why closed form: a track's position is the integral of its speed (SEMANTICS 4.2), and under a
// speed ramp that integral is from·(b − a) + (to − from)·d·(H(s_b) − H(s_a)), H = ∫ shape. Taken
// exactly, cutting [a, b] anywhere and summing the parts gives the same position up to rounding,
// so 1 step of 10 s and 1000 of 0.01 s agree; any per-step quadrature (Euler, midpoint) would make
// the position depend on the caller's step size.
// ∫ speed over [a, b] for a ramp active on the whole of [a, b].
template <class Ramp>
inline double ramp_integral(const Ramp& r, double a, double b) {
  const double sa = std::clamp((a - r.start) / r.duration, 0.0, 1.0);
  const double sb = std::clamp((b - r.start) / r.duration, 0.0, 1.0);
  return r.from * (b - a) +
         (r.to - r.from) * r.duration *
             (shape_integral(r.transition, sb) - shape_integral(r.transition, sa));
}

// The state and machinery behind AnimationController (anim/controller.h forwards every call
// here; the contracts are written there). The work is split by concern: creation, outputs, sets
// and tracks in controller.cpp; events and the time walk in controller_sequencer.cpp; bindings
// and the blend in controller_mixer.cpp; the callback scan in controller_callbacks.cpp.
class ControllerCore {
 public:
  // create() has checked the maxima; sizes every table and scratch buffer for them.
  explicit ControllerCore(ControllerMaxima maxima);

  Expected<std::unique_ptr<ControllerCore>> clone(ControllerMaxima maxima) const;
  D3dxStatus copy_state_from(const ControllerCore& source);

  const ControllerMaxima& maxima() const { return maxima_; }

  D3dxStatus register_output(std::string_view name, const OutputTargets& targets);
  D3dxStatus unregister_output(std::string_view name);
  void clear_output_targets();
  D3dxStatus pose_outputs(std::span<Srt> local) const;
  D3dxStatus pose_outputs(std::span<Mat4> parent_from_local) const;
  std::size_t output_count() const { return outputs_.size(); }
  std::string_view output_name(std::size_t output) const;

  D3dxStatus register_animation_set(std::shared_ptr<AnimationSet> set);
  D3dxStatus unregister_animation_set(const AnimationSet* set);
  std::size_t animation_set_count() const { return sets_.size(); }
  std::shared_ptr<AnimationSet> animation_set(std::size_t index) const;
  std::shared_ptr<AnimationSet> animation_set_by_name(std::string_view name) const;
  D3dxStatus get_animation_set(std::size_t index, std::shared_ptr<AnimationSet>* out) const;
  D3dxStatus get_animation_set_by_name(std::string_view name,
                                       std::shared_ptr<AnimationSet>* out) const;

  D3dxStatus set_track_animation_set(std::size_t track, const std::shared_ptr<AnimationSet>& set);
  D3dxStatus set_track_animation_set(std::size_t track, std::size_t set_index);
  std::shared_ptr<AnimationSet> track_animation_set(std::size_t track) const;
  D3dxStatus set_track_enable(std::size_t track, bool enable);
  D3dxStatus set_track_weight(std::size_t track, double weight);
  D3dxStatus set_track_speed(std::size_t track, double speed);
  D3dxStatus set_track_position(std::size_t track, double position_s);
  D3dxStatus set_track_priority(std::size_t track, Priority priority);
  D3dxStatus set_track_desc(std::size_t track, const TrackDesc& desc);
  D3dxStatus get_track_desc(std::size_t track, TrackDesc* out) const;
  D3dxStatus set_priority_blend(double blend);
  double priority_blend() const { return blend_.value; }

  D3dxStatus advance_time(double dt_s, CallbackHandler* handler);
  double time_s() const { return time_; }
  D3dxStatus reset_time();
  bool in_callback() const { return in_callback_; }

  EventHandle key_track_speed(std::size_t track, double speed, double start_s, double duration_s,
                              Transition transition);
  EventHandle key_track_weight(std::size_t track, double weight, double start_s, double duration_s,
                               Transition transition);
  EventHandle key_track_position(std::size_t track, double position_s, double start_s);
  EventHandle key_track_enable(std::size_t track, bool enable, double start_s);
  EventHandle key_priority_blend(double blend, double start_s, double duration_s,
                                 Transition transition);
  D3dxStatus unkey_event(EventHandle event);
  D3dxStatus unkey_all_track_events(std::size_t track);
  D3dxStatus unkey_all_priority_blends();
  D3dxStatus validate_event(EventHandle event) const;
  EventHandle current_track_event(std::size_t track, EventType type) const;
  EventHandle current_priority_blend() const;
  EventHandle upcoming_track_event(std::size_t track, EventHandle after) const;
  EventHandle upcoming_priority_blend(EventHandle after) const;
  D3dxStatus get_event_desc(EventHandle event, EventDesc* out) const;
  std::size_t event_count() const { return event_order_.size(); }
  EventHandle event_handle(std::size_t i) const;

 private:
  struct Ramp {
    bool active = false;
    std::size_t slot = 0;  // the event driving it
    double from = 0.0;
    double to = 0.0;
    double start = 0.0;
    double duration = 0.0;
    Transition transition = Transition::linear;
  };
  struct Property {
    double value = 0.0;
    Ramp ramp;
  };
  struct Track {
    std::shared_ptr<AnimationSet> set;
    bool enable = false;
    Property weight{1.0, {}};
    Property speed{1.0, {}};
    double position = 0.0;
    Priority priority = Priority::low;
    bool jump_pending = false;  // the next piece includes its start position (SEMANTICS 2.3)
  };
  struct Event {
    bool used = false;
    EventHandle handle = kNullEvent;
    std::uint64_t order = 0;  // keying order
    EventDesc desc;
  };
  struct Output {
    std::string name;
    OutputTargets targets;
  };
  // The bindings (which of the set's animations drives each output) are a cache of the set's
  // layout and the output table, refreshed by the mixer when either revision moved: mutable, so
  // posing (a const query) may refresh them.
  struct SetEntry {
    std::shared_ptr<AnimationSet> set;
    mutable std::uint64_t layout_revision = 0;
    mutable std::uint64_t outputs_revision = 0;
    mutable std::vector<std::int64_t> animation_of_output;  // sized maxima.outputs; -1 = none
  };
  // One stretch of an advance during which a track moved without events (see controller.cpp).
  struct Piece {
    std::size_t track = 0;
    const AnimationSet* set = nullptr;
    double t0 = 0.0, t1 = 0.0;  // global time
    double x0 = 0.0, x1 = 0.0;  // track position
    bool include_start = false;
    bool ramp = false;  // speed: constant `v` or the ramp below
    double v = 0.0;
    Ramp speed_ramp;
  };

  // A monotone part of a piece, and the lazy enumeration of the callback keys it crosses.
  struct Part {
    enum Direction { forward, backward, stationary };
    double ta = 0.0, xa = 0.0, tb = 0.0, xb = 0.0;
    Direction direction = forward;
    bool include_start = false;
  };
  struct Generator {
    const Piece* piece = nullptr;
    Part parts[2];
    int part_count = 0;
    int part = 0;
    bool fresh_part = true;
    CallbackCursor cursor;
    bool has_next = false;
    CallbackOccurrence next;
    double next_time = 0.0;
  };

  const Event* find_event(EventHandle event) const;
  EventHandle upcoming(bool blend_events, std::size_t track, EventHandle after) const;
  static double position_at(const Piece& p, double tau);
  static double speed_at(const Piece& p, double tau);
  static double time_of(const Piece& p, double ta, double xa, double tb, double xb, double target);
  void start_generator(Generator& g, const Piece& p);
  void advance_generator(Generator& g);
  EventHandle key_event(EventType type, std::size_t track, double start, double duration,
                        Transition transition, double value, bool enable);
  void insert_sorted(std::size_t slot);
  void remove_event_slot(std::size_t slot);
  Property* property_of(const EventDesc& desc);
  void complete_ramps_at(double t);
  void process_event(std::size_t slot, double t);
  double next_ramp_end_after(double t) const;
  void integrate(double t0, double t1);
  // The mix of every output at the current state, handed to write(output, srt) for each output
  // some track contributes to (controller_mixer.cpp).
  template <class Write>
  void mix(Write&& write) const;
  void mix_outputs();
  void resolve_bindings(const SetEntry& entry) const;
  SetEntry* entry_of(const AnimationSet* set);
  const SetEntry* entry_of(const AnimationSet* set) const;
  void deliver_callbacks(CallbackHandler& handler);

  ControllerMaxima maxima_;
  double time_ = 0.0;
  Property blend_{0.5, {}};
  std::vector<Output> outputs_;
  std::uint64_t outputs_revision_ = 1;
  std::vector<SetEntry> sets_;
  std::vector<Track> tracks_;
  std::vector<Event> events_;              // slots, size maxima.events
  std::vector<std::size_t> event_sorted_;  // used slots by (start, order)
  std::vector<std::size_t> event_order_;   // used slots by keying order
  EventHandle next_handle_ = 1;
  std::uint64_t next_order_ = 0;
  std::vector<Piece> pieces_;  // reserved at creation
  // The mixer's scratch, sized at creation so that neither advance_time nor pose_outputs
  // allocates. Mutable: posing is a const query that works in it (and so must not run
  // concurrently on one controller). The hints only make key lookups cheaper, never change a
  // sample (AnimationSet::sample_srt_hinted).
  mutable std::vector<double> track_periodic_;        // per track
  mutable std::vector<const SetEntry*> track_entry_;  // per track
  mutable std::vector<SampleHint> hints_;             // per track × output
  mutable std::vector<Srt> samples_;                  // per track × output
  struct GroupBlend {
    Srt acc;
    double weight_sum = 0.0;
    bool any = false;
    void add(const Srt& v, double w);
  };
  mutable std::vector<GroupBlend> group_high_, group_low_;  // per output
  mutable std::vector<std::uint8_t> sample_valid_;          // per track × output
  std::vector<Generator> generators_;  // per track, scratch for deliver_callbacks
  bool in_callback_ = false;
};

}  // namespace xanim::anim::internal
