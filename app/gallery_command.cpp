// SPDX-License-Identifier: MIT
#include "app/gallery_command.h"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <set>

#include "app/error_report.h"
#include "app/exit_codes.h"
#include "scenes/gallery/gallery_run.h"
#include "scenes/pipeline/command_job.h"

namespace xanim::app {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_gallery_signal(int signal_number) {
  g_stop.store(true);
  std::signal(signal_number, SIG_DFL);  // a second signal ends the process the default way
}

// Render flags the gallery sets itself for every render, with what to use instead.
struct Refused {
  const char* flag;
  const char* instead;
};
constexpr Refused kRefused[] = {
    {"--set", "use --sets NAME,… (or all, default)"},
    {"--out", "the frames are the gallery's own (use -o OUT for its folder)"},
    {"--preview", "the gallery writes each set's movie.mp4"},
    {"--contact-sheet", "the gallery writes each set's sheet.png (--tiles and --tile-size apply)"},
    {"--png", "the gallery writes each set's poster.png"},
    {"--pixel", "trace a pixel with xanim render"},
    {"--skip-existing", "a rerun of the gallery skips files already done"},
    {"--anim", "each file is its own model; merge clips first (xanim merge)"},
};

// Flags of `xanim info` among the render flags: what changes the loader's view of a file.
const std::set<std::string> kInfoFlags = {"--texture-path", "--ticks-per-second",
                                          "--allow-unbound"};

void print_progress(const scenes::gallery::FileEntry& e, std::size_t done, std::size_t total) {
  std::string what;
  if (e.reused) {
    what = "up to date";
  } else {
    what = scenes::gallery::to_string(e.outcome);
    if (e.failure) {
      std::string first = e.failure->message.substr(0, e.failure->message.find('\n'));
      what += " (" + e.failure->kind + "): " + first;
    } else {
      what += ", " + std::to_string(e.sets.size()) + (e.sets.size() == 1 ? " movie" : " movies");
    }
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, ", %.1f s", e.elapsed_s);
    if (!e.failure) what += seconds;
  }
  std::fprintf(stderr, "[%zu/%zu] %s: %s\n", done, total, e.name.c_str(), what.c_str());
}

}  // namespace

void setup_gallery(CLI::App& app, GalleryOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "gallery",
      "Preview every .X file of folders: per animation set a movie, a poster and a contact "
      "sheet, one OUT/index.html of them all and OUT/gallery.json");
  const std::size_t before = sub->get_options().size();
  add_render_flags(sub, o.render);
  // The render flags' one model is the gallery's many inputs.
  sub->remove_option(sub->get_option("model"));
  for (const CLI::Option* opt : sub->get_options()) o.render_flag_options.push_back(opt);
  o.render_flag_options.erase(o.render_flag_options.begin(),
                              o.render_flag_options.begin() + static_cast<long>(before));
  sub->add_option("inputs", o.inputs, "folders (searched for .x and .X files) and files")
      ->required();
  sub->add_option("-o,--output-dir", o.out,
                  "the gallery's folder: index.html, gallery.json, files/")
      ->required();
  sub->add_option("--glob", o.globs,
                  "keep only files whose path below their folder matches this shell pattern "
                  "('*' also matches '/'; repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--sets", o.sets,
                  "which animation sets get a movie: all, default (the file's own controller: "
                  "its last set) or set names, comma-separated; a file without animation gets "
                  "a turntable")
      ->delimiter(',')
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->default_str("all");
  sub->add_flag("--pages", o.pages,
                "also a behaviour page per set (xanim page), linked from its card");
  sub->add_option("-j,--jobs", o.jobs, "files worked on at once (each render gets the cores left)")
      ->check(CLI::Range(1, 256))
      ->default_str("1");
  sub->add_option("--file-timeout", o.file_timeout_s,
                  "seconds one file's work may take before it is stopped and its card says so "
                  "(0: no limit)")
      ->check(CLI::NonNegativeNumber)
      ->default_str("600");
}

