// SPDX-License-Identifier: MIT
#include "scenes/gallery/file_work.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

#include "base/output_file.h"
#include "scenes/farm/process.h"

namespace xanim::scenes::gallery {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

constexpr const char* kEntryFile = "entry.json";

// The wall-clock budget of one file, shared by its steps.
class Budget {
 public:
  explicit Budget(double limit_s) : limit_s_(limit_s), start_(Clock::now()) {}
  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  // What the next step may take: the rest of the limit (at least a millisecond, so a step
  // started at the limit is killed at once rather than never), or 0 for no limit.
  double remaining_s() const {
    return limit_s_ <= 0 ? 0.0 : std::max(0.001, limit_s_ - elapsed_s());
  }
  double limit_s() const { return limit_s_; }

 private:
  double limit_s_;
  Clock::time_point start_;
};

// The lines of a child's stderr that say what went wrong: everything but progress, trimmed,
// at most a few thousand bytes (a card shows it whole).
std::string error_text(const std::string& err) {
  std::istringstream lines(err);
  std::string line, text;
  while (std::getline(lines, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty()) continue;
    text += (text.empty() ? "" : "\n") + line;
  }
  if (text.size() > 4000) text = text.substr(text.size() - 4000);
  // "xanim info: in/a.x:81:32: …": the card names the step itself.
  for (const char* prefix : {"xanim info: ", "xanim render: "}) {
    if (text.starts_with(prefix)) text = text.substr(std::string_view(prefix).size());
  }
  return text;
}

// What a finished step that failed means for the card.
Failure failure_of(const farm::ProcessResult& r, const Budget& budget, const std::string& step) {
  if (r.timed_out) {
    return {"timeout", step + ": stopped after " +
                           std::to_string(static_cast<long>(budget.limit_s() + 0.5)) +
                           " s (--file-timeout)"};
  }
  if (r.stopped) return {"interrupted", step + ": interrupted"};
  if (r.signal != 0) {
    return {"crashed", step + ": killed by signal " + std::to_string(r.signal) +
                           (r.err.empty() ? "" : "\n" + error_text(r.err))};
  }
  std::string kind = "render";
  if (r.exit_code == 3) kind = "input";
  if (r.exit_code == 4) kind = "output";
  if (r.exit_code == 5) kind = "interrupted";
  if (r.exit_code == 2) kind = "usage";
  const std::string text = error_text(r.err);
  return {kind, step + ": " + (text.empty() ? "exit code " + std::to_string(r.exit_code) : text)};
}

bool retry_worthy(const std::optional<Failure>& f) {
  return f && (f->kind == "timeout" || f->kind == "crashed" || f->kind == "interrupted" ||
               f->kind == "output" || f->kind == "usage");
}

Expected<farm::ProcessResult> run_step(const std::vector<std::string>& argv, const Budget& budget,
                                       const GallerySettings& s) {
  farm::ProcessOptions options;
  options.timeout_s = budget.remaining_s();
  options.stop = s.stop;
  return farm::run_process(argv, options);
}

std::string relative_to(const fs::path& p, const fs::path& out) {
  return p.lexically_relative(out).generic_string();
}

// The sets to render, from the info JSON's "animation_sets" (file order).
std::vector<SetEntry> chosen_sets(const Json& info, const GallerySettings& s,
                                  std::string& missing) {
  std::vector<std::string> names;
  for (const Json& set : info.at("animation_sets")) {
    const std::string name = set.at("name").get<std::string>();
    names.push_back(name.empty() ? "(unnamed)" : name);
  }
  std::vector<SetEntry> sets;
  if (names.empty()) {
    if (s.sets == SetChoice::named) {
      missing = "the file has no animation set";
      return sets;
    }
    SetEntry turntable;
    turntable.label = "turntable";
    sets.push_back(turntable);
    return sets;
  }
  if (s.sets == SetChoice::file_default) {
    SetEntry own;
    own.label = names.back();  // the last set plays on track 0 (SEMANTICS 5.2)
    sets.push_back(own);
    return sets;
  }
  for (const std::string& name : names) {
    if (s.sets == SetChoice::named &&
        std::find(s.set_names.begin(), s.set_names.end(), name) == s.set_names.end()) {
      continue;
    }
    if (std::any_of(sets.begin(), sets.end(), [&](const SetEntry& e) { return e.label == name; })) {
      continue;  // two sets of one name: --set picks the first, one movie shows it
    }
    SetEntry entry;
    entry.label = name;
    entry.set = name;
    sets.push_back(entry);
  }
  if (sets.empty()) {
    std::string listed;
    for (const std::string& n : names) listed += (listed.empty() ? "" : ", ") + n;
    missing = "no set of that name (--sets); the file's sets: " + listed;
  }
  return sets;
}

std::optional<double> timeline_fps(const fs::path& timeline) {
  std::ifstream in(timeline);
  if (!in) return std::nullopt;
  try {
    const Json j = Json::parse(in);
    return j.at("fps").get<double>();
  } catch (const Json::exception&) {
    return std::nullopt;
  }
}

// Renders one set into `folder`; fills `set` (outputs or failure).
void render_set(const GalleryFile& file, const fs::path& out, const fs::path& folder,
                const GallerySettings& s, const Budget& budget, SetEntry& set) {
  const fs::path frames = folder / "frames";
  const fs::path movie = folder / "movie.mp4", sheet = folder / "sheet.png",
                 poster = folder / "poster.png", page = folder / "page";
  std::error_code ec;
  fs::create_directories(folder, ec);
  std::vector<std::string> argv = {s.xanim, "render", file.source.string()};
  argv.insert(argv.end(), s.render_flags.begin(), s.render_flags.end());
  if (set.set) argv.insert(argv.end(), {"--set", *set.set});
  argv.insert(argv.end(), {"--out", (frames / "frame.####.exr").string(), "--png", "--preview",
                           movie.string(), "--contact-sheet", sheet.string(), "--threads",
                           std::to_string(s.threads), "--quiet"});
  if (s.pages) argv.insert(argv.end(), {"--page", page.string()});
  auto result = run_step(argv, budget, s);
  if (!result) {
    set.failure = Failure{"crashed", result.error().message};
  } else if (!result->succeeded()) {
    set.failure = failure_of(*result, budget, "render");
  } else {
    // The frames written: the poster is the middle one's PNG.
    std::vector<fs::path> pngs;
    long exrs = 0;
    for (const auto& entry : fs::directory_iterator(frames, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.starts_with(".")) continue;
      if (entry.path().extension() == ".png") pngs.push_back(entry.path());
      if (entry.path().extension() == ".exr") ++exrs;
    }
    std::sort(pngs.begin(), pngs.end());
    const std::optional<double> fps = timeline_fps(frames / "timeline.json");
    if (pngs.empty() || !fps || *fps <= 0) {
      set.failure = Failure{"render", "render: wrote no frames in " + frames.string()};
    } else {
      const fs::path middle = pngs[pngs.size() / 2];
      auto temporary = temporary_path_for(poster.string());
      if (temporary && fs::copy_file(middle, *temporary, ec) && !ec &&
          rename_into_place(*temporary, poster.string())) {
        set.frames = exrs;
        set.fps = *fps;
        set.duration_s = static_cast<double>(exrs) / *fps;
        set.movie = relative_to(movie, out);
        set.poster = relative_to(poster, out);
        set.contact_sheet = relative_to(sheet, out);
        if (s.pages) set.page = relative_to(page / "index.html", out);
      } else {
        if (temporary) remove_quietly(*temporary);
        set.failure = Failure{"output", poster.string() + ": cannot write the poster" +
                                            (ec ? ": " + ec.message() : std::string())};
      }
    }
  }
  // The EXRs and PNGs were the movie's material (the page keeps copies of its PNGs).
  fs::remove_all(frames, ec);
}

bool outputs_present(const FileEntry& e, const fs::path& out) {
  for (const SetEntry& set : e.sets) {
    for (const std::string* p : {&set.movie, &set.poster, &set.contact_sheet, &set.page}) {
      std::error_code ec;
      if (!p->empty() && !fs::is_regular_file(out / *p, ec)) return false;
    }
  }
  return true;
}

Expected<void> write_entry(const FileEntry& e, const fs::path& folder) {
  return write_text_file((folder / kEntryFile).string(), entry_json(e).dump(2) + "\n");
}

}  // namespace

