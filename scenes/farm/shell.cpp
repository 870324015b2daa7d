// SPDX-License-Identifier: MIT
#include "scenes/farm/shell.h"

#include <cassert>

namespace xanim::scenes::farm {
namespace {

bool is_bare(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '@' || c == '%' || c == '+' || c == '=' || c == ':' || c == ',' || c == '.' ||
         c == '/' || c == '-';
}

}  // namespace

std::string shell_quote(std::string_view text) {
  assert(text.find('\0') == std::string_view::npos && "a shell word cannot hold NUL");
  bool bare = !text.empty();
  for (char c : text) bare = bare && is_bare(c);
  if (bare) return std::string(text);
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";  // end the quote, an escaped quote, reopen
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string shell_join(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) {
    if (!out.empty()) out += ' ';
    out += shell_quote(w);
  }
  return out;
}

Expected<std::string> sbatch_directive_quote(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\\' || c == '\n' || c == '\r' || c == '\0') {
      const char* name = c == '\\' ? "a backslash" : c == '\0' ? "a NUL byte" : "a line break";
      // Built by appending: "literal" + std::string&& trips a g++ 12 -Wrestrict false positive.
      std::string message(1, '"');
      message += text;
      message += "\" holds ";
      message += name;
      message += ", which an #SBATCH line cannot carry";
      return unexpected(std::move(message));
    }
    if (c == '"') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string slurm_filename_escape(std::string_view path) {
  std::string out;
  for (char c : path) {
    if (c == '%') out += '%';
    out += c;
  }
  return out;
}

}  // namespace xanim::scenes::farm
