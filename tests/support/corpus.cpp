// SPDX-License-Identifier: MIT
#include "tests/support/corpus.h"

namespace xanim::test_support {

std::filesystem::path corpus_dir() {
  return XANIM_TEST_CORPUS_DIR;
}

bool have_corpus() {
  std::error_code ec;
  return std::filesystem::is_directory(corpus_dir(), ec);
}

std::optional<std::filesystem::path> corpus_file(std::string_view relative) {
  std::filesystem::path p = corpus_dir() / relative;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) return std::nullopt;
  return p;
}

}  // namespace xanim::test_support
