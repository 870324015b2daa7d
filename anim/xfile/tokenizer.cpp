// SPDX-License-Identifier: MIT
#include "anim/xfile/tokenizer.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace xanim::anim::xfile {

namespace {

constexpr bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\0';
}

constexpr bool is_punct(char c) {
  switch (c) {
    case '{':
    case '}':
    case '[':
    case ']':
    case '(':
    case ')':
    case '<':
    case '>':
    case ',':
    case ';':
    case '"':
      return true;
    default:
      return false;
  }
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::uint32_t u16_at(std::string_view d, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(d[at])) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(d[at + 1])) << 8);
}
std::uint32_t u32_at(std::string_view d, std::size_t at) {
  return u16_at(d, at) | (u16_at(d, at + 2) << 16);
}

std::string clip(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) {
    auto u = static_cast<unsigned char>(c);
    out += (u >= 0x20 && u < 0x7f) ? c : '?';
  }
  if (s.size() > 40) out += "...";
  return out;
}

// Plain decimals ("-12.375", "0.000000", "7") with few significant digits, converted exactly:
// the digits as an integer m and the power of ten 10^k are both exactly representable (m < 2^24
// and k <= 10 for float, m < 2^53 and k <= 22 for double), so one IEEE division m / 10^k is the
// correctly rounded result, the same value from_chars gives (Clinger's fast path). Anything else
// (exponents, long mantissas, stray characters) returns false for from_chars to handle. Exporters
// write almost every number this way, and from_chars was the largest single cost of a text load.
template <class F>
bool plain_decimal(std::string_view s, F& out) {
  constexpr std::uint64_t kMaxMantissa = std::is_same_v<F, float> ? (1u << 24) : (1ull << 53);
  constexpr int kMaxPow10 = std::is_same_v<F, float> ? 10 : 22;
  static constexpr F kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                 1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  std::size_t i = 0;
  const bool negative = !s.empty() && s[0] == '-';
  if (negative) ++i;
  std::uint64_t m = 0;
  int digits = 0, fraction = 0;
  bool dot = false;
  for (; i < s.size(); ++i) {
    char c = s[i];
    if (c >= '0' && c <= '9') {
      m = m * 10 + static_cast<unsigned>(c - '0');
      if (m >= kMaxMantissa) return false;
      ++digits;
      if (dot) ++fraction;
    } else if (c == '.' && !dot) {
      dot = true;
    } else {
      return false;
    }
  }
  if (digits == 0 || fraction > kMaxPow10) return false;
  F v = static_cast<F>(m) / kPow10[fraction];
  out = negative ? -v : v;
  return true;
}

// Visual C++ printf output for non-finite values, as Blender's and other exporters wrote them.
bool is_msvc_nonfinite(std::string_view w) {
  if (!w.empty() && (w[0] == '-' || w[0] == '+')) w.remove_prefix(1);
  std::size_t hash = w.find('#');
  if (hash == std::string_view::npos) {
    return w == "nan" || w == "NaN" || w == "NAN" || w == "inf" || w == "INF" || w == "Inf";
  }
  std::string_view tail = w.substr(hash + 1);
  return tail.starts_with("QNAN") || tail.starts_with("SNAN") || tail.starts_with("IND") ||
         tail.starts_with("INF");
}

}  // namespace

std::string to_string(const Guid& g) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%08X-%04X-%04X-%02X%02X-%02X%02X%02X%02X%02X%02X", g.data1,
                g.data2, g.data3, g.data4[0], g.data4[1], g.data4[2], g.data4[3], g.data4[4],
                g.data4[5], g.data4[6], g.data4[7]);
  return buf;
}

