// SPDX-License-Identifier: MIT
// The line and column of a byte in a text, for readers whose parser reports only an offset
// (nlohmann::json's parse_error::byte), so their errors carry the place as every other reader's.
//
// Header-only, standard library only.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "base/expected.h"

namespace xanim {

// The place of the `byte`-th byte of `text` in `file`, 1-based as nlohmann::json::parse_error::byte
// counts the bytes it read up to and including the offending one (the last byte of the token it
// could not take). Line and column from 1, the column in bytes; a line ends at '\n'. `byte` 0 is
// the first byte; past the end is one column after the last byte, where a truncated text's
// error is.
inline FileLocation location_of_byte(std::string_view text, std::size_t byte, std::string file) {
  const std::size_t at = byte == 0 ? 0 : (byte - 1 < text.size() ? byte - 1 : text.size());
  long line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return FileLocation{std::move(file), line, static_cast<long>(at - line_start) + 1};
}

}  // namespace xanim
