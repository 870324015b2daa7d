// SPDX-License-Identifier: MIT
#include "render/sampling.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace xanim::render::sampling {
namespace {

TEST(Sampling, PermuteIsABijectionForEverySize) {
  for (uint32_t n : {1u, 2u, 3u, 5u, 16u, 17u, 100u, 1000u}) {
    for (uint32_t key : {0u, 1u, 0xdeadbeefu}) {
      std::vector<bool> seen(n, false);
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t p = permute(i, n, key);
        ASSERT_LT(p, n);
        ASSERT_FALSE(seen[p]) << "n " << n << " key " << key << " index " << i;
        seen[p] = true;
      }
    }
  }
  // Different keys give different orders.
  int same = 0;
  for (uint32_t i = 0; i < 64; ++i) same += permute(i, 64, 1u) == permute(i, 64, 2u);
  EXPECT_LT(same, 16);
}

TEST(Sampling, StratifiedSamplesFillEveryRowAndColumnOnce) {
  for (uint32_t n : {1u, 4u, 7u, 64u}) {
    std::vector<int> columns(n, 0), rows(n, 0);
    for (uint32_t i = 0; i < n; ++i) {
      const Sample2D s = stratified_2d(i, n, 1234u);
      ASSERT_GE(s.x, 0.0f);
      ASSERT_LT(s.x, 1.0f);
      ASSERT_GE(s.y, 0.0f);
      ASSERT_LT(s.y, 1.0f);
      ++columns[static_cast<uint32_t>(s.x * n)];
      ++rows[static_cast<uint32_t>(s.y * n)];
    }
    EXPECT_TRUE(std::all_of(columns.begin(), columns.end(), [](int c) { return c == 1; }));
    EXPECT_TRUE(std::all_of(rows.begin(), rows.end(), [](int c) { return c == 1; }));
  }
}

TEST(Sampling, PureFunctionsOfTheirArguments) {
  EXPECT_EQ(hash(1u, 2u, 3u), hash(1u, 2u, 3u));
  EXPECT_NE(hash(1u, 2u, 3u), hash(1u, 3u, 2u));
  const Sample2D a = stratified_2d(3, 8, 99u), b = stratified_2d(3, 8, 99u);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_LT(to_unit_float(0xffffffffu), 1.0f);
  EXPECT_EQ(to_unit_float(0u), 0.0f);
}

// sampling.h: the lane-parallel form is stratified_2d per lane, bit for bit: for every count a
// renderer uses (1 to 256 samples, powers of two and not, where the cycle walk repeats) and
// every sample index, with 16 unrelated keys at once.
TEST(Sampling, LanesAgreeWithOnePatternAtATimeBitForBit) {
  for (uint32_t count : {1u, 2u, 3u, 4u, 5u, 7u, 16u, 17u, 33u, 100u, 256u}) {
    for (uint32_t index = 0; index<count; index += count> 40 ? 7 : 1) {
      StratifiedLanes keys{};
      for (int l = 0; l < kLanes; ++l) {
        const StratifiedKey k(hash(count * 977u + index, static_cast<uint32_t>(l)));
        keys.key[l] = k.key;
        keys.x_key[l] = k.x_key;
        keys.y_key[l] = k.y_key;
      }
      float xs[kLanes], ys[kLanes];
      stratified_2d_lanes(index, count, keys, xs, ys);
      for (int l = 0; l < kLanes; ++l) {
        const Sample2D one = stratified_2d(index, count, keys.key[l]);
        EXPECT_EQ(std::bit_cast<uint32_t>(xs[l]), std::bit_cast<uint32_t>(one.x))
            << count << " " << index << " lane " << l;
        EXPECT_EQ(std::bit_cast<uint32_t>(ys[l]), std::bit_cast<uint32_t>(one.y))
            << count << " " << index << " lane " << l;
      }
    }
  }
}

// ---- Owen-scrambled Sobol ----

TEST(Sobol, ReverseBitsMirrorsTheWord) {
  EXPECT_EQ(reverse_bits(0u), 0u);
  EXPECT_EQ(reverse_bits(1u), 0x80000000u);
  EXPECT_EQ(reverse_bits(0x80000000u), 1u);
  EXPECT_EQ(reverse_bits(0x0000f00du), 0xb00f0000u);
  for (uint32_t x : {3u, 0x12345678u, 0xdeadbeefu}) EXPECT_EQ(reverse_bits(reverse_bits(x)), x);
}

