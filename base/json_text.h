// SPDX-License-Identifier: MIT
// JSON text from arbitrary bytes and doubles: the one string quoting and number form every JSON
// writer in the tree uses (the timeline JSON, the behaviour page's data, the Cryptomatte manifest,
// check.json). Header-only, std only.
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

namespace xanim {

// `s` with every byte that does not start or continue a valid UTF-8 sequence (overlong forms,
// surrogates and code points past U+10FFFF included) replaced by U+FFFD.
inline std::string valid_utf8(std::string_view s) {
  // Lengths and ranges per RFC 3629 section 4; each byte of an invalid sequence becomes one
  // U+FFFD, as browsers and Python's errors="replace" decode it.
  std::string out;
  out.reserve(s.size());
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = p[i];
    std::size_t len = 0;
    unsigned int cp = 0;
    if (c < 0x80) {
      len = 1;
      cp = c;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
      cp = c & 0x1Fu;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      cp = c & 0x0Fu;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      cp = c & 0x07u;
    }
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) {
      ok = (p[i + k] & 0xC0u) == 0x80u;
      cp = (cp << 6) | (p[i + k] & 0x3Fu);
    }
    // Overlong forms, surrogates and code points past U+10FFFF are invalid too.
    if (ok && len == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) ok = false;
    if (ok && len == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ok = false;
    if (ok) {
      out.append(s.substr(i, len));
      i += len;
    } else {
      out.append("\xEF\xBF\xBD");
      ++i;
    }
  }
  return out;
}

// A JSON string literal with the escapes JSON requires (RFC 8259 7: '"', '\\' and the control
// characters); invalid UTF-8 becomes U+FFFD first (valid_utf8), so the text is valid JSON for any
// bytes.
inline std::string json_string(std::string_view raw) {
  // Names come from .X files and may hold any bytes; JSON text must be UTF-8 (RFC 8259 8.1).
  const std::string s = valid_utf8(raw);
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          constexpr char kHex[] = "0123456789abcdef";
          out += "\\u00";
          out += kHex[static_cast<unsigned char>(c) >> 4];
          out += kHex[static_cast<unsigned char>(c) & 15];
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

// `v` so that it reads back identically: the shortest round-trip form (std::to_chars), as JSON
// allows; non-finite values are written as null.
inline std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  return std::string(buf, ptr);
}

}  // namespace xanim
