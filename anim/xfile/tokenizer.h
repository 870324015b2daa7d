// SPDX-License-Identifier: MIT
//
// One token stream over the text and the binary encodings of an .X body.
//
// Text: whitespace (and NUL) separates; `//` and `#` start comments where a token may start;
// `{ } [ ] ( ) < > , ;` are single-character tokens; `"..."` is a string (`\\` collapses to `\`,
// no other escapes); `<8-4-4-4-12>` is a GUID; everything else is a *word*, a name or a number
// depending on where the parser meets it (numbers are never told apart from names here, so names
// that start with a digit and numbers written oddly are both read the way the grammar needs).
//
// Binary: little-endian 16-bit token ids with payloads (NAME, STRING with its 2-byte terminator,
// INTEGER, GUID, INTEGER_LIST, FLOAT_LIST of 4- or 8-byte floats, punctuation, keywords).
//
// Member values are read with read_number()/read_string(), which skip `,`/`;` separators (they are
// optional and interchangeable, as real exporters need) and, in binary, walk INTEGER_LIST and
// FLOAT_LIST tokens with a "values left in the current list" cursor, pulling the next list token
// when one runs out: lists are cut wherever the member type changes, not per member.
#pragma once

#include "anim/xfile/raw.h"
#include "anim/xfile/source.h"
#include "base/expected.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace xanim::anim::xfile {

enum class TokenKind : std::uint8_t {
  end,
  error,  // the tokenizer's error() says what went wrong
  word,   // text: a name or a number
  name,   // binary NAME (may be empty)
  string,
  guid,
  integer,     // binary INTEGER (template array dimensions)
  int_list,    // binary INTEGER_LIST
  float_list,  // binary FLOAT_LIST
  lbrace,
  rbrace,
  lparen,
  rparen,
  lbracket,
  rbracket,
  lt,
  gt,
  dot,
  comma,
  semicolon,
  keyword,  // binary keyword token (template, WORD, …, array): see `keyword`
};

// Binary keyword ids (the format's token numbers).
enum class Keyword : std::uint16_t {
  none = 0,
  template_ = 31,
  word = 40,
  dword = 41,
  float_ = 42,
  double_ = 43,
  char_ = 44,
  uchar = 45,
  sword = 46,
  sdword = 47,
  void_ = 48,
  lpstr = 49,
  unicode = 50,
  cstring = 51,
  array = 52,
};

struct Token {
  TokenKind kind = TokenKind::end;
  std::size_t offset = 0;  // into Source::data()
  std::string_view text;   // word, name, string (binary: raw bytes; text: between the quotes)
  Guid guid{};
  std::uint32_t integer = 0;  // integer; list element count
  Keyword keyword = Keyword::none;
};

// Describes a token for messages: "'{'", "name 'Frame'", "end of file", …
std::string describe(const Token& token);

enum class NumberKind { unsigned_int, signed_int, real };

class Tokenizer {
 public:
  explicit Tokenizer(const Source& source);

  const Source& source() const { return source_; }
  bool binary() const { return binary_; }

  // Structure tokens. Calling these while values of a binary list are still unread drops them
  // (pending_values() says how many; the parser warns first).
  Token next();
  const Token& peek();

  // Reads one member value. In text a word is parsed as the number `kind` asks for (a float with
  // an integral value is accepted for an integer member, an integer for a real one; Visual C's
  // `1.#QNAN0`, `-1.#IND00`, `1.#INF00` read as 0 and are counted in sanitized_values()). 32-bit
  // files parse reals to float precision, as their binary twins store them. false on error (see
  // error()); `offset` receives where the value starts.
  bool read_number(NumberKind kind, double& out, std::size_t& offset);
  bool read_string(std::string& out, std::size_t& offset);

  std::size_t pending_values() const { return list_left_; }
  std::size_t sanitized_values() const { return sanitized_; }

  // Bytes from the current position to the end: bounds element counts before allocating.
  std::size_t remaining_bytes() const;
  // Lower bound on the bytes one member value takes: 1 in text (a digit), 4 in binary.
  std::size_t min_value_bytes() const { return binary_ ? 4 : 1; }

  // The offset of the next unread byte (for messages about a missing token).
  std::size_t position() const { return pos_; }

  const std::optional<Error>& error() const { return error_; }
  void set_error(std::size_t offset, std::string_view message);

 private:
  Token lex();
  Token lex_text();
  Token lex_binary();
  Token fail(std::size_t offset, std::string_view message);
  bool pull_list(NumberKind kind, std::size_t& offset);
  // Text fast paths of read_number, which build no Token. Each skips separators and comments and
  // returns false, consuming nothing, when what follows is not what it handles: a plain number
  // (read and converted in one pass), or any word.
  bool skip_text_separators(std::size_t& p) const;
  bool read_plain_text_number(NumberKind kind, double& out, std::size_t& offset);
  bool scan_text_word(std::string_view& word, std::size_t& offset);

  const Source& source_;
  std::string_view data_;
  std::size_t pos_;
  bool binary_;
  bool float64_;
  std::optional<Token> peeked_;
  std::optional<Error> error_;
  // Binary list cursor.
  std::size_t list_left_ = 0;
  bool list_is_float_ = false;
  std::size_t list_pos_ = 0;
  std::size_t sanitized_ = 0;
};

}  // namespace xanim::anim::xfile