std::optional<Guid> parse_guid(std::string_view t) {
  if (t.size() != 36 || t[8] != '-' || t[13] != '-' || t[18] != '-' || t[23] != '-') {
    return std::nullopt;
  }
  auto hex = [&](std::size_t at, std::size_t n, std::uint64_t& out) {
    out = 0;
    for (std::size_t i = 0; i < n; ++i) {
      int v = hex_value(t[at + i]);
      if (v < 0) return false;
      out = out * 16 + static_cast<unsigned>(v);
    }
    return true;
  };
  Guid g;
  std::uint64_t v = 0;
  if (!hex(0, 8, v)) return std::nullopt;
  g.data1 = static_cast<std::uint32_t>(v);
  if (!hex(9, 4, v)) return std::nullopt;
  g.data2 = static_cast<std::uint16_t>(v);
  if (!hex(14, 4, v)) return std::nullopt;
  g.data3 = static_cast<std::uint16_t>(v);
  const std::size_t at4[8] = {19, 21, 24, 26, 28, 30, 32, 34};
  for (int i = 0; i < 8; ++i) {
    if (!hex(at4[i], 2, v)) return std::nullopt;
    g.data4[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v);
  }
  return g;
}

std::string describe(const Token& t) {
  switch (t.kind) {
    case TokenKind::end:
      return "end of file";
    case TokenKind::error:
      return "an invalid token";
    case TokenKind::word:
      return std::string("'") + clip(t.text) + "'";
    case TokenKind::name:
      return t.text.empty() ? "an empty name" : std::string("name '") + clip(t.text) + "'";
    case TokenKind::string:
      return std::string("string \"") + clip(t.text) + "\"";
    case TokenKind::guid:
      return std::string("GUID <") + to_string(t.guid) + ">";
    case TokenKind::integer:
      return std::string("integer ") + std::to_string(t.integer);
    case TokenKind::int_list:
      return std::string("a list of ") + std::to_string(t.integer) + " integers";
    case TokenKind::float_list:
      return std::string("a list of ") + std::to_string(t.integer) + " floats";
    case TokenKind::lbrace:
      return "'{'";
    case TokenKind::rbrace:
      return "'}'";
    case TokenKind::lparen:
      return "'('";
    case TokenKind::rparen:
      return "')'";
    case TokenKind::lbracket:
      return "'['";
    case TokenKind::rbracket:
      return "']'";
    case TokenKind::lt:
      return "'<'";
    case TokenKind::gt:
      return "'>'";
    case TokenKind::dot:
      return "'.'";
    case TokenKind::comma:
      return "','";
    case TokenKind::semicolon:
      return "';'";
    case TokenKind::keyword:
      return std::string("keyword token ") + std::to_string(static_cast<unsigned>(t.keyword));
  }
  return "?";
}

Tokenizer::Tokenizer(const Source& source)
    : source_(source),
      data_(source.data()),
      pos_(source.body_begin()),
      binary_(source.format().encoding == Encoding::binary),
      float64_(source.format().float_bits == 64) {}

void Tokenizer::set_error(std::size_t offset, std::string_view message) {
  if (!error_) error_ = source_.error_at(offset, message);
}

Token Tokenizer::fail(std::size_t offset, std::string_view message) {
  set_error(offset, message);
  Token t;
  t.kind = TokenKind::error;
  t.offset = offset;
  return t;
}

std::size_t Tokenizer::remaining_bytes() const {
  std::size_t p = peeked_ ? peeked_->offset : (binary_ && list_left_ > 0 ? list_pos_ : pos_);
  return p < data_.size() ? data_.size() - p : 0;
}

Token Tokenizer::next() {
  if (peeked_) {
    Token t = *peeked_;
    peeked_.reset();
    return t;
  }
  if (list_left_ > 0) {
    // Structure follows a list that still holds values: the caller decided to drop them.
    pos_ = list_pos_ + list_left_ * (list_is_float_ ? (float64_ ? 8u : 4u) : 4u);
    list_left_ = 0;
  }
  return lex();
}

const Token& Tokenizer::peek() {
  if (!peeked_) peeked_ = next();
  return *peeked_;
}

Token Tokenizer::lex() {
  if (error_) {
    Token t;
    t.kind = TokenKind::error;
    t.offset = pos_;
    return t;
  }
  return binary_ ? lex_binary() : lex_text();
}

