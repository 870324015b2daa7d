// SPDX-License-Identifier: MIT
#include "base/version.h"

namespace xanim {

// Defined in the build's generated build_revision.cpp, so that a new commit recompiles that one
// file only.
extern const char* const kBuildRevision;

std::string_view version_number() {
  return XANIM_VERSION_NUMBER;
}

std::string_view build_revision() {
  return kBuildRevision;
}

std::string version_string() {
  const std::string_view revision = build_revision();
  std::string s(version_number());
  if (revision != "unknown") s += " (git " + std::string(revision) + ")";
  return s;
}

}  // namespace xanim
