// SPDX-License-Identifier: MIT
#include "anim/controller.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace xanim::anim {

namespace {

// SEMANTICS 4.3: the transition shapes h(s) and their integrals H(s) = ∫₀ˢ h, used to integrate a
// track's position exactly under a speed ramp.
double shape(Transition transition, double s) {
  return transition == Transition::linear ? s : s * s * (3.0 - 2.0 * s);
}
double shape_integral(Transition transition, double s) {
  return transition == Transition::linear ? 0.5 * s * s : s * s * s * (1.0 - 0.5 * s);
}

bool finite(double v) {
  return std::isfinite(v);
}

// Resets a flag on scope exit, so a handler that throws cannot leave the controller locked.
class ScopedFlag {
 public:
  explicit ScopedFlag(bool& flag) : flag_(flag) { flag_ = true; }
  ~ScopedFlag() { flag_ = false; }
  ScopedFlag(const ScopedFlag&) = delete;
  ScopedFlag& operator=(const ScopedFlag&) = delete;

 private:
  bool& flag_;
};

}  // namespace

// --- Ramps -------------------------------------------------------------------------------------

namespace {

template <class Ramp>
double ramp_end(const Ramp& r) {
  return r.start + r.duration;
}

template <class Ramp>
double ramp_value(const Ramp& r, double t) {
  const double s = std::clamp((t - r.start) / r.duration, 0.0, 1.0);
  if (s >= 1.0) return r.to;
  return r.from + (r.to - r.from) * shape(r.transition, s);
}

// ∫ speed over [a, b] for a ramp active on the whole of [a, b].
template <class Ramp>
double ramp_integral(const Ramp& r, double a, double b) {
  const double sa = std::clamp((a - r.start) / r.duration, 0.0, 1.0);
  const double sb = std::clamp((b - r.start) / r.duration, 0.0, 1.0);
  return r.from * (b - a) +
         (r.to - r.from) * r.duration *
             (shape_integral(r.transition, sb) - shape_integral(r.transition, sa));
}

}  // namespace

// --- Creation and cloning ----------------------------------------------------------------------

AnimationController::AnimationController(ControllerMaxima maxima) : maxima_(maxima) {
  outputs_.reserve(maxima.outputs);
  sets_.reserve(maxima.sets);
  tracks_.resize(maxima.tracks);
  events_.resize(maxima.events);
  event_sorted_.reserve(maxima.events);
  event_order_.reserve(maxima.events);
  // An advance has at most one breakpoint per event processed, one per ramp end and the end of
  // the step, plus the closing zero-length pieces: see advance_time.
  pieces_.reserve((2 * maxima.events + 2) * maxima.tracks);
  track_periodic_.resize(maxima.tracks);
  track_entry_.resize(maxima.tracks);
  hints_.resize(maxima.tracks * maxima.outputs);
  samples_.resize(maxima.tracks * maxima.outputs);
  group_high_.resize(maxima.outputs);
  group_low_.resize(maxima.outputs);
  sample_valid_.resize(maxima.tracks * maxima.outputs);
  generators_.resize(maxima.tracks);
}

AnimationController::~AnimationController() = default;

namespace {

// "outputs 4, sets 1, tracks 2, events 30": the maxima as an error message shows them.
std::string describe(const ControllerMaxima& m) {
  return "outputs " + std::to_string(m.outputs) + ", sets " + std::to_string(m.sets) + ", tracks " +
         std::to_string(m.tracks) + ", events " + std::to_string(m.events);
}

// The factories' failures keep D3DX's code visible at the front of the message, so a caller
// who knows the D3DX API reads "invalid_call" where D3DX would return D3DERR_INVALIDCALL.
Unexpected invalid_call(const std::string& what) {
  return unexpected("invalid_call: " + what);
}

}  // namespace

Expected<std::unique_ptr<AnimationController>> AnimationController::create(
    ControllerMaxima maxima) {
  if (maxima.outputs == 0 || maxima.sets == 0 || maxima.tracks == 0 || maxima.events == 0) {
    return invalid_call("a controller needs every maximum > 0 (" + describe(maxima) + ")");
  }
  return std::unique_ptr<AnimationController>(new AnimationController(maxima));
}

