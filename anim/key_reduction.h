// SPDX-License-Identifier: MIT
//
// Key reduction: a keyframed set that keeps, per channel, only those of the original's keys that
// a world-space error bound needs, their times and values bit for bit the original's. What
// `xanim compress` writes: a file any .X reader plays, where anim::compress makes a buffer only
// this project reads.
//
// The bound means what anim::compress's means (compressed_set.h): lossiness L maps to
// L × H / 200 model units, or an explicit bound is given, and it holds as compression_error.h
// measures it — virtual vertices at the shell distance from every joint, in world space when a
// hierarchy is given (errors accumulate down each chain), at every key time of the original and
// three times between each two (anim::measure_error with its default grid).
//
// How: a channel's interior key goes when interpolating its neighbours that are kept (lerp for
// S and T, shortest-arc slerp for R, as the set samples) stays within the channel's share of the
// bound at every original key time and midpoint it spans, measured as the displacement of a
// vertex at the animation's reach (the shell distance beyond its farthest descendant joint in
// the bind pose: a rotation error moves the whole subtree). The bound is shared down each chain
// of animated frames (a frame's share is the bound over the most animated frames on any
// root-to-leaf path through it, so the shares along a chain add up to at most the bound). That
// per-channel test is first-order, so the whole set is then measured with anim::measure_error
// and the shares scaled (a binary search over a factor) to the largest that holds the bound.
// The first and last key of every channel, and both keys of a step (equal times), are always
// kept, so the period and every step stay; a set whose bound is 0 keeps every key. With a
// hierarchy, an animation that names none of its frames drives nothing the world measure sees:
// its channels are each held to a third of the bound at the shell distance, locally.
#pragma once

#include "anim/compressed_set.h"
#include "anim/compression_error.h"
#include "anim/frame_hierarchy.h"
#include "anim/keyframed_set.h"
#include "base/expected.h"

#include <cstddef>
#include <memory>

namespace xanim::anim {

struct KeyReduction {
  // The reduced set: the original's name, tick rate, playback, callback keys and animations
  // (in order), each channel a subset of the original's keys.
  std::shared_ptr<KeyframedAnimationSet> set;
  ResolvedTarget target;                        // the bound and shell distance used, model units
  std::size_t keys_before = 0, keys_after = 0;  // S + R + T keys of every animation
  // S/R/T keys × (4-byte time + 12/16/12-byte value), D3DX's key arrays.
  std::size_t bytes_before = 0, bytes_after = 0;
  // The reduced set against the original (max, p99, per output; no series), ≤ target.bound.
  ErrorReport error;
};

// Reduces `set` to the keys `target` needs. `hierarchy` (optional, not kept, in its bind pose)
// binds animations to frames by name, as the controller does, and makes the bound a world-space
// one; without it each animation's local transform is bounded. Errors as resolve_target's (a
// lossiness outside [0, 1], a negative or non-finite bound or shell distance).
Expected<KeyReduction> reduce_keys(const KeyframedAnimationSet& set, const CompressTarget& target,
                                   const FrameHierarchy* hierarchy = nullptr);

}  // namespace xanim::anim