Token Tokenizer::lex_text() {
  const std::size_t n = data_.size();
  for (;;) {
    while (pos_ < n && is_space(data_[pos_])) ++pos_;
    if (pos_ >= n) {
      Token t;
      t.offset = n;
      return t;
    }
    char c = data_[pos_];
    // Both comment forms, anywhere a token may start: dwarf.x, heli.x, Cube.x and untitled.x have
    // them (xfile-format.md §3).
    if (c == '#' || (c == '/' && pos_ + 1 < n && data_[pos_ + 1] == '/')) {
      while (pos_ < n && data_[pos_] != '\n' && data_[pos_] != '\r') ++pos_;
      continue;
    }
    break;
  }
  Token t;
  t.offset = pos_;
  char c = data_[pos_];
  auto single = [&](TokenKind k) {
    t.kind = k;
    ++pos_;
    return t;
  };
  switch (c) {
    case '{':
      return single(TokenKind::lbrace);
    case '}':
      return single(TokenKind::rbrace);
    case '[':
      return single(TokenKind::lbracket);
    case ']':
      return single(TokenKind::rbracket);
    case '(':
      return single(TokenKind::lparen);
    case ')':
      return single(TokenKind::rparen);
    case '>':
      return single(TokenKind::gt);
    case ',':
      return single(TokenKind::comma);
    case ';':
      return single(TokenKind::semicolon);
    case '"': {
      // No escapes: a string ends at the next quote. The doubled backslashes of Windows paths
      // (tiny.x's "tiny\\Tiny_skin.dds") are collapsed when the value is read (read_string), as
      // assimp does.
      std::size_t close = data_.find('"', pos_ + 1);
      if (close == std::string_view::npos) {
        return fail(pos_, "unterminated string: expected a closing '\"' before the end of file");
      }
      t.kind = TokenKind::string;
      t.text = data_.substr(pos_ + 1, close - pos_ - 1);
      pos_ = close + 1;
      return t;
    }
    case '<': {
      std::size_t close = data_.find('>', pos_ + 1);
      std::string_view inner = close == std::string_view::npos
                                   ? std::string_view{}
                                   : data_.substr(pos_ + 1, close - pos_ - 1);
      // Tolerate spaces inside the brackets (`< F406B180-… >` in the chapter's listings).
      while (!inner.empty() && is_space(inner.front())) inner.remove_prefix(1);
      while (!inner.empty() && is_space(inner.back())) inner.remove_suffix(1);
      std::optional<Guid> g =
          // A GUID is 38 characters with its brackets, a few more with the spaces tolerated above:
          // a '>' further off closes something else, so the '<' is an error.
          close == std::string_view::npos || close - pos_ > 64 ? std::nullopt : parse_guid(inner);
      if (!g) {
        return fail(pos_, "expected a GUID <XXXXXXXX-XXXX-XXXX-XXXX-XXXXXXXXXXXX>, found '" +
                              clip(data_.substr(pos_, 40)) + "'");
      }
      t.kind = TokenKind::guid;
      t.guid = *g;
      pos_ = close + 1;
      return t;
    }
    default:
      break;
  }
  std::size_t start = pos_;
  while (pos_ < n) {
    char d = data_[pos_];
    if (is_space(d) || is_punct(d)) break;
    // A word is any run up to a space, punctuation or comment (assimp's reading, the safer one:
    // xfile-format.md §3), not only Wine's letters, digits, '_' and '-'; whether it is a name or a
    // number is the parser's to decide.
    if (d == '/' && pos_ + 1 < n && data_[pos_ + 1] == '/') break;
    ++pos_;
  }
  t.kind = TokenKind::word;
  t.text = data_.substr(start, pos_ - start);
  return t;
}