std::string GallerySettings::key() const {
  const char* choice = sets == SetChoice::all            ? "all"
                       : sets == SetChoice::file_default ? "default"
                                                         : "named";
  return Json{{"render", render_flags},
              {"info", info_flags},
              {"sets", choice},
              {"set_names", set_names},
              {"pages", pages}}
      .dump();
}

std::optional<FileEntry> stored_entry(const GalleryFile& file, const fs::path& out,
                                      const GallerySettings& settings) {
  const fs::path folder = out / "files" / file.id;
  std::ifstream in(folder / kEntryFile);
  if (!in) return std::nullopt;
  Json j;
  try {
    j = Json::parse(in);
  } catch (const Json::exception&) {
    return std::nullopt;
  }
  auto entry = entry_from_json(j);
  if (!entry || entry->name != file.name || entry->key != settings.key()) return std::nullopt;
  if (!outputs_present(*entry, out)) return std::nullopt;
  return std::move(*entry);
}

std::optional<FileEntry> reusable_entry(const GalleryFile& file, const fs::path& out,
                                        const GallerySettings& settings) {
  auto entry = stored_entry(file, out, settings);
  if (!entry) return std::nullopt;
  if (retry_worthy(entry->failure)) return std::nullopt;
  for (const SetEntry& set : entry->sets) {
    if (retry_worthy(set.failure)) return std::nullopt;
  }
  std::uintmax_t bytes = 0;
  auto hash = file_hash(file.source, &bytes);
  if (!hash || *hash != entry->hash || bytes != entry->bytes) return std::nullopt;
  entry->source = file.source.string();
  entry->reused = true;
  return std::move(*entry);
}

