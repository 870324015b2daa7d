// SPDX-License-Identifier: MIT
//
// One file's work in a gallery, each step in a child process of the `xanim` program (so a file
// that crashes the loader, hangs or takes gigabytes never takes the batch with it: the worker
// holds one file's JSON, never its model, and --file-timeout kills the child's process group):
//
//   xanim info FILE --json [info flags]             the numbers of the card, its sets, warnings
//   xanim render FILE [render flags] --set S        per set chosen: the frames (EXR + PNG, in a
//       --out OUT/files/<id>/<k>/frames/…  --png    work folder removed afterwards), the movie,
//       --preview …/movie.mp4 --contact-sheet …/sheet.png [--page …/page] --threads T --quiet
//   poster.png                                      the middle frame's PNG
//
// and OUT/files/<id>/entry.json, written last (so an entry names only outputs that exist).
#pragma once

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scenes/gallery/gallery_entry.h"
#include "scenes/gallery/gallery_files.h"

namespace xanim::scenes::gallery {

// Which animation sets get a movie: every set the file has (a file without any gets one
// turntable), the file's own controller (SEMANTICS 5.2: the last set on track 0, or the
// turntable), or the sets named (a file without any of them is `skipped`).
enum class SetChoice { all, file_default, named };

struct GallerySettings {
  std::string xanim;  // the program run for each step (the running binary)
  // Flags given to every `xanim render` as they are (the gallery's defaults — --size, --spp —
  // already in); never --set, --out, --preview, --contact-sheet, --page, --png, --threads, which
  // the gallery gives itself.
  std::vector<std::string> render_flags;
  std::vector<std::string> info_flags;  // given to `xanim info` (--texture-path, …)
  SetChoice sets = SetChoice::all;
  std::vector<std::string> set_names;  // SetChoice::named
  bool pages = false;                  // a behaviour page per set (xanim page)
  bool allow_empty = false;            // --allow-empty is among render_flags
  int threads = 0;  // each render's --threads (0 = all; run_gallery fills in -1); not in the key
  double file_timeout_s = 0;                // wall time of one file's whole work; 0 = no limit
  const std::atomic<bool>* stop = nullptr;  // set by SIGINT/SIGTERM: stop the child and give up

  // What the outputs depend on besides the file's bytes: the flags, the sets, the pages, in one
  // string. A file rendered with another key is rendered again.
  std::string key() const;
};

// The entry OUT/files/<id>/entry.json holds when it is reusable: the same name, bytes (hash)
// and key, every output it names present, and an outcome that would not change by trying again
// (a timeout, a crash, an interruption or an output error is tried again). Otherwise nullopt.
std::optional<FileEntry> reusable_entry(const GalleryFile& file, const std::filesystem::path& out,
                                        const GallerySettings& settings);

// The entry OUT/files/<id>/entry.json holds for `file` made with these settings, whatever its
// outcome (what a farm's assembly job collects), with its outputs present; else nullopt.
std::optional<FileEntry> stored_entry(const GalleryFile& file, const std::filesystem::path& out,
                                      const GallerySettings& settings);

// Does the file's work (the steps above) into OUT/files/<id>/ (emptied first) and returns its
// entry, whatever happened: a failure is the entry's outcome, never an error.
FileEntry process_file(const GalleryFile& file, const std::filesystem::path& out,
                       const GallerySettings& settings);

}  // namespace xanim::scenes::gallery
