// SPDX-License-Identifier: MIT
// Helpers shared by the farm tests: temporary folders, files, small EXRs written with OpenEXR.
#pragma once

#include <filesystem>
#include <string>

namespace xanim::farm::test {

// A fresh folder under /tmp, removed with everything in it on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "farm");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

void write_file(const std::filesystem::path& path, const std::string& text);
std::string read_file(const std::filesystem::path& path);
// Writes `text` and makes it executable (a fake program for a test).
void write_script(const std::filesystem::path& path, const std::string& text);

// A width x height RGBA half EXR (PIZ, like the renderer's) whose pixels depend on `seed`.
void write_test_exr(const std::string& path, int width, int height, int seed);

}  // namespace xanim::farm::test
