// SPDX-License-Identifier: MIT
//
// What a gallery knows of one file once its work is done: the outcome, the model's numbers, and
// per animation set the preview movie, poster and contact sheet (paths relative to the
// gallery's folder). Each file's entry is kept in OUT/files/<id>/entry.json (so a rerun can
// reuse it), and all of them make OUT/gallery.json (schema `xanim-gallery/1`, GALLERY-JSON.md).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "base/expected.h"

namespace xanim::scenes::gallery {

// A file's outcome, worst last: `ok`, `warnings` (rendered, with loader warnings: a texture not
// found, …), `skipped` (nothing to render: no set --sets names; not a failure), `failed`.
enum class Outcome { ok, warnings, skipped, failed };
const char* to_string(Outcome outcome);

// Why a file or set failed (GALLERY-JSON.md lists them): "input" (the file cannot be read or
// parsed), "no_mesh" (nothing to render), "timeout" (--file-timeout), "render" (a frame or a
// movie could not be made), "output" (a file could not be written), "crashed" (the worker
// process died), "interrupted" (SIGINT/SIGTERM), "no_set" (skipped: --sets names no set the file
// has).
struct Failure {
  std::string kind;
  std::string message;
};

struct SetEntry {
  std::string label;               // the set's name, "(unnamed)", or "turntable" (no animation)
  std::optional<std::string> set;  // the render's --set, none for the file's own controller
  long frames = 0;                 // frames in the movie
  double fps = 0;                  // frames per second
  double duration_s = 0;           // frames / fps
  // Relative to the gallery's folder, '/'-separated; "" when not made.
  std::string movie, poster, contact_sheet, page;
  std::optional<Failure> failure;
};

struct FileEntry {
  std::string name;    // GalleryFile::name
  std::string id;      // GalleryFile::id
  std::string source;  // the path it was read from
  std::uintmax_t bytes = 0;
  std::string hash;  // fnv1a64_hex of the bytes; "" when unreadable
  std::string key;   // the settings' identity (GallerySettings::key): a change re-renders
  Outcome outcome = Outcome::failed;
  std::optional<Failure> failure;  // the file's own (parse error, …), or its first set's
  // From `xanim info --json`; -1 when unknown (the file could not be read).
  long triangles = -1, meshes = -1, bones = -1, animation_sets = -1;
  std::vector<std::string> warnings;  // the loader's, as `xanim info` lists them
  std::vector<SetEntry> sets;         // one card each
  double elapsed_s = 0;               // the work's wall time when it was done
  bool reused = false;                // this run found it complete and did nothing (not stored)
};

nlohmann::ordered_json entry_json(const FileEntry& entry);
// The entry stored in entry.json; an input error when it is not one (a rerun then renders).
Expected<FileEntry> entry_from_json(const nlohmann::ordered_json& json);

// Counts of a gallery's files by outcome, and how many were rendered or reused in this run.
struct GallerySummary {
  std::size_t files = 0, ok = 0, warnings = 0, skipped = 0, failed = 0;
  std::size_t movies = 0;    // sets with a movie
  std::size_t rendered = 0;  // files whose work ran in this run
  std::size_t reused = 0;    // files whose outputs were complete and up to date
};
GallerySummary summarize(const std::vector<FileEntry>& files);

// "7 files: 4 ok, 1 with warnings, 2 failed; 9 movies (3 files processed, 4 up to date)".
std::string summary_text(const GallerySummary& summary);

}  // namespace xanim::scenes::gallery
