// SPDX-License-Identifier: MIT
#define XANIM_ANIM_INTERNAL  // anim/internal/ is private to anim/
#include "anim/internal/controller_core.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace xanim::anim {

using namespace internal;

// --- The sequencer -----------------------------------------------------------------------------

EventHandle ControllerCore::key_event(EventType type, std::size_t track, double start,
                                      double duration, Transition transition, double value,
                                      bool enable) {
  // Bad arguments get the null handle, as a full table does (4.5): keying has no status to return,
  // and a refused event must change nothing.
  if (!finite(start) || !finite(duration) || duration < 0.0 || !finite(value)) return kNullEvent;
  if (transition != Transition::linear && transition != Transition::ease_in_ease_out) {
    return kNullEvent;
  }
  if (type != EventType::priority_blend && track >= tracks_.size()) return kNullEvent;
  // The same range set_priority_blend enforces (3.4), so a ramp never carries the blend outside it.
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
  // SEMANTICS 4.5: handles only grow, so a handle kept after its event was unkeyed can never name
  // the event that reused its slot.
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

// event_sorted_ holds the used slots in the order SEMANTICS 4.3 processes events: by start time,
// ties by keying order. upper_bound puts a new event after every event with the same start, which
// is "later keyed, later". Kept sorted when keying, so advance_time walks the events with one
// cursor instead of scanning every slot at every breakpoint.
void ControllerCore::insert_sorted(std::size_t slot) {
  const auto it = std::upper_bound(
      event_sorted_.begin(), event_sorted_.end(), slot, [&](std::size_t a, std::size_t b) {
        const Event& ea = events_[a];
        const Event& eb = events_[b];
        return ea.desc.start_s < eb.desc.start_s ||
               (ea.desc.start_s == eb.desc.start_s && ea.order < eb.order);
      });
  event_sorted_.insert(it, slot);
}

EventHandle ControllerCore::key_track_speed(std::size_t track, double speed, double start_s,
                                            double duration_s, Transition transition) {
  return key_event(EventType::track_speed, track, start_s, duration_s, transition, speed, false);
}

EventHandle ControllerCore::key_track_weight(std::size_t track, double weight, double start_s,
                                             double duration_s, Transition transition) {
  return key_event(EventType::track_weight, track, start_s, duration_s, transition, weight, false);
}

EventHandle ControllerCore::key_track_position(std::size_t track, double position_s,
                                               double start_s) {
  return key_event(EventType::track_position, track, start_s, 0.0, Transition::linear, position_s,
                   false);
}

EventHandle ControllerCore::key_track_enable(std::size_t track, bool enable, double start_s) {
  return key_event(EventType::track_enable, track, start_s, 0.0, Transition::linear, 0.0, enable);
}

EventHandle ControllerCore::key_priority_blend(double blend, double start_s, double duration_s,
                                               Transition transition) {
  return key_event(EventType::priority_blend, 0, start_s, duration_s, transition, blend, false);
}

ControllerCore::Property* ControllerCore::property_of(const EventDesc& desc) {
  switch (desc.type) {
    case EventType::track_speed:
      return &tracks_[desc.track].speed;
    case EventType::track_weight:
      return &tracks_[desc.track].weight;
    case EventType::priority_blend:
      return &blend_;
    // A jump: the piece that starts here includes its start position, so a callback key exactly at
    // the new position fires (SEMANTICS 2.3).
    case EventType::track_position:
    case EventType::track_enable:
      return nullptr;
  }
  return nullptr;
}

void ControllerCore::remove_event_slot(std::size_t slot) {
  Event& e = events_[slot];
  if (Property* p = property_of(e.desc); p != nullptr && p->ramp.active && p->ramp.slot == slot) {
    // The property keeps the value the ramp had reached.
    p->value = ramp_value(p->ramp, time_);
    p->ramp.active = false;
  }
  // Unkeying is the one way a slot is freed (4.5): completed events hold theirs, since ResetTime
  // re-arms them.
  event_sorted_.erase(std::find(event_sorted_.begin(), event_sorted_.end(), slot));
  event_order_.erase(std::find(event_order_.begin(), event_order_.end(), slot));
  e = Event{};
}

D3dxStatus ControllerCore::unkey_event(EventHandle event) {
  if (event == kNullEvent) return D3dxStatus::not_found;
  for (std::size_t slot = 0; slot < events_.size(); ++slot) {
    if (events_[slot].used && events_[slot].handle == event) {
      remove_event_slot(slot);
      return D3dxStatus::ok;
    }
  }
  return D3dxStatus::not_found;
}

D3dxStatus ControllerCore::unkey_all_track_events(std::size_t track) {
  if (track >= tracks_.size()) return D3dxStatus::invalid_call;
  for (std::size_t slot = 0; slot < events_.size(); ++slot) {
    const Event& e = events_[slot];
    if (e.used && e.desc.type != EventType::priority_blend && e.desc.track == track) {
      remove_event_slot(slot);
    }
  }
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::unkey_all_priority_blends() {
  for (std::size_t slot = 0; slot < events_.size(); ++slot) {
    if (events_[slot].used && events_[slot].desc.type == EventType::priority_blend) {
      remove_event_slot(slot);
    }
  }
  return D3dxStatus::ok;
}

const ControllerCore::Event* ControllerCore::find_event(EventHandle event) const {
  if (event == kNullEvent) return nullptr;
  for (const Event& e : events_) {
    if (e.used && e.handle == event) return &e;
  }
  return nullptr;
}

D3dxStatus ControllerCore::validate_event(EventHandle event) const {
  const Event* e = find_event(event);
  if (e == nullptr) return D3dxStatus::not_found;
  // SEMANTICS 4.5: a completed event still exists (it keeps its slot) but is no longer valid; an
  // unkeyed one is not found at all.
  return e->desc.state == EventState::completed ? D3dxStatus::invalid_call : D3dxStatus::ok;
}

EventHandle ControllerCore::current_track_event(std::size_t track, EventType type) const {
  if (track >= tracks_.size()) return kNullEvent;
  const Property* p = nullptr;
  if (type == EventType::track_speed) p = &tracks_[track].speed;
  if (type == EventType::track_weight) p = &tracks_[track].weight;
  if (p == nullptr || !p->ramp.active) return kNullEvent;
  // SEMANTICS 4.4: "current" means running at the current global time, start ≤ T < start + d; a
  // ramp keyed to start later, or one that has just reached its end, is not current.
  if (!(p->ramp.start <= time_ && time_ < ramp_end(p->ramp))) return kNullEvent;
  return events_[p->ramp.slot].handle;
}

EventHandle ControllerCore::current_priority_blend() const {
  if (!blend_.ramp.active) return kNullEvent;
  if (!(blend_.ramp.start <= time_ && time_ < ramp_end(blend_.ramp))) return kNullEvent;
  return events_[blend_.ramp.slot].handle;
}

EventHandle ControllerCore::upcoming(bool blend_events, std::size_t track,
                                     EventHandle after) const {
  auto matches = [&](const Event& e) {
    if (blend_events) return e.desc.type == EventType::priority_blend;
    return e.desc.type != EventType::priority_blend && e.desc.track == track;
  };
  std::size_t i = 0;
  if (after != kNullEvent) {
    // SEMANTICS 4.5: with a handle, "upcoming" continues after that event in (start, keying order),
    // whatever the current time, so a caller can walk the whole schedule; a handle of another track
    // or kind ends the walk.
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

EventHandle ControllerCore::upcoming_track_event(std::size_t track, EventHandle after) const {
  if (track >= tracks_.size()) return kNullEvent;
  return upcoming(false, track, after);
}

EventHandle ControllerCore::upcoming_priority_blend(EventHandle after) const {
  return upcoming(true, 0, after);
}

D3dxStatus ControllerCore::get_event_desc(EventHandle event, EventDesc* out) const {
  if (out == nullptr) return D3dxStatus::invalid_call;
  const Event* e = find_event(event);
  if (e == nullptr) return D3dxStatus::not_found;
  *out = e->desc;
  return D3dxStatus::ok;
}

EventHandle ControllerCore::event_handle(std::size_t i) const {
  return i < event_order_.size() ? events_[event_order_[i]].handle : kNullEvent;
}

// --- Time --------------------------------------------------------------------------------------

D3dxStatus ControllerCore::reset_time() {
  if (in_callback_) return D3dxStatus::invalid_call;
  for (Track& t : tracks_) {
    // SEMANTICS 4.6: each position wraps to the value with the same periodic position and direction
    // (LOOP mod P, PINGPONG mod 2P, ONCE min(x, P)), so the pose does not move; no jump is marked,
    // so a key at the wrapped position does not fire again.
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
  // Events are re-armed rather than dropped because the chapter's schedules repeat after a reset
  // (10.9's ship flies again after ResetTime at 200 s; SEMANTICS 4.5, 4.6).
  for (Event& e : events_) {
    if (e.used) e.desc.state = EventState::pending;
  }
  time_ = 0.0;
  return D3dxStatus::ok;
}

void ControllerCore::complete_ramps_at(double t) {
  auto complete = [&](Property& p) {
    // SEMANTICS 4.3: at t ≥ start + d the value is exactly b, not the last interpolated value.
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

void ControllerCore::process_event(std::size_t slot, double t) {
  Event& e = events_[slot];
  const EventDesc& d = e.desc;
  switch (d.type) {
    // SEMANTICS 4.3: TrackEnable and TrackPosition are instantaneous, complete as soon as
    // processed.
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
  // A ramp that is over by the time an advance reaches it (keyed with a start in the past, 4.3)
  // just sets its end value; otherwise it starts from the value the property has now, not the one
  // it had when keyed (4.3).
  if (d.duration_s <= 0.0 || d.start_s + d.duration_s <= t) {
    p.value = d.value;
    e.desc.state = EventState::completed;
    return;
  }
  p.ramp = {true, slot, p.value, d.value, d.start_s, d.duration_s, d.transition};
  e.desc.state = EventState::running;
}

// Every running ramp's end is a breakpoint: a speed ramp's because the speed changes form there
// (ramp, then constant), so the position integral changes formula; the others' so that their
// events complete at their exact end time (ValidateEvent turns invalid then, 4.5), whatever steps
// the caller takes.
double ControllerCore::next_ramp_end_after(double t) const {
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

// One stretch between breakpoints: every enabled track moves by the exact integral of its speed
// (constant, or one ramp: ramp_integral), and the stretch is recorded as a piece so the callback
// scan can invert the same motion to find when each key was crossed (controller_callbacks.cpp).
void ControllerCore::integrate(double t0, double t1) {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& tr = tracks_[i];
    // A disabled track's position does not advance (4.2: the integral of speed over the time it was
    // enabled).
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

D3dxStatus ControllerCore::advance_time(double dt_s, CallbackHandler* handler) {
  if (in_callback_ || !finite(dt_s) || dt_s < 0.0) return D3dxStatus::invalid_call;
  const double t_begin = time_;
  const double t_end = t_begin + dt_s;
  // SEMANTICS 4.1: a step that would overflow global time changes nothing, like a negative one.
  if (!finite(t_end)) return D3dxStatus::invalid_call;
  pieces_.clear();

  // Walk (T0, T1] from breakpoint to breakpoint: a breakpoint is the start of a pending event,
  // the end of a running ramp, or T1. Between breakpoints nothing changes but track positions,
  // which are integrated exactly, so the result does not depend on how the caller cut time.
  double t = t_begin;
  std::size_t cursor = 0;  // into event_sorted_: everything before it was processed or skipped
  for (;;) {
    // Ramps ending at t complete first, so an event starting at t takes over from the ramp's exact
    // end value (4.4).
    complete_ramps_at(t);
    while (cursor < event_sorted_.size()) {
      const std::size_t slot = event_sorted_[cursor];
      const Event& e = events_[slot];
      if (e.desc.state != EventState::pending) {
        ++cursor;
        continue;
      }
      if (e.desc.start_s > t) break;
      // Events at the same breakpoint are applied in sorted order before any time passes: an event
      // keyed "now" lands at the start of the next advance (4.3), and two events at one time act in
      // keying order.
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
    // The stretch ends at the next pending event's start, the next ramp end or T1, whichever is
    // first; a stretch never spans a change of any speed's formula.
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

  // Positions were integrated without evaluating the ramped values at every breakpoint; weights,
  // speeds and the blend are settled once here, at T1, which is all the mixer and the getters
  // read.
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
  // SEMANTICS 2.4: callbacks come after the pose of this advance is written, so a handler reads the
  // outputs at T1.
  if (handler != nullptr) deliver_callbacks(*handler);
  return D3dxStatus::ok;
}

}  // namespace xanim::anim
