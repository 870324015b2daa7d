// SPDX-License-Identifier: MIT
#include "anim/compressed_set.h"

#include "anim/internal/animation_lookup.h"
#include "anim/internal/compressed_format.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>
#include <unordered_set>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace xanim::anim {

namespace {

using format::BitReader;

bool valid_time(double ticks) {
  return std::isfinite(ticks) && ticks >= 0.0;
}

// The interval [i, i + 1] of `times` (n ≥ 2) holding t strictly inside the keys, exactly as
// KeyframedAnimationSet finds it: the hint is checked first, then its successor, then a binary
// search; equal times resolve to the later key (a step).
std::size_t find_interval(const double* times, std::size_t n, double t, std::uint32_t* hint) {
  if (hint != nullptr) {
    const std::size_t c = *hint;
    if (c + 1 < n && times[c] <= t) {
      if (t < times[c + 1]) return c;
      if (c + 2 < n && t < times[c + 2]) {
        *hint = static_cast<std::uint32_t>(c + 1);
        return c + 1;
      }
    }
  }
  const double* after = std::upper_bound(times, times + n, t);
  const auto i = static_cast<std::size_t>(after - times) - 1;
  if (hint != nullptr) *hint = static_cast<std::uint32_t>(i);
  return i;
}

// √x for x ≥ 0: the square-root instruction alone (std::sqrt adds a branch for errno on
// negative input, on the sampling path).
inline double sqrt_non_negative(double x) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_sqrt_sd(_mm_setzero_pd(), _mm_set_sd(x)));
#else
  return std::sqrt(x);
#endif
}

// The parser's state: every read goes through `r`, and `fail` turns the first problem into the
// one error the caller sees, naming the byte where it was found.
struct Parser {
  BitReader r;
  std::string where;
  std::string problem;

  bool fail(const std::string& what) {
    if (problem.empty()) {
      problem = what + " (at byte " + std::to_string(format::kHeaderBytes + r.position() / 8) + ")";
    }
    return false;
  }
  bool truncated() { return fail("the buffer ends inside its data"); }
  bool ok() const { return problem.empty() && !r.failed(); }
};

const char* channel_name(int c) {
  return c == 0 ? "scale" : c == 1 ? "rotation" : "translation";
}

}  // namespace

