// SPDX-License-Identifier: MIT
// base/version.h: the version is project()'s, the revision the checkout's HEAD when built.
#include "base/version.h"

#include <cstdio>
#include <regex>
#include <string>

#include <gtest/gtest.h>

namespace xanim {
namespace {

TEST(Version, NumberIsTheProjectsVersion) {
  EXPECT_EQ(version_number(), XANIM_TEST_PROJECT_VERSION);
}

TEST(Version, StringIsTheNumberAndTheRevision) {
  const std::string revision(build_revision());
  if (revision == "unknown") {
    EXPECT_EQ(version_string(), std::string(version_number()));
  } else {
    EXPECT_TRUE(std::regex_match(revision, std::regex("[0-9a-f]{12}(-dirty)?"))) << revision;
    EXPECT_EQ(version_string(), std::string(version_number()) + " (git " + revision + ")");
  }
}

// The build writes the revision at every build: it is the checkout's HEAD, never a stale one.
TEST(Version, RevisionIsTheCheckoutsHead) {
  std::FILE* git =
      ::popen("git -C '" XANIM_TEST_SOURCE_DIR "' rev-parse --short=12 HEAD 2>/dev/null", "r");
  ASSERT_NE(git, nullptr);
  char head[64] = {0};
  const bool read = std::fgets(head, sizeof head, git) != nullptr;
  const int status = ::pclose(git);
  if (!read || status != 0) GTEST_SKIP() << "the source is not a git checkout";
  std::string expected(head);
  expected.erase(expected.find_last_not_of("\n") + 1);
  EXPECT_EQ(std::string(build_revision()).substr(0, 12), expected);
}

}  // namespace
}  // namespace xanim
