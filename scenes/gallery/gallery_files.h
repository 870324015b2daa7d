// SPDX-License-Identifier: MIT
//
// Which files a gallery shows (`xanim gallery DIR|FILE…`) and how it names them: every regular
// file ending in ".x" or ".X" under each folder given (recursively, symbolic links to files
// followed, to folders not, so no loop), every file given by name whatever its extension, each
// once, sorted by name. A folder is never a model, even when it is called ".x".
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.h"

namespace xanim::scenes::gallery {

struct GalleryFile {
  std::filesystem::path source;  // the file, as found (relative to the working folder if given so)
  // What the cards and gallery.json call it: the argument joined with the path found under it,
  // '/'-separated and lexically normal ("corpus/dxsdk/tiny.x"; "a.x" for "./a.x"). Any bytes.
  std::string name;
  // Its folder under OUT/files/: letters, digits, '-', '_' and '.' only (so it is safe in URLs,
  // shells and every file system), the name's readable part and 8 hex digits of its hash, so two
  // names never share a folder ("corpus_dxsdk_tiny.x-1f0c2a9e").
  std::string id;
};

struct FindOptions {
  // Shell patterns (fnmatch, '*' also matches '/') matched against a found file's path below
  // its folder argument ("dxsdk/tiny.x"); a file is kept when one matches (all kept when
  // empty). Files given by name are always kept.
  std::vector<std::string> globs;
  // A folder never searched (the gallery's own output, when it lies inside an input).
  std::filesystem::path exclude;
};

// The files of `inputs` (folders and files). Input errors, before anything is rendered: an
// input that does not exist or is neither a folder nor a file, a folder that cannot be read
// (naming it), and no file found at all (naming the inputs and the patterns).
Expected<std::vector<GalleryFile>> find_models(const std::vector<std::string>& inputs,
                                               const FindOptions& options = {});

// The gallery's folder name for a display name (GalleryFile::id).
std::string file_id(std::string_view name);

// 64-bit FNV-1a of bytes, as 16 lowercase hex digits: the identity of a file's contents and of a
// gallery's settings (a change detector, not a cryptographic hash).
std::string fnv1a64_hex(std::string_view bytes);
// The same of a whole file, read in pieces; an input error naming the file when it cannot be read.
Expected<std::string> file_hash(const std::filesystem::path& file, std::uintmax_t* size = nullptr);

}  // namespace xanim::scenes::gallery
