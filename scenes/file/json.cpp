// SPDX-License-Identifier: MIT
#include "scenes/file/json.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace xanim::scenes::file {

const JsonValue::Member* JsonValue::find(std::string_view key) const {
  for (const Member& m : members_) {
    if (m.key == key) return &m;
  }
  return nullptr;
}

std::string_view JsonValue::kind_name(Kind k) {
  switch (k) {
    case Kind::null:
      return "null";
    case Kind::boolean:
      return "a boolean";
    case Kind::number:
      return "a number";
    case Kind::string:
      return "a string";
    case Kind::array:
      return "an array";
    case Kind::object:
      return "an object";
  }
  return "?";
}

class JsonParser {
 public:
  JsonParser(std::string_view text, std::string_view name, std::size_t max_depth)
      : text_(text), name_(name), max_depth_(max_depth) {}

  xanim::Expected<JsonValue> run() {
    skip_space();
    if (!error_.empty()) return xanim::unexpected(xanim::Error(error_, where_));
    JsonValue root;
    if (!value(root, 0)) return xanim::unexpected(xanim::Error(error_, where_));
    skip_space();
    if (!error_.empty()) return xanim::unexpected(xanim::Error(error_, where_));
    if (i_ < text_.size()) {
      fail("expected the end of the file after the top-level value");
      return xanim::unexpected(xanim::Error(error_, where_));
    }
    return root;
  }

 private:
  bool fail(const std::string& what) {
    if (error_.empty()) {
      error_ = what;
      where_ = {std::string(name_), static_cast<long>(line_), static_cast<long>(column_)};
    }
    return false;
  }

  SourcePos here() const { return {line_, column_}; }

