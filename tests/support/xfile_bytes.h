// SPDX-License-Identifier: MIT
// Bytes of .X files in the binary encoding (xfile-format.md §4) and MSZIP-compressed
// (xfile-format.md §5), assembled by hand for the loader's tests and the fuzzer's seed writer.
// No dependency on the loader or writer: what is written here is what the format says, so a
// loader bug cannot hide in a shared helper.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

namespace xanim::test_support {

// Appends binary .X tokens, little-endian, to a body; file() prefixes the 16-byte header.
// Each call writes one token (with its payload) and returns *this for chaining. No validation:
// malformed streams are written on purpose by the tests.
class BinaryWriter {
 public:
  // Float lists are written as 64-bit doubles when float64 (header "0064"), else as floats.
  explicit BinaryWriter(bool float64 = false) : float64_(float64) {}

  BinaryWriter& token(std::uint16_t id);                                    // a bare token id
  BinaryWriter& name(std::string_view n);                                   // TOKEN_NAME (1)
  BinaryWriter& string(std::string_view s, std::uint16_t terminator = 20);  // TOKEN_STRING (2)
  // TOKEN_GUID (5): data1-3 little-endian, data4's eight bytes in the order written in text.
  BinaryWriter& guid(std::uint32_t d1, std::uint16_t d2, std::uint16_t d3,
                     std::uint64_t d4_big_endian);
  BinaryWriter& ints(std::initializer_list<std::uint32_t> v);  // TOKEN_INTEGER_LIST
  BinaryWriter& floats(std::initializer_list<double> v);       // TOKEN_FLOAT_LIST
  BinaryWriter& open() { return token(10); }                   // TOKEN_OBRACE
  BinaryWriter& close() { return token(11); }                  // TOKEN_CBRACE
  BinaryWriter& raw(std::string_view bytes);                   // bytes as given
  void u16(std::uint32_t v);                                   // the low 16 bits, little-endian
  void u32(std::uint32_t v);                                   // little-endian

  const std::string& body() const { return out_; }
  // "xof 0303bin 0032" (or "0064") followed by body().
  std::string file() const;

 private:
  bool float64_;
  std::string out_;
};

// An MSZIP-compressed file: `header` (the 16-byte "xof 0303tzip0032" or "…bzip…" line) as is,
// the u32 total uncompressed size (body + 16), then per chunk of at most `chunk_bytes` of body:
// u16 uncompressed size, u16 compressed size counting the "CK" signature, "CK", and a raw
// deflate stream whose preset dictionary is the previous chunk's data. Returns "" when zlib
// fails (the caller's test then fails on an empty file).
std::string mszip(std::string_view header, std::string_view body, std::size_t chunk_bytes = 32768);

}  // namespace xanim::test_support