Token Tokenizer::lex_binary() {
  const std::size_t n = data_.size();
  Token t;
  t.offset = pos_;
  if (pos_ >= n) {
    t.offset = n;
    return t;
  }
  if (n - pos_ < 2) return fail(pos_, "truncated token: expected a 2-byte token id");
  std::uint32_t id = u16_at(data_, pos_);
  std::size_t p = pos_ + 2;
  auto error_token = [&] {
    Token e;
    e.kind = TokenKind::error;
    e.offset = pos_;
    return e;
  };
  auto need = [&](std::uint64_t bytes, const char* what) {
    if (bytes > n - p) {
      fail(pos_, std::string("truncated ") + what + std::string(": needs ") +
                     std::to_string(bytes) + std::string(" bytes, ") + std::to_string(n - p) +
                     " left");
      return false;
    }
    return true;
  };
  switch (id) {
    case 1:    // NAME
    case 2: {  // STRING
      if (!need(4, id == 1 ? "name" : "string")) return error_token();
      std::uint32_t len = u32_at(data_, p);
      p += 4;
      if (!need(len, id == 1 ? "name" : "string")) return error_token();
      t.kind = id == 1 ? TokenKind::name : TokenKind::string;
      t.text = data_.substr(p, len);
      p += len;
      if (id == 2 && n - p >= 2) {
        // The terminator is a 2-byte ',' or ';' token (every real file; the SDK page's DWORD is
        // wrong).
        std::uint32_t term = u16_at(data_, p);
        if (term == 19 || term == 20) p += 2;
      }
      pos_ = p;
      return t;
    }
    case 3:
      if (!need(4, "integer")) return error_token();
      t.kind = TokenKind::integer;
      t.integer = u32_at(data_, p);
      pos_ = p + 4;
      return t;
    case 5: {
      if (!need(16, "GUID")) return error_token();
      t.kind = TokenKind::guid;
      t.guid.data1 = u32_at(data_, p);
      t.guid.data2 = static_cast<std::uint16_t>(u16_at(data_, p + 4));
      t.guid.data3 = static_cast<std::uint16_t>(u16_at(data_, p + 6));
      for (std::size_t i = 0; i < 8; ++i) {
        t.guid.data4[i] = static_cast<std::uint8_t>(data_[p + 8 + i]);
      }
      pos_ = p + 16;
      return t;
    }
    case 6:
    case 7: {
      const char* what = id == 6 ? "integer list" : "float list";
      if (!need(4, what)) return error_token();
      std::uint32_t count = u32_at(data_, p);
      p += 4;
      // The header's float size decides the width of a float list's values; Wine always reads 4
      // bytes, a bug (xfile-format.md §4).
      std::uint64_t elem = id == 6 ? 4 : (float64_ ? 8 : 4);
      // Checked against the bytes left before anything is read: the count is the file's and may be
      // four billion.
      if (!need(count * elem, what)) return error_token();
      t.kind = id == 6 ? TokenKind::int_list : TokenKind::float_list;
      t.integer = count;
      // The list's values are read by read_number(); structure resumes after them.
      // Lists are cut wherever the member type changes between integer and float, not per member (a
      // rotation key is INT_LIST[time, 4] FLOAT_LIST[w, x, y, z]: xfile-format.md §4), so values
      // are pulled from the current list on demand and structure resumes after it.
      list_pos_ = p;
      pos_ = p + static_cast<std::size_t>(count * elem);
      return t;
    }
    case 10:
    case 11:
    case 12:
    case 13:
    case 14:
    case 15:
    case 16:
    case 17:
    case 18:
    case 19:
    case 20: {
      static const TokenKind kInds[] = {TokenKind::lbrace, TokenKind::rbrace,   TokenKind::lparen,
                                        TokenKind::rparen, TokenKind::lbracket, TokenKind::rbracket,
                                        TokenKind::lt,     TokenKind::gt,       TokenKind::dot,
                                        TokenKind::comma,  TokenKind::semicolon};
      t.kind = kInds[id - 10];
      pos_ = p;
      return t;
    }
    case 31:
    case 40:
    case 41:
    case 42:
    case 43:
    case 44:
    case 45:
    case 46:
    case 47:
    case 48:
    case 49:
    case 50:
    case 51:
    case 52:
      t.kind = TokenKind::keyword;
      t.keyword = static_cast<Keyword>(id);
      pos_ = p;
      return t;
    default:
      return fail(pos_, std::string("unknown binary token id ") + std::to_string(id));
  }
}

