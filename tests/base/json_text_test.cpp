// SPDX-License-Identifier: MIT
// base/json_text.h: JSON string literals for any bytes.
#include "base/json_text.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace xanim
