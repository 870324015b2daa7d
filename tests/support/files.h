// SPDX-License-Identifier: MIT
// Files for tests: a fresh temporary folder per test, and whole-file reads and writes.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace xanim::test_support {

// A fresh, empty folder under the system temporary folder, owned by this object: the destructor
// removes it with everything inside (errors while removing are ignored, so a test that left a
// read-only file behind still ends). The name is unique within the machine at the time
// (`xanim-test-<pid>-<n>`); a leftover of a dead process with the same pid is removed first.
// The constructor throws std::filesystem::filesystem_error when the folder cannot be created,
// which GoogleTest reports as a failure of the test that made it. Not copyable or movable.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // path() / name as a string (name may hold '/'); nothing is created. `dir / "a.exr"` and
  // `dir.file("a.exr")` are the same: both spellings are in use across the suites.
  std::string operator/(std::string_view name) const { return (path_ / name).string(); }
  std::string file(std::string_view name) const { return *this / name; }

  // Writes `bytes` to path() / name (binary, truncating) and returns that path; a failed write
  // fails the calling test (ADD_FAILURE) and still returns the path.
  std::filesystem::path write(std::string_view name, std::string_view bytes) const;

  // The names of all entries directly inside (hidden ones included), sorted.
  std::vector<std::string> entries() const;

 private:
  std::filesystem::path path_;
};

// The whole content of a file, byte for byte; "" when it cannot be opened.
std::string read_bytes(const std::filesystem::path& path);

// Writes `bytes` as the whole content of `path` (binary, truncating; the folder must exist);
// a failed write fails the calling test (ADD_FAILURE).
void write_text(const std::filesystem::path& path, std::string_view bytes);

}  // namespace xanim::test_support
