// SPDX-License-Identifier: MIT
//
// The pieces of the compressed-set buffer format (docs/compressed-animation-format.md) that the
// writer (compress.cpp) and the reader (compressed_set.cpp) must agree on bit for bit: the bit
// order, the CRC, and how a quantized component or a rotation is reconstructed. Private to anim/.
#pragma once

#include "anim/math.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

namespace xanim::anim::format {

inline constexpr std::array<std::uint8_t, 4> kMagic = {'X', 'A', 'C', 'S'};
// magic, version, byte size, CRC-32: the fixed part before the bit stream.
inline constexpr std::size_t kHeaderBytes = 16;
inline constexpr std::size_t kCrcOffset = 12;

// Channel modes (2 bits).
inline constexpr unsigned kModeIdentity = 0;
inline constexpr unsigned kModeConstant = 1;
inline constexpr unsigned kModeQuantized = 2;
inline constexpr unsigned kModeRaw = 3;

// Widest quantized component; wider needs are stored raw (32-bit floats).
inline constexpr unsigned kMaxQuantizedBits = 24;
// A rotation's three smaller components lie in [−1/√2, 1/√2].
inline constexpr double kSmallestThreeLimit = 0.70710678118654752440;
// Rotation ranges are stored as 16-bit fractions of [−1, 1].
inline constexpr double kRangeUnits = 65535.0;

// CRC-32 (IEEE 802.3, reflected, as zlib's crc32).
inline std::uint32_t crc32(std::span<const std::byte> data) {
  static const std::array<std::uint32_t, 256> kTable = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::byte b : data) c = kTable[(c ^ static_cast<std::uint8_t>(b)) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

// Bits are packed least significant first: bit i of the stream is bit (i mod 8) of byte i / 8.
class BitWriter {
 public:
  void write(std::uint64_t value, unsigned bits) {
    for (unsigned i = 0; i < bits; ++i) {
      if ((bit_count_ & 7U) == 0) bytes_.push_back(std::byte{0});
      if (((value >> i) & 1U) != 0) {
        bytes_.back() |= static_cast<std::byte>(1U << (bit_count_ & 7U));
      }
      ++bit_count_;
    }
  }
  void write_f32(float v) { write(std::bit_cast<std::uint32_t>(v), 32); }
  void write_f64(double v) { write(std::bit_cast<std::uint64_t>(v), 64); }
  std::uint64_t bit_count() const { return bit_count_; }
  std::vector<std::byte>& bytes() { return bytes_; }

 private:
  std::vector<std::byte> bytes_;
  std::uint64_t bit_count_ = 0;
};

// Reads a bounded bit stream: reading past its end sets failed() and returns 0, so a damaged
// buffer turns into an error at the next check, never into a read outside it.
class BitReader {
 public:
  explicit BitReader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  std::uint64_t read(unsigned bits) {
    if (bits > 64 || remaining() < bits) {
      failed_ = true;
      pos_ = bytes_.size() * 8;
      return 0;
    }
    std::uint64_t v = 0;
    for (unsigned i = 0; i < bits; ++i, ++pos_) {
      const auto byte = static_cast<std::uint8_t>(bytes_[pos_ >> 3]);
      v |= static_cast<std::uint64_t>((byte >> (pos_ & 7U)) & 1U) << i;
    }
    return v;
  }
  float read_f32() { return std::bit_cast<float>(static_cast<std::uint32_t>(read(32))); }
  double read_f64() { return std::bit_cast<double>(read(64)); }
  bool skip(std::uint64_t bits) {
    if (remaining() < bits) {
      failed_ = true;
      pos_ = bytes_.size() * 8;
      return false;
    }
    pos_ += bits;
    return true;
  }
  std::uint64_t position() const { return pos_; }
  std::uint64_t remaining() const { return bytes_.size() * 8 - pos_; }
  bool failed() const { return failed_; }

 private:
  std::span<const std::byte> bytes_;
  std::uint64_t pos_ = 0;
  bool failed_ = false;
};

// Reads `bits` (≤ 32) at bit `pos` of a word array padded by one word: the sampling path.
inline std::uint32_t read_packed(const std::uint64_t* words, std::uint64_t pos, unsigned bits) {
  const std::uint64_t w = pos >> 6;
  const unsigned shift = static_cast<unsigned>(pos & 63U);
  // The next word's low bits, shifted in two steps so that shift = 0 needs no branch.
  const std::uint64_t v = (words[w] >> shift) | ((words[w + 1] << 1) << (63 - shift));
  return static_cast<std::uint32_t>(v & ((std::uint64_t{1} << bits) - 1));
}

// Bits needed to hold values 0..n (0 for n = 0).
inline unsigned bits_for(std::uint64_t n) {
  return n == 0 ? 0U : static_cast<unsigned>(std::bit_width(n));
}

// A quantized component: b = 0 → the midpoint of [lo, hi]; else lo + q (hi − lo) / (2^b − 1).
inline double dequantize(std::uint32_t q, unsigned bits, double lo, double step) {
  return bits == 0 ? lo : lo + static_cast<double>(q) * step;
}
// The (lo, step) pair dequantize takes, from the stored range.
inline void quantization(double lo, double hi, unsigned bits, double* base, double* step) {
  if (bits == 0) {
    *base = 0.5 * (lo + hi);
    *step = 0.0;
  } else {
    *base = lo;
    *step = (hi - lo) / static_cast<double>((std::uint64_t{1} << bits) - 1);
  }
}
inline std::uint32_t quantize(double v, unsigned bits, double lo, double step) {
  if (bits == 0 || !(step > 0.0)) return 0;
  const double maxq = static_cast<double>((std::uint64_t{1} << bits) - 1);
  const double q = std::nearbyint((v - lo) / step);
  return static_cast<std::uint32_t>(std::clamp(q, 0.0, maxq));
}

// A 16-bit range end over [−1, 1] (rotation components).
inline double range_value(std::uint32_t units) {
  return -1.0 + 2.0 * static_cast<double>(units) / kRangeUnits;
}

// Smallest three: the rotation from its three smaller components (in index order, skipping
// `largest`) and the code (largest index in bits 0-1, bit 2 set when that component is
// negative). The largest is rebuilt from the unit norm; it is ≥ 1/2 in magnitude, where the
// square root loses nothing, which is why the largest and not w is dropped. Components are
// w, x, y, z = 0..3.
inline Quat rotation_from_three(unsigned code, const double c[3]) {
  const unsigned largest = code & 3U;
  const double rest = 1.0 - (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  double big = std::sqrt(rest > 0.0 ? rest : 0.0);
  if ((code & 4U) != 0) big = -big;
  double q[4];
  unsigned k = 0;
  for (unsigned i = 0; i < 4; ++i) q[i] = i == largest ? big : c[k++];
  return Quat(q[0], q[1], q[2], q[3]);
}

inline double component(const Quat& q, unsigned i) {
  return i == 0 ? q.w : i == 1 ? q.x : i == 2 ? q.y : q.z;
}

}  // namespace xanim::anim::format
