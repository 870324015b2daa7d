// SPDX-License-Identifier: MIT
// Exact frame rates and the frame start times movie writers derive from them
// (render/frame_rate.h).
#include "render/frame_rate.h"

#include <limits>

#include <gtest/gtest.h>

namespace xanim::render {
namespace {

TEST(FrameRate, RejectsTextThatIsNoRate) {
  for (const char* text : {"", "0", "-30", "30/0", "0/1", "/1001", "30000/", "abc", "30fps", "1.",
                           ".5", "1e3", "30/1.5", "2000", "1/601", "3 0"}) {
    EXPECT_FALSE(parse_frame_rate(text)) << text;
  }
  auto r = parse_frame_rate("30/0");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "frame rate \"30/0\": expected N/D with positive integers N and D");
  r = parse_frame_rate("2000");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "frame rate 2000 is outside [1/600, 1000] fps");
}

TEST(FrameRate, ParsesIntegersFractionsAndExactDecimals) {
  EXPECT_EQ(parse_frame_rate("30").value(), (FrameRate{30, 1}));
  EXPECT_EQ(parse_frame_rate("30000/1001").value(), (FrameRate{30000, 1001}));
  EXPECT_EQ(parse_frame_rate("24000/1001").value(), (FrameRate{24000, 1001}));
  // A decimal is exactly its digits: 29.97 is not NTSC's 30000/1001.
  EXPECT_EQ(parse_frame_rate("29.97").value(), (FrameRate{2997, 100}));
  EXPECT_EQ(parse_frame_rate("23.976").value(), (FrameRate{23976, 1000}));
  EXPECT_EQ(parse_frame_rate("0.5").value(), (FrameRate{5, 10}));
  EXPECT_EQ(parse_frame_rate("1000").value(), (FrameRate{1000, 1}));
}

TEST(FrameRate, RecoversTheRationalOfADouble) {
  EXPECT_EQ(frame_rate_from_fps(30.0).value(), (FrameRate{30, 1}));
  EXPECT_EQ(frame_rate_from_fps(30000.0 / 1001.0).value(), (FrameRate{30000, 1001}));
  EXPECT_EQ(frame_rate_from_fps(24000.0 / 1001.0).value(), (FrameRate{24000, 1001}));
  EXPECT_EQ(frame_rate_from_fps(23.976).value(), (FrameRate{2997, 125}));
  EXPECT_EQ(frame_rate_from_fps(12.5).value(), (FrameRate{25, 2}));
  EXPECT_FALSE(frame_rate_from_fps(0.0));
  EXPECT_FALSE(frame_rate_from_fps(-30.0));
  EXPECT_FALSE(frame_rate_from_fps(1001.0));
  EXPECT_FALSE(frame_rate_from_fps(std::numeric_limits<double>::quiet_NaN()));
  // pi's best fraction with a denominator up to 10^5, 312689/99532, is 9e-12 relative off.
  auto pi = frame_rate_from_fps(3.14159265358979);
  ASSERT_FALSE(pi);
  EXPECT_EQ(pi.error().message,
            "frame rate 3.141593 is no fraction with a denominator up to 100000; give it as N/D");
  EXPECT_EQ(frame_rate_from_fps(312689.0 / 99532.0).value(), (FrameRate{312689, 99532}));
}

TEST(FrameRate, ValidatesTerms) {
  EXPECT_TRUE(validate(FrameRate{30, 1}));
  EXPECT_FALSE(validate(FrameRate{0, 1}));
  EXPECT_FALSE(validate(FrameRate{30, 0}));
  EXPECT_FALSE(validate(FrameRate{30, -1}));
  EXPECT_FALSE(validate(FrameRate{kMaxFrameRateTerm + 1, 1}));
  EXPECT_FALSE(validate(FrameRate{1, 601}));  // one frame in 601 s
  EXPECT_TRUE(validate(FrameRate{1, 600}));
}

TEST(FrameRate, FrameStartsRoundDownSoDurationsAddUp) {
  // 30 fps in 1/100 s:  frame   0   1   2    3    4    5    6
  //                     start   0   3   6   10   13   16   20   -> durations 3, 3, 4, 3, 3, 4
  const FrameRate thirty{30, 1};
  const int64_t starts[] = {0, 3, 6, 10, 13, 16, 20};
  for (int k = 0; k < 7; ++k) EXPECT_EQ(thirty.frame_start_ticks(k, 100), starts[k]) << k;
  EXPECT_EQ(thirty.frame_start_ticks(600, 100), 2000);
  // 30000/1001: frame k starts at floor(100 k * 1001 / 30000) cs; 600 frames last 20.02 s.
  const FrameRate ntsc{30000, 1001};
  EXPECT_EQ(ntsc.frame_start_ticks(3, 100), 10);  // 10.01 cs
  EXPECT_EQ(ntsc.frame_start_ticks(600, 100), 2002);
  EXPECT_EQ(ntsc.frame_start_ticks(30000, 100), 100100);
  // No overflow for long sequences at extreme terms.
  const FrameRate slow{kMaxFrameRateTerm, kMaxFrameRateTerm};
  EXPECT_EQ(slow.frame_start_ticks(1000000000, 90000), 90000LL * 1000000000LL);
  EXPECT_EQ(ntsc.to_string(), "30000/1001");
  EXPECT_EQ(thirty.to_string(), "30");
}

}  // namespace
}  // namespace xanim::render
