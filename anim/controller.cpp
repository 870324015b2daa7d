// SPDX-License-Identifier: MIT
#define XANIM_ANIM_INTERNAL  // anim/internal/ is private to anim/
#include "anim/internal/controller_core.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace xanim::anim {

using namespace internal;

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

}  // namespace xanim::anim
