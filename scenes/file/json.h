// SPDX-License-Identifier: MIT
//
// A JSON reader for scene files that remembers where every value and key came from, so a
// semantic error ("unknown field", "expected a number") can name the file, line, column and
// field. Accepts JSON plus `//` and `/* */` comments and trailing commas (scene files are
// written by hand). Numbers are doubles; integers up to 2^53 are exact.
#pragma once

#include "base/expected.h"

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace xanim::scenes::file {

struct SourcePos {
  std::size_t line = 1;    // 1-based
  std::size_t column = 1;  // 1-based, in bytes
};

class JsonValue {
 public:
  enum class Kind { null, boolean, number, string, array, object };

  struct Member;  // defined below: it holds a JsonValue

  Kind kind() const { return kind_; }
  const SourcePos& pos() const { return pos_; }
  bool is(Kind k) const { return kind_ == k; }

  bool boolean() const { return boolean_; }
  double number() const { return number_; }
  const std::string& string() const { return string_; }
  const std::vector<JsonValue>& array() const { return array_; }
  // Members in file order (duplicate keys are a parse error).
  const std::vector<Member>& members() const { return members_; }
  const Member* find(std::string_view key) const;

  static std::string_view kind_name(Kind k);

 private:
  friend class JsonParser;
  Kind kind_ = Kind::null;
  SourcePos pos_;
  bool boolean_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<JsonValue> array_;
  std::vector<Member> members_;
};

struct JsonValue::Member {
  std::string key;
  SourcePos key_pos;
  JsonValue value;
};

// Parses `text`; an error says what was expected, its place is `name`, the line and the column
// (to_string: "<name>:<line>:<column>: <what was expected>"). Nesting deeper than
// `max_depth` is an error.
xanim::Expected<JsonValue> parse_json(std::string_view text, std::string_view name,
                                      std::size_t max_depth = 64);

}  // namespace xanim::scenes::file
