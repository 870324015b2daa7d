// SPDX-License-Identifier: MIT
#include "app/check_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/exit_codes.h"
#include "base/number_text.h"
#include "base/output_file.h"
#include "render/image_compare.h"
#include "scenes/check/check_json.h"
#include "scenes/check/frame_check.h"
#include "scenes/check/junit.h"
#include "scenes/check/report.h"
#include "scenes/file/timeline.h"
#include "scenes/pipeline/job_outputs.h"
#include "scenes/pipeline/render_job.h"
#include "scenes/playback/output_pattern.h"

namespace xanim::app {
namespace {

namespace fs = std::filesystem;
using check::Outcome;

// Warnings on stderr (and kept for the report); one line when the render starts, nothing per
// frame (the verdicts follow).
class CheckObserver : public scenes::JobObserver {
 public:
  explicit CheckObserver(bool quiet) : quiet_(quiet) {}
  void on_warning(const std::string& message) override {
    std::fprintf(stderr, "warning: %s\n", message.c_str());
    warnings.push_back(message);
  }
  std::vector<std::string> warnings;
  void on_plan(const scenes::JobPlan& plan) override {
    if (quiet_) return;
    std::printf("check: frames %s (%ld frames)\n", plan.frames_text().c_str(), plan.frame_count());
    std::fflush(stdout);
  }