int run_gallery(GalleryOptions& o, const std::string& xanim_binary) {
  const char* verb = "gallery";
  scenes::gallery::GalleryRequest request;
  request.inputs = o.inputs;
  request.globs = o.globs;
  request.out = o.out;
  request.jobs = o.jobs;
  request.generator = "xanim " XANIM_VERSION;
  scenes::gallery::GallerySettings& s = request.settings;
  s.xanim = xanim_binary;
  s.pages = o.pages;
  s.file_timeout_s = o.file_timeout_s;
  s.stop = &g_stop;
  s.threads = o.render.flags.threads.value_or(-1);
  s.allow_empty = o.render.flags.allow_empty.value_or(false);
  if (o.sets.size() == 1 && o.sets[0] == "all") {
    s.sets = scenes::gallery::SetChoice::all;
  } else if (o.sets.size() == 1 && o.sets[0] == "default") {
    s.sets = scenes::gallery::SetChoice::file_default;
  } else {
    for (const std::string& name : o.sets) {
      if (name == "all" || name == "default") {
        return report_error(
            verb, Error("--sets " + name + " cannot be combined with set names", ErrorKind::usage));
      }
      if (name.empty())
        return report_error(verb, Error("--sets: an empty set name", ErrorKind::usage));
    }
    s.sets = scenes::gallery::SetChoice::named;
    s.set_names = o.sets;
  }
  // The render flags, as given, for every render; the gallery's grid defaults unless given.
  if (!o.render.flags.width) s.render_flags.insert(s.render_flags.end(), {"--size", "320x180"});
  if (!o.render.flags.spp) s.render_flags.insert(s.render_flags.end(), {"--spp", "4"});
  for (const CLI::Option* opt : o.render_flag_options) {
    if (opt->count() == 0) continue;
    const std::string name = opt->get_name();
    for (const Refused& r : kRefused) {
      if (name == r.flag) {
        return report_error(verb,
                            Error(name + " is not a gallery flag: " + r.instead, ErrorKind::usage));
      }
    }
    if (name == "--threads" || name == "--quiet") continue;  // the gallery's own use of them
    std::vector<std::string> words;
    if (opt->get_type_size() == 0) {
      words.push_back(name);
    } else {
      for (const std::string& value : opt->results()) words.insert(words.end(), {name, value});
    }
    s.render_flags.insert(s.render_flags.end(), words.begin(), words.end());
    if (kInfoFlags.count(name)) s.info_flags.insert(s.info_flags.end(), words.begin(), words.end());
  }
  // Flags that contradict each other are one usage error now, not one per card: the request is
  // checked as a render of a stand-in model (nothing is loaded).
  {
    RenderOptions check = o.render;
    check.model = "gallery-check.x";
    check.verb = verb;
    auto job = scenes::pipeline::resolve_command_job(command_request(check));
    if (!job && job.error().kind == ErrorKind::usage) return report_error(verb, job.error());
  }

  g_stop.store(false);
  std::signal(SIGINT, on_gallery_signal);
  std::signal(SIGTERM, on_gallery_signal);
  const bool quiet = o.render.quiet;
  auto result = scenes::gallery::run_gallery(
      request, quiet ? scenes::gallery::GalleryProgress() : print_progress);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!result) return report_error(verb, result.error());
  const scenes::gallery::GallerySummary& summary = result->summary;
  std::printf("gallery: %s\n", scenes::gallery::summary_text(summary).c_str());
  for (const scenes::gallery::FileEntry& e : result->files) {
    if (e.outcome != scenes::gallery::Outcome::failed || !e.failure) continue;
    const std::string first = e.failure->message.substr(0, e.failure->message.find('\n'));
    std::printf("failed: %s: %s: %s\n", e.name.c_str(), e.failure->kind.c_str(), first.c_str());
  }
  std::printf("index: %s\n", (request.out / "index.html").string().c_str());
  if (result->interrupted) {
    std::fprintf(stderr, "xanim gallery: interrupted; run the same command again to finish\n");
    return kExitInterrupted;
  }
  return summary.failed > 0 ? kExitFailed : kExitOk;
}

}  // namespace xanim::app