FileEntry process_file(const GalleryFile& file, const fs::path& out, const GallerySettings& s) {
  const Budget budget(s.file_timeout_s);
  FileEntry e;
  e.name = file.name;
  e.id = file.id;
  e.source = file.source.string();
  e.key = s.key();
  const fs::path folder = out / "files" / file.id;
  std::error_code ec;
  fs::remove_all(folder, ec);
  fs::create_directories(folder, ec);
  auto finish = [&]() {
    e.elapsed_s = budget.elapsed_s();
    if (auto written = write_entry(e, folder); !written && !e.failure) {
      e.outcome = Outcome::failed;
      e.failure = Failure{"output", written.error().message};
    }
    return e;
  };
  if (ec) {
    e.failure = Failure{"output", folder.string() + ": cannot create the folder: " + ec.message()};
    return finish();
  }
  auto hash = file_hash(file.source, &e.bytes);
  if (!hash) {
    e.failure = Failure{"input", hash.error().message};
    return finish();
  }
  e.hash = *hash;

  std::vector<std::string> info_argv = {s.xanim, "info", file.source.string(), "--json"};
  info_argv.insert(info_argv.end(), s.info_flags.begin(), s.info_flags.end());
  auto info_run = run_step(info_argv, budget, s);
  if (!info_run) {
    e.failure = Failure{"crashed", info_run.error().message};
    return finish();
  }
  if (!info_run->succeeded()) {
    e.failure = failure_of(*info_run, budget, "info");
    return finish();
  }
  std::vector<SetEntry> sets;
  std::string missing;
  try {
    const Json info = Json::parse(info_run->out);
    const Json& meshes = info.at("meshes");
    e.triangles = meshes.at("triangles").get<long>();
    e.meshes = meshes.at("total").get<long>();
    e.bones = meshes.at("skin_weights").get<long>();
    e.animation_sets = static_cast<long>(info.at("animation_sets").size());
    for (const Json& w : info.at("warnings"))
      e.warnings.push_back(w.at("message").get<std::string>());
    sets = chosen_sets(info, s, missing);
  } catch (const Json::exception& ex) {
    e.failure = Failure{"crashed", std::string("info: unreadable JSON: ") + ex.what()};
    return finish();
  }
  if (e.triangles == 0 && !s.allow_empty) {
    e.failure = Failure{"no_mesh", file.name + ": no mesh to render (" + std::to_string(e.meshes) +
                                       (e.meshes == 1 ? " mesh" : " meshes") +
                                       ", no triangle); --allow-empty renders it as empty frames"};
    return finish();
  }
  if (sets.empty()) {
    e.outcome = Outcome::skipped;
    e.failure = Failure{"no_set", missing};
    return finish();
  }
  for (std::size_t k = 0; k < sets.size(); ++k) {
    render_set(file, out, folder / std::to_string(k), s, budget, sets[k]);
    if (sets[k].failure && !e.failure) {
      e.failure = sets[k].failure;
      if (sets.size() > 1) e.failure->message = sets[k].label + ": " + e.failure->message;
    }
    // A timeout or an interruption ends the file's work: the budget is spent.
    if (sets[k].failure &&
        (sets[k].failure->kind == "timeout" || sets[k].failure->kind == "interrupted")) {
      for (std::size_t rest = k + 1; rest < sets.size(); ++rest)
        sets[rest].failure = sets[k].failure;
      break;
    }
  }
  e.sets = std::move(sets);
  e.outcome = e.failure ? Outcome::failed : e.warnings.empty() ? Outcome::ok : Outcome::warnings;
  return finish();
}

}  // namespace xanim::scenes::gallery
