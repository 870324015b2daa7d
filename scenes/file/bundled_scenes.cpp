// SPDX-License-Identifier: MIT
#include "scenes/file/bundled_scenes.h"

#include <algorithm>
#include <system_error>

namespace xanim::scenes::file {
namespace fs = std::filesystem;

std::optional<fs::path> bundled_scenes_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return std::nullopt;
  const fs::path installed = exe.parent_path() / XANIM_DATA_FROM_BIN / "scenes";
  if (fs::is_directory(installed, ec)) return installed.lexically_normal();
  // A program of the build folder (never an installed one) reads the scenes of its source tree.
  const std::string build_dir = XANIM_BUILD_DIR;
  if (exe.string().rfind(build_dir + "/", 0) == 0) {
    const fs::path source = fs::path(XANIM_SOURCE_DIR) / "scenes" / "bundled";
    if (fs::is_directory(source, ec)) return source;
  }
  return std::nullopt;
}

std::vector<std::string> bundled_scene_names() {
  std::vector<std::string> names;
  const std::optional<fs::path> dir = bundled_scenes_dir();
  if (!dir) return names;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(*dir, ec)) {
    if (fs::is_regular_file(e.path() / "scene.json", ec)) {
      names.push_back(e.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string resolve_bundled_scene(const std::string& argument) {
  std::error_code ec;
  if (argument.empty() || argument.find_first_of("/.") != std::string::npos ||
      fs::exists(argument, ec)) {
    return argument;
  }
  const std::optional<fs::path> dir = bundled_scenes_dir();
  if (!dir) return argument;
  const fs::path scene = *dir / argument / "scene.json";
  return fs::is_regular_file(scene, ec) ? scene.string() : argument;
}

}  // namespace xanim::scenes::file
