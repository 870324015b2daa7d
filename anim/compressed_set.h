// SPDX-License-Identifier: MIT
//
// Compressed animation sets: ID3DXKeyframedAnimationSet::Compress and
// ID3DXCompressedAnimationSet (D3DXCreateCompressedAnimationSet). D3DX keeps the buffer's format
// and the meaning of "lossiness" private; here both are defined (docs/compressed-animation-
// format.md) so that a user can trust them:
//
// - The bound. Compression holds a world-space error bound, measured as compression_error.h
//   measures it (virtual vertices at a shell distance from each joint, at every key time of the
//   original and three times between each two, so four times the key rate). With a hierarchy
//   the bound holds for the world pose of every frame (errors accumulate down each chain, and
//   the compressor splits its budget down the chain); without one (the SDK passes NULL) for
//   each animation's local transform.
// - Lossiness L in [0, 1] maps to the bound L × H / 200 in model units (H = model_size: the
//   largest bind-pose extent), so 0.8 lets a vertex at the shell distance move by 0.4 % of the
//   model's size and 0 is lossless (every key kept, stored as 32-bit floats: the keyframed
//   set's poses within float rounding). An explicit bound in model units may be given instead.
// - The compressed set keeps a subset of the original's key times per channel; what it keeps
//   and the bits per value are chosen against the bound. Constant channels are stored once,
//   channels at the identity not at all; rotations store the largest-magnitude component's
//   index and the other three, so reconstruction keeps its precision near w = 0.
#pragma once

#include "anim/animation_set.h"
#include "anim/frame_hierarchy.h"
#include "anim/keyframed_set.h"
#include "anim/keys.h"
#include "base/expected.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace xanim::anim {

// D3DXCOMPRESSION_FLAGS. `strong` (D3DXCOMPRESS_STRONG) searches harder for the same bound:
// slower, never more bytes than `standard` (D3DXCOMPRESS_DEFAULT).
enum class CompressFlags : unsigned { standard = 0, strong = 1 };

// What the compressed set must stay within.
struct CompressTarget {
  enum class Kind { lossiness, model_units };
  Kind kind = Kind::lossiness;
  // Lossiness in [0, 1], or the bound in model units (finite, ≥ 0; 0 = lossless).
  double value = 0.0;
  // The virtual vertices' distance from each joint, model units; 0 = default_shell_distance(H).
  double shell_distance = 0.0;

  static CompressTarget lossiness(double l) { return {Kind::lossiness, l, 0.0}; }
  static CompressTarget error(double model_units, double shell = 0.0) {
    return {Kind::model_units, model_units, shell};
  }
};

// The bound in model units that a lossiness maps to, for a model of size H (see above).
inline constexpr double kBoundPerLossinessAndModelSize = 1.0 / 200.0;
inline double lossiness_bound(double lossiness, double model_size) {
  return lossiness * model_size * kBoundPerLossinessAndModelSize;
}

// The bound and shell distance `target` resolves to for this set and hierarchy (model units).
struct ResolvedTarget {
  double bound = 0.0;
  double shell_distance = 0.0;
  double model_size = 0.0;
};
Expected<ResolvedTarget> resolve_target(const KeyframedAnimationSet& set,
                                        const FrameHierarchy* hierarchy,
                                        const CompressTarget& target);

// ID3DXKeyframedAnimationSet::Compress: the compressed buffer (format version
// kCompressedFormatVersion) for `set`, holding the target's bound at every grid time. The
// hierarchy (optional, not kept) binds animations to frames by name, as the controller does.
// Callback keys are not in the buffer (D3DX passes them again to create_compressed_set), nor
// are the name, tick rate and playback. An error ("invalid_call: ...") for a lossiness outside
// [0, 1], a negative or non-finite bound or shell distance, or an unknown flag.
Expected<std::vector<std::byte>> compress(const KeyframedAnimationSet& set, CompressFlags flags,
                                          const CompressTarget& target,
                                          const FrameHierarchy* hierarchy = nullptr);

inline constexpr std::uint32_t kCompressedFormatVersion = 1;

class CompressedAnimationSet;

// D3DXCreateCompressedAnimationSet. The buffer is copied. `ticks_per_second` finite and > 0;
// callback keys need finite times ≥ 0 (copied, as KeyframedAnimationSet::create takes them).
// A buffer that is not a version-kCompressedFormatVersion buffer, or is damaged (truncated,
// flipped bits, counts or offsets out of range) is an error ("invalid_call: compressed animation
// set \"NAME\": ..." saying what and at which byte), never undefined behaviour.
Expected<std::shared_ptr<CompressedAnimationSet>> create_compressed_set(
    std::string name, double ticks_per_second, Playback playback, std::span<const std::byte> buffer,
    std::span<const CallbackKey> callback_keys = {});

// compress, then create_compressed_set with `set`'s name, tick rate, playback and callback keys:
// what the SDK's MultiAnimation sample does per clip, in one call.
Expected<std::shared_ptr<CompressedAnimationSet>> compress_set(
    const KeyframedAnimationSet& set, CompressFlags flags, const CompressTarget& target,
    const FrameHierarchy* hierarchy = nullptr);

// The set's keys as the issue counts "raw" bytes: every S, R, T key as a 4-byte time and a
// 12-, 16- or 12-byte value.
std::size_t raw_key_bytes(const KeyframedAnimationSet& set);

