// SPDX-License-Identifier: MIT
//
// scenes/check/junit: the XML is well-formed whatever the bytes (checked with xmllint, libxml2's
// reader, which Jenkins-style tools share the rules of), and carries the counts and elements
// JUnit readers look for.
#include "scenes/check/junit.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/files.h"

namespace xanim::scenes::check {
namespace {

using xanim::test_support::TempDir;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

JunitSuite suite_of_every_kind() {
  JunitSuite s;
  s.name = "xanim check walk";
  s.timestamp = "2026-12-18T02:00:00";
  s.time_s = 1.25;
  s.cases.push_back(
      {"frame 0000", "xanim.check.walk", 0.01, JunitCase::Result::passed, "", "", ""});
  s.cases.push_back({"frame 0001", "xanim.check.walk", 0.02, JunitCase::Result::failure,
                     "FAILED: max error 0.3 at (1, 2) in R", "details <&> \"quoted\"", ""});
  s.cases.push_back({"frame 0002", "xanim.check.walk", 0.0, JunitCase::Result::error,
                     "NO REFERENCE: refs/walk.0002.exr is missing", "", ""});
  s.cases.push_back(
      {"frame 0003", "xanim.check.walk", 0.0, JunitCase::Result::skipped, "why", "", ""});
  // A set named in Latin-1 (invalid UTF-8) with a control character: must not break the file.
  s.cases.push_back({std::string("frame Lan\xE7\x01"), "xanim.check.walk", 0.0,
                     JunitCase::Result::passed, "", "", "WARNING: within the limits"});
  return s;
}

TEST(JunitXml, CountsEveryResult) {
  const std::string x = junit_xml(suite_of_every_kind());
  EXPECT_TRUE(contains(x, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites ")) << x;
  EXPECT_TRUE(contains(x, "tests=\"5\" failures=\"1\" errors=\"1\" skipped=\"1\" time=\"1.250\""))
      << x;
  EXPECT_TRUE(contains(x, "timestamp=\"2026-12-18T02:00:00\"")) << x;
  EXPECT_TRUE(contains(x,
                       "<testcase name=\"frame 0000\" classname=\"xanim.check.walk\" "
                       "time=\"0.010\"/>"))
      << x;
  EXPECT_TRUE(contains(x,
                       "<failure message=\"FAILED: max error 0.3 at (1, 2) in R\" "
                       "type=\"regression\">details &lt;&amp;&gt; &quot;quoted&quot;</failure>"))
      << x;
  EXPECT_TRUE(contains(x, "<error message=\"NO REFERENCE")) << x;
  EXPECT_TRUE(contains(x, "<skipped message=\"why\"/>")) << x;
  EXPECT_TRUE(contains(x, "<system-out>WARNING: within the limits</system-out>")) << x;
  EXPECT_TRUE(contains(x, "name=\"frame Lan\xEF\xBF\xBD\"")) << x;  // U+FFFD, control dropped
}

TEST(JunitXml, IsWellFormedForXmllint) {
  if (std::system("command -v xmllint > /dev/null 2>&1") != 0) GTEST_SKIP() << "no xmllint";
  TempDir dir;
  ASSERT_TRUE(write_junit(dir / "out/j.xml", suite_of_every_kind()).has_value());
  EXPECT_EQ(std::system(("xmllint --noout '" + (dir / "out/j.xml") + "'").c_str()), 0);
  // The counts as an XPath reader sees them.
  const std::string cmd = "xmllint --xpath 'count(//testcase/failure)' '" + (dir / "out/j.xml") +
                          "' > '" + (dir / "n") + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(xanim::test_support::read_bytes(dir / "n"), "1\n");
  // No temporary is left beside it.
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"n", "out"}));
}

TEST(JunitXml, AnUnwritablePathIsAnError) {
  auto written = write_junit("/proc/xanim/j.xml", suite_of_every_kind());
  ASSERT_FALSE(written.has_value());
  EXPECT_TRUE(contains(written.error().message, "/proc/xanim/j.xml")) << written.error().message;
}

}  // namespace
}  // namespace xanim::scenes::check