Expected<std::shared_ptr<CompressedAnimationSet>> create_compressed_set(
    std::string name, double ticks_per_second, Playback playback, std::span<const std::byte> buffer,
    std::span<const CallbackKey> callback_keys) {
  const std::string where = "invalid_call: compressed animation set \"" + name + "\": ";
  if (!std::isfinite(ticks_per_second) || !(ticks_per_second > 0.0)) {
    return unexpected(where + "ticks per second must be finite and > 0, got " +
                      std::to_string(ticks_per_second));
  }
  if (playback != Playback::loop && playback != Playback::once && playback != Playback::pingpong) {
    return unexpected(where + "unknown playback " + std::to_string(static_cast<int>(playback)));
  }
  for (std::size_t i = 0; i < callback_keys.size(); ++i) {
    if (!valid_time(callback_keys[i].time_ticks)) {
      return unexpected(where + "callback key " + std::to_string(i) +
                        " has a negative or non-finite time");
    }
  }

  // --- The fixed header: what the buffer is, before trusting a bit of the rest. ---------------
  if (buffer.size() < format::kHeaderBytes) {
    return unexpected(where + "the buffer has " + std::to_string(buffer.size()) +
                      " bytes, fewer than the " + std::to_string(format::kHeaderBytes) +
                      "-byte header: not a compressed animation buffer");
  }
  auto u32_at = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(buffer[at + i])) << (8 * i);
    }
    return v;
  };
  for (std::size_t i = 0; i < 4; ++i) {
    if (static_cast<std::uint8_t>(buffer[i]) != format::kMagic[i]) {
      return unexpected(where +
                        "the buffer does not start with \"XACS\": not a compressed "
                        "animation buffer");
    }
  }
  const std::uint32_t version = u32_at(4);
  if (version != kCompressedFormatVersion) {
    return unexpected(where + "the buffer is format version " + std::to_string(version) +
                      "; this build reads version " + std::to_string(kCompressedFormatVersion));
  }
  const std::uint32_t size = u32_at(8);
  if (size != buffer.size()) {
    return unexpected(where + "the buffer says it has " + std::to_string(size) + " bytes but has " +
                      std::to_string(buffer.size()) + (size > buffer.size() ? " (truncated)" : ""));
  }
  std::vector<std::byte> zeroed(buffer.begin(), buffer.end());
  for (std::size_t i = 0; i < 4; ++i) zeroed[format::kCrcOffset + i] = std::byte{0};
  if (format::crc32(zeroed) != u32_at(format::kCrcOffset)) {
    return unexpected(where + "the buffer's CRC-32 does not match its bytes (damaged)");
  }

  std::shared_ptr<CompressedAnimationSet> set(new CompressedAnimationSet());
  set->name_ = std::move(name);
  set->ticks_per_second_ = ticks_per_second;
  set->playback_ = playback;
  set->data_.assign(buffer.begin(), buffer.end());
  set->callback_keys_.assign(callback_keys.begin(), callback_keys.end());
  // The words sampling reads, plus one so that a two-word read at the end stays inside.
  set->bits_.assign(buffer.size() / 8 + 2, 0);
  for (std::size_t i = 0; i < buffer.size(); ++i) {
    set->bits_[i / 8] |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(buffer[i]))
                         << (8 * (i % 8));
  }

  Parser p{BitReader(buffer.subspan(format::kHeaderBytes)), where, {}};
  BitReader& r = p.r;
  auto error = [&]() { return unexpected(where + p.problem); };

  // --- Times ------------------------------------------------------------------------------------
  const double period_ticks = r.read_f64();
  const auto animation_count = static_cast<std::uint32_t>(r.read(32));
  const auto time_count = static_cast<std::uint32_t>(r.read(32));
  if (r.failed()) return p.truncated(), error();
  if (!valid_time(period_ticks)) return p.fail("the period is negative or not finite"), error();
  // Every animation takes at least 6 bits, every time at least one: counts beyond what the
  // buffer can hold are damage, caught before anything is sized by them.
  if (static_cast<std::uint64_t>(animation_count) * 6 > r.remaining() ||
      time_count > r.remaining()) {
    return p.fail("counts larger than the buffer can hold"), error();
  }
  std::vector<double> times(time_count);
  const bool integral = r.read(1) != 0;
  if (time_count > 0) {
    if (integral) {
      double t = static_cast<double>(r.read(32));
      const auto delta_bits = static_cast<unsigned>(r.read(6));
      if (delta_bits > 32) return p.fail("a time delta wider than 32 bits"), error();
      times[0] = t;
      for (std::uint32_t i = 1; i < time_count && !r.failed(); ++i) {
        t += static_cast<double>(r.read(delta_bits)) + 1.0;
        times[i] = t;
      }
    } else {
      for (std::uint32_t i = 0; i < time_count && !r.failed(); ++i) {
        times[i] = r.read_f64();
        if (!valid_time(times[i]) || (i > 0 && !(times[i] > times[i - 1]))) {
          return p.fail("key times are not finite, ≥ 0 and increasing"), error();
        }
      }
    }
    if (r.failed()) return p.truncated(), error();
    if (times.back() > period_ticks) return p.fail("a key time lies after the period"), error();
  }

  // --- Animations -------------------------------------------------------------------------------
  set->animations_.resize(animation_count);
  std::unordered_set<std::string> names;
  const unsigned index_bits = format::bits_for(time_count == 0 ? 0 : time_count - 1);
  const auto name_bits = static_cast<unsigned>(r.read(5));
  const unsigned char_bits = r.read(1) != 0 ? 7 : 8;
  if (name_bits > 16) return p.fail("name lengths wider than 16 bits"), error();
  for (std::uint32_t a = 0; a < animation_count; ++a) {
    CompressedAnimationSet::Animation& anim = set->animations_[a];
    const auto shared = static_cast<std::size_t>(r.read(name_bits));
    const auto rest = static_cast<std::size_t>(r.read(name_bits));
    const std::string& previous = a == 0 ? std::string() : set->animations_[a - 1].name;
    if (shared > previous.size())
      return p.fail("a name shares more than its predecessor has"), error();
    if (r.remaining() < rest * char_bits) return p.truncated(), error();
    anim.name = previous.substr(0, shared);
    for (std::size_t i = 0; i < rest; ++i)
      anim.name.push_back(static_cast<char>(r.read(char_bits)));
    if (!names.insert(anim.name).second) {
      return p.fail("two animations are named \"" + anim.name + "\""), error();
    }
    for (int c = 0; c < 3; ++c) {
      const bool rotation = c == 1;
      CompressedAnimationSet::Channel& ch =
          c == 0 ? anim.scale : (rotation ? anim.rotation : anim.translation);
      const std::string what =
          "animation " + std::to_string(a) + " (\"" + anim.name + "\") " + channel_name(c);
      const auto mode = static_cast<unsigned>(r.read(2));
      if (mode == format::kModeIdentity) {
        ch.mode = CompressedAnimationSet::Channel::Mode::identity;
        continue;
      }
      if (mode == format::kModeConstant) {
        ch.mode = CompressedAnimationSet::Channel::Mode::constant;
        ch.key_count = 1;
        if (!rotation) {
          for (int i = 0; i < 3; ++i) ch.constant[i] = r.read_f32();
        } else {
          const auto code = static_cast<unsigned>(r.read(3));
          const auto bits = static_cast<unsigned>(r.read(5));
          if (bits == 0 || bits > format::kMaxQuantizedBits) {
            return p.fail(what + ": constant rotation of " + std::to_string(bits) + " bits"),
                   error();
          }
          double base = 0.0;
          double step = 0.0;
          format::quantization(-format::kSmallestThreeLimit, format::kSmallestThreeLimit, bits,
                               &base, &step);
          double three[3];
          for (double& v : three)
            v = format::dequantize(static_cast<std::uint32_t>(r.read(bits)), bits, base, step);
          const Quat q = format::rotation_from_three(code, three);
          ch.constant[0] = q.w;
          ch.constant[1] = q.x;
          ch.constant[2] = q.y;
          ch.constant[3] = q.z;
        }
        if (r.failed()) return p.truncated(), error();
        for (int i = 0; i < 4; ++i) {
          if (!std::isfinite(ch.constant[i])) return p.fail(what + ": a value not finite"), error();
        }
        continue;
      }
      // Keyed channels: which times, then how the values are packed.
      const bool raw = mode == format::kModeRaw;
      ch.mode = raw ? CompressedAnimationSet::Channel::Mode::raw
                    : CompressedAnimationSet::Channel::Mode::quantized;
      const auto count_bits = static_cast<unsigned>(r.read(5));
      const std::uint64_t key_count = r.read(count_bits);
      const bool repeats = r.read(1) != 0;
      const std::uint64_t first = r.read(index_bits);
      const auto gap_bits = static_cast<unsigned>(r.read(5));
      if (r.failed()) return p.truncated(), error();
      if (key_count == 0 || time_count == 0)
        return p.fail(what + ": a keyed channel without keys"), error();
      if (first >= time_count) return p.fail(what + ": a key time index out of range"), error();
      if (gap_bits > 0 && (key_count - 1) > r.remaining() / gap_bits) return p.truncated(), error();
      if (gap_bits == 0 && !repeats && key_count > time_count) {
        return p.fail(what + ": more keys than times"), error();
      }
      if (key_count > 2ULL * time_count) {
        return p.fail(what + ": more than two keys per time"), error();
      }
      if (key_count > 0xFFFFFFFFULL - set->key_times_.size()) {
        return p.fail(what + ": too many keys"), error();
      }
      ch.key_begin = static_cast<std::uint32_t>(set->key_times_.size());
      ch.key_count = static_cast<std::uint32_t>(key_count);
      std::uint64_t index = first;
      set->key_times_.push_back(times[first]);
      std::uint64_t run = 1;  // keys so far at the current time
      for (std::uint64_t k = 1; k < key_count; ++k) {
        const std::uint64_t gap = r.read(gap_bits) + (repeats ? 0 : 1);
        run = gap == 0 ? run + 1 : 1;
        if (run > 2) return p.fail(what + ": more than two keys at one time"), error();
        index += gap;
        if (index >= time_count) {
          return p.fail(what + ": a key time index out of range"), error();
        }
        set->key_times_.push_back(times[index]);
      }
      if (r.failed()) return p.truncated(), error();

      if (raw) {
        const unsigned n = rotation ? 4 : 3;
        for (unsigned i = 0; i < n; ++i) ch.bits[i] = 32;
        ch.key_bits = 32 * n;
      } else if (!rotation) {
        for (int i = 0; i < 3; ++i) {
          const auto bits = static_cast<unsigned>(r.read(5));
          if (bits > format::kMaxQuantizedBits) {
            return p.fail(what + ": a component of " + std::to_string(bits) + " bits"), error();
          }
          ch.bits[i] = static_cast<std::uint8_t>(bits);
          const double lo = r.read_f32();
          const double hi = bits == 0 ? lo : r.read_f32();
          if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) {
            return p.fail(what + ": a value range not finite or reversed"), error();
          }
          format::quantization(lo, hi, bits, &ch.base[i], &ch.step[i]);
          if (bits == 0) ch.base[i] = lo;
          ch.key_bits += bits;
        }
      } else {
        ch.per_key_code = r.read(1) != 0;
        if (!ch.per_key_code) ch.code = static_cast<std::uint8_t>(r.read(3));
        unsigned widest = 0;
        for (unsigned i = 0; i < 4; ++i) {
          if (!ch.per_key_code && i == (ch.code & 3U)) continue;
          const auto bits = static_cast<unsigned>(r.read(5));
          if (bits > format::kMaxQuantizedBits) {
            return p.fail(what + ": a component of " + std::to_string(bits) + " bits"), error();
          }
          ch.bits[i] = static_cast<std::uint8_t>(bits);
          const double lo = format::range_value(static_cast<std::uint32_t>(r.read(16)));
          const double hi =
              bits == 0 ? lo : format::range_value(static_cast<std::uint32_t>(r.read(16)));
          if (!(lo <= hi)) return p.fail(what + ": a value range reversed"), error();
          format::quantization(lo, hi, bits, &ch.base[i], &ch.step[i]);
          if (bits == 0) ch.base[i] = lo;
          widest = std::max(widest, bits);
          if (!ch.per_key_code) ch.key_bits += bits;
        }
        if (ch.per_key_code) {
          ch.slot_bits = static_cast<std::uint8_t>(widest);
          ch.key_bits = 3 + 3 * widest;
        }
      }
      if (r.failed()) return p.truncated(), error();
      // Every key takes at least one bit: what a buffer can make the reader allocate is bounded
      // by its size.
      if (ch.key_bits == 0) return p.fail(what + ": keys of 0 bits"), error();
      ch.bit_offset = format::kHeaderBytes * 8 + r.position();
      if (ch.key_bits > 0 && key_count > r.remaining() / ch.key_bits) {
        return p.truncated(), error();
      }
      r.skip(key_count * ch.key_bits);
    }
  }
  // What is left is the padding to a whole byte, which is zero.
  if (!p.ok()) return p.truncated(), error();
  if (r.remaining() >= 8) return p.fail("bytes after the last animation"), error();
  if (r.read(static_cast<unsigned>(r.remaining())) != 0) {
    return p.fail("padding bits are not zero"), error();
  }

  // --- Decoded checks and the prepared arcs -----------------------------------------------------
  for (std::uint32_t a = 0; a < animation_count; ++a) {
    CompressedAnimationSet::Animation& anim = set->animations_[a];
    for (CompressedAnimationSet::Channel* ch : {&anim.scale, &anim.translation}) {
      if (ch->mode != CompressedAnimationSet::Channel::Mode::raw) continue;
      for (std::uint32_t k = 0; k < ch->key_count; ++k) {
        const Vec3 v = set->decode_vector(*ch, k);
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
          return unexpected(where + "animation " + std::to_string(a) +
                            ": a key value is not finite");
        }
      }
    }
    CompressedAnimationSet::Channel& ch = anim.rotation;
    if (ch.key_count == 0 || ch.mode == CompressedAnimationSet::Channel::Mode::constant) continue;
    ch.arc_begin = static_cast<std::uint32_t>(set->arcs_.size());
    Quat q0 = set->decode_rotation(ch, 0);
    for (std::uint32_t k = 0; k < ch.key_count; ++k) {
      if (!std::isfinite(q0.w) || !std::isfinite(q0.x) || !std::isfinite(q0.y) ||
          !std::isfinite(q0.z)) {
        return unexpected(where + "animation " + std::to_string(a) + ": a key value is not finite");
      }
      if (k + 1 == ch.key_count) break;
      const Quat q1 = set->decode_rotation(ch, k + 1);
      set->arcs_.push_back(prepare_slerp_arc(q0, q1));  // as KeyframedAnimationSet::prepare_arcs
      q0 = q1;
    }
  }
  set->period_ticks_ = period_ticks;

  // Callback searches and periodic positions: a keyframed set holding the callback keys and one
  // hidden key at the period, so the period is what a keyframed set of these keys would have.
  auto timing =
      KeyframedAnimationSet::create(set->name_, ticks_per_second, playback, 1, set->callback_keys_);
  if (!timing) return unexpected(timing.error());
  const VectorKey end{period_ticks, Vec3(1.0)};
  (*timing)->register_animation_srt_keys("", std::span<const VectorKey>(&end, 1), {}, {});
  set->timing_ = std::move(*timing);
  set->period_ticks_ = set->timing_->period_ticks();
  return set;
}