// The generator matrices' columns (the value of index 2^k) are the known direction numbers:
// dimension 0 is van der Corput (2^(31-k)), dimension 1 those of Joe and Kuo's table and of
// pbrt-v4's SobolMatrices32 for its second dimension (Pascal's triangle mod 2, from the top
// bit). And the first values of the sequence in index order.
TEST(Sobol, MatricesMatchTheKnownDirectionNumbers) {
  const uint32_t dim1[] = {0x80000000u, 0xc0000000u, 0xa0000000u, 0xf0000000u,
                           0x88000000u, 0xcc000000u, 0xaa000000u, 0xff000000u,
                           0x80800000u, 0xc0c00000u, 0xa0a00000u, 0xf0f00000u};
  for (int k = 0; k < 12; ++k) {
    EXPECT_EQ(sobol_0(1u << k), 0x80000000u >> k) << k;
    EXPECT_EQ(sobol_1(1u << k), dim1[k]) << k;
  }
  EXPECT_EQ(sobol_1(0xffffffffu) & 1u, 1u);  // the last column has its low bit set
  const double first0[] = {0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875};
  const double first1[] = {0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
  for (uint32_t i = 0; i < 8; ++i) {
    EXPECT_EQ(sobol_0(i) / 4294967296.0, first0[i]) << i;
    EXPECT_EQ(sobol_1(i) / 4294967296.0, first1[i]) << i;
  }
}

// Owen scrambling is a bijection that keeps leading digits together: two values that share
// their first d binary digits still share d digits after it.
TEST(Sobol, OwenScrambleIsANestedPermutation) {
  for (uint32_t seed : {0u, 1u, 0x9e3779b9u}) {
    std::vector<bool> seen(256, false);
    for (uint32_t i = 0; i < 256; ++i) {
      const uint32_t top = owen_scramble(i << 24, seed) >> 24;
      ASSERT_FALSE(seen[top]) << seed << " " << i;
      seen[top] = true;
      // The low bits of the input never change the top byte of the output.
      EXPECT_EQ(owen_scramble((i << 24) | 0x00abcdefu, seed) >> 24, top);
    }
  }
  EXPECT_NE(owen_scramble(0x40000000u, 1u), owen_scramble(0x40000000u, 2u));
}

TEST(Sobol, EverySampleIsInTheUnitSquare) {
  for (uint32_t key : {0u, 7u, 0xffffffffu, 0x80000000u}) {
    const SobolKey k(key);
    const Sobol1DKey k1(key);
    for (uint32_t index : {0u, 1u, 2u, 1000u, 0x7fffffffu, 0xfffffffeu, 0xffffffffu}) {
      const Sample2D s = sobol_2d(index, k);
      EXPECT_GE(s.x, 0.0f);
      EXPECT_LT(s.x, 1.0f);
      EXPECT_GE(s.y, 0.0f);
      EXPECT_LT(s.y, 1.0f);
      const float t = sobol_1d(index, k1);
      EXPECT_GE(t, 0.0f);
      EXPECT_LT(t, 1.0f);
    }
  }
  // A scrambled value of all ones maps to the largest float below 1.
  EXPECT_LT(to_unit_float(0xffffffffu), 1.0f);
}

// The progressive property the adaptive sampler relies on: for every key, the first 2^k samples
// put exactly one sample in each elementary interval of area 2^-k (every shape 2^a x 2^(k-a)),
// and the 1D pattern one in each of its 2^k strata. For k up to 10 (1024 samples).
TEST(Sobol, EveryPowerOfTwoPrefixIsAStratifiedNet) {
  for (uint32_t key = 0; key < 12; ++key) {
    const SobolKey k(hash(key, 77u));
    const Sobol1DKey k1(hash(key, 78u));
    for (int m = 0; m <= 10; ++m) {
      const uint32_t n = 1u << m;
      for (int a = 0; a <= m; ++a) {
        std::vector<int> cells(n, 0);
        for (uint32_t i = 0; i < n; ++i) {
          const Sample2D s = sobol_2d(i, k);
          const uint32_t cx = static_cast<uint32_t>(s.x * static_cast<float>(1u << a));
          const uint32_t cy = static_cast<uint32_t>(s.y * static_cast<float>(1u << (m - a)));
          ++cells[(cy << a) | cx];
        }
        ASSERT_TRUE(std::all_of(cells.begin(), cells.end(), [](int c) { return c == 1; }))
            << "key " << key << ", " << n << " samples, " << (1u << a) << " x " << (n >> a);
      }
      std::vector<int> strata(n, 0);
      for (uint32_t i = 0; i < n; ++i) {
        ++strata[static_cast<uint32_t>(sobol_1d(i, k1) * static_cast<float>(n))];
      }
      ASSERT_TRUE(std::all_of(strata.begin(), strata.end(), [](int c) { return c == 1; }))
          << "key " << key << ", " << n << " samples in 1D";
    }
  }
}

// Each pattern of a pixel has seeds of its own: the same sample index of two patterns (a
// pixel's position and its shadow point, say) must not be paired in a fixed way. Over many
// keys, the correlation of sample i's x in one pattern with sample i's x in another is that of
// independent points (|r| ~ 1/sqrt(n)); shared seeds would give r = 1.
TEST(Sobol, PatternsOfOnePixelAreIndependent) {
  constexpr uint32_t kN = 64;
  double mean_r = 0.0, mean_abs_r = 0.0;
  int same_cell = 0;
  constexpr int kKeys = 400;
  for (uint32_t key = 0; key < kKeys; ++key) {
    const SobolKey a(hash(key, 1u)), b(hash(key, 2u));
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (uint32_t i = 0; i < kN; ++i) {
      const double x = sobol_2d(i, a).x, y = sobol_2d(i, b).x;
      sa += x;
      sb += y;
      saa += x * x;
      sbb += y * y;
      sab += x * y;
      if (i == 0) {
        same_cell += (sobol_2d(0, a).x < 0.5) == (sobol_2d(0, b).x < 0.5);
      }
    }
    const double cov = sab / kN - (sa / kN) * (sb / kN);
    const double r =
        cov / std::sqrt((saa / kN - sa * sa / (kN * kN)) * (sbb / kN - sb * sb / (kN * kN)));
    mean_r += r / kKeys;
    mean_abs_r += std::abs(r) / kKeys;
  }
  EXPECT_LT(std::abs(mean_r), 0.03);
  EXPECT_LT(mean_abs_r, 0.15);  // independent: E|r| = sqrt(2 / (pi n)) ~ 0.10
  // Sample 0 of two patterns lands in the same half about half the time.
  EXPECT_GT(same_cell, kKeys * 4 / 10);
  EXPECT_LT(same_cell, kKeys * 6 / 10);
  // Different keys, different patterns; the same key, the same samples.
  EXPECT_NE(sobol_2d(3, SobolKey(1u)).x, sobol_2d(3, SobolKey(2u)).x);
  EXPECT_EQ(sobol_2d(3, SobolKey(1u)).y, sobol_2d(3, SobolKey(1u)).y);
}

// Neighbouring pixels are decorrelated too: sample 0 of pixel keys 0..N is spread like random
// points, not one fixed point (the mean of a pixel's first sample over many keys is 1/2).
TEST(Sobol, PixelsAreDecorrelated) {
  double mean_x = 0.0, mean_y = 0.0;
  constexpr int kKeys = 4096;
  for (uint32_t key = 0; key < kKeys; ++key) {
    const Sample2D s = sobol_2d(0, SobolKey(hash(key)));
    mean_x += s.x / kKeys;
    mean_y += s.y / kKeys;
  }
  EXPECT_NEAR(mean_x, 0.5, 0.02);
  EXPECT_NEAR(mean_y, 0.5, 0.02);
}

// The lane forms are the scalar ones bit for bit, for indices across the 32-bit range.
TEST(Sobol, LanesAgreeWithOnePatternAtATimeBitForBit) {
  for (uint32_t index : {0u, 1u, 2u, 3u, 7u, 8u, 100u, 255u, 4095u, 0x12345678u, 0xffffffffu}) {
    Pattern2DLanes keys{};
    uint32_t keys1[kLanes], perm1[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      const SobolKey k(hash(index * 977u, static_cast<uint32_t>(l)));
      keys.key[l] = k.key;
      keys.x_key[l] = k.x_key;
      keys.y_key[l] = k.y_key;
      const Sobol1DKey k1(hash(index * 31u, static_cast<uint32_t>(l)));
      keys1[l] = k1.key;
      perm1[l] = k1.perm_key;
    }
    float xs[kLanes], ys[kLanes], ts[kLanes];
    sobol_2d_lanes(index, keys, xs, ys);
    sobol_1d_lanes(index, keys1, perm1, ts);
    for (int l = 0; l < kLanes; ++l) {
      const Sample2D one = sobol_2d(index, Pattern2DKey{keys.key[l], keys.x_key[l], keys.y_key[l]});
      EXPECT_EQ(std::bit_cast<uint32_t>(xs[l]), std::bit_cast<uint32_t>(one.x))
          << index << " " << l;
      EXPECT_EQ(std::bit_cast<uint32_t>(ys[l]), std::bit_cast<uint32_t>(one.y))
          << index << " " << l;
      const float t = sobol_1d(index, Pattern1DKey{keys1[l], perm1[l]});
      EXPECT_EQ(std::bit_cast<uint32_t>(ts[l]), std::bit_cast<uint32_t>(t)) << index << " " << l;
    }
  }
}

// The dispatch picks the sampler: stratified gives stratified_2d's samples (today's images).
TEST(Sampler, DispatchAndNames) {
  const Pattern2DKey ks = pattern_2d_key(Sampler::stratified, 42u);
  const Sample2D a = pattern_2d(Sampler::stratified, 3, 8, ks), b = stratified_2d(3, 8, 42u);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  const Pattern2DKey ko = pattern_2d_key(Sampler::sobol, 42u);
  EXPECT_EQ(pattern_2d(Sampler::sobol, 3, 8, ko).x, sobol_2d(3, SobolKey(42u)).x);
  EXPECT_EQ(pattern_1d(Sampler::stratified, 2, 5, pattern_1d_key(Sampler::stratified, 9u)),
            stratified_1d(2, 5, Stratified1DKey(9u)));
  EXPECT_EQ(pattern_1d(Sampler::sobol, 2, 5, pattern_1d_key(Sampler::sobol, 9u)),
            sobol_1d(2, Sobol1DKey(9u)));
  EXPECT_EQ(parse_sampler("sobol"), Sampler::sobol);
  EXPECT_EQ(parse_sampler("stratified"), Sampler::stratified);
  EXPECT_EQ(parse_sampler("Sobol"), std::nullopt);
  EXPECT_EQ(parse_sampler(""), std::nullopt);
  EXPECT_STREQ(sampler_name(Sampler::sobol), "sobol");
  EXPECT_STREQ(sampler_name(Sampler::stratified), "stratified");
}

// unit_circle(u) against cos and sin of 2 pi u in double: the 128 floats around every eighth
// turn (at the odd eighths the reduction switches quadrant), 2^20 evenly spaced u and the
// largest float below 1. Within 3e-7 (libm's float sincosf: about 6e-8), on the circle to 6e-7,
// and exact at the quarter turns.
TEST(UnitCircle, MatchesCosAndSinOfTheTurn) {
  const auto check = [](float u) {
    const UnitCircle a = unit_circle(u);
    const double phi = 2.0 * std::numbers::pi * static_cast<double>(u);
    EXPECT_NEAR(a.cos, std::cos(phi), 3e-7) << u;
    EXPECT_NEAR(a.sin, std::sin(phi), 3e-7) << u;
    EXPECT_NEAR(static_cast<double>(a.cos) * a.cos + static_cast<double>(a.sin) * a.sin, 1.0, 6e-7)
        << u;
  };
  for (const float quarter : {0.0f, 0.125f, 0.25f, 0.375f, 0.5f, 0.625f, 0.75f, 0.875f, 1.0f}) {
    float u = quarter;
    for (int k = 0; k < 64; ++k) u = std::nextafter(u, 0.0f);
    for (int k = 0; k < 128 && u < 1.0f; ++k, u = std::nextafter(u, 2.0f)) {
      if (u >= 0.0f) check(u);
    }
  }
  constexpr int kSteps = 1 << 20;
  for (int i = 0; i < kSteps; ++i) check(static_cast<float>(i) / kSteps);
  check(0x1.fffffep-1f);
  EXPECT_EQ(unit_circle(0.0f).cos, 1.0f);
  EXPECT_EQ(unit_circle(0.0f).sin, 0.0f);
  EXPECT_EQ(unit_circle(0.25f).cos, 0.0f);
  EXPECT_EQ(unit_circle(0.25f).sin, 1.0f);
  EXPECT_EQ(unit_circle(0.5f).cos, -1.0f);
  EXPECT_EQ(unit_circle(0.75f).sin, -1.0f);
}

}  // namespace
}  // namespace xanim::render::sampling