bool Tokenizer::pull_list(NumberKind kind, std::size_t& offset) {
  for (;;) {
    Token t = next();
    switch (t.kind) {
      case TokenKind::comma:
      case TokenKind::semicolon:
        continue;
      case TokenKind::int_list:
      case TokenKind::float_list:
        if (t.integer == 0) continue;
        list_left_ = t.integer;
        list_is_float_ = t.kind == TokenKind::float_list;
        // next() had moved pos_ past the list; reading resumes at its first element.
        pos_ = list_pos_;
        offset = t.offset;
        return true;
      case TokenKind::integer:
        // A lone INTEGER token where data is read: treat it as a one-element list.
        list_left_ = 1;
        list_is_float_ = false;
        list_pos_ = t.offset + 2;
        pos_ = list_pos_;
        offset = t.offset;
        return true;
      case TokenKind::error:
        return false;
      default:
        set_error(t.offset, std::string("expected ") +
                                (kind == NumberKind::real ? "a float" : "an integer") +
                                std::string(" value, found ") + describe(t));
        return false;
    }
  }
}

// Characters that end a text word (one table look-up per character instead of is_space/is_punct's
// comparisons: the word loop is the inner loop of a text load). '/' ends one only as `//`.
constexpr auto kEndsWord = [] {
  std::array<bool, 256> t{};
  for (unsigned c = 0; c < 256; ++c) {
    t[c] = is_space(static_cast<char>(c)) || is_punct(static_cast<char>(c)) || c == '/';
  }
  return t;
}();

bool Tokenizer::skip_text_separators(std::size_t& p) const {
  // Exactly lex_text's rules: whitespace, `#`/`//` comments where a token may start, and `,`/`;`
  // (skipped, as read_number skips those tokens).
  const std::size_t n = data_.size();
  for (;;) {
    while (p < n && is_space(data_[p])) ++p;
    if (p >= n) return false;
    char c = data_[p];
    if (c == ',' || c == ';') {
      ++p;
      continue;
    }
    if (c == '#' || (c == '/' && p + 1 < n && data_[p + 1] == '/')) {
      while (p < n && data_[p] != '\n' && data_[p] != '\r') ++p;
      continue;
    }
    return !is_punct(c);
  }
}

bool Tokenizer::scan_text_word(std::string_view& word, std::size_t& offset) {
  // A word runs to whitespace, punctuation or `//`. Leaves pos_ untouched when no word comes next.
  const std::size_t n = data_.size();
  std::size_t p = pos_;
  if (!skip_text_separators(p)) return false;
  const std::size_t start = p;
  while (p < n) {
    char d = data_[p];
    if (kEndsWord[static_cast<unsigned char>(d)]) {
      if (d != '/') break;
      if (p + 1 < n && data_[p + 1] == '/') break;  // a lone '/' belongs to the word
    }
    ++p;
  }
  word = data_.substr(start, p - start);
  offset = start;
  pos_ = p;
  return true;
}

