// SPDX-License-Identifier: MIT
#include "scenes/gallery/gallery_run.h"

#include <algorithm>
#include <mutex>
#include <system_error>
#include <thread>

#include <nlohmann/json.hpp>

#include "base/json_text.h"
#include "base/output_file.h"
#include "scenes/gallery/gallery_farm.h"
#include "scenes/gallery/index_page.h"

namespace xanim::scenes::gallery {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

FileEntry interrupted_entry(const GalleryFile& file) {
  FileEntry e;
  e.name = file.name;
  e.id = file.id;
  e.source = file.source.string();
  e.failure = Failure{"interrupted", "interrupted before its turn"};
  return e;
}

}  // namespace

int threads_per_job(int jobs, unsigned cores) {
  if (jobs <= 1) return 0;  // all of them
  return std::max(1, static_cast<int>(cores) / jobs);
}

Expected<std::vector<GalleryFile>> gallery_files(const GalleryRequest& request) {
  FindOptions find;
  find.globs = request.globs;
  find.exclude = request.out;
  return find_models(request.inputs, find);
}

std::string gallery_json_text(const GalleryRequest& request, const std::vector<FileEntry>& files) {
  const GallerySummary s = summarize(files);
  Json inputs = Json::array();
  for (const std::string& i : request.inputs) inputs.push_back(valid_utf8(i));
  Json list = Json::array();
  for (const FileEntry& f : files) list.push_back(entry_json(f));
  const GallerySettings& g = request.settings;
  const char* sets = g.sets == SetChoice::all            ? "all"
                     : g.sets == SetChoice::file_default ? "default"
                                                         : "named";
  Json doc = {{"schema", "xanim-gallery/1"},
              {"generator", request.generator},
              {"inputs", inputs},
              {"globs", request.globs},
              {"settings",
               {{"render_flags", g.render_flags},
                {"sets", sets},
                {"set_names", g.set_names},
                {"pages", g.pages},
                {"file_timeout_s", g.file_timeout_s}}},
              {"summary",
               {{"files", s.files},
                {"ok", s.ok},
                {"warnings", s.warnings},
                {"skipped", s.skipped},
                {"failed", s.failed},
                {"movies", s.movies},
                {"processed", s.rendered},
                {"up_to_date", s.reused}}},
              {"files", list}};
  return doc.dump(2) + "\n";
}

Expected<void> write_gallery(const GalleryRequest& request, const std::vector<FileEntry>& files) {
  IndexOptions index;
  index.generator = request.generator;
  index.settings = request.settings.render_flags;
  if (auto w = write_text_file((request.out / "gallery.json").string(),
                               gallery_json_text(request, files));
      !w) {
    return unexpected(Error(w.error().message, ErrorKind::output));
  }
  if (auto w = write_text_file((request.out / "index.html").string(), index_html(files, index));
      !w) {
    return unexpected(Error(w.error().message, ErrorKind::output));
  }
  return ok();
}

Expected<GalleryResult> run_gallery(GalleryRequest request, const GalleryProgress& progress) {
  auto files = gallery_files(request);
  if (!files) return unexpected(files.error());
  std::error_code ec;
  fs::create_directories(request.out / "files", ec);
  if (ec) {
    return unexpected(
        request.out.string() + ": cannot create the gallery's folder: " + ec.message(),
        ErrorKind::output);
  }
  if (request.settings.threads < 0) {
    request.settings.threads = threads_per_job(request.jobs, std::thread::hardware_concurrency());
  }
  GalleryResult result;
  result.files.resize(files->size());
  std::mutex lock;
  std::size_t next = 0, done = 0;
  auto worker = [&]() {
    for (;;) {
      std::size_t i;
      {
        std::lock_guard<std::mutex> guard(lock);
        if (next >= files->size()) return;
        i = next++;
      }
      const GalleryFile& file = (*files)[i];
      FileEntry entry;
      if (request.settings.stop && request.settings.stop->load()) {
        entry = interrupted_entry(file);
      } else if (auto reused = reusable_entry(file, request.out, request.settings)) {
        entry = std::move(*reused);
      } else {
        entry = process_file(file, request.out, request.settings);
      }
      std::lock_guard<std::mutex> guard(lock);
      result.files[i] = std::move(entry);
      ++done;
      if (progress) progress(result.files[i], done, files->size());
    }
  };
  const int jobs = std::clamp(request.jobs, 1, static_cast<int>(files->size()));
  std::vector<std::thread> workers;
  for (int j = 1; j < jobs; ++j) workers.emplace_back(worker);
  worker();
  for (std::thread& t : workers) t.join();
  result.interrupted = request.settings.stop && request.settings.stop->load();
  result.summary = summarize(result.files);
  if (auto w = write_gallery(request, result.files); !w) return unexpected(w.error());
  return result;
}

Expected<FileEntry> run_farm_task(GalleryRequest request, long index) {
  auto files = read_farm_files(request.out);
  if (!files) return unexpected(files.error());
  if (index < 0 || index >= static_cast<long>(files->size())) {
    return unexpected("--farm-task " + std::to_string(index) + ": the gallery has files 0-" +
                          std::to_string(static_cast<long>(files->size()) - 1),
                      ErrorKind::usage);
  }
  if (request.settings.threads < 0) request.settings.threads = 0;
  const GalleryFile& file = (*files)[static_cast<std::size_t>(index)];
  if (auto reused = reusable_entry(file, request.out, request.settings)) return std::move(*reused);
  return process_file(file, request.out, request.settings);
}

Expected<GalleryResult> assemble_gallery(const GalleryRequest& request) {
  auto files = read_farm_files(request.out);
  if (!files) return unexpected(files.error());
  GalleryResult result;
  for (std::size_t i = 0; i < files->size(); ++i) {
    const GalleryFile& file = (*files)[i];
    if (auto stored = stored_entry(file, request.out, request.settings)) {
      result.files.push_back(std::move(*stored));
      continue;
    }
    FileEntry e;
    e.name = file.name;
    e.id = file.id;
    e.source = file.source.string();
    e.failure = Failure{"crashed", "its farm task (" + std::to_string(i) + ") left no entry: see " +
                                       (request.out / "farm/logs").string()};
    result.files.push_back(std::move(e));
  }
  result.summary = summarize(result.files);
  if (auto w = write_gallery(request, result.files); !w) return unexpected(w.error());
  return result;
}

}  // namespace xanim::scenes::gallery
