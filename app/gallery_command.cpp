// SPDX-License-Identifier: MIT
#include "app/gallery_command.h"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <set>

#include "app/error_report.h"
#include "app/exit_codes.h"
#include "base/version.h"
#include "scenes/farm/slurm.h"
#include "scenes/gallery/gallery_compare.h"
#include "scenes/gallery/gallery_farm.h"
#include "scenes/gallery/gallery_run.h"
#include "scenes/pipeline/command_job.h"

namespace xanim::app {
namespace {

namespace fs = std::filesystem;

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
  // The help says what the gallery makes of the render flags it sets itself or defaults.
  for (const Refused& r : kRefused) {
    if (CLI::Option* opt = sub->get_option_no_throw(r.flag)) {
      opt->description(std::string("not in a gallery: ") + r.instead);
    }
  }
  sub->get_option("--size")->default_str("320x180");
  sub->get_option("--spp")->default_str("4");
  sub->get_option("--threads")
      ->description(
          "each render's threads (default: the cores left to each of the -j files; never changes "
          "the image)");
  sub->get_option("--quiet")->description("no line per file on stderr");
  sub->footer(
      "Render flags (see `xanim render --help`) go to every file's render as given, with the "
      "grid's defaults --size 320x180 --spp 4. Exit 0 when no file failed, 1 when some did, 2 "
      "bad command line, 3 no file found, 4 OUT not writable, 5 interrupted.");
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
  CLI::Option* compare =
      sub->add_option("--compare", o.compare,
                      "render this folder (or file) beside the input, both files of each pair "
                      "with one camera, cards with a slider and a flip (before/after)");
  CLI::Option* task =
      sub->add_option("--farm-task", o.farm_task,
                      "what a `farm slurm --gallery` array task runs: the work of file I of "
                      "OUT/farm/files.json alone (its entry written; no index)")
          ->check(CLI::NonNegativeNumber);
  sub->add_flag("--farm-assemble", o.farm_assemble,
                "what a `farm slurm --gallery` index job runs: index.html and gallery.json from "
                "the entries of OUT/farm/files.json, rendering nothing")
      ->excludes(task)
      ->excludes(compare);
  task->excludes(compare);
}

namespace {

// The request of the options: the sets, the render flags to pass on (refused ones a usage
// error), the whole checked as a render would check it.
Expected<scenes::gallery::GalleryRequest> gallery_request(GalleryOptions& o,
                                                          const std::string& xanim_binary) {
  scenes::gallery::GalleryRequest request;
  request.inputs = o.inputs;
  request.globs = o.globs;
  request.out = o.out;
  request.jobs = o.jobs;
  request.generator = "xanim " + version_string();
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
        return unexpected(
            Error("--sets " + name + " cannot be combined with set names", ErrorKind::usage));
      }
      if (name.empty()) return unexpected(Error("--sets: an empty set name", ErrorKind::usage));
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
        return unexpected(Error(name + " is not a gallery flag: " + r.instead, ErrorKind::usage));
      }
    }
    if (name == "--threads" || name == "--quiet") continue;  // the gallery's own use of them
    std::vector<std::string> words;
    // A flag (CLI11's add_flag*: no value expected) is passed as itself; its results() is "true".
    if (opt->get_type_size() == 0 || opt->get_expected_max() == 0) {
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
    check.verb = "gallery";
    auto job = scenes::pipeline::resolve_command_job(command_request(check));
    if (!job && job.error().kind == ErrorKind::usage) return unexpected(job.error());
  }
  return request;
}

}  // namespace

