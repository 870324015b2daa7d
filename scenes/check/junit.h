// SPDX-License-Identifier: MIT
//
// JUnit XML, the test-report format GitLab (`artifacts:reports:junit`), Jenkins (the JUnit
// plugin) and GitHub's test-reporter actions read: <testsuites> holding one <testsuite> whose
// <testcase>s carry a <failure> (the check found a difference), an <error> (it could not be
// checked: a missing or unreadable file) or <skipped/>; anything else passed. Text is made
// well-formed XML 1.0 whatever the bytes: invalid UTF-8 becomes U+FFFD, characters XML cannot
// hold (controls other than tab, newline, return) are dropped, markup is escaped.
#pragma once

#include <string>
#include <vector>

#include "base/expected.h"

namespace xanim::scenes::check {

struct JunitCase {
  std::string name;        // "frame 0010"
  std::string class_name;  // "xanim.check.<scene>"
  double time_s = 0.0;
  enum class Result { passed, failure, error, skipped } result = Result::passed;
  std::string message;  // one line, the failure's or error's message attribute
  std::string details;  // the element's text
  std::string output;   // <system-out>: notes of a passing case (warnings)
};

struct JunitSuite {
  std::string name;
  std::string timestamp;  // ISO 8601, "2026-12-18T02:00:00"
  double time_s = 0.0;
  std::vector<JunitCase> cases;
};

std::string junit_xml(const JunitSuite& suite);

// Writes junit_xml(suite) to `path` under a temporary name, renamed into place.
Expected<void> write_junit(const std::string& path, const JunitSuite& suite);

}  // namespace xanim::scenes::check
