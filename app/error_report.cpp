// SPDX-License-Identifier: MIT
#include "app/error_report.h"

#include <cstdio>

#include "app/exit_codes.h"

namespace xanim::app {

std::string error_line(std::string_view verb, const Error& error) {
  return (verb.empty() ? std::string("xanim: ") : "xanim " + std::string(verb) + ": ") +
         to_string(error);
}

int report_error(std::string_view verb, const Error& error) {
  const std::string line = error_line(verb, error) + "\n";
  std::fputs(line.c_str(), stderr);
  return exit_for(error.kind);
}

void print_warning(std::string_view verb, std::string_view message) {
  const std::string line = (verb.empty() ? std::string() : "xanim " + std::string(verb) + ": ") +
                           "warning: " + std::string(message) + "\n";
  std::fputs(line.c_str(), stderr);
}

void print_note(std::string_view verb, std::string_view message) {
  const std::string line = (verb.empty() ? std::string() : "xanim " + std::string(verb) + ": ") +
                           "note: " + std::string(message) + "\n";
  std::fputs(line.c_str(), stderr);
}

}  // namespace xanim::app
