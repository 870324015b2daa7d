// SPDX-License-Identifier: MIT
#include "scenes/check/junit.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/json_text.h"

namespace xanim::check {
namespace {

// Character data or an attribute value (quotes escaped too).
std::string xml_text(std::string_view raw) {
  const std::string text = valid_utf8(raw);
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // XML 1.0 §2.2 allows no C0 control but tab, line feed and carriage return.
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') break;
        out += ch;
    }
  }
  return out;
}

// ".name.partial": built by appending, since g++ 12's -Wrestrict misfires on
// `"." + s + ".partial"`.
std::string hidden_partial_name(const std::filesystem::path& path) {
  std::string name = ".";
  name += path.filename().string();
  name += ".partial";
  return name;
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
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const fs::path temporary = target.parent_path() / hidden_partial_name(target);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << junit_xml(suite);
    out.close();
    if (!out) {
      fs::remove(temporary, ec);
      return unexpected("cannot write the JUnit report " + path);
    }
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    return unexpected("cannot write the JUnit report " + path + ": " + ec.message());
  }
  return ok();
}

}  // namespace xanim::check