// --- Sampling ---------------------------------------------------------------------------------

// The decoders run twice per channel per sample: no branch on the widths (a 0-bit read is 0, and
// a 0-bit component's base is its value), and the three stored components of a rotation come
// from a table instead of a loop that skips the largest.
[[gnu::always_inline]] inline Vec3 CompressedAnimationSet::decode_vector(const Channel& c,
                                                                         std::uint32_t key) const {
  const std::uint64_t* words = bits_.data();
  const std::uint64_t pos = c.bit_offset + static_cast<std::uint64_t>(key) * c.key_bits;
  if (c.mode == Channel::Mode::raw) {
    return Vec3(std::bit_cast<float>(format::read_packed(words, pos, 32)),
                std::bit_cast<float>(format::read_packed(words, pos + 32, 32)),
                std::bit_cast<float>(format::read_packed(words, pos + 64, 32)));
  }
  const unsigned b0 = c.bits[0];
  const unsigned b1 = c.bits[1];
  return Vec3(c.base[0] + format::read_packed(words, pos, b0) * c.step[0],
              c.base[1] + format::read_packed(words, pos + b0, b1) * c.step[1],
              c.base[2] + format::read_packed(words, pos + b0 + b1, c.bits[2]) * c.step[2]);
}

[[gnu::always_inline]] inline Quat CompressedAnimationSet::decode_rotation(
    const Channel& c, std::uint32_t key) const {
  const std::uint64_t* words = bits_.data();
  std::uint64_t pos = c.bit_offset + static_cast<std::uint64_t>(key) * c.key_bits;
  if (c.mode == Channel::Mode::raw) {
    return Quat(std::bit_cast<float>(format::read_packed(words, pos, 32)),
                std::bit_cast<float>(format::read_packed(words, pos + 32, 32)),
                std::bit_cast<float>(format::read_packed(words, pos + 64, 32)),
                std::bit_cast<float>(format::read_packed(words, pos + 96, 32)));
  }
  static constexpr std::uint8_t kOthers[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  unsigned code = c.code;
  if (c.per_key_code) {
    code = format::read_packed(words, pos, 3);
    pos += 3;
  }
  const std::uint8_t* others = kOthers[code & 3U];
  double v[3];
  for (int j = 0; j < 3; ++j) {
    const unsigned i = others[j];
    const unsigned b = c.per_key_code ? c.slot_bits : c.bits[i];
    v[j] = c.base[i] + format::read_packed(words, pos, b) * c.step[i];
    pos += b;
  }
  // format::rotation_from_three, with the components kept in registers (an array written by
  // index and read back as a quaternion stalls store forwarding).
  const double sum = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  double big = sqrt_non_negative(sum < 1.0 ? 1.0 - sum : 0.0);
  if ((code & 4U) != 0) big = -big;
  switch (code & 3U) {
    case 0:
      return Quat(big, v[0], v[1], v[2]);
    case 1:
      return Quat(v[0], big, v[1], v[2]);
    case 2:
      return Quat(v[0], v[1], big, v[2]);
    default:
      return Quat(v[0], v[1], v[2], big);
  }
}

[[gnu::always_inline]] inline Vec3 CompressedAnimationSet::sample_vector(
    const Channel& c, double t, std::uint32_t* hint) const {
  if (c.mode == Channel::Mode::constant) return Vec3(c.constant[0], c.constant[1], c.constant[2]);
  const double* times = key_times_.data() + c.key_begin;
  const std::uint32_t n = c.key_count;
  if (t <= times[0]) return decode_vector(c, 0);
  if (t >= times[n - 1]) return decode_vector(c, n - 1);
  const auto i = static_cast<std::uint32_t>(find_interval(times, n, t, hint));
  return lerp(decode_vector(c, i), decode_vector(c, i + 1),
              (t - times[i]) / (times[i + 1] - times[i]));
}

[[gnu::always_inline]] inline Quat CompressedAnimationSet::sample_rotation(
    const Channel& c, double t, std::uint32_t* hint) const {
  if (c.mode == Channel::Mode::constant) {
    return Quat(c.constant[0], c.constant[1], c.constant[2], c.constant[3]);
  }
  const double* times = key_times_.data() + c.key_begin;
  const std::uint32_t n = c.key_count;
  if (t <= times[0]) return decode_rotation(c, 0);
  if (t >= times[n - 1]) return decode_rotation(c, n - 1);
  const auto i = static_cast<std::uint32_t>(find_interval(times, n, t, hint));
  const double s = (t - times[i]) / (times[i + 1] - times[i]);
  // The keyframed set's slerp over prepared arcs (KeyframedAnimationSet::sample_rotation).
  const Arc& arc = arcs_[c.arc_begin + i];
  double wa = 1.0 - s;
  double wb = s;
  if (!arc.linear) {
    const Double2 w = sin_quarter_turn2(Double2{(1.0 - s) * arc.theta, s * arc.theta});
    wa = w[0] * arc.inv_sin_theta;
    wb = w[1] * arc.inv_sin_theta;
  }
  wb *= arc.sign;
  const Quat q0 = decode_rotation(c, i);
  const Quat q1 = decode_rotation(c, i + 1);
  return Quat(wa * q0.w + wb * q1.w, wa * q0.x + wb * q1.x, wa * q0.y + wb * q1.y,
              wa * q0.z + wb * q1.z);
}

D3dxStatus CompressedAnimationSet::sample_srt_hinted(double periodic_position_s,
                                                     std::size_t animation, Srt* out,
                                                     SampleHint* hint) const {
  if (animation >= animations_.size() || out == nullptr) return D3dxStatus::invalid_call;
  const Animation& a = animations_[animation];
  const double t = periodic_position_s * ticks_per_second_;
  out->scale = a.scale.mode == Channel::Mode::identity
                   ? Vec3(1.0)
                   : sample_vector(a.scale, t, hint != nullptr ? &hint->scale : nullptr);
  out->translation =
      a.translation.mode == Channel::Mode::identity
          ? Vec3(0.0)
          : sample_vector(a.translation, t, hint != nullptr ? &hint->translation : nullptr);
  // SEMANTICS 1.5: the buffer holds the stored (file) quaternions; GetSRT returns the conjugate.
  out->rotation = a.rotation.mode == Channel::Mode::identity
                      ? Quat(1.0, 0.0, 0.0, 0.0)
                      : glm::conjugate(sample_rotation(
                            a.rotation, t, hint != nullptr ? &hint->rotation : nullptr));
  return D3dxStatus::ok;
}

D3dxStatus CompressedAnimationSet::sample_srt(double periodic_position_s, std::size_t animation,
                                              Srt* out) const {
  return sample_srt_hinted(periodic_position_s, animation, out, nullptr);
}

// --- The rest of the interface ----------------------------------------------------------------

double CompressedAnimationSet::periodic_position_s(double position_s) const {
  return timing_->periodic_position_s(position_s);
}

double CompressedAnimationSet::reset_position_s(double position_s) const {
  return timing_->reset_position_s(position_s);
}

D3dxStatus CompressedAnimationSet::next_callback(double position_s, CallbackSearch flags,
                                                 double* callback_position_s,
                                                 void** payload) const {
  return timing_->next_callback(position_s, flags, callback_position_s, payload);
}

D3dxStatus CompressedAnimationSet::next_callback_occurrence(CallbackCursor from,
                                                            Direction direction,
                                                            CallbackOccurrence* out) const {
  return timing_->next_callback_occurrence(from, direction, out);
}

D3dxStatus CompressedAnimationSet::animation_index(std::string_view name,
                                                   std::size_t* index) const {
  return internal::animation_index_by_name(animations_, name, index);
}

D3dxStatus CompressedAnimationSet::animation_name(std::size_t index, std::string_view* name) const {
  return internal::animation_name_by_index(animations_, index, name);
}

D3dxStatus CompressedAnimationSet::get_callback_keys(std::span<CallbackKey> out) const {
  if (out.size() < callback_keys_.size()) return D3dxStatus::invalid_call;
  std::copy(callback_keys_.begin(), callback_keys_.end(), out.begin());
  return D3dxStatus::ok;
}

std::size_t CompressedAnimationSet::scale_key_count(std::size_t animation) const {
  return animation < animations_.size() ? animations_[animation].scale.key_count : 0;
}
std::size_t CompressedAnimationSet::rotation_key_count(std::size_t animation) const {
  return animation < animations_.size() ? animations_[animation].rotation.key_count : 0;
}
std::size_t CompressedAnimationSet::translation_key_count(std::size_t animation) const {
  return animation < animations_.size() ? animations_[animation].translation.key_count : 0;
}

Expected<std::shared_ptr<KeyframedAnimationSet>> CompressedAnimationSet::to_keyframed() const {
  auto out =
      KeyframedAnimationSet::create(name_, ticks_per_second_, playback_,
                                    std::max<std::size_t>(animations_.size(), 1), callback_keys_);
  if (!out) return out;
  KeyframedAnimationSet& set = **out;
  // A constant channel's one key sits at the period: sampling clamps to it everywhere, and the
  // period stays what it was.
  const double end = period_ticks_;
  // Keyed channels keep their first and last original keys, so only a set whose every channel
  // is at the identity could come out shorter: one identity scale key at the end keeps it.
  const bool all_identity =
      std::all_of(animations_.begin(), animations_.end(), [](const Animation& a) {
        return a.scale.mode == Channel::Mode::identity &&
               a.rotation.mode == Channel::Mode::identity &&
               a.translation.mode == Channel::Mode::identity;
      });
  for (const Animation& a : animations_) {
    std::vector<VectorKey> scale;
    std::vector<QuaternionKey> rotation;
    std::vector<VectorKey> translation;
    auto vectors = [&](const Channel& c, std::vector<VectorKey>& keys) {
      if (c.mode == Channel::Mode::constant) {
        keys.push_back({end, Vec3(c.constant[0], c.constant[1], c.constant[2])});
      } else if (c.mode != Channel::Mode::identity) {
        for (std::uint32_t k = 0; k < c.key_count; ++k) {
          keys.push_back({key_times_[c.key_begin + k], decode_vector(c, k)});
        }
      }
    };
    vectors(a.scale, scale);
    vectors(a.translation, translation);
    if (all_identity && &a == &animations_.front() && end > 0.0) scale.push_back({end, Vec3(1.0)});
    const Channel& r = a.rotation;
    if (r.mode == Channel::Mode::constant) {
      rotation.push_back({end, Quat(r.constant[0], r.constant[1], r.constant[2], r.constant[3])});
    } else if (r.mode != Channel::Mode::identity) {
      for (std::uint32_t k = 0; k < r.key_count; ++k) {
        rotation.push_back({key_times_[r.key_begin + k], decode_rotation(r, k)});
      }
    }
    if (set.register_animation_srt_keys(a.name, scale, rotation, translation) != D3dxStatus::ok) {
      return unexpected("invalid_call: compressed animation set \"" + name_ + "\": animation \"" +
                        a.name + "\" cannot be registered");
    }
  }
  return out;
}

std::size_t raw_key_bytes(const KeyframedAnimationSet& set) {
  std::size_t bytes = 0;
  for (std::size_t a = 0; a < set.animation_count(); ++a) {
    bytes += set.scale_key_count(a) * 16 + set.rotation_key_count(a) * 20 +
             set.translation_key_count(a) * 16;
  }
  return bytes;
}

}  // namespace xanim::anim