class CompressedAnimationSet final : public AnimationSet {
 public:
  // --- ID3DXAnimationSet ----------------------------------------------------------------------
  std::string_view name() const override { return name_; }
  // As KeyframedAnimationSet: the latest key time of the original (stored in the buffer, so
  // removed trailing keys do not shorten it) or callback key, over ticks_per_second.
  double period_s() const override { return period_ticks_ / ticks_per_second_; }
  double periodic_position_s(double position_s) const override;
  std::size_t animation_count() const override { return animations_.size(); }
  D3dxStatus animation_index(std::string_view name, std::size_t* index) const override;
  D3dxStatus animation_name(std::size_t index, std::string_view* name) const override;
  // SEMANTICS 1.4 over the kept keys (clamp outside them, lerp S and T, shortest-arc slerp R,
  // conjugate on output), values decoded from the buffer. Pure, no allocation.
  D3dxStatus sample_srt(double periodic_position_s, std::size_t animation, Srt* out) const override;
  D3dxStatus sample_srt_hinted(double periodic_position_s, std::size_t animation, Srt* out,
                               SampleHint* hint) const override;
  D3dxStatus next_callback(double position_s, CallbackSearch flags, double* callback_position_s,
                           void** payload) const override;
  D3dxStatus next_callback_occurrence(CallbackCursor from, Direction direction,
                                      CallbackOccurrence* out) const override;
  double reset_position_s(double position_s) const override;

  // --- ID3DXCompressedAnimationSet ------------------------------------------------------------
  Playback playback() const { return playback_; }                       // GetPlaybackType
  double ticks_per_second() const { return ticks_per_second_; }         // GetSourceTicksPerSecond
  std::span<const std::byte> compressed_data() const { return data_; }  // GetCompressedData
  std::size_t callback_key_count() const { return callback_keys_.size(); }  // GetNumCallbackKeys
  D3dxStatus get_callback_keys(std::span<CallbackKey> out) const;           // GetCallbackKeys
  std::span<const CallbackKey> callback_keys() const { return callback_keys_; }

  // --- Ours -----------------------------------------------------------------------------------
  double period_ticks() const { return period_ticks_; }
  // The kept keys per channel (0 for an index out of range).
  std::size_t scale_key_count(std::size_t animation) const;
  std::size_t rotation_key_count(std::size_t animation) const;
  std::size_t translation_key_count(std::size_t animation) const;
  // A keyframed set with the kept keys and their decoded values (the same name, tick rate,
  // playback and callback keys): it samples as this set does within float rounding, and is what
  // `xanim compress` writes. The period is kept: a callback-less set whose last keys were
  // removed gets no shorter (its last kept key is always the original's last key time).
  Expected<std::shared_ptr<KeyframedAnimationSet>> to_keyframed() const;

  // The decoded layout of the buffer (not API: what sampling reads).
  struct Channel {
    enum class Mode : std::uint8_t { identity, constant, quantized, raw };
    Mode mode = Mode::identity;
    bool per_key_code = false;     // rotation: each key has its own largest-component code
    std::uint8_t code = 0;         // rotation, else: largest index (bits 0-1), its sign (bit 2)
    std::uint8_t slot_bits = 0;    // rotation with per-key codes: each stored component's slot
    std::uint8_t bits[4] = {};     // per component (vector x, y, z; rotation w, x, y, z)
    std::uint32_t key_begin = 0;   // first kept key time, into key_times_
    std::uint32_t key_count = 0;   // kept keys (constant: 1, identity: 0)
    std::uint32_t key_bits = 0;    // bits per key in bits_
    std::uint64_t bit_offset = 0;  // key 0's value in bits_
    std::uint32_t arc_begin = 0;   // rotation: first key pair, into arcs_
    double base[4] = {};           // quantized: value = base + q × step, per component
    double step[4] = {};
    double constant[4] = {};  // constant: x, y, z (vector) or w, x, y, z (rotation)
  };
  struct Animation {
    std::string name;
    Channel scale, rotation, translation;
  };

 private:
  friend Expected<std::shared_ptr<CompressedAnimationSet>> create_compressed_set(
      std::string, double, Playback, std::span<const std::byte>, std::span<const CallbackKey>);
  CompressedAnimationSet() = default;
  Vec3 sample_vector(const Channel& c, double t, std::uint32_t* hint) const;
  Quat sample_rotation(const Channel& c, double t, std::uint32_t* hint) const;
  Quat decode_rotation(const Channel& c, std::uint32_t key) const;
  Vec3 decode_vector(const Channel& c, std::uint32_t key) const;

  std::string name_;
  double ticks_per_second_ = 1.0;
  Playback playback_ = Playback::loop;
  std::vector<std::byte> data_;      // the buffer as given
  std::vector<std::uint64_t> bits_;  // its packed values, padded for 64-bit reads
  std::vector<Animation> animations_;
  std::vector<double> key_times_;  // every channel's kept key times, ticks
  using Arc = SlerpArc;            // the slerp between kept rotation keys i and i + 1
  std::vector<Arc> arcs_;
  std::vector<CallbackKey> callback_keys_;
  // The callback keys and the period in a keyframed set of no visible animation: callback
  // searches and periodic positions are exactly the keyframed set's.
  std::shared_ptr<KeyframedAnimationSet> timing_;
  double period_ticks_ = 0.0;
};

}  // namespace xanim::anim
