// SPDX-License-Identifier: MIT
//
// The animation-set interface the controller consumes (ID3DXAnimationSet). Implement it to plug
// your own interpolation into the controller; KeyframedAnimationSet is the stock implementation.
#pragma once

#include "anim/d3dx_status.h"
#include "anim/math.h"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

namespace xanim::anim {

// D3DXPLAYBACK_TYPE: how a track position maps to a periodic position (SEMANTICS 1.3).
enum class Playback { loop = 0, once = 1, pingpong = 2 };

// D3DXCALLBACK_SEARCH_FLAGS, combinable with |.
enum class CallbackSearch : unsigned {
  none = 0,
  excluding_initial_position = 1,  // a key exactly at the start position is not returned
  behind_initial_position = 2,     // search backwards (towards smaller track positions)
};
constexpr CallbackSearch operator|(CallbackSearch a, CallbackSearch b) {
  return static_cast<CallbackSearch>(static_cast<unsigned>(a) | static_cast<unsigned>(b));
}
constexpr bool has_flag(CallbackSearch set, CallbackSearch flag) {
  return (static_cast<unsigned>(set) & static_cast<unsigned>(flag)) != 0;
}

// One place where a callback key is crossed, on the track-position axis. Occurrences are totally
// ordered by (position_s, ordinal); `ordinal` only breaks ties between keys that sit at the same
// track position (equal key times, or a key at 0 meeting a key at the period in a loop).
struct CallbackOccurrence {
  double position_s = 0.0;
  std::int64_t ordinal = 0;
  void* payload = nullptr;
};

// Where an occurrence search starts: strictly after (or before, backwards) this point of the
// (position, ordinal) order. `before_all_at` / `after_all_at` make a start that includes /
// excludes every occurrence at `position_s`.
struct CallbackCursor {
  double position_s = 0.0;
  std::int64_t ordinal = 0;

  static CallbackCursor before_all_at(double x) {
    return {x, std::numeric_limits<std::int64_t>::min()};
  }
  static CallbackCursor after_all_at(double x) {
    return {x, std::numeric_limits<std::int64_t>::max()};
  }
};

enum class Direction { forward, backward };

// Where the previous sample of one animation found its keys, per channel: a hint that makes the
// next lookup O(1) while positions move a little at a time. Owned by the caller (the controller
// keeps one per track and output). Any value is valid — it is checked before use — and results
// never depend on it.
struct SampleHint {
  std::uint32_t scale = 0;
  std::uint32_t rotation = 0;
  std::uint32_t translation = 0;
};

// Thread safety: every const method may be called concurrently. Editing a set (see
// KeyframedAnimationSet) while a controller that uses it is inside advance_time is a broken
// contract.
class AnimationSet {
 public:
  virtual ~AnimationSet() = default;

  // --- The eight methods of ID3DXAnimationSet. -----------------------------------------------

  // GetName. May be empty (unnamed sets are legal in X files).
  virtual std::string_view name() const = 0;

  // GetPeriod, in seconds, ≥ 0.
  virtual double period_s() const = 0;

  // GetPeriodicPosition: maps a track position (seconds, any finite value) to a position in the
  // set's local timeline, in [0, period_s()].
  virtual double periodic_position_s(double position_s) const = 0;

  // GetNumAnimations.
  virtual std::size_t animation_count() const = 0;

  // GetAnimationIndexByName: not_found when no animation has that name.
  virtual D3dxStatus animation_index(std::string_view name, std::size_t* index) const = 0;

  // GetAnimationNameByIndex: invalid_call when index ≥ animation_count() or name is null.
  // The view stays valid until the set is edited or destroyed.
  virtual D3dxStatus animation_name(std::size_t index, std::string_view* name) const = 0;

  // GetSRT: the transform of animation `animation` at a periodic position (seconds), written to
  // *out. invalid_call when the index is out of range or out is null. Pure: reads no mutable
  // state and allocates nothing.
  virtual D3dxStatus sample_srt(double periodic_position_s, std::size_t animation,
                                Srt* out) const = 0;

  // GetCallback (SEMANTICS 2.2): the next callback key from track position `position_s`, as a
  // track position (not a periodic position), and its payload. not_found when there is none.
  // Either output may be null.
  virtual D3dxStatus next_callback(double position_s, CallbackSearch flags,
                                   double* callback_position_s, void** payload) const = 0;

  // --- Extensions the controller uses; defaults are built on the eight above. ----------------

  // sample_srt with a caller-owned lookup hint (updated). Must give exactly what sample_srt
  // gives. The default ignores the hint.
  virtual D3dxStatus sample_srt_hinted(double periodic_position_s, std::size_t animation, Srt* out,
                                       SampleHint* hint) const {
    (void)hint;
    return sample_srt(periodic_position_s, animation, out);
  }

  // Samples many animations at one periodic position: for each i with animations[i] ≥ 0,
  // out[i] = sample_srt(periodic_position_s, animations[i]) and valid[i] = 1 on success; entries
  // with animations[i] < 0 get valid[i] = 0. All spans have the same size. Results are exactly
  // those of sample_srt; the batch form lets a set interleave the work. Default: one call each.
  virtual void sample_many(double periodic_position_s, std::span<const std::int64_t> animations,
                           std::span<Srt> out, std::span<SampleHint> hints,
                           std::span<std::uint8_t> valid) const;

  // The next occurrence strictly after `from` (forward) or strictly before it (backward) in the
  // (position, ordinal) order. not_found when there is none. The default implementation uses
  // next_callback and so cannot tell apart two keys at the same track position (the second is
  // lost); override it when a set can have such keys, as KeyframedAnimationSet does.
  virtual D3dxStatus next_callback_occurrence(CallbackCursor from, Direction direction,
                                              CallbackOccurrence* out) const;

  // The track position ResetTime wraps `position_s` to (SEMANTICS 4.6): same periodic position
  // and the same direction of play, as close to 0 as that allows. Default: periodic_position_s,
  // which is what D3DX does and is right for looping sets.
  virtual double reset_position_s(double position_s) const {
    return periodic_position_s(position_s);
  }

  // Changes whenever animation names or indices change (register / unregister animation), so a
  // controller knows to re-resolve which animation drives which output. Sets whose animations
  // never change may keep the default.
  virtual std::uint64_t layout_revision() const { return 0; }
};

// SEMANTICS 1.3 as a free function, shared by KeyframedAnimationSet and available to custom sets.
double periodic_position(Playback playback, double period_s, double position_s);

// SEMANTICS 4.6 wrap for ResetTime.
double reset_position(Playback playback, double period_s, double position_s);

}  // namespace xanim::anim
