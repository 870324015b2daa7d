// SPDX-License-Identifier: MIT
// The scene files' JSON reader: comments allowed (SCENE-AND-TIMELINE.md "Scene file"), errors
// with line and column.
#include "scenes/file/json.h"

#include "base/json_text.h"

#include <gtest/gtest.h>

#include <string>

namespace xanim::scenes::file {
namespace {

std::string error_of(std::string_view text) {
  auto r = parse_json(text, "t.json");
  return r ? std::string("(parsed)") : to_string(r.error());
}

TEST(ParseJson, ReportsTheLineAndColumnOfEveryError) {
  EXPECT_EQ(error_of(""), "t.json:1:1: expected a value, found the end of the file");
  EXPECT_EQ(error_of("{\n  \"a\": 1,\n  \"a\": 2\n}"), "t.json:3:3: duplicate field \"a\"");
  EXPECT_EQ(error_of("{\"a\" 1}"), "t.json:1:6: expected ':' after field \"a\"");
  EXPECT_EQ(error_of("[1, 2"), "t.json:1:6: unterminated array: expected ',' or ']'");
  EXPECT_EQ(error_of("\"abc"), "t.json:1:5: unterminated string");
  EXPECT_EQ(error_of("{a: 1}"), "t.json:1:2: expected a quoted field name, found 'a'");
  EXPECT_EQ(error_of("1e999"), "t.json:1:6: number out of range: 1e999");
  EXPECT_EQ(error_of("[1] 2"),
            "t.json:1:5: expected the end of the file after the top-level value");
  EXPECT_EQ(error_of("/* open"), "t.json:1:1: unterminated /* comment");
  EXPECT_EQ(error_of("\"\\q\""), "t.json:1:4: unknown escape \\q");
  EXPECT_EQ(error_of("tru"),
            "t.json:1:1: expected a value (object, array, string, number, true, "
            "false or null), found 't'");
  EXPECT_EQ(error_of("-"), "t.json:1:2: expected digits in a number");
  std::string deep(100, '[');
  EXPECT_EQ(error_of(deep), "t.json:1:66: nesting deeper than 64");
}

TEST(ParseJson, AcceptsCommentsAndTrailingCommas) {
  auto r = parse_json(R"({
    // a comment
    "a": [1, 2.5e1, -3,],  /* another */
    "b": {"c": "x\u00e9\n", "d": true, "e": null,},
  })",
                      "t.json");
  ASSERT_TRUE(r) << to_string(r.error());
  const JsonValue& v = *r;
  ASSERT_TRUE(v.is(JsonValue::Kind::object));
  const auto* a = v.find("a");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->key_pos.line, 3u);
  EXPECT_EQ(a->key_pos.column, 5u);
  ASSERT_EQ(a->value.array().size(), 3u);
  EXPECT_EQ(a->value.array()[1].number(), 25.0);
  EXPECT_EQ(a->value.array()[2].pos().column, 21u);
  const auto* b = v.find("b");
  EXPECT_EQ(b->value.find("c")->value.string(), "x\xc3\xa9\n");
  EXPECT_TRUE(b->value.find("d")->value.boolean());
  EXPECT_TRUE(b->value.find("e")->value.is(JsonValue::Kind::null));
}

TEST(JsonNumber, RoundTripsDoubles) {
  for (double v : {0.1, 1.0 / 3.0, -42.857142857142854, 1e-300, 123456789.0}) {
    auto r = parse_json(json_number(v), "n");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->number(), v);
  }
  EXPECT_EQ(json_number(1.0 / 0.0), "null");
  EXPECT_EQ(json_string("a\"b\\\n\x01"), "\"a\\\"b\\\\\\n\\u0001\"");
}

}  // namespace
}  // namespace xanim::scenes::file