bool Tokenizer::read_plain_text_number(NumberKind kind, double& out, std::size_t& offset) {
  // The word is read and converted in one pass when it is a plain number: [+-]digits[.digits]
  // for reals (converted exactly, see plain_decimal), [+]digits or (signed) [+-]digits for
  // integers, in range. Anything else returns false, consuming nothing, for the general path.
  const std::size_t n = data_.size();
  std::size_t p = pos_;
  if (!skip_text_separators(p)) return false;
  const std::size_t start = p;
  bool negative = false;
  if (data_[p] == '-' || data_[p] == '+') {
    negative = data_[p] == '-';
    ++p;
  }
  const bool real = kind == NumberKind::real;
  if (negative && kind == NumberKind::unsigned_int) return false;  // the general path says why
  const std::uint64_t max_mantissa = !real      ? (std::uint64_t{1} << 32)
                                     : float64_ ? (std::uint64_t{1} << 53)
                                                : (std::uint64_t{1} << 24);
  std::uint64_t m = 0;
  int digits = 0, fraction = 0;
  bool dot = false;
  for (; p < n; ++p) {
    char c = data_[p];
    if (c >= '0' && c <= '9') {
      m = m * 10 + static_cast<unsigned>(c - '0');
      if (m >= max_mantissa) return false;
      ++digits;
      if (dot) ++fraction;
    } else if (c == '.' && real && !dot) {
      dot = true;
    } else if (kEndsWord[static_cast<unsigned char>(c)] &&
               (c != '/' || (p + 1 < n && data_[p + 1] == '/'))) {
      break;  // the word ends here
    } else {
      return false;
    }
  }
  if (digits == 0) return false;
  if (real) {
    if (float64_) {
      static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                          1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                          1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
      if (fraction > 22) return false;
      double v = static_cast<double>(m) / kPow10[fraction];
      out = negative ? -v : v;
    } else {
      static constexpr float kPow10[] = {1e0f, 1e1f, 1e2f, 1e3f, 1e4f, 1e5f,
                                         1e6f, 1e7f, 1e8f, 1e9f, 1e10f};
      if (fraction > 10) return false;
      float v = static_cast<float>(m) / kPow10[fraction];
      out = negative ? -v : v;
    }
  } else {
    // m < 2^32 here; a signed member takes [-2^31, 2^31 - 1].
    if (kind == NumberKind::signed_int && m > (negative ? 2147483648u : 2147483647u)) return false;
    out = negative ? -static_cast<double>(m) : static_cast<double>(m);
  }
  offset = start;
  pos_ = p;
  return true;
}

