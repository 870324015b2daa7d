// SPDX-License-Identifier: MIT
#include "tests/support/corpus.h"

namespace xanim::test_support {
namespace {

bool corpus_folder_present() {
  std::error_code ec;
  return std::filesystem::is_directory(corpus_dir(), ec);
}

std::string gone_message() {
  return "the shared .X corpus was at " + corpus_dir().string() +
         " when the build was configured and is gone: restore it, or configure again to skip "
         "its tests";
}

}  // namespace

std::filesystem::path corpus_dir() {
  return XANIM_TEST_CORPUS_DIR;
}

CorpusCheck check_corpus(std::initializer_list<std::filesystem::path> needed) {
  CorpusCheck check;
  const bool present = corpus_folder_present();
  if (!present && !XANIM_TEST_CORPUS_FOUND) {
    check.skip = true;
    check.skip_reason = "the shared .X corpus is not at " + corpus_dir().string();
    return check;
  }
  if (!present) {
    check.failure = gone_message();
    return check;
  }
  std::string missing;
  for (const std::filesystem::path& file : needed) {
    const std::filesystem::path path = (corpus_dir() / file).lexically_normal();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      missing += (missing.empty() ? "" : ", ") + path.string();
    }
  }
  if (!missing.empty()) {
    check.failure = "the shared .X corpus is at " + corpus_dir().string() + " but has no " +
                    missing + ": while the corpus is present, a test that needs a file of it " +
                    "fails rather than skips";
  }
  return check;
}

bool have_corpus() {
  const bool present = corpus_folder_present();
  if (!present && XANIM_TEST_CORPUS_FOUND) ADD_FAILURE() << gone_message();
  return present;
}

std::optional<std::filesystem::path> corpus_file(std::string_view relative) {
  const CorpusCheck check = check_corpus({std::filesystem::path(relative)});
  if (!check.failure.empty()) ADD_FAILURE() << check.failure;
  if (check.skip || !check.failure.empty()) return std::nullopt;
  return corpus_dir() / relative;
}

}  // namespace xanim::test_support
