// SPDX-License-Identifier: MIT
// The shared third-party .X corpus (MANIFEST.md there), which lives beside the repository at
// <repository>/../shared/xfiles and is never copied into it. Whether it is there is decided when
// the build is configured (tests/support/CMakeLists.txt). A test that reads it:
//   - skips, with a message naming the folder, when the build was configured without it: a
//     machine without the corpus runs the rest of the suite;
//   - fails when the build was configured with it and it has gone, and when it is there but
//     lacks a file the test needs: while the corpus is present, none of its tests may skip.
// The suite's summary (scripts/test-skips.sh, run by `scripts/bootstrap.sh test`) lists every
// skip with its reason.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

namespace xanim::test_support {

// <repository>/../shared/xfiles, fixed at configure time; it may not exist.
std::filesystem::path corpus_dir();

// Whether corpus_dir() is a folder. When the build was configured with the corpus and it has
// gone, that is also a failure of the calling test (ADD_FAILURE), so a test that does part of
// its work only with the corpus cannot pass silently without it.
bool have_corpus();

// corpus_dir() / relative (e.g. "dxsdk/tiny.x") when that is a regular file, else nullopt; a
// missing file of a corpus that is there (or has gone since configure) also fails the calling
// test (ADD_FAILURE), so a test that skips on nullopt fails instead.
std::optional<std::filesystem::path> corpus_file(std::string_view relative);

// What XANIM_REQUIRE_CORPUS makes of the corpus and the files a test needs: `skip` with the
// reason when the build was configured without the corpus; else `failure` says what is missing
// ("" when nothing is).
struct CorpusCheck {
  bool skip = false;
  std::string skip_reason;
  std::string failure;
};
// `needed`: paths relative to corpus_dir() (or absolute, for a path that a scene file names),
// each of which must be a regular file.
CorpusCheck check_corpus(std::initializer_list<std::filesystem::path> needed);

}  // namespace xanim::test_support

// XANIM_REQUIRE_CORPUS() or XANIM_REQUIRE_CORPUS("dxsdk/tiny.x", ...): skips the current test
// when the build was configured without the corpus, and fails it (fatally) when the corpus has
// gone since or lacks one of the named files. GTEST_SKIP and FAIL return, so it must stand in
// the test body or in a void function it calls.
#define XANIM_REQUIRE_CORPUS(...)                                                    \
  do {                                                                               \
    const ::xanim::test_support::CorpusCheck xanim_corpus_check_ =                   \
        ::xanim::test_support::check_corpus({__VA_ARGS__});                          \
    if (xanim_corpus_check_.skip) GTEST_SKIP() << xanim_corpus_check_.skip_reason;   \
    if (!xanim_corpus_check_.failure.empty()) FAIL() << xanim_corpus_check_.failure; \
  } while (0)