Expected<std::unique_ptr<AnimationController>> AnimationController::clone(
    ControllerMaxima maxima) const {
  if (in_callback_) return invalid_call("a controller cannot be cloned from inside a callback");
  if (maxima.outputs == 0 || maxima.sets == 0 || maxima.tracks == 0 || maxima.events == 0) {
    return invalid_call("a clone needs every maximum > 0 (" + describe(maxima) + ")");
  }
  if (outputs_.size() > maxima.outputs || sets_.size() > maxima.sets ||
      event_order_.size() > maxima.events) {
    return invalid_call("clone maxima (" + describe(maxima) + ") below what is in use (outputs " +
                        std::to_string(outputs_.size()) + ", sets " + std::to_string(sets_.size()) +
                        ", events " + std::to_string(event_order_.size()) + ")");
  }
  for (std::size_t t = maxima.tracks; t < tracks_.size(); ++t) {
    if (tracks_[t].set || tracks_[t].enable) {
      return invalid_call("clone maxima drop track " + std::to_string(t) +
                          ", which has a set or is enabled");
    }
  }
  std::unique_ptr<AnimationController> c(new AnimationController(maxima));
  c->time_ = time_;
  c->blend_ = blend_;
  c->outputs_ = outputs_;
  c->outputs_revision_ = outputs_revision_;
  for (const SetEntry& e : sets_) {
    SetEntry copy;
    copy.set = e.set;
    copy.animation_of_output.assign(maxima.outputs, -1);
    copy.outputs_revision = 0;  // forces a re-resolve for the new output capacity
    c->sets_.push_back(std::move(copy));
  }
  const std::size_t shared_tracks = std::min(maxima.tracks, tracks_.size());
  for (std::size_t t = 0; t < shared_tracks; ++t) c->tracks_[t] = tracks_[t];
  // Events keep their handles, keying order and state; only their slots are renumbered.
  std::vector<std::size_t> new_slot(events_.size(), 0);
  for (std::size_t i = 0; i < event_order_.size(); ++i) {
    const std::size_t old = event_order_[i];
    new_slot[old] = i;
    c->events_[i] = events_[old];
    c->event_order_.push_back(i);
  }
  for (std::size_t old : event_sorted_) c->event_sorted_.push_back(new_slot[old]);
  auto remap = [&](Property& p) {
    if (p.ramp.active) p.ramp.slot = new_slot[p.ramp.slot];
  };
  remap(c->blend_);
  for (std::size_t t = 0; t < shared_tracks; ++t) {
    remap(c->tracks_[t].speed);
    remap(c->tracks_[t].weight);
  }
  c->next_handle_ = next_handle_;
  c->next_order_ = next_order_;
  return c;
}

// --- Outputs -----------------------------------------------------------------------------------

