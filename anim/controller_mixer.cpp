// SPDX-License-Identifier: MIT
#define XANIM_ANIM_INTERNAL  // anim/internal/ is private to anim/
#include "anim/internal/controller_core.h"

#include <cassert>

namespace xanim::anim {

using namespace internal;

// --- The mixer ---------------------------------------------------------------------------------

// Which of a set's animations drives each output is resolved by name here, once, and again only
// when the set's layout (animations added or removed) or the output table changed: the
// per-advance mix never compares a string.
void ControllerCore::resolve_bindings(const SetEntry& entry) const {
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
// Incremental: after k tracks `acc` is the weighted average of the first k, and a new sample is
// blended in with f = w / (Σw + w). For S and T this is Σ wᵢvᵢ / Σ wᵢ; for rotations it is the
// chain of shortest-arc slerps SEMANTICS 3.3 specifies, which is order-dependent, hence track
// order.
void ControllerCore::GroupBlend::add(const Srt& v, double w) {
  // SEMANTICS 3.3: one contribution alone is used as is, whatever its weight; the first sample also
  // seeds W, so the next blend factor is w / (W + w).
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

template <class Write>
void ControllerCore::mix(Write&& write) const {
  // Per track: the set's entry (bindings refreshed if the set or the outputs changed) and its
  // periodic position, computed once for all outputs.
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    const Track& tr = tracks_[k];
    track_entry_[k] = nullptr;
    // A weight of 0 (or below) contributes nothing: a group of zero weights has no average (3.3).
    if (!tr.enable || !tr.set || !(tr.weight.value > 0.0)) continue;
    const SetEntry* entry = entry_of(tr.set.get());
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
    // SEMANTICS 3.4: the two priority groups are averaged separately and only then mixed, so a HIGH
    // track's weight never dilutes the LOW group's average.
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
    // SEMANTICS 3.4: final = mix(HIGH, LOW, b), b the LOW share (the chapter's High + (Low −
    // High)·BlendWeight); with only one group present, b is ignored and that group is used fully.
    if (high.any && low.any) {
      out.scale = lerp(high.acc.scale, low.acc.scale, b);
      out.rotation = slerp_shortest(high.acc.rotation, low.acc.rotation, b);
      out.translation = lerp(high.acc.translation, low.acc.translation, b);
    } else {
      out = high.any ? high.acc : low.acc;
    }
    // SEMANTICS 3.5: the output is written absolutely, never accumulated onto its previous value.
    write(o, out);
  }
}

// RegisterAnimationOutput's pointers are an adapter on top of the pose: the same mix, written
// through each output's targets. A template rather than a callback through a pointer, so the
// write inlines into the blend loop and advance_time costs what it did before poses had a span.
void ControllerCore::mix_outputs() {
  mix([this](std::size_t o, const Srt& out) {
    const OutputTargets& targets = outputs_[o].targets;
    if (targets.parent_from_local != nullptr) *targets.parent_from_local = matrix_from_srt(out);
    if (targets.scale != nullptr) *targets.scale = out.scale;
    if (targets.rotation != nullptr) *targets.rotation = out.rotation;
    if (targets.translation != nullptr) *targets.translation = out.translation;
  });
}

D3dxStatus ControllerCore::pose_outputs(std::span<Srt> local) const {
  if (local.size() < outputs_.size()) return D3dxStatus::invalid_call;
  mix([local](std::size_t o, const Srt& out) { local[o] = out; });
  return D3dxStatus::ok;
}

D3dxStatus ControllerCore::pose_outputs(std::span<Mat4> parent_from_local) const {
  if (parent_from_local.size() < outputs_.size()) return D3dxStatus::invalid_call;
  mix([parent_from_local](std::size_t o, const Srt& out) {
    parent_from_local[o] = matrix_from_srt(out);
  });
  return D3dxStatus::ok;
}

}  // namespace xanim::anim
