// SPDX-License-Identifier: MIT
//
// `xanim gallery` as a whole: the files found (gallery_files.h), each file's work done or
// reused (file_work.h) by -j workers, one file per worker at a time, and the gallery's own
// files written from the entries:
//
//   OUT/index.html                 the page (index_page.h)
//   OUT/gallery.json               every file with its outcome (GALLERY-JSON.md)
//   OUT/files/<id>/entry.json      one file's entry (what a rerun reuses)
//   OUT/files/<id>/<k>/            set k's movie.mp4, poster.png, sheet.png [, page/]
//
// A bad file never stops the batch: its failure is its entry's. The farm's tasks do one file
// each (process_one) and its assembly job writes the index from the entries (assemble_gallery).
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "base/expected.h"
#include "scenes/gallery/file_work.h"
#include "scenes/gallery/gallery_entry.h"
#include "scenes/gallery/gallery_files.h"

namespace xanim::scenes::gallery {

struct GalleryRequest {
  std::vector<std::string> inputs;  // folders and files
  std::vector<std::string> globs;   // FindOptions::globs
  std::filesystem::path out;        // the gallery's folder (created)
  GallerySettings settings;         // threads -1: the cores left to each of the jobs
  int jobs = 1;                     // files worked on at once, ≥ 1
  std::string generator;            // "xanim 0.9.0", for the page and gallery.json
};

struct GalleryResult {
  std::vector<FileEntry> files;  // in name order
  GallerySummary summary;
  bool interrupted = false;  // settings.stop became true: files not begun are `interrupted`
};

// Called as each file is done (from the worker that did it, under a lock: one call at a time).
using GalleryProgress =
    std::function<void(const FileEntry& entry, std::size_t done, std::size_t total)>;

// Finds the files (input errors, before anything else), makes OUT (an output error when it
// cannot be created or written), does every file's work or reuses it, and writes index.html
// and gallery.json (output errors).
Expected<GalleryResult> run_gallery(GalleryRequest request, const GalleryProgress& progress = {});

// The files of a request (find_models with OUT excluded).
Expected<std::vector<GalleryFile>> gallery_files(const GalleryRequest& request);

// The threads each render gets when `jobs` renders run at once on `cores` cores: what is left
// to each, at least one.
int threads_per_job(int jobs, unsigned cores);

// A farm task (gallery_farm.h): the work of file `index` of OUT/farm/files.json, reused when
// up to date, its entry.json written. Input errors for a missing list or an index outside it.
Expected<FileEntry> run_farm_task(GalleryRequest request, long index);

// The farm's assembly: every file of OUT/farm/files.json with its stored entry (a file whose task
// left none, or one of other settings, is `failed`: "crashed", naming the task's log), then
// index.html and gallery.json.
Expected<GalleryResult> assemble_gallery(const GalleryRequest& request);

// index.html and gallery.json of `files` in OUT.
Expected<void> write_gallery(const GalleryRequest& request, const std::vector<FileEntry>& files);

// gallery.json's document (GALLERY-JSON.md).
std::string gallery_json_text(const GalleryRequest& request, const std::vector<FileEntry>& files);

}  // namespace xanim::scenes::gallery
