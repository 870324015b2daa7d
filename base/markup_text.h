// SPDX-License-Identifier: MIT
// Markup text from arbitrary bytes: the one escaping every XML and HTML writer in the tree uses
// (the timeline's SVG plot, the behaviour page, the check report, JUnit XML). Header-only, std
// only.
#pragma once

#include <string>
#include <string_view>

namespace xanim {

// `s` for XML / HTML content and attribute values: < > & " escaped, every other byte as it is
// (make it valid UTF-8 first, base/json_text.h's valid_utf8, where the bytes may be anything).
inline std::string markup_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace xanim
