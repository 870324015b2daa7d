// SPDX-License-Identifier: MIT
//
// KeyframedAnimationSet: ID3DXKeyframedAnimationSet. Named animations, each with independent
// scale, rotation and translation key lists, plus callback keys belonging to the whole set.
#pragma once

#include "anim/animation_set.h"
#include "anim/keys.h"
#include "anim/math.h"
#include "base/expected.h"

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace xanim::anim {

class KeyframedAnimationSet final : public AnimationSet {
 public:
  // D3DXCreateKeyframedAnimationSet. `ticks_per_second` must be finite and > 0;
  // `max_animations` (the capacity for RegisterAnimationSRTKeys) must be > 0; every callback key
  // needs a finite time ≥ 0. The callback keys are copied; their number is fixed for the set's
  // life (D3DX allocates them at creation) and their values can be changed with
  // set_callback_key. Fails with an Error whose message starts with "invalid_call: " and says
  // which argument was invalid.
  static Expected<std::shared_ptr<KeyframedAnimationSet>> create(
      std::string name, double ticks_per_second, Playback playback, std::size_t max_animations,
      std::span<const CallbackKey> callback_keys = {});

  // --- ID3DXAnimationSet ----------------------------------------------------------------------
  std::string_view name() const override { return name_; }
  double period_s() const override { return period_ticks_ / ticks_per_second_; }
  double periodic_position_s(double position_s) const override;
  std::size_t animation_count() const override { return animations_.size(); }
  D3dxStatus animation_index(std::string_view name, std::size_t* index) const override;
  D3dxStatus animation_name(std::size_t index, std::string_view* name) const override;
  // SEMANTICS 1.4: per channel, clamp outside the keys, lerp (S, T) or shortest-arc slerp (R)
  // between the keys found by binary search; a channel without keys gives its identity
  // component; equal key times give a step. The rotation written is the conjugate of the
  // interpolated stored quaternion (SEMANTICS 1.5).
  D3dxStatus sample_srt(double periodic_position_s, std::size_t animation, Srt* out) const override;
  D3dxStatus sample_srt_hinted(double periodic_position_s, std::size_t animation, Srt* out,
                               SampleHint* hint) const override;
  void sample_many(double periodic_position_s, std::span<const std::int64_t> animations,
                   std::span<Srt> out, std::span<SampleHint> hints,
                   std::span<std::uint8_t> valid) const override;
  D3dxStatus next_callback(double position_s, CallbackSearch flags, double* callback_position_s,
                           void** payload) const override;
  D3dxStatus next_callback_occurrence(CallbackCursor from, Direction direction,
                                      CallbackOccurrence* out) const override;
  double reset_position_s(double position_s) const override;
  std::uint64_t layout_revision() const override { return layout_revision_; }

  // --- Properties -------------------------------------------------------------------------------
  Playback playback() const { return playback_; }
  // Not in D3DX (playback is fixed at creation there); scene files set it (SEMANTICS 1.7).
  void set_playback(Playback playback) { playback_ = playback; }
  double ticks_per_second() const { return ticks_per_second_; }  // GetSourceTicksPerSecond
  double period_ticks() const { return period_ticks_; }
  std::size_t max_animations() const { return max_animations_; }

  // --- Animations (section 10.6.1) --------------------------------------------------------------

  // RegisterAnimationSRTKeys. Any list may be empty. Keys are copied and sorted by time (stable:
  // equal times keep their order). Rotation keys are in the stored convention (keys.h).
  // invalid_call when the set is at capacity, `name` is already used by another animation, or a
  // key has a non-finite or negative time or a non-finite value. *index (optional) receives the
  // new animation's index, which is the previous animation_count().
  D3dxStatus register_animation_srt_keys(std::string_view name, std::span<const VectorKey> scale,
                                         std::span<const QuaternionKey> rotation,
                                         std::span<const VectorKey> translation,
                                         std::size_t* index = nullptr);

  // UnregisterAnimation: removes it; later animations move down one index.
  D3dxStatus unregister_animation(std::size_t animation);

  // GetNum{Scale,Rotation,Translation}Keys. 0 for an index out of range (as a UINT return can't
  // fail).
  std::size_t scale_key_count(std::size_t animation) const;
  std::size_t rotation_key_count(std::size_t animation) const;
  std::size_t translation_key_count(std::size_t animation) const;

  // Get{Scale,Rotation,Translation}Keys: copies every key into `out`, which must hold at least
  // the key count (extra entries are left untouched). invalid_call otherwise.
  D3dxStatus get_scale_keys(std::size_t animation, std::span<VectorKey> out) const;
  D3dxStatus get_rotation_keys(std::size_t animation, std::span<QuaternionKey> out) const;
  D3dxStatus get_translation_keys(std::size_t animation, std::span<VectorKey> out) const;

  // Read-only views of the same keys (valid until the set is edited or destroyed).
  std::span<const VectorKey> scale_keys(std::size_t animation) const;
  std::span<const QuaternionKey> rotation_keys(std::size_t animation) const;
  std::span<const VectorKey> translation_keys(std::size_t animation) const;

  // Get{Scale,Rotation,Translation}Key: one key by index. invalid_call on a bad index or null out.
  D3dxStatus get_scale_key(std::size_t animation, std::size_t key, VectorKey* out) const;
  D3dxStatus get_rotation_key(std::size_t animation, std::size_t key, QuaternionKey* out) const;
  D3dxStatus get_translation_key(std::size_t animation, std::size_t key, VectorKey* out) const;

  // Set{Scale,Rotation,Translation}Key: replaces an existing key. The new time must keep the list
  // sorted (between its neighbours' times, inclusive) so that indices stay meaningful;
  // invalid_call otherwise, and for a bad index or a non-finite value.
  D3dxStatus set_scale_key(std::size_t animation, std::size_t key, const VectorKey& value);
  D3dxStatus set_rotation_key(std::size_t animation, std::size_t key, const QuaternionKey& value);
  D3dxStatus set_translation_key(std::size_t animation, std::size_t key, const VectorKey& value);

  // Unregister{Scale,Rotation,Translation}Key: removes one key; later keys move down one index.
  D3dxStatus unregister_scale_key(std::size_t animation, std::size_t key);
  D3dxStatus unregister_rotation_key(std::size_t animation, std::size_t key);
  D3dxStatus unregister_translation_key(std::size_t animation, std::size_t key);

  // --- Callback keys (section 10.10.4) ----------------------------------------------------------
  std::size_t callback_key_count() const { return callback_keys_.size(); }
  D3dxStatus get_callback_keys(std::span<CallbackKey> out) const;
  D3dxStatus get_callback_key(std::size_t key, CallbackKey* out) const;
  // Any finite time ≥ 0 (it may move the key past others and change the period).
  D3dxStatus set_callback_key(std::size_t key, const CallbackKey& value);

 private:
  // The slerp between rotation keys i and i + 1, prepared when the keys change.
  using Arc = SlerpArc;  // rotation keys i and i + 1 (prepare_arcs)
  struct Animation {
    std::string name;
    std::vector<VectorKey> scale;
    std::vector<QuaternionKey> rotation;
    std::vector<VectorKey> translation;
    std::vector<Arc> arcs;  // rotation.size() − 1 entries
  };
  static void prepare_arcs(Animation& a);
  D3dxStatus sample(double periodic_position_s, std::size_t animation, Srt* out,
                    SampleHint* hint) const;
  static Quat sample_rotation(const Animation& a, double t, std::uint32_t* hint);

  KeyframedAnimationSet(std::string name, double ticks_per_second, Playback playback,
                        std::size_t max_animations, std::span<const CallbackKey> callback_keys);

  void on_keys_changed();
  void on_callbacks_changed();
  D3dxStatus find_occurrence(CallbackCursor from, Direction direction,
                             CallbackOccurrence* out) const;

  std::string name_;
  double ticks_per_second_;
  Playback playback_;
  std::size_t max_animations_;
  std::vector<Animation> animations_;
  std::vector<CallbackKey> callback_keys_;
  // Callback keys sorted by (time, index), in seconds, for occurrence searches.
  struct SortedCallback {
    double time_s;
    void* payload;
  };
  std::vector<SortedCallback> sorted_callbacks_;
  double period_ticks_ = 0.0;
  std::uint64_t layout_revision_ = 0;
};

}  // namespace xanim::anim
