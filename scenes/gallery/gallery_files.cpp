// SPDX-License-Identifier: MIT
#include "scenes/gallery/gallery_files.h"

#include <fnmatch.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <system_error>

namespace xanim::scenes::gallery {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;
constexpr std::uint64_t kFnvPrime = 1099511628211ull;

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = kFnvOffset) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= kFnvPrime;
  }
  return h;
}

std::string hex(std::uint64_t v, int digits) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return std::string(buffer + 16 - digits);
}

bool has_x_extension(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".x" || ext == ".X";
}

bool matches(const std::vector<std::string>& globs, const std::string& relative) {
  if (globs.empty()) return true;
  return std::any_of(globs.begin(), globs.end(), [&](const std::string& g) {
    return ::fnmatch(g.c_str(), relative.c_str(), 0) == 0;
  });
}

std::string display_name(const fs::path& p) {
  std::string name = p.lexically_normal().generic_string();
  return name.empty() ? p.generic_string() : name;
}

// The canonical path when it can be had (two spellings of one file count once), else the path.
std::string identity(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.string() : c.string();
}

}  // namespace

std::string fnv1a64_hex(std::string_view bytes) {
  return hex(fnv1a64(bytes), 16);
}

Expected<std::string> file_hash(const fs::path& file, std::uintmax_t* size) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return unexpected(file.string() + ": cannot read the file", ErrorKind::input);
  std::uint64_t h = kFnvOffset;
  std::uintmax_t total = 0;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    const std::streamsize n = in.gcount();
    if (n <= 0) break;
    h = fnv1a64(std::string_view(buffer, static_cast<std::size_t>(n)), h);
    total += static_cast<std::uintmax_t>(n);
  }
  if (in.bad()) return unexpected(file.string() + ": cannot read the file", ErrorKind::input);
  if (size) *size = total;
  return hex(h, 16);
}

std::string file_id(std::string_view name) {
  std::string readable;
  for (const char c : name) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '.';
    readable += safe ? c : '_';
  }
  // Keep the end (the file's own name) when the path is long; never start with '.' or '-'
  // (hidden files, options).
  if (readable.size() > 48) readable = readable.substr(readable.size() - 48);
  while (!readable.empty() && (readable.front() == '.' || readable.front() == '-')) {
    readable.front() = '_';
  }
  return readable + "-" + hex(fnv1a64(name), 8);
}

Expected<std::vector<GalleryFile>> find_models(const std::vector<std::string>& inputs,
                                               const FindOptions& options) {
  std::vector<GalleryFile> files;
  const std::string excluded = options.exclude.empty() ? "" : identity(options.exclude);
  auto add = [&](const fs::path& source, std::string name) {
    GalleryFile f;
    f.source = source;
    f.id = file_id(name);
    f.name = std::move(name);
    files.push_back(std::move(f));
  };
  for (const std::string& input : inputs) {
    const fs::path root(input);
    std::error_code ec;
    const fs::file_status status = fs::status(root, ec);
    if (ec || !fs::exists(status)) {
      return unexpected(input + ": no such file or folder", ErrorKind::input);
    }
    if (fs::is_regular_file(status)) {
      add(root, display_name(root));
      continue;
    }
    if (!fs::is_directory(status)) {
      return unexpected(input + ": neither a folder nor a file", ErrorKind::input);
    }
    fs::recursive_directory_iterator it(root, fs::directory_options::none, ec);
    if (ec)
      return unexpected(input + ": cannot read the folder: " + ec.message(), ErrorKind::input);
    for (; it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (ec) break;
      const fs::directory_entry& entry = *it;
      std::error_code entry_ec;
      if (entry.is_directory(entry_ec) && !entry.is_symlink(entry_ec)) {
        if (!excluded.empty() && identity(entry.path()) == excluded) it.disable_recursion_pending();
        continue;
      }
      if (!entry.is_regular_file(entry_ec) || !has_x_extension(entry.path())) continue;
      const std::string relative = entry.path().lexically_relative(root).generic_string();
      if (!matches(options.globs, relative)) continue;
      add(entry.path(), display_name(root / fs::path(relative)));
    }
    if (ec) {
      return unexpected(input + ": cannot read a folder under it: " + ec.message(),
                        ErrorKind::input);
    }
  }
  if (files.empty()) {
    std::string what;
    for (const std::string& input : inputs) what += (what.empty() ? "" : ", ") + input;
    std::string patterns;
    for (const std::string& g : options.globs) patterns += (patterns.empty() ? "" : ", ") + g;
    return unexpected(
        "found no .x file under " + what + (patterns.empty() ? "" : " matching --glob " + patterns),
        ErrorKind::input);
  }
  std::sort(files.begin(), files.end(),
            [](const GalleryFile& a, const GalleryFile& b) { return a.name < b.name; });
  // One file under two spellings (a link, two inputs) is shown once, under its first name.
  std::set<std::string> seen;
  std::erase_if(files,
                [&](const GalleryFile& f) { return !seen.insert(identity(f.source)).second; });
  return files;
}

}  // namespace xanim::scenes::gallery
