// SPDX-License-Identifier: MIT
// base/number_text.h: format_g writes what printf's "%g" writes (C11 7.21.6.1, the g conversion
// with the default precision 6), worked out by hand here.
#include "base/number_text.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <limits>

namespace xanim {
namespace {

TEST(FormatG, ValuesThatAreNoNumber) {
  EXPECT_EQ(format_g(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_g(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(format_g(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_g(-std::numeric_limits<double>::quiet_NaN()), "-nan");
}

TEST(FormatG, TrailingZerosAndPointAreDropped) {
  EXPECT_EQ(format_g(0.0), "0");
  EXPECT_EQ(format_g(-0.0), "-0");
  EXPECT_EQ(format_g(360.0), "360");
  EXPECT_EQ(format_g(22.5), "22.5");
  EXPECT_EQ(format_g(0.5), "0.5");
  EXPECT_EQ(format_g(-1.25), "-1.25");
  EXPECT_EQ(format_g(0.001), "0.001");  // the check's default fail threshold
}

TEST(FormatG, SixSignificantDigitsRoundedToNearest) {
  EXPECT_EQ(format_g(1.0 / 3.0), "0.333333");
  EXPECT_EQ(format_g(2.0 / 3.0), "0.666667");
  EXPECT_EQ(format_g(123456.0), "123456");
  EXPECT_EQ(format_g(1234.5678), "1234.57");
  EXPECT_EQ(format_g(0.1234567), "0.123457");
  EXPECT_EQ(format_g(29.97002997), "29.97");  // 30000/1001 fps
}

// The exponent form: X < -4 or X >= 6, where X is the decimal exponent after rounding to six
// digits (so 999999.5 rounds up to 1e+06).
TEST(FormatG, ExponentFormOutsideOneTenThousandthToAMillion) {
  EXPECT_EQ(format_g(999999.0), "999999");
  EXPECT_EQ(format_g(999999.5), "1e+06");
  EXPECT_EQ(format_g(1e6), "1e+06");
  EXPECT_EQ(format_g(1234567.0), "1.23457e+06");
  EXPECT_EQ(format_g(0.0001), "0.0001");
  EXPECT_EQ(format_g(0.00001), "1e-05");
  EXPECT_EQ(format_g(-0.000015), "-1.5e-05");
  EXPECT_EQ(format_g(1e100), "1e+100");
}

TEST(FormatG, TheLongestOutputsFitWhole) {
  EXPECT_EQ(format_g(-DBL_MIN), "-2.22507e-308");
  EXPECT_EQ(format_g(-DBL_MAX), "-1.79769e+308");
  EXPECT_EQ(format_g(-DBL_TRUE_MIN), "-4.94066e-324");
}

}  // namespace
}  // namespace xanim