D3dxStatus AnimationController::register_output(std::string_view name,
                                                const OutputTargets& targets) {
  if (name.empty() || outputs_.size() >= maxima_.outputs) return D3dxStatus::invalid_call;
  if (targets.parent_from_local == nullptr && targets.scale == nullptr &&
      targets.rotation == nullptr && targets.translation == nullptr) {
    return D3dxStatus::invalid_call;
  }
  for (const Output& o : outputs_) {
    if (o.name == name) return D3dxStatus::invalid_call;
  }
  outputs_.push_back({std::string(name), targets});
  ++outputs_revision_;
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::unregister_output(std::string_view name) {
  for (auto it = outputs_.begin(); it != outputs_.end(); ++it) {
    if (it->name == name) {
      outputs_.erase(it);
      ++outputs_revision_;
      return D3dxStatus::ok;
    }
  }
  return D3dxStatus::not_found;
}

std::string_view AnimationController::output_name(std::size_t output) const {
  return output < outputs_.size() ? std::string_view(outputs_[output].name) : std::string_view();
}

// --- Sets --------------------------------------------------------------------------------------

AnimationController::SetEntry* AnimationController::entry_of(const AnimationSet* set) {
  for (SetEntry& e : sets_) {
    if (e.set.get() == set) return &e;
  }
  return nullptr;
}

D3dxStatus AnimationController::register_animation_set(std::shared_ptr<AnimationSet> set) {
  if (in_callback_ || !set || sets_.size() >= maxima_.sets || entry_of(set.get()) != nullptr) {
    return D3dxStatus::invalid_call;
  }
  SetEntry e;
  e.set = std::move(set);
  e.animation_of_output.assign(maxima_.outputs, -1);
  e.outputs_revision = 0;
  sets_.push_back(std::move(e));
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::unregister_animation_set(const AnimationSet* set) {
  if (in_callback_) return D3dxStatus::invalid_call;
  for (auto it = sets_.begin(); it != sets_.end(); ++it) {
    if (it->set.get() == set) {
      for (Track& t : tracks_) {
        if (t.set.get() == set) t.set.reset();
      }
      sets_.erase(it);
      return D3dxStatus::ok;
    }
  }
  return D3dxStatus::not_found;
}

std::shared_ptr<AnimationSet> AnimationController::animation_set(std::size_t index) const {
  return index < sets_.size() ? sets_[index].set : nullptr;
}

std::shared_ptr<AnimationSet> AnimationController::animation_set_by_name(
    std::string_view name) const {
  for (const SetEntry& e : sets_) {
    if (e.set->name() == name) return e.set;
  }
  return nullptr;
}

D3dxStatus AnimationController::get_animation_set(std::size_t index,
                                                  std::shared_ptr<AnimationSet>* out) const {
  if (out == nullptr || index >= sets_.size()) return D3dxStatus::invalid_call;
  *out = sets_[index].set;
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::get_animation_set_by_name(
    std::string_view name, std::shared_ptr<AnimationSet>* out) const {
  if (out == nullptr) return D3dxStatus::invalid_call;
  auto set = animation_set_by_name(name);
  if (!set) return D3dxStatus::not_found;
  *out = std::move(set);
  return D3dxStatus::ok;
}

// --- Tracks ------------------------------------------------------------------------------------

D3dxStatus AnimationController::set_track_animation_set(std::size_t track,
                                                        const std::shared_ptr<AnimationSet>& set) {
  if (track >= tracks_.size()) return D3dxStatus::invalid_call;
  if (set && entry_of(set.get()) == nullptr) return D3dxStatus::invalid_call;
  tracks_[track].set = set;
  tracks_[track].jump_pending = static_cast<bool>(set);
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::set_track_animation_set(std::size_t track, std::size_t set_index) {
  if (set_index >= sets_.size()) return D3dxStatus::invalid_call;
  return set_track_animation_set(track, sets_[set_index].set);
}

std::shared_ptr<AnimationSet> AnimationController::track_animation_set(std::size_t track) const {
  return track < tracks_.size() ? tracks_[track].set : nullptr;
}

D3dxStatus AnimationController::set_track_enable(std::size_t track, bool enable) {
  if (track >= tracks_.size()) return D3dxStatus::invalid_call;
  tracks_[track].enable = enable;
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::set_track_weight(std::size_t track, double weight) {
  if (track >= tracks_.size() || !finite(weight)) return D3dxStatus::invalid_call;
  tracks_[track].weight.value = weight;
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::set_track_speed(std::size_t track, double speed) {
  if (track >= tracks_.size() || !finite(speed)) return D3dxStatus::invalid_call;
  tracks_[track].speed.value = speed;
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::set_track_position(std::size_t track, double position_s) {
  if (track >= tracks_.size() || !finite(position_s)) return D3dxStatus::invalid_call;
  tracks_[track].position = position_s;
  tracks_[track].jump_pending = true;
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::set_track_priority(std::size_t track, Priority priority) {
  if (track >= tracks_.size()) return D3dxStatus::invalid_call;
  if (priority != Priority::low && priority != Priority::high) return D3dxStatus::invalid_call;
  tracks_[track].priority = priority;
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::set_track_desc(std::size_t track, const TrackDesc& desc) {
  if (track >= tracks_.size() || !finite(desc.weight) || !finite(desc.speed) ||
      !finite(desc.position_s)) {
    return D3dxStatus::invalid_call;
  }
  if (desc.priority != Priority::low && desc.priority != Priority::high) {
    return D3dxStatus::invalid_call;
  }
  Track& t = tracks_[track];
  t.priority = desc.priority;
  t.weight.value = desc.weight;
  t.speed.value = desc.speed;
  if (t.position != desc.position_s) t.jump_pending = true;
  t.position = desc.position_s;
  t.enable = desc.enable;
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::get_track_desc(std::size_t track, TrackDesc* out) const {
  if (track >= tracks_.size() || out == nullptr) return D3dxStatus::invalid_call;
  const Track& t = tracks_[track];
  out->priority = t.priority;
  out->weight = t.weight.value;
  out->speed = t.speed.value;
  out->position_s = t.position;
  out->enable = t.enable;
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::set_priority_blend(double blend) {
  if (!finite(blend) || blend < 0.0 || blend > 1.0) return D3dxStatus::invalid_call;
  blend_.value = blend;
  return D3dxStatus::ok;
}

// --- The sequencer -----------------------------------------------------------------------------

EventHandle AnimationController::key_event(EventType type, std::size_t track, double start,
                                           double duration, Transition transition, double value,
                                           bool enable) {
  if (!finite(start) || !finite(duration) || duration < 0.0 || !finite(value)) return kNullEvent;
  if (transition != Transition::linear && transition != Transition::ease_in_ease_out) {
    return kNullEvent;
  }
  if (type != EventType::priority_blend && track >= tracks_.size()) return kNullEvent;
  if (type == EventType::priority_blend && (value < 0.0 || value > 1.0)) return kNullEvent;
  std::size_t slot = events_.size();
  for (std::size_t i = 0; i < events_.size(); ++i) {
    if (!events_[i].used) {
      slot = i;
      break;
    }
  }
  if (slot == events_.size()) return kNullEvent;
  Event& e = events_[slot];
  e.used = true;
  e.handle = next_handle_++;
  e.order = next_order_++;
  e.desc = {type,       type == EventType::priority_blend ? 0 : track,
            start,      duration,
            transition, value,
            enable,     EventState::pending};
  insert_sorted(slot);
  event_order_.push_back(slot);
  return e.handle;
}

void AnimationController::insert_sorted(std::size_t slot) {
  const auto it = std::upper_bound(
      event_sorted_.begin(), event_sorted_.end(), slot, [&](std::size_t a, std::size_t b) {
        const Event& ea = events_[a];
        const Event& eb = events_[b];
        return ea.desc.start_s < eb.desc.start_s ||
               (ea.desc.start_s == eb.desc.start_s && ea.order < eb.order);
      });
  event_sorted_.insert(it, slot);
}

EventHandle AnimationController::key_track_speed(std::size_t track, double speed, double start_s,
                                                 double duration_s, Transition transition) {
  return key_event(EventType::track_speed, track, start_s, duration_s, transition, speed, false);
}

EventHandle AnimationController::key_track_weight(std::size_t track, double weight, double start_s,
                                                  double duration_s, Transition transition) {
  return key_event(EventType::track_weight, track, start_s, duration_s, transition, weight, false);
}

EventHandle AnimationController::key_track_position(std::size_t track, double position_s,
                                                    double start_s) {
  return key_event(EventType::track_position, track, start_s, 0.0, Transition::linear, position_s,
                   false);
}

EventHandle AnimationController::key_track_enable(std::size_t track, bool enable, double start_s) {
  return key_event(EventType::track_enable, track, start_s, 0.0, Transition::linear, 0.0, enable);
}

EventHandle AnimationController::key_priority_blend(double blend, double start_s, double duration_s,
                                                    Transition transition) {
  return key_event(EventType::priority_blend, 0, start_s, duration_s, transition, blend, false);
}

AnimationController::Property* AnimationController::property_of(const EventDesc& desc) {
  switch (desc.type) {
    case EventType::track_speed:
      return &tracks_[desc.track].speed;
    case EventType::track_weight:
      return &tracks_[desc.track].weight;
    case EventType::priority_blend:
      return &blend_;
    case EventType::track_position:
    case EventType::track_enable:
      return nullptr;
  }
  return nullptr;
}

void AnimationController::remove_event_slot(std::size_t slot) {
  Event& e = events_[slot];
  if (Property* p = property_of(e.desc); p != nullptr && p->ramp.active && p->ramp.slot == slot) {
    // The property keeps the value the ramp had reached.
    p->value = ramp_value(p->ramp, time_);
    p->ramp.active = false;
  }
  event_sorted_.erase(std::find(event_sorted_.begin(), event_sorted_.end(), slot));
  event_order_.erase(std::find(event_order_.begin(), event_order_.end(), slot));
  e = Event{};
}

D3dxStatus AnimationController::unkey_event(EventHandle event) {
  if (event == kNullEvent) return D3dxStatus::not_found;
  for (std::size_t slot = 0; slot < events_.size(); ++slot) {
    if (events_[slot].used && events_[slot].handle == event) {
      remove_event_slot(slot);
      return D3dxStatus::ok;
    }
  }
  return D3dxStatus::not_found;
}

D3dxStatus AnimationController::unkey_all_track_events(std::size_t track) {
  if (track >= tracks_.size()) return D3dxStatus::invalid_call;
  for (std::size_t slot = 0; slot < events_.size(); ++slot) {
    const Event& e = events_[slot];
    if (e.used && e.desc.type != EventType::priority_blend && e.desc.track == track) {
      remove_event_slot(slot);
    }
  }
  return D3dxStatus::ok;
}

D3dxStatus AnimationController::unkey_all_priority_blends() {
  for (std::size_t slot = 0; slot < events_.size(); ++slot) {
    if (events_[slot].used && events_[slot].desc.type == EventType::priority_blend) {
      remove_event_slot(slot);
    }
  }
  return D3dxStatus::ok;
}

const AnimationController::Event* AnimationController::find_event(EventHandle event) const {
  if (event == kNullEvent) return nullptr;
  for (const Event& e : events_) {
    if (e.used && e.handle == event) return &e;
  }
  return nullptr;
}

D3dxStatus AnimationController::validate_event(EventHandle event) const {
  const Event* e = find_event(event);
  if (e == nullptr) return D3dxStatus::not_found;
  return e->desc.state == EventState::completed ? D3dxStatus::invalid_call : D3dxStatus::ok;
}

EventHandle AnimationController::current_track_event(std::size_t track, EventType type) const {
  if (track >= tracks_.size()) return kNullEvent;
  const Property* p = nullptr;
  if (type == EventType::track_speed) p = &tracks_[track].speed;
  if (type == EventType::track_weight) p = &tracks_[track].weight;
  if (p == nullptr || !p->ramp.active) return kNullEvent;
  if (!(p->ramp.start <= time_ && time_ < ramp_end(p->ramp))) return kNullEvent;
  return events_[p->ramp.slot].handle;
}

EventHandle AnimationController::current_priority_blend() const {
  if (!blend_.ramp.active) return kNullEvent;
  if (!(blend_.ramp.start <= time_ && time_ < ramp_end(blend_.ramp))) return kNullEvent;
  return events_[blend_.ramp.slot].handle;
}

EventHandle AnimationController::upcoming(bool blend_events, std::size_t track,
                                          EventHandle after) const {
  auto matches = [&](const Event& e) {
    if (blend_events) return e.desc.type == EventType::priority_blend;
    return e.desc.type != EventType::priority_blend && e.desc.track == track;
  };
  std::size_t i = 0;
  if (after != kNullEvent) {
    while (i < event_sorted_.size() && events_[event_sorted_[i]].handle != after) ++i;
    if (i == event_sorted_.size() || !matches(events_[event_sorted_[i]])) return kNullEvent;
    ++i;
  } else {
    while (i < event_sorted_.size() && !(events_[event_sorted_[i]].desc.start_s > time_)) ++i;
  }
  for (; i < event_sorted_.size(); ++i) {
    const Event& e = events_[event_sorted_[i]];
    if (matches(e)) return e.handle;
  }
  return kNullEvent;
}

EventHandle AnimationController::upcoming_track_event(std::size_t track, EventHandle after) const {
  if (track >= tracks_.size()) return kNullEvent;
  return upcoming(false, track, after);
}

EventHandle AnimationController::upcoming_priority_blend(EventHandle after) const {
  return upcoming(true, 0, after);
}

D3dxStatus AnimationController::get_event_desc(EventHandle event, EventDesc* out) const {
  if (out == nullptr) return D3dxStatus::invalid_call;
  const Event* e = find_event(event);
  if (e == nullptr) return D3dxStatus::not_found;
  *out = e->desc;
  return D3dxStatus::ok;
}

EventHandle AnimationController::event_handle(std::size_t i) const {
  return i < event_order_.size() ? events_[event_order_[i]].handle : kNullEvent;
}

// --- Time --------------------------------------------------------------------------------------

D3dxStatus AnimationController::reset_time() {
  if (in_callback_) return D3dxStatus::invalid_call;
  for (Track& t : tracks_) {
    if (t.set) t.position = t.set->reset_position_s(t.position);
  }
  // Ramps stop where they are; their events are re-armed and will start again (from the value
  // then current) when global time reaches them in the new timeframe.
  auto freeze = [&](Property& p) {
    if (p.ramp.active) {
      p.value = ramp_value(p.ramp, time_);
      p.ramp.active = false;
    }
  };
  freeze(blend_);
  for (Track& t : tracks_) {
    freeze(t.speed);
    freeze(t.weight);
  }
  for (Event& e : events_) {
    if (e.used) e.desc.state = EventState::pending;
  }
  time_ = 0.0;
  return D3dxStatus::ok;
}

void AnimationController::complete_ramps_at(double t) {
  auto complete = [&](Property& p) {
    if (p.ramp.active && ramp_end(p.ramp) <= t) {
      p.value = p.ramp.to;
      p.ramp.active = false;
      events_[p.ramp.slot].desc.state = EventState::completed;
    }
  };
  complete(blend_);
  for (Track& tr : tracks_) {
    complete(tr.speed);
    complete(tr.weight);
  }
}

void AnimationController::process_event(std::size_t slot, double t) {
  Event& e = events_[slot];
  const EventDesc& d = e.desc;
  switch (d.type) {
    case EventType::track_enable:
      tracks_[d.track].enable = d.enable;
      e.desc.state = EventState::completed;
      return;
    case EventType::track_position:
      tracks_[d.track].position = d.value;
      tracks_[d.track].jump_pending = true;
      e.desc.state = EventState::completed;
      return;
    case EventType::track_speed:
    case EventType::track_weight:
    case EventType::priority_blend:
      break;
  }
  Property& p = *property_of(d);
  if (p.ramp.active) {
    // A later-starting ramp of the same property takes over from the value reached (4.4).
    p.value = ramp_value(p.ramp, t);
    p.ramp.active = false;
    events_[p.ramp.slot].desc.state = EventState::completed;
  }
  if (d.duration_s <= 0.0 || d.start_s + d.duration_s <= t) {
    p.value = d.value;
    e.desc.state = EventState::completed;
    return;
  }
  p.ramp = {true, slot, p.value, d.value, d.start_s, d.duration_s, d.transition};
  e.desc.state = EventState::running;
}

double AnimationController::next_ramp_end_after(double t) const {
  double next = std::numeric_limits<double>::infinity();
  auto consider = [&](const Property& p) {
    if (p.ramp.active && ramp_end(p.ramp) > t) next = std::min(next, ramp_end(p.ramp));
  };
  consider(blend_);
  for (const Track& tr : tracks_) {
    consider(tr.speed);
    consider(tr.weight);
  }
  return next;
}

void AnimationController::integrate(double t0, double t1) {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& tr = tracks_[i];
    if (!tr.enable || !tr.set) continue;
    Piece piece;
    piece.track = i;
    piece.set = tr.set.get();
    piece.t0 = t0;
    piece.t1 = t1;
    piece.x0 = tr.position;
    piece.include_start = tr.jump_pending;
    if (tr.speed.ramp.active) {
      piece.ramp = true;
      piece.speed_ramp = tr.speed.ramp;
      tr.position += ramp_integral(tr.speed.ramp, t0, t1);
    } else {
      piece.v = tr.speed.value;
      tr.position += tr.speed.value * (t1 - t0);
    }
    piece.x1 = tr.position;
    tr.jump_pending = false;
    assert(pieces_.size() < pieces_.capacity());
    pieces_.push_back(piece);
  }
}

D3dxStatus AnimationController::advance_time(double dt_s, CallbackHandler* handler) {
  if (in_callback_ || !finite(dt_s) || dt_s < 0.0) return D3dxStatus::invalid_call;
  const double t_begin = time_;
  const double t_end = t_begin + dt_s;
  if (!finite(t_end)) return D3dxStatus::invalid_call;
  pieces_.clear();

  // Walk (T0, T1] from breakpoint to breakpoint: a breakpoint is the start of a pending event,
  // the end of a running ramp, or T1. Between breakpoints nothing changes but track positions,
  // which are integrated exactly, so the result does not depend on how the caller cut time.
  double t = t_begin;
  std::size_t cursor = 0;  // into event_sorted_: everything before it was processed or skipped
  for (;;) {
    complete_ramps_at(t);
    while (cursor < event_sorted_.size()) {
      const std::size_t slot = event_sorted_[cursor];
      const Event& e = events_[slot];
      if (e.desc.state != EventState::pending) {
        ++cursor;
        continue;
      }
      if (e.desc.start_s > t) break;
      time_ = t;  // ramps capture their start value "now"
      process_event(slot, t);
      ++cursor;
    }
    if (t >= t_end) break;
    double next = t_end;
    for (std::size_t i = cursor; i < event_sorted_.size(); ++i) {
      const Event& e = events_[event_sorted_[i]];
      if (e.desc.state == EventState::pending) {
        next = std::min(next, e.desc.start_s);
        break;
      }
    }
    next = std::min(next, next_ramp_end_after(t));
    integrate(t, next);
    t = next;
  }
  time_ = t_end;

  // A jump at the very end of the step (or before a zero-length step) still fires a key exactly
  // at the new position in this advance, as it would had the step gone on.
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& tr = tracks_[i];
    if (!tr.enable || !tr.set || !tr.jump_pending) continue;
    Piece piece;
    piece.track = i;
    piece.set = tr.set.get();
    piece.t0 = piece.t1 = t_end;
    piece.x0 = piece.x1 = tr.position;
    piece.include_start = true;
    tr.jump_pending = false;
    assert(pieces_.size() < pieces_.capacity());
    pieces_.push_back(piece);
  }

  // Current values of running ramps, so getters report the state at the new global time.
  auto settle = [&](Property& p) {
    if (p.ramp.active) p.value = ramp_value(p.ramp, t_end);
  };
  settle(blend_);
  for (Track& tr : tracks_) {
    settle(tr.speed);
    settle(tr.weight);
  }

  mix_outputs();
  if (handler != nullptr) deliver_callbacks(*handler);
  return D3dxStatus::ok;
}

// --- The mixer ---------------------------------------------------------------------------------

void AnimationController::resolve_bindings(SetEntry& entry) {
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    std::size_t index = 0;
    entry.animation_of_output[o] =
        entry.set->animation_index(outputs_[o].name, &index) == D3dxStatus::ok
            ? static_cast<std::int64_t>(index)
            : -1;
  }
  entry.layout_revision = entry.set->layout_revision();
  entry.outputs_revision = outputs_revision_;
}

// SEMANTICS 3.3: a normalised weighted average built incrementally in track order.
void AnimationController::GroupBlend::add(const Srt& v, double w) {
  if (!any) {
    acc = v;
    weight_sum = w;
    any = true;
    return;
  }
  const double f = w / (weight_sum + w);
  acc.scale = lerp(acc.scale, v.scale, f);
  acc.rotation = slerp_shortest(acc.rotation, v.rotation, f);
  acc.translation = lerp(acc.translation, v.translation, f);
  weight_sum += w;
}

void AnimationController::mix_outputs() {
  // Per track: the set's entry (bindings refreshed if the set or the outputs changed) and its
  // periodic position, computed once for all outputs.
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    const Track& tr = tracks_[k];
    track_entry_[k] = nullptr;
    if (!tr.enable || !tr.set || !(tr.weight.value > 0.0)) continue;
    SetEntry* entry = entry_of(tr.set.get());
    assert(entry != nullptr);
    if (entry->layout_revision != entry->set->layout_revision() ||
        entry->outputs_revision != outputs_revision_) {
      resolve_bindings(*entry);
    }
    track_entry_[k] = entry;
    track_periodic_[k] = tr.set->periodic_position_s(tr.position);
  }
  // Sample every (track, output) first, then blend: two loops of independent iterations keep
  // more work in flight than one loop that samples and blends each output in turn.
  const std::size_t n_out = outputs_.size();
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    const SetEntry* entry = track_entry_[k];
    if (entry == nullptr) continue;
    const std::size_t base = k * maxima_.outputs;
    entry->set->sample_many(
        track_periodic_[k], std::span<const std::int64_t>(entry->animation_of_output.data(), n_out),
        std::span<Srt>(&samples_[base], n_out), std::span<SampleHint>(&hints_[base], n_out),
        std::span<std::uint8_t>(&sample_valid_[base], n_out));
  }
  // Blend track by track across all outputs (the order within an output is still track order,
  // SEMANTICS 3.3): each inner iteration is one small independent slerp, so the processor
  // overlaps many of them, where one loop per output would wait on each output's chain.
  for (std::size_t o = 0; o < n_out; ++o) {
    group_high_[o].any = false;
    group_low_[o].any = false;
  }
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    if (track_entry_[k] == nullptr) continue;
    const Track& tr = tracks_[k];
    GroupBlend* groups = tr.priority == Priority::high ? group_high_.data() : group_low_.data();
    const Srt* samples = &samples_[k * maxima_.outputs];
    const std::uint8_t* valid = &sample_valid_[k * maxima_.outputs];
    const double w = tr.weight.value;
    for (std::size_t o = 0; o < n_out; ++o) {
      if (valid[o]) groups[o].add(samples[o], w);
    }
  }
  const double b = blend_.value;
  for (std::size_t o = 0; o < n_out; ++o) {
    const GroupBlend& high = group_high_[o];
    const GroupBlend& low = group_low_[o];
    if (!high.any && !low.any) continue;  // 3.4: no contribution leaves the output as it was
    Srt out;
    if (high.any && low.any) {
      out.scale = lerp(high.acc.scale, low.acc.scale, b);
      out.rotation = slerp_shortest(high.acc.rotation, low.acc.rotation, b);
      out.translation = lerp(high.acc.translation, low.acc.translation, b);
    } else {
      out = high.any ? high.acc : low.acc;
    }
    const OutputTargets& targets = outputs_[o].targets;
    if (targets.parent_from_local != nullptr) *targets.parent_from_local = matrix_from_srt(out);
    if (targets.scale != nullptr) *targets.scale = out.scale;
    if (targets.rotation != nullptr) *targets.rotation = out.rotation;
    if (targets.translation != nullptr) *targets.translation = out.translation;
  }
}

// --- Callbacks ---------------------------------------------------------------------------------
//
// Each piece of the advance is a stretch where one track's position moved as a known function of
// global time (constant speed, or a speed ramp). A speed ramp can change sign once, so a piece is
// at most two monotone parts. Keys crossed are (x0, x1] moving forward and [x1, x0) moving
// backward (SEMANTICS 2.3): the start is excluded unless the piece starts after a jump, and a
// turning point is fired by the part that reaches it. Pieces of the same stretch (one per moving
// track) are merged by global time, ties by track order.

double AnimationController::position_at(const Piece& p, double tau) {
  if (tau <= p.t0) return p.x0;
  if (tau >= p.t1) return p.x1;
  if (!p.ramp) return p.x0 + p.v * (tau - p.t0);
  return p.x0 + ramp_integral(p.speed_ramp, p.t0, tau);
}

double AnimationController::speed_at(const Piece& p, double tau) {
  return p.ramp ? ramp_value(p.speed_ramp, tau) : p.v;
}

// The global time in [ta, tb] at which a monotone part reaches `target`, exact at the ends.
double AnimationController::time_of(const Piece& p, double ta, double xa, double tb, double xb,
                                    double target) {
  if (target == xa) return ta;
  if (target == xb) return tb;
  if (!p.ramp) {
    const double tau = p.t0 + (target - p.x0) / p.v;
    return std::clamp(tau, ta, tb);
  }
  const bool increasing = xb > xa;
  double lo = ta, hi = tb;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    const double x = position_at(p, mid);
    if ((x < target) == increasing) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

void AnimationController::start_generator(Generator& g, const Piece& p) {
  g = Generator{};
  g.piece = &p;
  g.part_count = 0;
  const bool stationary = p.t1 <= p.t0 || (!p.ramp && p.v == 0.0) ||
                          (p.ramp && p.speed_ramp.from == 0.0 && p.speed_ramp.to == 0.0);
  if (stationary) {
    if (p.include_start) {
      g.parts[0] = {p.t0, p.x0, p.t0, p.x0, Part::stationary, true};
      g.part_count = 1;
    }
  } else {
    const double v0 = speed_at(p, p.t0);
    const double v1 = speed_at(p, p.t1);
    double t_turn = p.t1;
    if ((v0 > 0.0 && v1 < 0.0) || (v0 < 0.0 && v1 > 0.0)) {
      // The ramp's shape is monotone, so speed crosses zero once: find it by bisection.
      double lo = p.t0, hi = p.t1;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        if ((speed_at(p, mid) > 0.0) == (v0 > 0.0)) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      t_turn = 0.5 * (lo + hi);
    }
    const double dir0 = v0 != 0.0 ? v0 : v1;
    if (t_turn < p.t1) {
      const double x_turn = position_at(p, t_turn);
      g.parts[0] = {
          p.t0, p.x0, t_turn, x_turn, dir0 > 0.0 ? Part::forward : Part::backward, p.include_start};
      g.parts[1] = {t_turn, x_turn, p.t1, p.x1, dir0 > 0.0 ? Part::backward : Part::forward, false};
      g.part_count = 2;
    } else {
      g.parts[0] = {p.t0,           p.x0, p.t1, p.x1, dir0 > 0.0 ? Part::forward : Part::backward,
                    p.include_start};
      g.part_count = 1;
    }
  }
  g.part = 0;
  g.fresh_part = true;
  advance_generator(g);
}

void AnimationController::advance_generator(Generator& g) {
  g.has_next = false;
  while (g.part < g.part_count) {
    const Part& part = g.parts[g.part];
    const Piece& p = *g.piece;
    const bool backward = part.direction == Part::backward;
    if (g.fresh_part) {
      if (part.direction == Part::stationary || !backward) {
        g.cursor = part.include_start ? CallbackCursor::before_all_at(part.xa)
                                      : CallbackCursor::after_all_at(part.xa);
      } else {
        g.cursor = part.include_start ? CallbackCursor::after_all_at(part.xa)
                                      : CallbackCursor::before_all_at(part.xa);
      }
      g.fresh_part = false;
    }
    CallbackOccurrence occ;
    const D3dxStatus s = p.set->next_callback_occurrence(
        g.cursor, backward ? Direction::backward : Direction::forward, &occ);
    bool inside = false;
    if (s == D3dxStatus::ok) {
      switch (part.direction) {
        case Part::stationary:
          inside = occ.position_s == part.xa;
          break;
        case Part::forward:
          inside = occ.position_s <= part.xb;
          break;
        case Part::backward:
          inside = occ.position_s >= part.xb;
          break;
      }
    }
    if (inside) {
      g.cursor = {occ.position_s, occ.ordinal};
      g.next = occ;
      g.next_time = part.direction == Part::stationary
                        ? part.ta
                        : time_of(p, part.ta, part.xa, part.tb, part.xb, occ.position_s);
      g.has_next = true;
      return;
    }
    ++g.part;
    g.fresh_part = true;
  }
}

void AnimationController::deliver_callbacks(CallbackHandler& handler) {
  ScopedFlag guard(in_callback_);
  std::size_t i = 0;
  while (i < pieces_.size()) {
    // One stretch: consecutive pieces with the same global time span.
    std::size_t j = i;
    while (j < pieces_.size() && pieces_[j].t0 == pieces_[i].t0 && pieces_[j].t1 == pieces_[i].t1) {
      ++j;
    }
    const std::size_t count = j - i;
    for (std::size_t k = 0; k < count; ++k) start_generator(generators_[k], pieces_[i + k]);
    for (;;) {
      std::size_t best = count;
      for (std::size_t k = 0; k < count; ++k) {
        if (generators_[k].has_next &&
            (best == count || generators_[k].next_time < generators_[best].next_time)) {
          best = k;
        }
      }
      if (best == count) break;
      Generator& g = generators_[best];
      CallbackEvent ev;
      ev.track = g.piece->track;
      ev.set = g.piece->set;
      ev.payload = g.next.payload;
      ev.global_time_s = g.next_time;
      ev.position_s = g.next.position_s;
      handler.handle_callback(ev);
      advance_generator(g);
    }
    i = j;
  }
}

}  // namespace xanim::anim
