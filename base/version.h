// SPDX-License-Identifier: MIT
// The program's version: one source of truth, the `project(xanim VERSION …)` of the top-level
// CMakeLists.txt (which also names the Debian package), and the git revision the build was made
// from (cmake/build_revision.cmake writes it at every build). `xanim --version` prints it, and
// every output that says what made it records version_string(): the EXRs' `software` attribute,
// timeline.json (`"xanim"`), the behaviour page and the check references' check.json.
#pragma once

#include <string>
#include <string_view>

namespace xanim {

// "0.1.0": major.minor.patch of the project.
std::string_view version_number();

// The git commit the build was made from: 12 hex digits, "-dirty" appended when tracked files
// had uncommitted changes; "unknown" when the source was not a git checkout (a tarball).
std::string_view build_revision();

// "0.1.0 (git 7c05a88d1e2f)" or "0.1.0" when the revision is unknown: the one string every
// output records, and what `check` compares to say that references came from another version.
std::string version_string();

}  // namespace xanim
