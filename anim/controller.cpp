// SPDX-License-Identifier: MIT
#define XANIM_ANIM_INTERNAL  // anim/internal/ is private to anim/
#include "anim/internal/controller_core.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace xanim::anim {

using namespace internal;

// --- Creation and cloning ----------------------------------------------------------------------

ControllerCore::ControllerCore(ControllerMaxima maxima) : maxima_(maxima) {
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

Expected<std::unique_ptr<ControllerCore>> ControllerCore::clone(ControllerMaxima maxima) const {
  // SEMANTICS 5.3: a clone may shrink the maxima only down to what is in use, so nothing
  // registered, keyed or playing is silently dropped; a zero maximum is refused as at creation
  // (5.1).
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
  auto c = std::make_unique<ControllerCore>(maxima);
  c->time_ = time_;
  c->blend_ = blend_;
  c->outputs_ = outputs_;
  c->outputs_revision_ = outputs_revision_;
  for (const SetEntry& e : sets_) {
    // The clone shares the set object (5.3: key edits show in both, as in D3DX) but not the
    // bindings cache, which is sized for the old output capacity.
    SetEntry copy;
    copy.set = e.set;
    copy.animation_of_output.assign(maxima.outputs, -1);
    copy.outputs_revision = 0;  // forces a re-resolve for the new output capacity
    c->sets_.push_back(std::move(copy));
  }
  const std::size_t shared_tracks = std::min(maxima.tracks, tracks_.size());
  for (std::size_t t = 0; t < shared_tracks; ++t) c->tracks_[t] = tracks_[t];
  // The clone's slots are compacted to 0..n−1 in keying order; handles, keying order and states are
  // copied, so validate_event, upcoming_* and get_event_desc answer the same on both
  // (SEMANTICS 5.3), and running ramps are pointed at their events' new slots below.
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

D3dxStatus ControllerCore::copy_state_from(const ControllerCore& source) {
  if (this == &source) return D3dxStatus::ok;
  if (in_callback_) return D3dxStatus::invalid_call;
  const ControllerMaxima& m = source.maxima_;
  if (m.outputs != maxima_.outputs || m.sets != maxima_.sets || m.tracks != maxima_.tracks ||
      m.events != maxima_.events) {
    return D3dxStatus::invalid_call;
  }
  // The state below indexes the output and set tables (bindings, track sets), so both must be
  // the same tables; comparing names and pointers allocates nothing.
  if (outputs_.size() != source.outputs_.size() || sets_.size() != source.sets_.size()) {
    return D3dxStatus::invalid_call;
  }
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    if (outputs_[o].name != source.outputs_[o].name) return D3dxStatus::invalid_call;
  }
  for (std::size_t i = 0; i < sets_.size(); ++i) {
    if (sets_[i].set != source.sets_[i].set) return D3dxStatus::invalid_call;
  }
  // Equal maxima: the same slot count, so slots, ramp slots and both orders copy as they are
  // (no compaction, unlike clone). Every vector here has its final size or reserved capacity
  // (the constructor's), so the assignments copy in place; a track's shared set pointer only
  // changes a reference count.
  time_ = source.time_;
  blend_ = source.blend_;
  tracks_ = source.tracks_;
  events_ = source.events_;
  event_sorted_ = source.event_sorted_;
  event_order_ = source.event_order_;
  next_handle_ = source.next_handle_;
  next_order_ = source.next_order_;
  return D3dxStatus::ok;
}

// --- Outputs -----------------------------------------------------------------------------------

D3dxStatus ControllerCore::register_output(std::string_view name, const OutputTargets& targets) {
  // Refused rather than replaced (SEMANTICS 5.1, 6): set animations bind to outputs by name, so a
  // second output of one name would be ambiguous, and an empty name would bind the animations
  // that name no frame, which the loader keeps unbound.
  if (name.empty() || outputs_.size() >= maxima_.outputs) return D3dxStatus::invalid_call;
  if (targets.parent_from_local == nullptr && targets.scale == nullptr &&
      targets.rotation == nullptr && targets.translation == nullptr) {
    return D3dxStatus::invalid_call;
  }
  for (const Output& o : outputs_) {
    if (o.name == name) return D3dxStatus::invalid_call;
  }
  outputs_.push_back({std::string(name), targets});
  // Every set's cached bindings index the output table, so any change to it invalidates them all.
  ++outputs_revision_;
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::unregister_output(std::string_view name) {
  for (auto it = outputs_.begin(); it != outputs_.end(); ++it) {
    if (it->name == name) {
      outputs_.erase(it);
      ++outputs_revision_;
      return D3dxStatus::ok;
    }
  }
  return D3dxStatus::not_found;
}

std::string_view ControllerCore::output_name(std::size_t output) const {
  return output < outputs_.size() ? std::string_view(outputs_[output].name) : std::string_view();
}

void ControllerCore::clear_output_targets() {
  for (Output& o : outputs_) o.targets = OutputTargets{};
}

// --- Sets --------------------------------------------------------------------------------------

ControllerCore::SetEntry* ControllerCore::entry_of(const AnimationSet* set) {
  for (SetEntry& e : sets_) {
    if (e.set.get() == set) return &e;
  }
  return nullptr;
}

const ControllerCore::SetEntry* ControllerCore::entry_of(const AnimationSet* set) const {
  for (const SetEntry& e : sets_) {
    if (e.set.get() == set) return &e;
  }
  return nullptr;
}

D3dxStatus ControllerCore::register_animation_set(std::shared_ptr<AnimationSet> set) {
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

D3dxStatus ControllerCore::unregister_animation_set(const AnimationSet* set) {
  if (in_callback_) return D3dxStatus::invalid_call;
  for (auto it = sets_.begin(); it != sets_.end(); ++it) {
    if (it->set.get() == set) {
      for (Track& t : tracks_) {
        // A track must not keep a set the controller no longer owns: it stops contributing (3.2),
        // and the set maximum (5.1) keeps bounding what the tracks hold.
        if (t.set.get() == set) t.set.reset();
      }
      sets_.erase(it);
      return D3dxStatus::ok;
    }
  }
  return D3dxStatus::not_found;
}

std::shared_ptr<AnimationSet> ControllerCore::animation_set(std::size_t index) const {
  return index < sets_.size() ? sets_[index].set : nullptr;
}

std::shared_ptr<AnimationSet> ControllerCore::animation_set_by_name(std::string_view name) const {
  for (const SetEntry& e : sets_) {
    if (e.set->name() == name) return e.set;
  }
  return nullptr;
}

D3dxStatus ControllerCore::get_animation_set(std::size_t index,
                                             std::shared_ptr<AnimationSet>* out) const {
  if (out == nullptr || index >= sets_.size()) return D3dxStatus::invalid_call;
  *out = sets_[index].set;
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::get_animation_set_by_name(std::string_view name,
                                                     std::shared_ptr<AnimationSet>* out) const {
  if (out == nullptr) return D3dxStatus::invalid_call;
  auto set = animation_set_by_name(name);
  if (!set) return D3dxStatus::not_found;
  *out = std::move(set);
  return D3dxStatus::ok;
}

// --- Tracks ------------------------------------------------------------------------------------

D3dxStatus ControllerCore::set_track_animation_set(std::size_t track,
                                                   const std::shared_ptr<AnimationSet>& set) {
  if (track >= tracks_.size()) return D3dxStatus::invalid_call;
  // Only registered sets can play: the mixer's bindings live in the set's entry, and the set
  // maximum (5.1) must bound what the tracks hold.
  if (set && entry_of(set.get()) == nullptr) return D3dxStatus::invalid_call;
  tracks_[track].set = set;
  // A new set is "arrived at" like a jump: a callback key exactly at the track's position fires on
  // the next advance (SEMANTICS 2.3).
  tracks_[track].jump_pending = static_cast<bool>(set);
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::set_track_animation_set(std::size_t track, std::size_t set_index) {
  if (set_index >= sets_.size()) return D3dxStatus::invalid_call;
  return set_track_animation_set(track, sets_[set_index].set);
}

std::shared_ptr<AnimationSet> ControllerCore::track_animation_set(std::size_t track) const {
  return track < tracks_.size() ? tracks_[track].set : nullptr;
}

D3dxStatus ControllerCore::set_track_enable(std::size_t track, bool enable) {
  if (track >= tracks_.size()) return D3dxStatus::invalid_call;
  tracks_[track].enable = enable;
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::set_track_weight(std::size_t track, double weight) {
  if (track >= tracks_.size() || !finite(weight)) return D3dxStatus::invalid_call;
  tracks_[track].weight.value = weight;
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::set_track_speed(std::size_t track, double speed) {
  if (track >= tracks_.size() || !finite(speed)) return D3dxStatus::invalid_call;
  tracks_[track].speed.value = speed;
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::set_track_position(std::size_t track, double position_s) {
  if (track >= tracks_.size() || !finite(position_s)) return D3dxStatus::invalid_call;
  tracks_[track].position = position_s;
  // SEMANTICS 2.3: a jump, so a callback key exactly at the new position fires on the next advance.
  tracks_[track].jump_pending = true;
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::set_track_priority(std::size_t track, Priority priority) {
  if (track >= tracks_.size()) return D3dxStatus::invalid_call;
  if (priority != Priority::low && priority != Priority::high) return D3dxStatus::invalid_call;
  tracks_[track].priority = priority;
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::set_track_desc(std::size_t track, const TrackDesc& desc) {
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
  // Only a changed position is a jump: writing back a desc read with get_track_desc must not fire
  // the key at the current position a second time.
  if (t.position != desc.position_s) t.jump_pending = true;
  t.position = desc.position_s;
  t.enable = desc.enable;
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::get_track_desc(std::size_t track, TrackDesc* out) const {
  if (track >= tracks_.size() || out == nullptr) return D3dxStatus::invalid_call;
  const Track& t = tracks_[track];
  out->priority = t.priority;
  out->weight = t.weight.value;
  out->speed = t.speed.value;
  out->position_s = t.position;
  out->enable = t.enable;
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::set_priority_blend(double blend) {
  // SEMANTICS 3.4: b is the LOW group's share of a mix, meaningless outside [0, 1]; out of range is
  // invalid-call, never clamped (6).
  if (!finite(blend) || blend < 0.0 || blend > 1.0) return D3dxStatus::invalid_call;
  blend_.value = blend;
  return D3dxStatus::ok;
}

// --- AnimationController: the public face ------------------------------------------------------

AnimationController::AnimationController(std::unique_ptr<ControllerCore> core)
    : core_(std::move(core)) {}

AnimationController::~AnimationController() = default;

Expected<std::unique_ptr<AnimationController>> AnimationController::create(
    ControllerMaxima maxima) {
  // SEMANTICS 5.1: every table is sized once here and never grows, so a zero maximum would be a
  // controller that can do nothing; it is not created.
  if (maxima.outputs == 0 || maxima.sets == 0 || maxima.tracks == 0 || maxima.events == 0) {
    return invalid_call("a controller needs every maximum > 0 (" + describe(maxima) + ")");
  }
  return std::unique_ptr<AnimationController>(
      new AnimationController(std::make_unique<ControllerCore>(maxima)));
}

Expected<std::unique_ptr<AnimationController>> AnimationController::clone(
    ControllerMaxima maxima) const {
  auto core = core_->clone(maxima);
  if (!core) return unexpected(std::move(core).error());
  return std::unique_ptr<AnimationController>(new AnimationController(std::move(*core)));
}

D3dxStatus AnimationController::copy_state_from(const AnimationController& source) {
  if (source.core_->in_callback()) return D3dxStatus::invalid_call;
  return core_->copy_state_from(*source.core_);
}

const ControllerMaxima& AnimationController::maxima() const {
  return core_->maxima();
}

D3dxStatus AnimationController::register_output(std::string_view name,
                                                const OutputTargets& targets) {
  return core_->register_output(name, targets);
}

D3dxStatus AnimationController::unregister_output(std::string_view name) {
  return core_->unregister_output(name);
}

std::size_t AnimationController::output_count() const {
  return core_->output_count();
}

std::string_view AnimationController::output_name(std::size_t output) const {
  return core_->output_name(output);
}

void AnimationController::clear_output_targets() {
  core_->clear_output_targets();
}

D3dxStatus AnimationController::pose_outputs(std::span<Srt> local) const {
  return core_->pose_outputs(local);
}

D3dxStatus AnimationController::pose_outputs(std::span<Mat4> parent_from_local) const {
  return core_->pose_outputs(parent_from_local);
}

D3dxStatus AnimationController::register_animation_set(std::shared_ptr<AnimationSet> set) {
  return core_->register_animation_set(std::move(set));
}

D3dxStatus AnimationController::unregister_animation_set(const AnimationSet* set) {
  return core_->unregister_animation_set(set);
}

std::size_t AnimationController::animation_set_count() const {
  return core_->animation_set_count();
}

std::shared_ptr<AnimationSet> AnimationController::animation_set(std::size_t index) const {
  return core_->animation_set(index);
}

std::shared_ptr<AnimationSet> AnimationController::animation_set_by_name(
    std::string_view name) const {
  return core_->animation_set_by_name(name);
}

D3dxStatus AnimationController::get_animation_set(std::size_t index,
                                                  std::shared_ptr<AnimationSet>* out) const {
  return core_->get_animation_set(index, out);
}

D3dxStatus AnimationController::get_animation_set_by_name(
    std::string_view name, std::shared_ptr<AnimationSet>* out) const {
  return core_->get_animation_set_by_name(name, out);
}

D3dxStatus AnimationController::set_track_animation_set(std::size_t track,
                                                        const std::shared_ptr<AnimationSet>& set) {
  return core_->set_track_animation_set(track, set);
}

D3dxStatus AnimationController::set_track_animation_set(std::size_t track, std::size_t set_index) {
  return core_->set_track_animation_set(track, set_index);
}

std::shared_ptr<AnimationSet> AnimationController::track_animation_set(std::size_t track) const {
  return core_->track_animation_set(track);
}

D3dxStatus AnimationController::set_track_enable(std::size_t track, bool enable) {
  return core_->set_track_enable(track, enable);
}

D3dxStatus AnimationController::set_track_weight(std::size_t track, double weight) {
  return core_->set_track_weight(track, weight);
}

D3dxStatus AnimationController::set_track_speed(std::size_t track, double speed) {
  return core_->set_track_speed(track, speed);
}

D3dxStatus AnimationController::set_track_position(std::size_t track, double position_s) {
  return core_->set_track_position(track, position_s);
}

D3dxStatus AnimationController::set_track_priority(std::size_t track, Priority priority) {
  return core_->set_track_priority(track, priority);
}

D3dxStatus AnimationController::set_track_desc(std::size_t track, const TrackDesc& desc) {
  return core_->set_track_desc(track, desc);
}

D3dxStatus AnimationController::get_track_desc(std::size_t track, TrackDesc* out) const {
  return core_->get_track_desc(track, out);
}

D3dxStatus AnimationController::set_priority_blend(double blend) {
  return core_->set_priority_blend(blend);
}

double AnimationController::priority_blend() const {
  return core_->priority_blend();
}

D3dxStatus AnimationController::advance_time(double dt_s, CallbackHandler* handler) {
  return core_->advance_time(dt_s, handler);
}

double AnimationController::time_s() const {
  return core_->time_s();
}

D3dxStatus AnimationController::reset_time() {
  return core_->reset_time();
}

EventHandle AnimationController::key_track_speed(std::size_t track, double speed, double start_s,
                                                 double duration_s, Transition transition) {
  return core_->key_track_speed(track, speed, start_s, duration_s, transition);
}

EventHandle AnimationController::key_track_weight(std::size_t track, double weight, double start_s,
                                                  double duration_s, Transition transition) {
  return core_->key_track_weight(track, weight, start_s, duration_s, transition);
}

EventHandle AnimationController::key_track_position(std::size_t track, double position_s,
                                                    double start_s) {
  return core_->key_track_position(track, position_s, start_s);
}

EventHandle AnimationController::key_track_enable(std::size_t track, bool enable, double start_s) {
  return core_->key_track_enable(track, enable, start_s);
}

EventHandle AnimationController::key_priority_blend(double blend, double start_s, double duration_s,
                                                    Transition transition) {
  return core_->key_priority_blend(blend, start_s, duration_s, transition);
}

D3dxStatus AnimationController::unkey_event(EventHandle event) {
  return core_->unkey_event(event);
}

D3dxStatus AnimationController::unkey_all_track_events(std::size_t track) {
  return core_->unkey_all_track_events(track);
}

D3dxStatus AnimationController::unkey_all_priority_blends() {
  return core_->unkey_all_priority_blends();
}

D3dxStatus AnimationController::validate_event(EventHandle event) const {
  return core_->validate_event(event);
}

EventHandle AnimationController::current_track_event(std::size_t track, EventType type) const {
  return core_->current_track_event(track, type);
}

EventHandle AnimationController::current_priority_blend() const {
  return core_->current_priority_blend();
}

EventHandle AnimationController::upcoming_track_event(std::size_t track, EventHandle after) const {
  return core_->upcoming_track_event(track, after);
}

EventHandle AnimationController::upcoming_priority_blend(EventHandle after) const {
  return core_->upcoming_priority_blend(after);
}

D3dxStatus AnimationController::get_event_desc(EventHandle event, EventDesc* out) const {
  return core_->get_event_desc(event, out);
}

std::size_t AnimationController::event_count() const {
  return core_->event_count();
}

EventHandle AnimationController::event_handle(std::size_t i) const {
  return core_->event_handle(i);
}
}  // namespace xanim::anim
