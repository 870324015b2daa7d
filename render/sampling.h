// SPDX-License-Identifier: MIT
// Counter-based random numbers and stratified sample patterns for the renderer.
//
// Everything here is a pure function of its arguments: the renderer derives every random
// number from (seed, frame, pixel, sample index, dimension), never from a thread or a running
// generator, so an image does not depend on thread count or tile order.
#pragma once

#include <bit>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string_view>

namespace xanim::render::sampling {

// Every function here is always inlined: the renderer's lane loops call them inside render_tile,
// which is compiled once per CPU level (target_clones). An out-of-line copy is the baseline
// x86-64 one, called one lane at a time, and GCC's inliner gave up on them in the larger of
// render_tile's sample loops (the draws were a fifth of a spaceport frame's CPU time there and
// 1 % in the other loop, whose images are the same).

// A 32-bit integer hash with good avalanche (xor-shift-multiply rounds).
[[gnu::always_inline]] constexpr uint32_t hash(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// Hash of a sequence: folds each value into the running state.
[[gnu::always_inline]] constexpr uint32_t hash(uint32_t a, uint32_t b) {
  return hash(a ^ (hash(b) + 0x9e3779b9u + (a << 6) + (a >> 2)));
}
[[gnu::always_inline]] constexpr uint32_t hash(uint32_t a, uint32_t b, uint32_t c) {
  return hash(hash(a, b), c);
}
[[gnu::always_inline]] constexpr uint32_t hash(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  return hash(hash(a, b, c), d);
}

// Maps 32 random bits to a float in [0, 1) (24 bits of mantissa, never 1.0).
[[gnu::always_inline]] constexpr float to_unit_float(uint32_t bits) {
  return static_cast<float>(bits >> 8) * (1.0f / 16777216.0f);
}

// A bijection of [0, n) chosen by `key`: index -> permuted index. n >= 1. Works by a keyed
// invertible mix on the next power-of-two domain and cycle-walking back into [0, n); every
// step (xor, odd multiply, xor-shift-right, add, all modulo 2^k) is invertible, so the walk
// always returns into the range.
// One round of permute's keyed mix on the domain [0, mask]; `shift` is half its bit count.
[[gnu::always_inline]] constexpr uint32_t permute_round(uint32_t i, uint32_t mask, int shift,
                                                        uint32_t key) {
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
[[gnu::always_inline]] constexpr uint32_t permute_mask(uint32_t n) {
  return std::bit_ceil(n) - 1u;
}
[[gnu::always_inline]] constexpr int permute_shift(uint32_t mask) {
  const int bits = std::bit_width(mask);
  return bits > 1 ? bits / 2 : 1;
}
[[gnu::always_inline]] constexpr uint32_t permute(uint32_t index, uint32_t n, uint32_t key) {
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
// Pattern2DKey: the three seeds of one 2D pattern, whichever sampler reads them (StratifiedKey
// or SobolKey below make them from one key).
struct Pattern2DKey {
  uint32_t key = 0, x_key = 0, y_key = 0;
};
struct StratifiedKey : Pattern2DKey {
  StratifiedKey() = default;
  [[gnu::always_inline]] constexpr explicit StratifiedKey(uint32_t k)
      : Pattern2DKey{k, hash(k, 0x68bc21ebu), hash(k, 0x02e5be93u)} {}
};
[[gnu::always_inline]] constexpr Sample2D stratified_2d(uint32_t index, uint32_t count,
                                                        const Pattern2DKey& k) {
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
[[gnu::always_inline]] constexpr Sample2D stratified_2d(uint32_t index, uint32_t count,
                                                        uint32_t key) {
  return stratified_2d(index, count, StratifiedKey(key));
}

// Sample `index` of `count` (index < count) of a stratified 1D pattern in [0, 1): each of the
// count strata holds exactly one sample, the strata are shuffled per key, and each sample is
// jittered inside its stratum. For a pixel's ray times: key it apart from its 2D patterns.
// Pattern1DKey: the two seeds of one 1D pattern (Stratified1DKey or Sobol1DKey make them).
struct Pattern1DKey {
  uint32_t key = 0, perm_key = 0;
};
struct Stratified1DKey : Pattern1DKey {
  Stratified1DKey() = default;
  [[gnu::always_inline]] constexpr explicit Stratified1DKey(uint32_t k)
      : Pattern1DKey{k, hash(k, 0x3c6ef372u)} {}
};
[[gnu::always_inline]] constexpr float stratified_1d(uint32_t index, uint32_t count,
                                                     const Pattern1DKey& k) {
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
// A Pattern2DKey by lane (stratified or Sobol alike).
struct Pattern2DLanes {
  uint32_t key[kLanes], x_key[kLanes], y_key[kLanes];
};
using StratifiedLanes = Pattern2DLanes;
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

// ---- Owen-scrambled Sobol (Burley 2020, "Practical Hash-based Owen Scrambling") ----
//
// Each pattern of a pixel (its position, its ray time, its key-light disc point, its AO
// directions) is the first two dimensions of the Sobol sequence — van der Corput and the
// (x + 1) dimension, together a (0,2)-sequence —, with its own three seeds: one shuffles the
// sample index, two Owen-scramble the coordinates. Owen scrambling keeps the net properties; the
// index shuffle is a nested uniform scramble of the index, which maps the indices [0, 2^k) to
// one aligned block of 2^k Sobol indices. So every prefix 0..2^k-1 of a pixel's samples is a
// (0,k,2)-net (exactly one sample in each elementary interval of area 2^-k), whatever spp is:
// spp need not be a power of two, and a pixel stopped early at any n keeps a well-spread set.
// Independent seeds decorrelate the patterns of one pixel and the pixels from each other (the
// error is white across pixels, as with stratified jitter, only smaller).
//
// Both samplers keep the key derivation from (seed, frame, pixel, dimension): a pixel is still a
// pure function of (scene, settings, frame, pixel, sample).
enum class Sampler : uint8_t {
  sobol,       // Owen-scrambled Sobol, the default
  stratified,  // N-rooks jitter, the images of xanim before issue 25, bit for bit
};

// Bit i of x to bit 31 - i.
[[gnu::always_inline]] constexpr uint32_t reverse_bits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// An Owen scramble on bit-reversed values: every step (xor with an even multiple of itself,
// add, multiply by odd) changes bit i by a function of bits 0..i only and is a bijection, so on
// the reversed value it flips each digit by a hash of the digits above it. Constants from
// Nathan Vegdahl's improvement of Laine-Karras ("Building a Better LK Hash", 2021).
[[gnu::always_inline]] constexpr uint32_t owen_reversed(uint32_t x, uint32_t seed) {
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return x;
}
// Nested uniform scramble of x read as a fraction (bit 31 the first binary digit).
[[gnu::always_inline]] constexpr uint32_t owen_scramble(uint32_t x, uint32_t seed) {
  return reverse_bits(owen_reversed(reverse_bits(x), seed));
}

// The Sobol sequence's first two dimensions as 32-bit fractions, index < 2^32. Dimension 0 is
// the van der Corput sequence; dimension 1 has direction numbers v_0 = 2^31,
// v_k = v_(k-1) xor (v_(k-1) >> 1) (primitive polynomial x + 1), summed (xor) over index's bits.
[[gnu::always_inline]] constexpr uint32_t sobol_0(uint32_t index) {
  return reverse_bits(index);
}
// Dimension 1 bit-reversed (reverse_bits(sobol_1(i))): its direction numbers reversed are
// r_k = (1 + x)^k over GF(2), whose bit j is C(k, j) mod 2, odd exactly when j's bits are a
// subset of k's (Lucas). So bit j of the result is the parity of index's bits at every superset
// of j: a superset-sum transform, one step per bit of the bit position (five shifts and masks,
// branch-free, and it vectorises over lanes).
[[gnu::always_inline]] constexpr uint32_t sobol_1_reversed(uint32_t index) {
  uint32_t x = index;
  x ^= (x >> 1) & 0x55555555u;
  x ^= (x >> 2) & 0x33333333u;
  x ^= (x >> 4) & 0x0f0f0f0fu;
  x ^= (x >> 8) & 0x00ff00ffu;
  x ^= (x >> 16) & 0x0000ffffu;
  return x;
}
[[gnu::always_inline]] constexpr uint32_t sobol_1(uint32_t index) {
  return reverse_bits(sobol_1_reversed(index));
}

// A pattern's seeds from its key (the index shuffle, then x and y's scrambles).
struct SobolKey : Pattern2DKey {
  SobolKey() = default;
  [[gnu::always_inline]] constexpr explicit SobolKey(uint32_t k)
      : Pattern2DKey{hash(k, 0x5bd1e995u), hash(k, 0x1b873593u), hash(k, 0xcc9e2d51u)} {}
};
struct Sobol1DKey : Pattern1DKey {
  Sobol1DKey() = default;
  [[gnu::always_inline]] constexpr explicit Sobol1DKey(uint32_t k)
      : Pattern1DKey{hash(k, 0xe6546b64u), hash(k, 0x85ebca6bu)} {}
};

// Sample `index` of a pixel's scrambled Sobol pattern in [0, 1)^2 (any index; prefixes of 2^k
// samples are (0,k,2)-nets). The shuffled index is reverse_bits(owen_reversed(reverse_bits(i)));
// its van der Corput value reversed is the shuffled index itself, so dimension 0 needs one
// reversal less.
[[gnu::always_inline]] constexpr Sample2D sobol_2d(uint32_t index, const Pattern2DKey& k) {
  const uint32_t shuffled = owen_scramble(index, k.key);
  const uint32_t x = reverse_bits(owen_reversed(shuffled, k.x_key));
  const uint32_t y = reverse_bits(owen_reversed(sobol_1_reversed(shuffled), k.y_key));
  return Sample2D{to_unit_float(x), to_unit_float(y)};
}
// Sample `index` of a scrambled van der Corput pattern in [0, 1) (prefixes of 2^k samples hold
// one sample in each of 2^k strata).
[[gnu::always_inline]] constexpr float sobol_1d(uint32_t index, const Pattern1DKey& k) {
  const uint32_t shuffled = owen_scramble(index, k.key);
  return to_unit_float(reverse_bits(owen_reversed(shuffled, k.perm_key)));
}

// sobol_2d / sobol_1d for kLanes patterns at once, bit for bit (like stratified_2d_lanes).
[[gnu::always_inline]] inline void sobol_2d_lanes(uint32_t index, const Pattern2DLanes& keys,
                                                  float* xs, float* ys) {
  for (int l = 0; l < kLanes; ++l) {
    const uint32_t shuffled = owen_scramble(index, keys.key[l]);
    const uint32_t x = reverse_bits(owen_reversed(shuffled, keys.x_key[l]));
    const uint32_t y = reverse_bits(owen_reversed(sobol_1_reversed(shuffled), keys.y_key[l]));
    // Through int32: the same values (all below 2^24), in a conversion SSE2 has.
    xs[l] = static_cast<float>(static_cast<int32_t>(x >> 8)) * (1.0f / 16777216.0f);
    ys[l] = static_cast<float>(static_cast<int32_t>(y >> 8)) * (1.0f / 16777216.0f);
  }
}
[[gnu::always_inline]] inline void sobol_1d_lanes(uint32_t index, const uint32_t* keys,
                                                  const uint32_t* perm_keys, float* xs) {
  for (int l = 0; l < kLanes; ++l) {
    const uint32_t shuffled = owen_scramble(index, keys[l]);
    const uint32_t x = reverse_bits(owen_reversed(shuffled, perm_keys[l]));
    xs[l] = static_cast<float>(static_cast<int32_t>(x >> 8)) * (1.0f / 16777216.0f);
  }
}

// cos(2 pi u) and sin(2 pi u), the point at `u` turns of the unit circle, for u in [0, 1):
// within 3e-7 of the exact values (tested), and branch-free, so that a loop over a packet's lanes
// vectorises (libm's sincosf is a call per lane: 15 % of a spaceport frame's CPU, for the
// soft key light's and the sky's disc points). The reduction to the nearest quarter turn q is
// exact in floats (u - q / 4, |u - q / 4| <= 1/8, is a multiple of u's last bit), the rest
// Cephes' float polynomials of sinf and cosf on [-pi/4, pi/4]; floating-point contraction is off
// (the top-level CMakeLists.txt), so every CPU gets the same bits. u outside [0, 1) still gets a
// point of the circle for |u| < 2^29, less exactly.
struct UnitCircle {
  float cos, sin;
};
[[gnu::always_inline]] inline UnitCircle unit_circle(float u) {
  // u * 4 + 0.5 >= 0 for the u here: truncation is floor, and cvttps2dq vectorises on baseline
  // x86-64, where floorf is a call.
  const int32_t q = static_cast<int32_t>(u * 4.0f + 0.5f);
  const float x = (u - static_cast<float>(q) * 0.25f) * (2.0f * std::numbers::pi_v<float>);
  const float z = x * x;
  const float sin_x =
      ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * x + x;
  const float cos_x =
      ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z -
      0.5f * z + 1.0f;
  // cos and sin of q pi / 2 + x.
  const int32_t quadrant = q & 3;
  const float c = quadrant == 0 ? cos_x : quadrant == 1 ? -sin_x : quadrant == 2 ? -cos_x : sin_x;
  const float s = quadrant == 0 ? sin_x : quadrant == 1 ? cos_x : quadrant == 2 ? -sin_x : -cos_x;
  return UnitCircle{c, s};
}

// The sampler's choice, for the renderer's draws: the pattern keys from a dimension's key, and
// sample `index` of `count` (count is the stratified pattern's size; Sobol ignores it).
[[gnu::always_inline]] constexpr Pattern2DKey pattern_2d_key(Sampler s, uint32_t k) {
  return s == Sampler::sobol ? Pattern2DKey(SobolKey(k)) : Pattern2DKey(StratifiedKey(k));
}
[[gnu::always_inline]] constexpr Pattern1DKey pattern_1d_key(Sampler s, uint32_t k) {
  return s == Sampler::sobol ? Pattern1DKey(Sobol1DKey(k)) : Pattern1DKey(Stratified1DKey(k));
}
[[gnu::always_inline]] constexpr Sample2D pattern_2d(Sampler s, uint32_t index, uint32_t count,
                                                     const Pattern2DKey& k) {
  return s == Sampler::sobol ? sobol_2d(index, k) : stratified_2d(index, count, k);
}
[[gnu::always_inline]] constexpr float pattern_1d(Sampler s, uint32_t index, uint32_t count,
                                                  const Pattern1DKey& k) {
  return s == Sampler::sobol ? sobol_1d(index, k) : stratified_1d(index, count, k);
}
[[gnu::always_inline]] inline void pattern_2d_lanes(Sampler s, uint32_t index, uint32_t count,
                                                    const Pattern2DLanes& keys, float* xs,
                                                    float* ys) {
  if (s == Sampler::sobol) {
    sobol_2d_lanes(index, keys, xs, ys);
  } else {
    stratified_2d_lanes(index, count, keys, xs, ys);
  }
}
[[gnu::always_inline]] inline void pattern_1d_lanes(Sampler s, uint32_t index, uint32_t count,
                                                    const uint32_t* keys, const uint32_t* perm_keys,
                                                    float* xs) {
  if (s == Sampler::sobol) {
    sobol_1d_lanes(index, keys, perm_keys, xs);
  } else {
    stratified_1d_lanes(index, count, keys, perm_keys, xs);
  }
}

// "sobol" / "stratified", and back (nullopt for any other text).
constexpr const char* sampler_name(Sampler s) {
  return s == Sampler::sobol ? "sobol" : "stratified";
}
constexpr std::optional<Sampler> parse_sampler(std::string_view text) {
  if (text == "sobol") return Sampler::sobol;
  if (text == "stratified") return Sampler::stratified;
  return std::nullopt;
}

}  // namespace xanim::render::sampling