  void advance() {
    if (text_[i_] == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    ++i_;
  }

  void skip_space() {
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        advance();
      } else if (c == '/' && i_ + 1 < text_.size() && text_[i_ + 1] == '/') {
        while (i_ < text_.size() && text_[i_] != '\n') advance();
      } else if (c == '/' && i_ + 1 < text_.size() && text_[i_ + 1] == '*') {
        const SourcePos start = here();
        advance();
        advance();
        while (i_ + 1 < text_.size() && !(text_[i_] == '*' && text_[i_ + 1] == '/')) advance();
        if (i_ + 1 >= text_.size()) {
          line_ = start.line;
          column_ = start.column;
          fail("unterminated /* comment");
          i_ = text_.size();
          return;
        }
        advance();
        advance();
      } else {
        return;
      }
    }
  }

  bool literal(std::string_view word) {
    if (text_.substr(i_, word.size()) != word) return false;
    for (std::size_t k = 0; k < word.size(); ++k) advance();
    return true;
  }

  bool value(JsonValue& out, std::size_t depth) {
    if (depth > max_depth_) return fail("nesting deeper than " + std::to_string(max_depth_));
    if (i_ >= text_.size()) return fail("expected a value, found the end of the file");
    out.pos_ = here();
    const char c = text_[i_];
    if (c == '{') return object(out, depth);
    if (c == '[') return array(out, depth);
    if (c == '"') {
      out.kind_ = JsonValue::Kind::string;
      return string(out.string_);
    }
    if (c == '-' || (c >= '0' && c <= '9')) return number(out);
    if (literal("true")) {
      out.kind_ = JsonValue::Kind::boolean;
      out.boolean_ = true;
      return true;
    }
    if (literal("false")) {
      out.kind_ = JsonValue::Kind::boolean;
      return true;
    }
    if (literal("null")) {
      out.kind_ = JsonValue::Kind::null;
      return true;
    }
    return fail(std::string("expected a value (object, array, string, number, true, false or "
                            "null), found '") +
                c + "'");
  }

  bool number(JsonValue& out) {
    const std::size_t start = i_;
    if (text_[i_] == '-') advance();
    auto digits = [&] {
      std::size_t n = 0;
      while (i_ < text_.size() && text_[i_] >= '0' && text_[i_] <= '9') {
        advance();
        ++n;
      }
      return n;
    };
    if (digits() == 0) return fail("expected digits in a number");
    if (i_ < text_.size() && text_[i_] == '.') {
      advance();
      if (digits() == 0) return fail("expected digits after the decimal point");
    }
    if (i_ < text_.size() && (text_[i_] == 'e' || text_[i_] == 'E')) {
      advance();
      if (i_ < text_.size() && (text_[i_] == '+' || text_[i_] == '-')) advance();
      if (digits() == 0) return fail("expected digits in the exponent");
    }
    double v = 0.0;
    const char* first = text_.data() + start;
    const char* last = text_.data() + i_;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || ptr != last || !std::isfinite(v)) {
      return fail("number out of range: " + std::string(first, last));
    }
    out.kind_ = JsonValue::Kind::number;
    out.number_ = v;
    return true;
  }

  static void append_utf8(std::string& s, unsigned cp) {
    if (cp < 0x80) {
      s += static_cast<char>(cp);
    } else if (cp < 0x800) {
      s += static_cast<char>(0xC0 | (cp >> 6));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      s += static_cast<char>(0xE0 | (cp >> 12));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      s += static_cast<char>(0xF0 | (cp >> 18));
      s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  bool hex4(unsigned& out) {
    out = 0;
    for (int k = 0; k < 4; ++k) {
      if (i_ >= text_.size()) return fail("unterminated \\u escape");
      const char c = text_[i_];
      unsigned d;
      if (c >= '0' && c <= '9') {
        d = static_cast<unsigned>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        d = static_cast<unsigned>(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        d = static_cast<unsigned>(c - 'A' + 10);
      } else {
        return fail("expected four hex digits after \\u");
      }
      out = out * 16 + d;
      advance();
    }
    return true;
  }

  bool string(std::string& out) {
    advance();  // "
    for (;;) {
      if (i_ >= text_.size()) return fail("unterminated string");
      const char c = text_[i_];
      if (c == '"') {
        advance();
        return true;
      }
      if (static_cast<unsigned char>(c) < 0x20) {
        return fail("control character in a string (write \\n, \\t, …)");
      }
      if (c != '\\') {
        out += c;
        advance();
        continue;
      }
      advance();
      if (i_ >= text_.size()) return fail("unterminated string");
      const char e = text_[i_];
      advance();
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out += e;
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          unsigned cp = 0;
          if (!hex4(cp)) return false;
          if (cp >= 0xD800 && cp < 0xDC00) {
            unsigned low = 0;
            if (!literal("\\u") || !hex4(low) || low < 0xDC00 || low >= 0xE000) {
              return fail("expected the low half of a surrogate pair");
            }
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          } else if (cp >= 0xDC00 && cp < 0xE000) {
            return fail("unpaired low surrogate in \\u escape");
          }
          append_utf8(out, cp);
          break;
        }
        default:
          return fail(std::string("unknown escape \\") + e);
      }
    }
  }

  bool array(JsonValue& out, std::size_t depth) {
    out.kind_ = JsonValue::Kind::array;
    advance();  // [
    for (;;) {
      skip_space();
      if (!error_.empty()) return false;
      if (i_ >= text_.size()) return fail("unterminated array: expected ']'");
      if (text_[i_] == ']') {
        advance();
        return true;
      }
      JsonValue element;
      if (!value(element, depth + 1)) return false;
      out.array_.push_back(std::move(element));
      skip_space();
      if (!error_.empty()) return false;
      if (i_ >= text_.size()) return fail("unterminated array: expected ',' or ']'");
      if (text_[i_] == ',') {
        advance();
      } else if (text_[i_] != ']') {
        return fail(std::string("expected ',' or ']' in an array, found '") + text_[i_] + "'");
      }
    }
  }

  bool object(JsonValue& out, std::size_t depth) {
    out.kind_ = JsonValue::Kind::object;
    advance();  // {
    for (;;) {
      skip_space();
      if (!error_.empty()) return false;
      if (i_ >= text_.size()) return fail("unterminated object: expected '}'");
      if (text_[i_] == '}') {
        advance();
        return true;
      }
      if (text_[i_] != '"') {
        return fail(std::string("expected a quoted field name, found '") + text_[i_] + "'");
      }
      JsonValue::Member m;
      m.key_pos = here();
      if (!string(m.key)) return false;
      if (out.find(m.key) != nullptr) {
        line_ = m.key_pos.line;
        column_ = m.key_pos.column;
        return fail("duplicate field \"" + m.key + "\"");
      }
      skip_space();
      if (!error_.empty()) return false;
      if (i_ >= text_.size() || text_[i_] != ':') {
        return fail("expected ':' after field \"" + m.key + "\"");
      }
      advance();
      skip_space();
      if (!error_.empty()) return false;
      if (!value(m.value, depth + 1)) return false;
      out.members_.push_back(std::move(m));
      skip_space();
      if (!error_.empty()) return false;
      if (i_ >= text_.size()) return fail("unterminated object: expected ',' or '}'");
      if (text_[i_] == ',') {
        advance();
      } else if (text_[i_] != '}') {
        return fail(std::string("expected ',' or '}' in an object, found '") + text_[i_] + "'");
      }
    }
  }

  std::string_view text_;
  std::string_view name_;
  std::size_t max_depth_;
  std::size_t i_ = 0;
  std::size_t line_ = 1;
  std::size_t column_ = 1;
  std::string error_;  // what was expected, at where_
  xanim::FileLocation where_;
};

xanim::Expected<JsonValue> parse_json(std::string_view text, std::string_view name,
                                      std::size_t max_depth) {
  return JsonParser(text, name, max_depth).run();
}

}  // namespace xanim::scenes::file
