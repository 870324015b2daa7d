// SPDX-License-Identifier: MIT
// base/markup_text.h: text for XML and HTML content and attribute values.
#include "base/markup_text.h"

#include <gtest/gtest.h>

namespace xanim {
namespace {

TEST(MarkupEscape, EscapesTheFourCharactersMarkupGivesMeaning) {
  EXPECT_EQ(markup_escape("<a href=\"x\">&</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&lt;/a&gt;");
  // An escape is escaped again: the text is the text, not markup.
  EXPECT_EQ(markup_escape("&amp;"), "&amp;amp;");
}

TEST(MarkupEscape, LeavesEveryOtherByteAsItIs) {
  EXPECT_EQ(markup_escape(""), "");
  EXPECT_EQ(markup_escape("Walk 'fast' \xC3\xA7\n\t"), "Walk 'fast' \xC3\xA7\n\t");
  EXPECT_EQ(markup_escape(std::string_view("a\0b", 3)), std::string("a\0b", 3));
}

}  // namespace
}  // namespace xanim
