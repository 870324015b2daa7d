// SPDX-License-Identifier: MIT
// location_of_byte (base/text_location.h): the line and column of nlohmann's byte count, worked
// out by hand on a three-line text.
//   byte:  1 2 3 4 | 5 6 7 8 | 9
//   text:  { \n " a | " : \n  | }        ("{\n\"a\":\n}")
#include "base/text_location.h"

#include <gtest/gtest.h>

namespace xanim {
namespace {

TEST(TextLocation, TheByteCountIsTheOffendingBytesPlace) {
  const std::string_view text = "{\n\"a\":\n}";
  EXPECT_EQ(location_of_byte(text, 1, "f.json"), (FileLocation{"f.json", 1, 1}));  // '{'
  EXPECT_EQ(location_of_byte(text, 2, "f.json"), (FileLocation{"f.json", 1, 2}));  // its '\n'
  EXPECT_EQ(location_of_byte(text, 3, "f.json"), (FileLocation{"f.json", 2, 1}));  // '"'
  EXPECT_EQ(location_of_byte(text, 6, "f.json"), (FileLocation{"f.json", 2, 4}));  // ':'
  EXPECT_EQ(location_of_byte(text, 8, "f.json"), (FileLocation{"f.json", 3, 1}));  // '}'
}

TEST(TextLocation, EdgesAreTheTextsEnds) {
  const std::string_view text = "ab\ncd";
  EXPECT_EQ(location_of_byte(text, 0, "t"), (FileLocation{"t", 1, 1}));
  // A truncated text: nlohmann counts one byte past the end; the place is after the last byte.
  EXPECT_EQ(location_of_byte(text, 6, "t"), (FileLocation{"t", 2, 3}));
  EXPECT_EQ(location_of_byte(text, 1000, "t"), (FileLocation{"t", 2, 3}));
  EXPECT_EQ(location_of_byte("", 1, ""), (FileLocation{"", 1, 1}));
}

}  // namespace
}  // namespace xanim