 private:
  bool quiet_;
};

Expected<std::string> read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return unexpected(path.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes `text` to `path` by the writers' atomic rule (base/output_file.h): a hidden
// temporary beside it, renamed into place when complete, so a reference is never half written.
Expected<void> write_text(const fs::path& path, const std::string& text) {
  if (auto written = write_text_file(path.string(), text); !written) {
    return unexpected(written.error().message, ErrorKind::output);
  }
  return ok();
}

// Copies `from` over `to` by the same rule.
Expected<void> copy_into_place(const fs::path& from, const fs::path& to) {
  auto temporary = temporary_path_for(to.string());
  if (!temporary) return unexpected(temporary.error().message, ErrorKind::output);
  std::error_code ec;
  fs::copy_file(from, *temporary, fs::copy_options::overwrite_existing, ec);
  if (ec) {
    remove_quietly(*temporary);
    return unexpected(to.string() + ": cannot write the reference: " + ec.message(),
                      ErrorKind::output);
  }
  if (auto renamed = rename_into_place(*temporary, to.string()); !renamed) {
    return unexpected(renamed.error().message, ErrorKind::output);
  }
  return ok();
}

// The reference timeline with the fresh frames put in (replacing those of the same number), so
// updating part of a shot keeps the states of the other frames.
std::string merged_timeline(const std::string& fresh_json, const fs::path& ref_path) {
  using nlohmann::ordered_json;
  ordered_json fresh = ordered_json::parse(fresh_json);
  std::error_code ec;
  if (!fs::is_regular_file(ref_path, ec)) return fresh_json;
  auto text = read_text(ref_path);
  if (!text) return fresh_json;
  ordered_json ref = ordered_json::parse(*text, nullptr, false);
  if (ref.is_discarded() || !ref.is_object() || !ref.contains("frames") ||
      !ref["frames"].is_array() || ref.value("fps", ordered_json()) != fresh["fps"] ||
      ref.value("start", ordered_json()) != fresh["start"]) {
    return fresh_json;  // another shot: the fresh one replaces it
  }
  std::map<long, ordered_json> frames;
  for (const ordered_json& f : ref["frames"]) {
    if (f.is_object() && f.contains("frame") && f["frame"].is_number_integer()) {
      frames[f["frame"].get<long>()] = f;
    }
  }
  for (const ordered_json& f : fresh["frames"]) frames[f["frame"].get<long>()] = f;
  fresh["frames"] = ordered_json::array();
  for (auto& [k, f] : frames) fresh["frames"].push_back(std::move(f));
  return fresh.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
}

// --- check.json and the update command, through the parsed command line ---------------------

std::string flag_name(const CLI::Option* opt) {
  return opt->get_lnames().empty() ? std::string() : opt->get_lnames().front();
}

// Flags that decide the pictures or the verdict, kept in check.json and repeated by the update
// command: every flag of `check` but these (where files go, how the run reports, what it takes
// its frames from; --out, --images and --report are repeated by the update command, not kept).
bool recorded(const CLI::Option* opt) {
  static const std::set<std::string> kNotRecorded = {
      "help", "refs", "images",  "update",        "report", "junit", "quiet",         "threads",
      "out",  "png",  "preview", "skip-existing", "pixel",  "tiles", "contact-sheet", "tile-size"};
  return !opt->get_positional() && !flag_name(opt).empty() &&
         !kNotRecorded.contains(flag_name(opt));
}

bool is_switch(const CLI::Option* opt) {
  return opt->get_expected_max() == 0;
}

// The option as given: its results as typed (a delimited list joined again into one word).
check::Flag given_flag(const CLI::Option* opt) {
  check::Flag f;
  f.name = flag_name(opt);
  if (is_switch(opt)) return f;
  if (opt->get_delimiter() != '\0') {
    std::string joined;
    for (const std::string& r : opt->results()) {
      joined += (joined.empty() ? "" : std::string(1, opt->get_delimiter())) + r;
    }
    f.values.push_back(joined);
  } else {
    f.values = opt->results();
  }
  return f;
}

std::vector<check::Flag> given_flags(const CLI::App& sub) {
  std::vector<check::Flag> given;
  for (const CLI::Option* opt : sub.get_options()) {
    if (recorded(opt) && opt->count() > 0) given.push_back(given_flag(opt));
  }
  return given;
}

check::FlagRules flag_rules(const CLI::App& sub) {
  check::FlagRules rules;
  rules.selections = {"frames", "duration"};
  for (const CLI::Option* opt : sub.get_options()) {
    if (!recorded(opt)) continue;
    for (const CLI::Option* other : opt->get_excludes()) {
      rules.excludes[flag_name(opt)].insert(flag_name(other));
    }
    for (const CLI::Option* other : opt->get_needs()) {
      rules.needs[flag_name(opt)].insert(flag_name(other));
    }
  }
  return rules;
}

// Every flag of check.json must be one check.json keeps, in its form (a switch as true).
Expected<void> validate_stored(const CLI::App& sub, const check::CheckJson& stored) {
  for (const check::Flag& f : stored.flags) {
    const CLI::Option* opt = sub.get_option_no_throw("--" + f.name);
    if (!opt || !recorded(opt)) {
      return unexpected(Error(
          "flags." + f.name + ": not a flag that check.json keeps (" +
              (opt ? "--" + f.name + " is never kept" : "xanim check has no --" + f.name) + ")",
          f.where, ErrorKind::input));
    }
    if (is_switch(opt) != f.values.empty()) {
      return unexpected(Error("flags." + f.name + ": " +
                                  (is_switch(opt) ? "--" + f.name + " is a switch, stored as true"
                                                  : "--" + f.name + " takes a value"),
                              f.where, ErrorKind::input));
    }
  }
  return {};
}

// Gives the stored flags to the parser as if they had been typed: each is validated and
// converted by its own option (its callback fills RenderOptions::flags, the thresholds, ...).
Expected<void> apply_flags(CLI::App& sub, const std::vector<check::Flag>& flags) {
  for (const check::Flag& f : flags) {
    CLI::Option* opt = sub.get_option("--" + f.name);
    try {
      if (f.values.empty()) {
        opt->add_result(std::string("true"));
      } else {
        for (const std::string& v : f.values) opt->add_result(v);
      }
      opt->run_callback();
    } catch (const CLI::Error& e) {
      return unexpected(Error("flags." + f.name + ": " + e.what(), f.where, ErrorKind::input));
    }
  }
  return {};
}

// The run's settings in option order: given, else taken from check.json, else (comparison
// flags, with `defaults`) their default.
std::vector<check::Flag> effective_flags(const CheckOptions& o,
                                         const std::vector<check::Flag>& given,
                                         const std::vector<check::Flag>& taken, bool defaults) {
  auto find = [](const std::vector<check::Flag>& flags, const std::string& name) {
    return std::find_if(flags.begin(), flags.end(),
                        [&](const check::Flag& f) { return f.name == name; });
  };
  std::vector<check::Flag> out;
  for (const CLI::Option* opt : o.command->get_options()) {
    if (!recorded(opt)) continue;
    const std::string name = flag_name(opt);
    const bool comparison =
        std::find(o.comparison.begin(), o.comparison.end(), opt) != o.comparison.end();
    check::Flag f;
    if (auto g = find(given, name); g != given.end()) {
      f = *g;
    } else if (auto t = find(taken, name); t != taken.end()) {
      f = *t;
      f.where = {};
    } else if (comparison && !opt->get_default_str().empty()) {
      f = {name, {opt->get_default_str()}, {}};
    } else {
      continue;
    }
    // The printed command leaves out what it would only repeat of the defaults.
    if (!defaults && comparison &&
        check::same_values(f, check::Flag{name, {opt->get_default_str()}, {}})) {
      continue;
    }
    out.push_back(std::move(f));
  }
  return out;
}

// `xanim check MODEL --refs DIR <every flag that matters> --update`: what makes references
// from this very run, ready to paste.
std::string update_command(const CheckOptions& o, const std::vector<check::Flag>& flags) {
  std::vector<std::string> words = {"xanim", "check", o.render.model, "--refs", o.refs};
  for (const check::Flag& f : flags) {
    for (std::string& w : check::flag_words(f)) words.push_back(std::move(w));
  }
  for (const char* where : {"--out", "--images", "--report"}) {
    const CLI::Option* opt = o.command->get_option_no_throw(where);
    if (opt && opt->count() > 0) {
      for (std::string& w : check::flag_words(given_flag(opt))) words.push_back(std::move(w));
    }
  }
  words.push_back("--update");
  return check::command_line(words);
}

// The frames the references' folder holds under the references' file names.
std::set<long> reference_frames(const fs::path& refs, const scenes::OutputPattern& pattern) {
  std::set<long> frames;
  std::error_code ec;
  if (!fs::is_directory(refs, ec)) return frames;
  for (const fs::directory_entry& e : fs::directory_iterator(refs, ec)) {
    if (const auto k = pattern.frame_of(e.path().filename().string())) frames.insert(*k);
  }
  return frames;
}

std::string timestamp_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &utc);
  return buf;
}

}  // namespace