bool Tokenizer::read_number(NumberKind kind, double& out, std::size_t& offset) {
  if (error_) return false;
  if (binary_) {
    if (peeked_) {
      // A peeked list token is where the values come from.
      Token t = *peeked_;
      peeked_.reset();
      if (t.kind == TokenKind::int_list || t.kind == TokenKind::float_list) {
        if (t.integer > 0) {
          list_left_ = t.integer;
          list_is_float_ = t.kind == TokenKind::float_list;
          pos_ = list_pos_;
        }
      } else if (t.kind != TokenKind::comma && t.kind != TokenKind::semicolon) {
        set_error(t.offset, std::string("expected ") +
                                (kind == NumberKind::real ? "a float" : "an integer") +
                                std::string(" value, found ") + describe(t));
        return false;
      }
    }
    if (list_left_ == 0 && !pull_list(kind, offset)) return false;
    offset = pos_;
    if (list_is_float_) {
      double v;
      if (float64_) {
        std::uint64_t bits = static_cast<std::uint64_t>(u32_at(data_, pos_)) |
                             (static_cast<std::uint64_t>(u32_at(data_, pos_ + 4)) << 32);
        std::memcpy(&v, &bits, 8);
        pos_ += 8;
      } else {
        std::uint32_t bits = u32_at(data_, pos_);
        float f;
        std::memcpy(&f, &bits, 4);
        v = f;
        pos_ += 4;
      }
      --list_left_;
      list_pos_ = pos_;
      if (!std::isfinite(v)) {
        ++sanitized_;
        v = 0.0;
      }
      if (kind != NumberKind::real) {
        // An integer member stored in a float list: only an exact integral value makes sense.
        double lo = kind == NumberKind::signed_int ? -2147483648.0 : 0.0;
        double hi = kind == NumberKind::signed_int ? 2147483647.0 : 4294967295.0;
        if (v != std::floor(v) || v < lo || v > hi) {
          set_error(offset,
                    std::string("expected an integer value, found the float ") + std::to_string(v));
          return false;
        }
      }
      out = v;
      return true;
    }
    std::uint32_t u = u32_at(data_, pos_);
    pos_ += 4;
    --list_left_;
    list_pos_ = pos_;
    if (kind == NumberKind::signed_int) {
      out = static_cast<double>(static_cast<std::int32_t>(u));
    } else {
      out = static_cast<double>(u);
    }
    return true;
  }

  // Text. Numbers are most of a text file: scan the separators and the word in place, as lex_text
  // would, without building Token objects (copying those cost more than the scanning itself, by
  // perf on tiny.x). Anything but a word, or a peeked token, takes the general path below.
  const char* want = kind == NumberKind::real ? "a number" : "an integer";
  if (!peeked_ && read_plain_text_number(kind, out, offset)) return true;
  std::string_view w;
  if (!peeked_ && scan_text_word(w, offset)) {
    // offset and w are set; pos_ is past the word.
  } else {
    Token t;
    for (;;) {
      t = next();
      if (t.kind == TokenKind::comma || t.kind == TokenKind::semicolon) continue;
      break;
    }
    offset = t.offset;
    if (t.kind == TokenKind::error) return false;
    if (t.kind != TokenKind::word) {
      set_error(t.offset, std::string("expected ") + want + std::string(", found ") + describe(t));
      return false;
    }
    w = t.text;
  }
  std::string_view body = w;
  if (!body.empty() && body[0] == '+') body.remove_prefix(1);
  const char* first = body.data();
  const char* last = body.data() + body.size();
  if (kind != NumberKind::real) {
    std::int64_t iv = 0;
    auto r = std::from_chars(first, last, iv);
    if (r.ec == std::errc() && r.ptr == last) {
      bool ok = kind == NumberKind::signed_int ? (iv >= -2147483648LL && iv <= 2147483647LL)
                                               : (iv >= 0 && iv <= 4294967295LL);
      if (!ok) {
        set_error(offset, std::string("integer ") + std::string(w) + " is out of range for a " +
                              (kind == NumberKind::signed_int ? "signed" : "unsigned") +
                              " 32-bit member");
        return false;
      }
      out = static_cast<double>(iv);
      return true;
    }
    double dv = 0;
    auto rd = std::from_chars(first, last, dv);
    if (rd.ec == std::errc() && rd.ptr == last && dv == std::floor(dv) &&
        dv >= (kind == NumberKind::signed_int ? -2147483648.0 : 0.0) && dv <= 4294967295.0) {
      out = dv;
      return true;
    }
    set_error(offset, std::string("expected ") + want + std::string(", found '") + clip(w) + "'");
    return false;
  }
  if (float64_) {
    double dv = 0;
    if (plain_decimal(body, dv)) {
      out = dv;
      return true;
    }
    auto r = std::from_chars(first, last, dv);
    if (r.ec == std::errc() && r.ptr == last && std::isfinite(dv)) {
      out = dv;
      return true;
    }
  } else {
    float fv = 0;
    if (plain_decimal(body, fv)) {
      out = fv;
      return true;
    }
    auto r = std::from_chars(first, last, fv);
    if (r.ec == std::errc() && r.ptr == last && std::isfinite(fv)) {
      out = fv;
      return true;
    }
    if (r.ec == std::errc::result_out_of_range && r.ptr == last) {
      // Too small for a float (denormal underflow) reads as the nearest float; too large is an
      // error below.
      double dv = 0;
      auto rd = std::from_chars(first, last, dv);
      if (rd.ec == std::errc() && std::fabs(dv) < 1.0) {
        out = static_cast<float>(dv);
        return true;
      }
    }
  }
  if (is_msvc_nonfinite(w)) {
    ++sanitized_;
    out = 0.0;
    return true;
  }
  set_error(offset, std::string("expected a number, found '") + clip(w) + "'");
  return false;
}

bool Tokenizer::read_string(std::string& out, std::size_t& offset) {
  if (error_) return false;
  Token t;
  for (;;) {
    t = next();
    if (t.kind == TokenKind::comma || t.kind == TokenKind::semicolon) continue;
    break;
  }
  offset = t.offset;
  if (t.kind == TokenKind::error) return false;
  if (t.kind != TokenKind::string) {
    set_error(t.offset, std::string("expected a quoted string, found ") + describe(t));
    return false;
  }
  out.clear();
  if (binary_) {
    out.assign(t.text);
    return true;
  }
  out.reserve(t.text.size());
  for (std::size_t i = 0; i < t.text.size(); ++i) {
    out += t.text[i];
    if (t.text[i] == '\\' && i + 1 < t.text.size() && t.text[i + 1] == '\\') ++i;
  }
  return true;
}

}  // namespace xanim::anim::xfile
