// SPDX-License-Identifier: MIT
// Output patterns (scenes/playback/output_pattern.h): a frame number to its file name and back.
#include "scenes/playback/output_pattern.h"

#include <gtest/gtest.h>

namespace xanim::scenes::playback {
namespace {

TEST(OutputPattern, RejectsWhatCannotNameOneFilePerFrame) {
  EXPECT_EQ(OutputPattern::parse("a.####.png").error().message,
            "--out a.####.png: must end in .exr");
  EXPECT_EQ(OutputPattern::parse(".exr").error().message, "--out .exr: must end in .exr");
  EXPECT_EQ(OutputPattern::parse("out/.exr").error().message, "--out out/.exr: has no file name");
  EXPECT_EQ(OutputPattern::parse("a.##.#.exr").error().message,
            "--out a.##.#.exr: more than one frame number placeholder");
  EXPECT_EQ(OutputPattern::parse("a.%s.exr").error().message,
            "--out a.%s.exr: only %d or %0Nd placeholders are allowed");
  EXPECT_FALSE(OutputPattern::parse("a.####.%d.exr"));
  EXPECT_FALSE(OutputPattern::parse("a.%019d.exr"));
  EXPECT_EQ(OutputPattern::parse("shot_####/a.exr").error().message,
            "--out shot_####/a.exr: the frame number must be in the file name, not in a folder "
            "name");
}

TEST(OutputPattern, NamesEachFrame) {
  auto p = OutputPattern::parse("out/a.####.exr");
  ASSERT_TRUE(p);
  EXPECT_TRUE(p->has_placeholder());
  EXPECT_EQ(p->exr_path(12), "out/a.0012.exr");
  EXPECT_EQ(p->png_path(12), "out/a.0012.png");
  EXPECT_EQ(p->exr_path(12345), "out/a.12345.exr");
  EXPECT_EQ(OutputPattern::parse("b_%04d.exr")->exr_path(3), "b_0003.exr");
  EXPECT_EQ(OutputPattern::parse("c%d.exr")->exr_path(31), "c31.exr");
  // ".EXR" is accepted; the frames are written ".exr", the extension every reader looks for.
  EXPECT_EQ(OutputPattern::parse("d.####.EXR")->exr_path(1), "d.0001.exr");
  auto still = OutputPattern::parse("still.exr");
  ASSERT_TRUE(still);
  EXPECT_FALSE(still->has_placeholder());
  EXPECT_EQ(still->exr_path(5), "still.exr");
}

TEST(OutputPattern, FrameOfReadsOnlyTheSpellingExrPathWrites) {
  auto p = OutputPattern::parse("out/a.####.exr");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->frame_of("a.0007.exr"), 7);
  EXPECT_EQ(p->frame_of("a.12345.exr"), 12345);
  EXPECT_EQ(p->frame_of("a.007.exr"), std::nullopt);    // shorter than the placeholder
  EXPECT_EQ(p->frame_of("a.00007.exr"), std::nullopt);  // a leading zero exr_path never writes
  EXPECT_EQ(p->frame_of("a.00x7.exr"), std::nullopt);
  EXPECT_EQ(p->frame_of("b.0007.exr"), std::nullopt);
  EXPECT_EQ(p->frame_of("a.0007.png"), std::nullopt);
  EXPECT_EQ(p->frame_of(".a.0007.tmp-1-1.exr"), std::nullopt);
  EXPECT_EQ(OutputPattern::parse("still.exr")->frame_of("still.exr"), std::nullopt);
}

}  // namespace
}  // namespace xanim::scenes::playback