void setup_check(CLI::App& app, CheckOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "check",
      "Render frames (or take --images) and compare them with reference images and the "
      "reference timeline.json: an HTML report, JUnit XML, exit 1 on a regression");
  o.render.verb = "check";
  o.command = sub;
  add_render_flags(sub, o.render);
  sub->add_option("--refs", o.refs,
                  "the references' folder: frames under the output pattern's file names, "
                  "timeline.json, and check.json, whose flags are the defaults of this check "
                  "(a flag contradicting one is an error)")
      ->required();
  sub->add_option("--images", o.images,
                  "compare the frames in this folder (same file names) instead of rendering")
      ->check(CLI::ExistingDirectory);
  sub->add_flag("--update", o.update,
                "write the fresh frames, timeline.json and check.json (the flags they are made "
                "with) into --refs, and the report to review them (the only way references "
                "change)");
  sub->add_option("--report", o.report_dir,
                  "folder for report.html, its PNGs and the rendered frames")
      ->default_str(o.report_dir);
  sub->add_option("--junit", o.junit, "also write JUnit XML here (GitLab, Jenkins, GitHub)");
  o.comparison.push_back(
      sub->add_option("--channels", o.channels, "channels to compare, comma-separated")
          ->delimiter(',')
          ->default_str("R,G,B,A"));
  render::CompareThresholds& t = o.thresholds;
  auto threshold = [&](const char* name, double& field, const char* help) {
    o.comparison.push_back(sub->add_option(name, field, help)
                               ->check(CLI::NonNegativeNumber)
                               ->default_str(format_g(field)));
  };
  threshold("--fail", t.fail, "a value fails when its error exceeds this (idiff -fail)");
  threshold("--failrelative", t.fail_relative,
            "... and also exceeds this fraction of the two values' mean (0: off)");
  threshold("--failpercent", t.fail_percent,
            "the frame fails when more than this percentage of its pixels fail");
  threshold("--hardfail", t.hard_fail, "the frame fails when any error exceeds this");
  o.comparison.push_back(sub->add_option("--allowfailures", t.allow_failures,
                                         "this many failing pixels never fail the frame")
                             ->check(CLI::NonNegativeNumber)
                             ->default_str("0"));
  threshold("--warn", t.warn,
            "a frame with failing pixels within the fail limits is a warning when more than "
            "--warnpercent of its pixels exceed this");
  threshold("--warnrelative", t.warn_relative, "relative warning threshold (0: off)");
  threshold("--warnpercent", t.warn_percent, "percentage of pixels that may be over --warn");
  o.comparison.push_back(
      sub->add_option("--hardwarn", t.hard_warn, "warn when any error exceeds this (default: off)")
          ->check(CLI::NonNegativeNumber));
  o.comparison.push_back(
      sub->add_option("--state-tolerance", o.state_tolerance,
                      "controller state: numbers may differ by this, absolutely or relatively")
          ->check(CLI::NonNegativeNumber)
          ->default_str("1e-09"));
}

