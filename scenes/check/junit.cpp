// SPDX-License-Identifier: MIT
#include "scenes/check/junit.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "base/json_text.h"
#include "base/markup_text.h"
#include "base/output_file.h"

namespace xanim::scenes::check {
namespace {

// Character data or an attribute value in double quotes: valid UTF-8 (invalid bytes become
// U+FFFD), without the C0 controls XML 1.0 §2.2 forbids (all but tab, line feed, return), and
// with markup escaped.
std::string xml_text(std::string_view raw) {
  std::string text = valid_utf8(raw);
  std::erase_if(text, [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return c < 0x20 && c != '\t' && c != '\n' && c != '\r';
  });
  return markup_escape(text);
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s < 0 ? 0.0 : s);
  return buf;
}

}  // namespace

std::string junit_xml(const JunitSuite& suite) {
  long failures = 0, errors = 0, skipped = 0;
  for (const JunitCase& c : suite.cases) {
    failures += c.result == JunitCase::Result::failure;
    errors += c.result == JunitCase::Result::error;
    skipped += c.result == JunitCase::Result::skipped;
  }
  const std::string counts = " tests=\"" + std::to_string(suite.cases.size()) + "\" failures=\"" +
                             std::to_string(failures) + "\" errors=\"" + std::to_string(errors) +
                             "\" skipped=\"" + std::to_string(skipped) + "\" time=\"" +
                             seconds(suite.time_s) + "\"";
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"" << xml_text(suite.name) << "\"" << counts << ">\n";
  x << "  <testsuite name=\"" << xml_text(suite.name) << "\"" << counts;
  if (!suite.timestamp.empty()) x << " timestamp=\"" << xml_text(suite.timestamp) << "\"";
  x << ">\n";
  for (const JunitCase& c : suite.cases) {
    x << "    <testcase name=\"" << xml_text(c.name) << "\" classname=\"" << xml_text(c.class_name)
      << "\" time=\"" << seconds(c.time_s) << "\"";
    const char* element = c.result == JunitCase::Result::failure ? "failure"
                          : c.result == JunitCase::Result::error ? "error"
                                                                 : nullptr;
    if (!element && c.result != JunitCase::Result::skipped && c.output.empty()) {
      x << "/>\n";
      continue;
    }
    x << ">\n";
    if (element) {
      x << "      <" << element << " message=\"" << xml_text(c.message) << "\" type=\""
        << (c.result == JunitCase::Result::failure ? "regression" : "input") << "\">"
        << xml_text(c.details) << "</" << element << ">\n";
    } else if (c.result == JunitCase::Result::skipped) {
      x << "      <skipped message=\"" << xml_text(c.message) << "\"/>\n";
    }
    if (!c.output.empty()) x << "      <system-out>" << xml_text(c.output) << "</system-out>\n";
    x << "    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

Expected<void> write_junit(const std::string& path, const JunitSuite& suite) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path(), ec);
  // The writers' atomic rule (base/output_file.h): a hidden temporary, renamed when complete.
  if (auto written = write_text_file(path, junit_xml(suite)); !written) {
    return unexpected("cannot write the JUnit report: " + written.error().message,
                      ErrorKind::output);
  }
  return ok();
}

}  // namespace xanim::scenes::check
