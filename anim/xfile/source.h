// SPDX-License-Identifier: MIT
//
// The outer layer of an .X file: the 16-byte header and, for `tzip`/`bzip`, MSZIP decompression.
// Produces the body bytes the tokenizer reads and formats source locations for error messages.
#pragma once

#include "base/expected.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace xanim::anim::xfile {

enum class Encoding { text, binary };
enum class Compression { none, mszip };

// What the header says, plus sizes measured while opening the file.
struct FormatInfo {
  int major_version = 3;  // "0302" → 3, 2
  int minor_version = 3;
  Encoding encoding = Encoding::text;
  Compression compression = Compression::none;
  int float_bits = 32;           // 32 or 64: the size of binary FLOAT_LIST elements
  std::uint64_t file_bytes = 0;  // size of the file as given
  std::uint64_t body_bytes = 0;  // bytes after the header (after decompression for tzip/bzip)
  std::size_t mszip_chunks = 0;  // 0 unless compressed
};

// Short names as in the header: "txt", "bin", "tzip", "bzip".
std::string_view format_name(const FormatInfo& format);

struct SourceLimits {
  // Upper bound on the declared decompressed size of a tzip/bzip file (bytes, header included).
  std::uint64_t max_decompressed_bytes = std::uint64_t{1} << 30;
};

// An opened file. `data()` holds the bytes the tokenizer reads, from `body_begin()` on; source
// offsets are offsets into `data()` (the file itself when uncompressed, the decompressed stream
// otherwise).
class Source {
 public:
  const std::string& display_name() const { return display_name_; }
  const FormatInfo& format() const { return format_; }
  std::string_view data() const { return data_; }
  std::size_t body_begin() const { return body_begin_; }

  // "12:5" style text for a data offset: "line 12, column 5" for text encodings, "byte 1234" (or
  // "byte 1234 of the decompressed data") for binary ones.
  std::string describe(std::size_t offset) const;
  // An error at a data offset. Text files: `message` at the file, line and column (to_string:
  // "<file>:<line>:<column>: <message>"). Binary or compressed ones have no such place: the
  // message is "<file>:byte 1234: <message>" (or "<file>:12:5 of the decompressed text: …")
  // and `where` is empty.
  Error error_at(std::size_t offset, std::string_view message) const;
  // `message` at the file (to_string: "<file>: <message>").
  Error error(std::string_view message) const;

 private:
  friend Expected<Source> open_source(std::string bytes, std::string display_name,
                                      const SourceLimits& limits);
  std::string display_name_;
  FormatInfo format_;
  std::string data_;
  std::size_t body_begin_ = 0;
};

// Parses the header and decompresses MSZIP bodies. Errors (each naming the file and the byte
// offset): a short or unknown header, a truncated or corrupt MSZIP chunk, chunk sizes that do not
// add up to the declared size, a declared size above `limits`. A 0302/0303 version is accepted;
// other versions are accepted as well (loaders never checked them) and flagged by the caller.
Expected<Source> open_source(std::string bytes, std::string display_name,
                             const SourceLimits& limits = {});

}  // namespace xanim::anim::xfile