int run_check(CheckOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  RenderOptions& ro = o.render;
  if (!ro.pixel.empty()) {
    std::fprintf(stderr, "xanim check: --pixel writes nothing, so there is nothing to check\n");
    return kExitUsage;
  }
  std::error_code ec;
  const fs::path refs(o.refs);
  const bool refs_exist = fs::is_directory(refs, ec);
  std::vector<std::string> notes;  // for the console and the report
  auto note = [&](const std::string& text) {
    std::fprintf(stderr, "note: %s\n", text.c_str());
    notes.push_back(text);
  };

  // The references' settings: flags not given are taken from check.json before the job is made.
  const fs::path check_json = refs / check::kCheckJsonName;
  auto stored = check::read_check_json(check_json);
  if (!stored) {
    std::fprintf(stderr, "xanim check: %s\n", to_string(stored.error()).c_str());
    return exit_for(stored.error().kind);
  }
  const std::vector<check::Flag> given = given_flags(*o.command);
  std::vector<check::Flag> taken;
  if (*stored) {
    auto take = [&]() -> Expected<std::vector<check::Flag>> {
      if (auto valid = validate_stored(*o.command, **stored); !valid) {
        return unexpected(valid.error());
      }
      return check::flags_to_take(**stored, check_json.string(), given, flag_rules(*o.command),
                                  o.update);
    }();
    if (!take) {
      std::fprintf(stderr, "xanim check: %s\n", to_string(take.error()).c_str());
      return exit_for(take.error().kind);
    }
    if (auto applied = apply_flags(*o.command, *take); !applied) {
      std::fprintf(stderr, "xanim check: %s\n", to_string(applied.error()).c_str());
      return exit_for(applied.error().kind);
    }
    taken = std::move(*take);
  }
  const bool range_given = std::any_of(given.begin(), given.end(), [](const check::Flag& f) {
    return f.name == "frames" || f.name == "duration";
  });
  // The settings check.json gave that a job error may stem from (its comparison defaults
  // aside), for the note after such an error.
  auto from_check_json = [&] {
    std::vector<std::string> words;
    for (const check::Flag& f : effective_flags(o, {}, taken, false)) {
      for (std::string& w : check::flag_words(f)) words.push_back(std::move(w));
    }
    return check::command_line(words);
  };
  const std::string updating = update_command(o, effective_flags(o, given, taken, false));

  CommandJob command;
  if (int code = make_job(ro, command); code != kExitOk) {
    if (const std::string taken_text = from_check_json(); !taken_text.empty()) {
      std::fprintf(stderr, "note: these flags came from %s: %s\n", check_json.string().c_str(),
                   taken_text.c_str());
    }
    return code;
  }
  scenes::RenderJob& job = command.job;
  // A check writes its frames and its report; a scene file's preview movies are a render's
  // business (a --preview given to check is honoured).
  if (!ro.flags.previews) job.output.previews.clear();
  const fs::path file_pattern = fs::path(job.output.pattern).filename();
  if (!o.images.empty()) {
    job.output.pattern = (fs::path(o.images) / file_pattern).string();
    job.output.existing_only = true;
  } else if (!ro.flags.out) {
    job.output.pattern = (fs::path(o.report_dir) / "frames" / file_pattern).string();
  }
  auto fresh_pattern = scenes::OutputPattern::parse(job.output.pattern);
  auto ref_pattern = scenes::OutputPattern::parse((refs / file_pattern).string());
  if (!fresh_pattern || !ref_pattern) {
    std::fprintf(stderr, "xanim check: %s\n",
                 (!fresh_pattern ? fresh_pattern : ref_pattern).error().message.c_str());
    return kExitUsage;
  }

  // References change only with --update: a check never renders (or writes PNGs) into them.
  {
    const fs::path fresh_dir = fs::path(fresh_pattern->exr_path(0)).parent_path();
    const bool into_refs = fs::weakly_canonical(fresh_dir.empty() ? "." : fresh_dir, ec) ==
                           fs::weakly_canonical(refs, ec);
    if (into_refs && o.images.empty()) {
      std::fprintf(stderr,
                   "xanim check: --out %s would render into the references' folder %s; render "
                   "elsewhere (the default is %s/frames/) and use --update to replace "
                   "references\n",
                   job.output.pattern.c_str(), o.refs.c_str(), o.report_dir.c_str());
      return kExitUsage;
    }
    if (into_refs) job.output.png = false;
  }

  const std::set<long> frames_before = reference_frames(refs, *ref_pattern);
  if (!o.update) {
    if (!refs_exist) {
      note("the references' folder " + o.refs +
           " does not exist (write it with --update): every frame is reported missing");
    } else if (frames_before.empty()) {
      note("the references' folder " + o.refs + " holds no " + file_pattern.string() +
           " references (write them with --update): every frame is reported missing");
    }
  }
  if (*stored && !(*stored)->files.empty() && (*stored)->files != file_pattern.string()) {
    note(check_json.string() + " names the references " + (*stored)->files +
         ", this run names its frames " + file_pattern.string() +
         " (after the model or scene folder, or --out): " +
         (o.update ? "the old references stay beside the new ones; remove them"
                   : "give --out with their name, or make new references with --update"));
  } else if (!*stored && !frames_before.empty() && !o.update) {
    note(o.refs + " has no " + std::string(check::kCheckJsonName) +
         " (references made before xanim check recorded their settings): the flags given are "
         "all the settings; --update writes one");
  }

  CheckObserver observer(ro.quiet);
  auto summary = scenes::run_render_job(job, &observer);
  if (!summary) {
    std::fprintf(stderr, "xanim check: %s\n", summary.error().message.c_str());
    if (const std::string taken_text = from_check_json(); !taken_text.empty()) {
      std::fprintf(stderr, "note: these flags came from %s: %s\n", check_json.string().c_str(),
                   taken_text.c_str());
    }
    return exit_for(summary.error().kind);
  }
  const scenes::JobPlan& plan = summary->plan;
  const scenes::FrameRange range = plan.frames;
  std::vector<long> checked;
  for (long i = 0; i < plan.frame_count(); ++i) checked.push_back(plan.frame_at(i));
  const std::string fresh_timeline = scenes::timeline_json(command.hook->timeline(), false);
  const fs::path ref_timeline = refs / "timeline.json";
  if (!ro.contact_sheet.empty()) {
    if (auto written = scenes::write_job_contact_sheet(ro.contact_sheet, *fresh_pattern,
                                                       command.hook->timeline(), ro.sheet);
        !written) {
      std::fprintf(stderr, "xanim check: contact sheet: %s\n", written.error().message.c_str());
      return kExitOutput;
    }
  }
  // The frames' name without its frame number and extension ("walk.v2.####.exr": "walk.v2").
  const std::string case_name = [&] {
    std::string name = file_pattern.string();
    const std::size_t number = name.find_first_of("#%");
    name = number == std::string::npos ? fs::path(name).stem().string() : name.substr(0, number);
    while (!name.empty() && (name.back() == '.' || name.back() == '_' || name.back() == '-')) {
      name.pop_back();
    }
    return name.empty() ? std::string("frames") : name;
  }();

  // Reference frames the check did not produce: the shot got shorter, or the folder holds more.
  // Only a check of the whole set (the default range, or the frames check.json keeps) can tell.
  std::set<long> extras;
  if (!range_given) {
    const std::set<long> wanted(checked.begin(), checked.end());
    for (long k : frames_before) {
      if (!wanted.contains(k)) extras.insert(k);
    }
  }

  check::FrameCheckSettings settings;
  settings.channels = o.channels;
  settings.thresholds = o.thresholds;
  settings.report_dir = o.report_dir;
  settings.case_name = case_name;
  if (!fs::is_directory(o.report_dir, ec)) fs::create_directories(o.report_dir, ec);
  const fs::path report = fs::path(o.report_dir) / "report.html";
  check::ReportText text;
  text.title = "xanim check: " + case_name;
  text.notes = notes;
  text.warnings = observer.warnings;
  text.compared = "Channels " +
                  [&] {
                    std::string list;
                    for (const std::string& c : o.channels) list += (list.empty() ? "" : ",") + c;
                    return list;
                  }() +
                  " against " + o.refs + " (" + check::describe(o.thresholds) +
                  "); the controller state against timeline.json.";
  auto write_report = [&](const std::vector<check::ReportRow>& rows) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string error = check::write_report(report.string(), rows, seconds, text);
    if (!error.empty()) std::fprintf(stderr, "xanim check: %s\n", error.c_str());
    return error.empty();
  };

  if (o.update) {
    fs::create_directories(refs, ec);
    for (long k : checked) {
      if (auto copied = copy_into_place(fresh_pattern->exr_path(k), ref_pattern->exr_path(k));
          !copied) {
        std::fprintf(stderr, "xanim check: %s\n", copied.error().message.c_str());
        return kExitOutput;
      }
    }
    for (long k : extras) fs::remove(ref_pattern->exr_path(k), ec);
    if (auto written = write_text(ref_timeline, merged_timeline(fresh_timeline, ref_timeline));
        !written) {
      std::fprintf(stderr, "xanim check: %s\n", written.error().message.c_str());
      return kExitOutput;
    }
    // check.json: what was made, and the flags it was made with.
    const std::set<long> frames_after = reference_frames(refs, *ref_pattern);
    check::CheckJson made;
    made.command = updating;
    made.input = ro.model;
    made.files = file_pattern.string();
    made.frames.assign(frames_after.begin(), frames_after.end());
    if (o.images.empty()) {
      made.width = job.settings.width;
      made.height = job.settings.height;
      made.spp = job.settings.spp;
    } else if (auto first = render::read_channels(ref_pattern->exr_path(checked.front()), {});
               first) {
      made.width = first->width;  // the images' own size; their samples are not known
      made.height = first->height;
    }
    const check::Flag* stored_range = nullptr;
    if (*stored) {
      for (const check::Flag& f : (*stored)->flags) {
        if (f.name == "frames" || f.name == "duration") stored_range = &f;
      }
    }
    std::vector<check::Flag> flags = effective_flags(o, given, taken, true);
    const auto range_flag = std::find_if(flags.begin(), flags.end(), [](const check::Flag& f) {
      return f.name == "frames" || f.name == "duration";
    });
    const std::optional<check::Flag> kept_range =
        check::frames_after_update(range_flag == flags.end() ? nullptr : &*range_flag, range_given,
                                   stored_range, frames_before, checked, frames_after);
    if (range_flag != flags.end()) {
      if (kept_range) {
        *range_flag = *kept_range;
      } else {
        flags.erase(range_flag);
      }
    }
    made.flags = std::move(flags);
    if (auto written = check::write_check_json(check_json, made); !written) {
      std::fprintf(stderr, "xanim check: %s\n", written.error().message.c_str());
      return kExitOutput;
    }
    std::vector<check::ReportRow> rows;
    for (long k : checked) {
      rows.push_back(check::updated_frame({k, scenes::frame_time_s(job.timeline, k),
                                           fresh_pattern->exr_path(k), ref_pattern->exr_path(k)},
                                          settings));
    }
    text.updated_refs = o.refs;
    if (!write_report(rows)) return kExitOutput;
    std::printf("check: wrote %ld references, timeline.json and %s to %s%s; review them in %s\n",
                plan.frame_count(), std::string(check::kCheckJsonName).c_str(), o.refs.c_str(),
                extras.empty()
                    ? ""
                    : (", removed " + std::to_string(extras.size()) + " extra frames").c_str(),
                report.string().c_str());
    return kExitOk;
  }

  // The controller state.
  check::StateComparison state;
  std::vector<std::string> state_problem;  // why the state could not be compared
  if (!fs::is_regular_file(ref_timeline, ec)) {
    state_problem.push_back(ref_timeline.string() + " is missing: the state was not compared");
  } else if (auto ref_text = read_text(ref_timeline); !ref_text) {
    state_problem.push_back(ref_text.error().message);
  } else if (auto compared = check::compare_timelines(fresh_timeline, *ref_text,
                                                      ref_timeline.string(), o.state_tolerance);
             !compared) {
    state_problem.push_back(compared.error().message);
  } else {
    state = std::move(*compared);
  }

  std::vector<check::ReportRow> rows;
  check::JunitSuite suite;
  suite.name = "xanim check " + case_name;
  suite.timestamp = timestamp_now();
  bool regression = false, unusable = false;
  auto tally = [&](Outcome outcome) {
    regression = regression || outcome == Outcome::failed || outcome == Outcome::state;
    unusable = unusable || (check::is_failure(outcome) && outcome != Outcome::failed &&
                            outcome != Outcome::state);
  };
  auto print_row = [&](const check::ReportRow& row) {
    if (row.outcome == Outcome::ok && ro.quiet) return;
    std::printf("frame %ld: %s", row.frame, check::label(row.outcome));
    if (row.compared)
      std::printf(" (max error %.5g, %.4f %% over)", row.max_error, row.failed_percent);
    std::printf("\n");
    if (row.outcome != Outcome::ok) {
      for (const std::string& n : row.notes) std::printf("  %s\n", n.c_str());
    }
  };

  if (!state_problem.empty() || !state.global.empty()) {
    check::ReportRow row;
    row.case_name = case_name + " (timeline.json)";
    row.frame = -1;  // the whole shot
    row.outcome = state_problem.empty()                   ? Outcome::state
                  : fs::is_regular_file(ref_timeline, ec) ? Outcome::unreadable
                                                          : Outcome::no_reference;
    row.notes = state_problem.empty() ? state.global : state_problem;
    check::JunitCase c;
    c.name = "controller state";
    c.class_name = "xanim.check." + case_name;
    c.result = row.outcome == Outcome::state ? check::JunitCase::Result::failure
                                             : check::JunitCase::Result::error;
    c.message = std::string(check::label(row.outcome)) + ": " + row.notes.front();
    for (const std::string& n : row.notes) c.details += n + "\n";
    tally(row.outcome);
    std::printf("timeline.json: %s\n", check::label(row.outcome));
    for (const std::string& n : row.notes) std::printf("  %s\n", n.c_str());
    suite.cases.push_back(std::move(c));
    rows.push_back(std::move(row));
  }
  const std::vector<std::string> no_differences;
  for (long k : checked) {
    check::FrameFiles files;
    files.frame = k;
    files.time_s = scenes::frame_time_s(job.timeline, k);
    files.fresh = fresh_pattern->exr_path(k);
    files.ref = ref_pattern->exr_path(k);
    const auto it = state.frames.find(k);
    check::FrameCheck result =
        check::check_frame(files, settings, it == state.frames.end() ? no_differences : it->second);
    tally(result.row.outcome);
    print_row(result.row);
    suite.cases.push_back(std::move(result.junit));
    rows.push_back(std::move(result.row));
  }
  for (long k : extras) {
    check::ReportRow row;
    row.case_name = case_name;
    row.frame = k;
    row.outcome = Outcome::extra_reference;
    row.notes.push_back(ref_pattern->exr_path(k) + " is a reference for frame " +
                        std::to_string(k) + ", outside the checked frames " +
                        (checked.size() == static_cast<std::size_t>(range.count())
                             ? std::to_string(range.first) + "-" + std::to_string(range.last)
                             : check::frame_list_text(checked)) +
                        " (the shot is shorter than the references; --update removes it)");
    check::JunitCase c;
    c.name = "frame " + std::to_string(k);
    c.class_name = "xanim.check." + case_name;
    c.result = check::JunitCase::Result::error;
    c.message = "EXTRA REFERENCE: " + row.notes.front();
    c.details = row.notes.front();
    tally(row.outcome);
    print_row(row);
    suite.cases.push_back(std::move(c));
    rows.push_back(std::move(row));
  }

  suite.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const long failing = std::count_if(rows.begin(), rows.end(), [](const check::ReportRow& r) {
    return check::is_failure(r.outcome);
  });
  text.update_command = updating;
  if (!write_report(rows)) return kExitOutput;
  if (!o.junit.empty()) {
    if (auto written = check::write_junit(o.junit, suite); !written) {
      std::fprintf(stderr, "xanim check: %s\n", written.error().message.c_str());
      return kExitOutput;
    }
  }
  std::printf("check: %ld frames, %ld failing -> %s\n", plan.frame_count(), failing,
              report.string().c_str());
  if (failing > 0) {
    std::printf("check: review the report; to make these frames the references: %s\n",
                updating.c_str());
  }
  if (regression) return kExitFailed;
  if (unusable) return kExitInput;
  return kExitOk;
}

}  // namespace xanim::app
