// SPDX-License-Identifier: MIT
// base/json_text.h: JSON string literals for any bytes, numbers that read back identically.
#include "base/json_text.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

namespace xanim {
namespace {

TEST(JsonString, EscapesWhatJsonRequires) {
  // RFC 8259 7: quotation mark, reverse solidus and the control characters U+0000 to U+001F.
  EXPECT_EQ(json_string("a\"b\\\n\x01"), "\"a\\\"b\\\\\\n\\u0001\"");
  EXPECT_EQ(json_string("\x1f\b\f\r\t"), "\"\\u001f\\u0008\\u000c\\r\\t\"");
  EXPECT_EQ(json_string(std::string_view("\0", 1)), "\"\\u0000\"");
}

// RFC 3629 section 4: names from .X files may hold any bytes (a set named "Lan\xE7" in
// Latin-1); JSON text must be UTF-8 (RFC 8259 8.1), so each invalid byte becomes U+FFFD.
TEST(JsonString, InvalidUtf8BecomesReplacementCharacters) {
  const std::string replacement = "\xEF\xBF\xBD";
  EXPECT_EQ(json_string("Lan\xE7"), "\"Lan" + replacement + "\"");
  EXPECT_EQ(valid_utf8("\xC3\xA7"), "\xC3\xA7");                                   // U+00E7, valid
  EXPECT_EQ(valid_utf8("\xC0\xAF"), replacement + replacement);                    // overlong '/'
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), replacement + replacement + replacement);  // a surrogate
  EXPECT_EQ(valid_utf8("\xF4\x90\x80\x80"),
            replacement + replacement + replacement + replacement);     // > U+10FFFF
  EXPECT_EQ(valid_utf8("\xF0\x9F\x98\x80"), "\xF0\x9F\x98\x80");        // U+1F600, valid
  EXPECT_EQ(valid_utf8("a\xE2\x82"), "a" + replacement + replacement);  // cut short
}

// The shortest form that reads back to the same double (std::to_chars), so timelines and
// check.json are stable across runs and libraries; JSON has no infinities or NaN.
TEST(JsonNumber, ShortestFormThatReadsBackIdentically) {
  EXPECT_EQ(json_number(0.1), "0.1");
  EXPECT_EQ(json_number(2.0), "2");
  EXPECT_EQ(json_number(-0.0), "-0");
  EXPECT_EQ(json_number(1e-300), "1e-300");
  EXPECT_EQ(json_number(1.0 / 3.0), "0.3333333333333333");
  for (const double v : {1.0 / 3.0, -42.857142857142854, 123456789.0, 5e-324, 1.7976931348623157e308}) {
    EXPECT_EQ(std::strtod(json_number(v).c_str(), nullptr), v) << json_number(v);
  }
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_number(-std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_number(std::numeric_limits<double>::quiet_NaN()), "null");
}

}  // namespace
}  // namespace xanim
