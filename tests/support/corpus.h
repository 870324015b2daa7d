// SPDX-License-Identifier: MIT
// The shared third-party .X corpus (MANIFEST.md there), which lives beside the repository at
// <repository>/../shared/xfiles and is never copied into it. Tests that read it skip, with a
// message naming the path, when it is absent; they never fail for want of it.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string_view>

namespace xanim::test_support {

// <repository>/../shared/xfiles, fixed at configure time; it may not exist.
std::filesystem::path corpus_dir();

// Whether corpus_dir() is a folder.
bool have_corpus();

// corpus_dir() / relative (e.g. "dxsdk/tiny.x") when that is a regular file, else nullopt.
std::optional<std::filesystem::path> corpus_file(std::string_view relative);

}  // namespace xanim::test_support

// Skips the current test (GTEST_SKIP, so it must stand in the test body or a void function it
// calls) when the corpus folder is absent.
#define XANIM_REQUIRE_CORPUS()                                                                  \
  do {                                                                                          \
    if (!::xanim::test_support::have_corpus())                                                  \
      GTEST_SKIP() << "the shared .X corpus is not at " << ::xanim::test_support::corpus_dir(); \
  } while (0)
