// SPDX-License-Identifier: MIT
#include "base/output_file.h"

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace xanim {
namespace fs = std::filesystem;
namespace {
std::atomic<uint64_t> g_temporary_counter{0};
}  // namespace

Expected<std::string> temporary_path_for(const std::string& path) {
  if (path.empty()) return unexpected("output path is empty");
  const fs::path final_path(path);
  if (!final_path.has_filename()) return unexpected("output path \"" + path + "\" names no file");
  const fs::path dir = final_path.has_parent_path() ? final_path.parent_path() : fs::path(".");
  std::error_code ec;
  const fs::file_status dir_status = fs::status(dir, ec);
  if (!fs::exists(dir_status)) {
    return unexpected("cannot write \"" + path + "\": folder \"" + dir.string() +
                      "\" does not exist");
  }
  if (!fs::is_directory(dir_status)) {
    return unexpected("cannot write \"" + path + "\": \"" + dir.string() + "\" is not a folder");
  }
  if (fs::is_directory(fs::status(final_path, ec))) {
    return unexpected("cannot write \"" + path + "\": it is a folder");
  }
  // Built by appending: "." + string&& trips a g++ 12 -Wrestrict false positive.
  std::string name(".");
  name += final_path.stem().string();
  name += ".tmp-";
  name += std::to_string(static_cast<long>(::getpid()));
  name += "-";
  name += std::to_string(g_temporary_counter.fetch_add(1));
  name += final_path.extension().string();
  return (dir / name).string();
}

Expected<void> write_text_file(const std::string& path, std::string_view text,
                               std::optional<std::filesystem::perms> permissions) {
  auto temporary = temporary_path_for(path);
  if (!temporary) return unexpected(temporary.error());
  {
    std::ofstream out(*temporary, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      remove_quietly(*temporary);
      return unexpected("cannot write \"" + path + "\": the write failed");
    }
  }
  if (permissions) {
    std::error_code ec;
    fs::permissions(*temporary, *permissions, ec);
    if (ec) {
      remove_quietly(*temporary);
      return unexpected("cannot write \"" + path +
                        "\": setting its permissions failed: " + ec.message());
    }
  }
  return rename_into_place(*temporary, path);
}

void remove_quietly(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

Expected<void> rename_into_place(const std::string& temporary, const std::string& path) {
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    remove_quietly(temporary);
    return unexpected("cannot write \"" + path + "\": rename failed: " + ec.message());
  }
  return ok();
}

}  // namespace xanim