int run_gallery(GalleryOptions& o, const std::string& xanim_binary) {
  const char* verb = "gallery";
  auto made = gallery_request(o, xanim_binary);
  if (!made) return report_error(verb, made.error());
  scenes::gallery::GalleryRequest& request = *made;
  if (o.farm_task >= 0) {
    auto entry = scenes::gallery::run_farm_task(request, o.farm_task);
    if (!entry) return report_error(verb, entry.error());
    std::printf("%s: %s%s\n", entry->name.c_str(), scenes::gallery::to_string(entry->outcome),
                entry->failure
                    ? (" (" + entry->failure->kind + "): " + entry->failure->message).c_str()
                    : "");
    // The file's outcome is in its entry; only an entry that could not be written (or an
    // interruption) fails the task, so that one bad file never keeps the index from being made.
    if (entry->failure && entry->failure->kind == "output") return kExitOutput;
    if (entry->failure && entry->failure->kind == "interrupted") return kExitInterrupted;
    return kExitOk;
  }
  if (!o.compare.empty()) {
    g_stop.store(false);
    std::signal(SIGINT, on_gallery_signal);
    std::signal(SIGTERM, on_gallery_signal);
    auto compared = scenes::gallery::run_compare(request, o.compare);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (!compared) return report_error(verb, compared.error());
    std::printf("compare: %zu pairs, %zu failed\nindex: %s\n", compared->pairs.size(),
                compared->failed, (request.out / "index.html").string().c_str());
    if (compared->interrupted) return kExitInterrupted;
    return compared->failed > 0 ? kExitFailed : kExitOk;
  }
  if (o.farm_assemble) {
    auto assembled = scenes::gallery::assemble_gallery(request);
    if (!assembled) return report_error(verb, assembled.error());
    std::printf("gallery: %s\nindex: %s\n",
                scenes::gallery::summary_text(assembled->summary).c_str(),
                (request.out / "index.html").string().c_str());
    return assembled->summary.failed > 0 ? kExitFailed : kExitOk;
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

int run_gallery_farm(const GalleryFarmOptions& f, const std::string& xanim_binary) {
  const char* verb = "farm slurm";
  // The gallery's own parser takes the arguments, as the tasks will.
  CLI::App parser{"xanim farm slurm --gallery"};
  GalleryOptions o;
  setup_gallery(parser, o);
  std::vector<std::string> args = {"gallery"};
  args.insert(args.end(), f.args.begin(), f.args.end());
  args.insert(args.end(), {"-o", f.out});
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    parser.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return report_error(verb, Error(e.what(), ErrorKind::usage));
  }
  if (o.farm_task >= 0 || o.farm_assemble || !o.compare.empty()) {
    return report_error(
        verb, Error("--farm-task and --farm-assemble are what the jobs run; --compare runs locally",
                    ErrorKind::usage));
  }
  auto made = gallery_request(o, xanim_binary);
  if (!made) return report_error(verb, made.error());
  auto files = scenes::gallery::gallery_files(*made);
  if (!files) return report_error(verb, files.error());
  std::error_code ec;
  scenes::gallery::GalleryFarmRequest request;
  request.xanim = xanim_binary;
  request.out = fs::absolute(f.out, ec).lexically_normal();
  request.chdir = fs::current_path(ec);
  request.files = *files;
  request.arguments = f.args;
  request.arguments.insert(request.arguments.end(), {"-o", f.out});
  // Each task's renders use its CPUs, unless --threads says otherwise.
  if (!o.render.flags.threads) {
    request.arguments.insert(request.arguments.end(),
                             {"--threads", std::to_string(f.cpus_per_task)});
  }
  request.cpus_per_task = f.cpus_per_task;
  request.max_running = f.max_running;
  request.partition = f.partition;
  request.time_limit = f.time_limit;
  request.memory = f.memory;
  request.account = f.account;
  request.qos = f.qos;
  if (f.dry_run) {
    auto task = scenes::gallery::gallery_task_script(request);
    if (!task) return report_error(verb, task.error());
    auto index = scenes::gallery::gallery_index_script(request);
    if (!index) return report_error(verb, index.error());
    std::printf("# %s\n%s\n# %s\n%s", (request.out / "farm/gallery.sbatch").string().c_str(),
                task->c_str(), (request.out / "farm/index.sbatch").string().c_str(),
                index->c_str());
    return kExitOk;
  }
  // Task ids are file indices: Slurm refuses ids from MaxArraySize on.
  if (auto limit = scenes::farm::query_max_array_size(scenes::farm::SlurmTools{}); limit) {
    if (static_cast<long>(request.files.size()) > *limit) {
      return report_error(
          verb, Error("the gallery has " + std::to_string(request.files.size()) +
                          " files, more array tasks than the cluster's MaxArraySize (" +
                          std::to_string(*limit) + "): split it with --glob or several folders",
                      ErrorKind::usage));
    }
  }
  auto submitted = scenes::gallery::submit_gallery(request);
  if (!submitted) return report_error(verb, submitted.error());
  std::printf("gallery array job %s (%zu files, one task each)\n", submitted->array_job.c_str(),
              request.files.size());
  std::printf("index job %s (after the array succeeds): %s\n", submitted->index_job.c_str(),
              (request.out / "index.html").string().c_str());
  return kExitOk;
}

}  // namespace xanim::app
