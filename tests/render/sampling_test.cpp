// SPDX-License-Identifier: MIT
#include "render/sampling.h"

#include <algorithm>
#include <bit>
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

}  // namespace
}  // namespace xanim::render::sampling
