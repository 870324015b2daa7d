// SPDX-License-Identifier: MIT
// Counter-based random numbers and stratified sample patterns for the renderer.
//
// Everything here is a pure function of its arguments: the renderer derives every random
// number from (seed, frame, pixel, sample index, dimension), never from a thread or a running
// generator, so an image does not depend on thread count or tile order.
#pragma once

#include <bit>
#include <cstdint>

namespace xanim::render::sampling {

// A 32-bit integer hash with good avalanche (xor-shift-multiply rounds).
constexpr uint32_t hash(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// Hash of a sequence: folds each value into the running state.
constexpr uint32_t hash(uint32_t a, uint32_t b) {
  return hash(a ^ (hash(b) + 0x9e3779b9u + (a << 6) + (a >> 2)));
}
constexpr uint32_t hash(uint32_t a, uint32_t b, uint32_t c) {
  return hash(hash(a, b), c);
}
constexpr uint32_t hash(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  return hash(hash(a, b, c), d);
}

// Maps 32 random bits to a float in [0, 1) (24 bits of mantissa, never 1.0).
constexpr float to_unit_float(uint32_t bits) {
  return static_cast<float>(bits >> 8) * (1.0f / 16777216.0f);
}

// A bijection of [0, n) chosen by `key`: index -> permuted index. n >= 1. Works by a keyed
// invertible mix on the next power-of-two domain and cycle-walking back into [0, n); every
// step (xor, odd multiply, xor-shift-right, add, all modulo 2^k) is invertible, so the walk
// always returns into the range.
// One round of permute's keyed mix on the domain [0, mask]; `shift` is half its bit count.
constexpr uint32_t permute_round(uint32_t i, uint32_t mask, int shift, uint32_t key) {
  i ^= key & mask;
  i = (i * 0x2c1b3c6du) & mask;
  i ^= i >> shift;
  i = (i + (key >> 8)) & mask;
  i = (i * (0x297a2d39u | 1u)) & mask;
  i ^= i >> shift;
  i = (i * ((key >> 16) | 1u)) & mask;
  i ^= i >> shift;
  return i;
}
// The mix's domain for a size n >= 2: the next power of two, as a mask, and the shift.
// The number of set bits of the all-ones mask is taken as bit_width: popcount compiles to a
// library call on baseline x86-64 (no POPCNT), bit_width to one BSR.
constexpr uint32_t permute_mask(uint32_t n) {
  return std::bit_ceil(n) - 1u;
}
constexpr int permute_shift(uint32_t mask) {
  const int bits = std::bit_width(mask);
  return bits > 1 ? bits / 2 : 1;
}
constexpr uint32_t permute(uint32_t index, uint32_t n, uint32_t key) {
  if (n <= 1) return 0;
  const uint32_t mask = permute_mask(n);
  const int shift = permute_shift(mask);
  uint32_t i = index;
  do {
    i = permute_round(i, mask, shift, key);
  } while (i >= n);
  return i;
}

// Sample `index` of `count` (index < count) of a 2D Latin-hypercube ("N-rooks") pattern in
// [0,1)^2: every column and every row of the count x count grid holds exactly one sample, the
// strata are shuffled per `key`, and each sample is jittered inside its cell. Different keys
// give independent patterns, so each sampling dimension of a pixel gets its own key.
struct Sample2D {
  float x, y;
};
// A pattern's key with the two permutation keys derived from it, for callers that draw many
// samples of one pattern (a pixel's camera samples): stratified_2d(i, n, StratifiedKey(k)) is
// stratified_2d(i, n, k), bit for bit.
struct StratifiedKey {
  StratifiedKey() = default;
  constexpr explicit StratifiedKey(uint32_t k)
      : key(k), x_key(hash(k, 0x68bc21ebu)), y_key(hash(k, 0x02e5be93u)) {}
  uint32_t key = 0, x_key = 0, y_key = 0;
};
constexpr Sample2D stratified_2d(uint32_t index, uint32_t count, const StratifiedKey& k) {
  const uint32_t key = k.key;
  const uint32_t sx = permute(index, count, k.x_key);
  const uint32_t sy = permute(index, count, k.y_key);
  const float jx = to_unit_float(hash(key, index, 0x1u));
  const float jy = to_unit_float(hash(key, index, 0x2u));
  const float inv = 1.0f / static_cast<float>(count);
  // Guard against (count - 1 + ~1) * inv rounding up to exactly 1.
  float x = (static_cast<float>(sx) + jx) * inv;
  float y = (static_cast<float>(sy) + jy) * inv;
  if (x >= 1.0f) x = 0x1.fffffep-1f;
  if (y >= 1.0f) y = 0x1.fffffep-1f;
  return Sample2D{x, y};
}
constexpr Sample2D stratified_2d(uint32_t index, uint32_t count, uint32_t key) {
  return stratified_2d(index, count, StratifiedKey(key));
}

// Sample `index` of `count` (index < count) of a stratified 1D pattern in [0, 1): each of the
// count strata holds exactly one sample, the strata are shuffled per key, and each sample is
// jittered inside its stratum. For a pixel's ray times: key it apart from its 2D patterns.
struct Stratified1DKey {
  Stratified1DKey() = default;
  constexpr explicit Stratified1DKey(uint32_t k) : key(k), perm_key(hash(k, 0x3c6ef372u)) {}
  uint32_t key = 0, perm_key = 0;
};
constexpr float stratified_1d(uint32_t index, uint32_t count, const Stratified1DKey& k) {
  const uint32_t s = permute(index, count, k.perm_key);
  const float j = to_unit_float(hash(k.key, index));
  const float x = (static_cast<float>(s) + j) * (1.0f / static_cast<float>(count));
  return x >= 1.0f ? 0x1.fffffep-1f : x;
}

// stratified_2d(index, count, keys[l]) for kLanes patterns at once (l < kLanes), bit for bit,
// written as branch-free loops over the lanes that a compiler vectorises (the permutation's
// cycle walk runs until every lane is back in range; lanes already there keep their value).
// For a packet of camera rays: one pattern per pixel, the same sample index. Always inlined, so
// that they vectorise as wide as the caller is compiled for (tile_loop.cpp's render_tile clones).
inline constexpr int kLanes = 16;
struct StratifiedLanes {
  uint32_t key[kLanes], x_key[kLanes], y_key[kLanes];
};
[[gnu::always_inline]] inline void permute_lanes(uint32_t index, uint32_t n, const uint32_t* key,
                                                 uint32_t* out) {
  if (n <= 1) {
    for (int l = 0; l < kLanes; ++l) out[l] = 0;
    return;
  }
  const uint32_t mask = permute_mask(n);
  const int shift = permute_shift(mask);
  uint32_t done[kLanes];
  for (int l = 0; l < kLanes; ++l) {
    out[l] = index;
    done[l] = 0;
  }
  for (;;) {
    uint32_t pending = 0;
    for (int l = 0; l < kLanes; ++l) {
      const uint32_t i = permute_round(out[l], mask, shift, key[l]);
      out[l] = done[l] ? out[l] : i;
      done[l] |= out[l] < n ? ~0u : 0u;
      pending |= ~done[l];
    }
    if (pending == 0) return;
  }
}
[[gnu::always_inline]] inline void stratified_2d_lanes(uint32_t index, uint32_t count,
                                                       const StratifiedLanes& keys, float* xs,
                                                       float* ys) {
  uint32_t sx[kLanes], sy[kLanes];
  permute_lanes(index, count, keys.x_key, sx);
  permute_lanes(index, count, keys.y_key, sy);
  const float inv = 1.0f / static_cast<float>(count);
  for (int l = 0; l < kLanes; ++l) {
    const uint32_t base = hash(keys.key[l], index);
    // Through int32: the same values (all below 2^24), in a conversion SSE2 has.
    const float jx =
        static_cast<float>(static_cast<int32_t>(hash(base, 0x1u) >> 8)) * (1.0f / 16777216.0f);
    const float jy =
        static_cast<float>(static_cast<int32_t>(hash(base, 0x2u) >> 8)) * (1.0f / 16777216.0f);
    float x = (static_cast<float>(static_cast<int32_t>(sx[l])) + jx) * inv;
    float y = (static_cast<float>(static_cast<int32_t>(sy[l])) + jy) * inv;
    xs[l] = x >= 1.0f ? 0x1.fffffep-1f : x;
    ys[l] = y >= 1.0f ? 0x1.fffffep-1f : y;
  }
}

// stratified_1d(index, count, Stratified1DKey(keys[l]))... for kLanes patterns at once, bit for
// bit, from their keys and permutation keys by lane (branch-free, like stratified_2d_lanes).
[[gnu::always_inline]] inline void stratified_1d_lanes(uint32_t index, uint32_t count,
                                                       const uint32_t* keys,
                                                       const uint32_t* perm_keys, float* xs) {
  uint32_t s[kLanes];
  permute_lanes(index, count, perm_keys, s);
  const float inv = 1.0f / static_cast<float>(count);
  for (int l = 0; l < kLanes; ++l) {
    // Through int32: the same values (all below 2^24), in a conversion SSE2 has.
    const float j =
        static_cast<float>(static_cast<int32_t>(hash(keys[l], index) >> 8)) * (1.0f / 16777216.0f);
    const float x = (static_cast<float>(static_cast<int32_t>(s[l])) + j) * inv;
    xs[l] = x >= 1.0f ? 0x1.fffffep-1f : x;
  }
}

}  // namespace xanim::render::sampling
