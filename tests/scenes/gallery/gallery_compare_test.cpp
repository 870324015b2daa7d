// SPDX-License-Identifier: MIT
// Pairing and the shared camera of `xanim gallery --compare` (scenes/gallery/gallery_compare.h).
#include "scenes/gallery/gallery_compare.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "tests/support/files.h"

namespace xanim::scenes::gallery {
namespace {

namespace fs = std::filesystem;

TEST(ComparePairs, AFolderAndAFileIsAUsageErrorAMissingInputAnInputError) {
  test_support::TempDir dir;
  dir.write("a.x", "");
  auto pairs = compare_pairs(dir.path().string(), dir / "a.x", {});
  ASSERT_FALSE(pairs);
  EXPECT_EQ(pairs.error().kind, ErrorKind::usage);
  pairs = compare_pairs(dir / "a.x", dir / "missing.x", {});
  ASSERT_FALSE(pairs);
  EXPECT_EQ(pairs.error().message, dir / "missing.x" + ": no such file or folder");
}

TEST(ComparePairs, FilesArePairedByTheirPathBelowEachFolder) {
  test_support::TempDir dir;
  fs::create_directories(dir.path() / "a/sub");
  fs::create_directories(dir.path() / "b/sub");
  dir.write("a/sub/m.x", "");
  dir.write("b/sub/m.x", "");
  dir.write("a/only_a.x", "");
  dir.write("b/only_b.X", "");
  auto pairs = compare_pairs(dir / "a", dir / "b", {});
  ASSERT_TRUE(pairs) << pairs.error().message;
  ASSERT_EQ(pairs->size(), 3u);
  EXPECT_EQ((*pairs)[0].name, "only_a.x");
  EXPECT_TRUE((*pairs)[0].a && !(*pairs)[0].b);
  EXPECT_EQ((*pairs)[1].name, "only_b.X");
  EXPECT_TRUE(!(*pairs)[1].a && (*pairs)[1].b);
  EXPECT_EQ((*pairs)[2].name, "sub/m.x");
  EXPECT_TRUE((*pairs)[2].a && (*pairs)[2].b);
  // Two files: one pair.
  pairs = compare_pairs(dir / "a/sub/m.x", dir / "b/only_b.X", {});
  ASSERT_TRUE(pairs);
  ASSERT_EQ(pairs->size(), 1u);
  EXPECT_EQ((*pairs)[0].name, "m.x | only_b.X");
}

TEST(SharedCamera, LooksAtTheUnionsCentreFromTheFrontWithItsSphereInTheFieldOfView) {
  EXPECT_TRUE(shared_camera_flags(std::nullopt, std::nullopt).empty());
  // [-1,1]^3 and [0,3]x[-1,1]x[-1,1]: union [-1,3]x[-1,1]x[-1,1], centre (1,0,0), radius √6.
  const Bound a{{-1, -1, -1}, {1, 1, 1}};
  const Bound b{{0, -1, -1}, {3, 1, 1}};
  const std::vector<std::string> flags = shared_camera_flags(a, b, 40, 20);
  ASSERT_EQ(flags.size(), 4u);
  const double d = 1.1 * std::sqrt(6.0) / std::sin(20.0 * std::numbers::pi / 180.0);
  const double up = d * std::sin(20.0 * std::numbers::pi / 180.0);
  const double back = -d * std::cos(20.0 * std::numbers::pi / 180.0);
  char expected[128];
  std::snprintf(expected, sizeof expected, "1,%g,%g", up, back);
  EXPECT_EQ(flags[0], "--camera-from");
  EXPECT_EQ(flags[1], expected);
  EXPECT_EQ(flags[2], "--camera-to");
  EXPECT_EQ(flags[3], "1,0,0");
  // Symmetric: the same camera whichever side is A.
  EXPECT_EQ(shared_camera_flags(b, a, 40, 20), flags);
  // One side alone.
  EXPECT_EQ(shared_camera_flags(a, std::nullopt)[3], "0,0,0");
}

}  // namespace
}  // namespace xanim::scenes::gallery
