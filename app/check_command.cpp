// SPDX-License-Identifier: MIT
#include "app/check_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "app/error_report.h"
#include "app/exit_codes.h"
#include "base/number_text.h"
#include "scenes/check/check_json.h"
#include "scenes/check/check_run.h"
#include "scenes/pipeline/command_job.h"

namespace xanim::app {
namespace {

namespace fs = std::filesystem;
using scenes::check::Outcome;

// What a check shows: warnings and notes on stderr, one line when the render starts, then each
// verdict as it is decided (a pass only without --quiet). Remembers whether the render job
// failed, for the note on where its settings came from.
class CheckPrinter final : public scenes::check::CheckObserver {
 public:
  explicit CheckPrinter(bool quiet) : quiet_(quiet) {}
  void on_warning(const std::string& message) override { print_warning("", message); }
  void on_plan(const scenes::pipeline::JobPlan& plan) override {
    if (quiet_) return;
    std::printf("check: frames %s (%ld frames)\n", plan.frames_text().c_str(), plan.frame_count());
    std::fflush(stdout);
  }
  void on_note(const std::string& note) override { print_note("", note); }
  void on_job_failed() override { job_failed = true; }
  void on_row(const scenes::check::ReportRow& row) override {
    if (row.frame < 0) {  // the controller state of the whole shot
      std::printf("timeline.json: %s\n", scenes::check::label(row.outcome));
      for (const std::string& n : row.notes) std::printf("  %s\n", n.c_str());
      return;
    }
    if (row.outcome == Outcome::ok && quiet_) return;
    std::printf("frame %ld: %s", row.frame, scenes::check::label(row.outcome));
    if (row.compared) {
      std::printf(" (max error %.5g, %.4f %% over)", row.max_error, row.failed_percent);
    }
    std::printf("\n");
    if (row.outcome != Outcome::ok) {
      for (const std::string& n : row.notes) std::printf("  %s\n", n.c_str());
    }
  }
  bool job_failed = false;

 private:
  bool quiet_;
};

// --- check.json and the update command, through the parsed command line ---------------------

std::string flag_name(const CLI::Option* opt) {
  return opt->get_lnames().empty() ? std::string() : opt->get_lnames().front();
}

// Flags that decide the pictures or the verdict, kept in check.json and repeated by the update
// command: every flag of `check` but these (where files go, how the run reports, what it takes
// its frames from; --out, --images and --report are repeated by the update command, not kept).
bool recorded(const CLI::Option* opt) {
  static const std::set<std::string> kNotRecorded = {
      "help",  "refs",    "images",        "update",    "report",  "junit",
      "quiet", "threads", "out",           "png",       "preview", "skip-existing",
      "pixel", "tiles",   "contact-sheet", "tile-size", "burn-in"};
  return !opt->get_positional() && !flag_name(opt).empty() &&
         !kNotRecorded.contains(flag_name(opt));
}

bool is_switch(const CLI::Option* opt) {
  return opt->get_expected_max() == 0;
}

// The option as given: its results as typed (a delimited list joined again into one word).
scenes::check::Flag given_flag(const CLI::Option* opt) {
  scenes::check::Flag f;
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

std::vector<scenes::check::Flag> given_flags(const CLI::App& sub) {
  std::vector<scenes::check::Flag> given;
  for (const CLI::Option* opt : sub.get_options()) {
    if (recorded(opt) && opt->count() > 0) given.push_back(given_flag(opt));
  }
  return given;
}

scenes::check::FlagRules flag_rules(const CLI::App& sub) {
  scenes::check::FlagRules rules;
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
Expected<void> validate_stored(const CLI::App& sub, const scenes::check::CheckJson& stored) {
  for (const scenes::check::Flag& f : stored.flags) {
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
Expected<void> apply_flags(CLI::App& sub, const std::vector<scenes::check::Flag>& flags) {
  for (const scenes::check::Flag& f : flags) {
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
std::vector<scenes::check::Flag> effective_flags(const CheckOptions& o,
                                                 const std::vector<scenes::check::Flag>& given,
                                                 const std::vector<scenes::check::Flag>& taken,
                                                 bool defaults) {
  auto find = [](const std::vector<scenes::check::Flag>& flags, const std::string& name) {
    return std::find_if(flags.begin(), flags.end(),
                        [&](const scenes::check::Flag& f) { return f.name == name; });
  };
  std::vector<scenes::check::Flag> out;
  for (const CLI::Option* opt : o.command->get_options()) {
    if (!recorded(opt)) continue;
    const std::string name = flag_name(opt);
    const bool comparison =
        std::find(o.comparison.begin(), o.comparison.end(), opt) != o.comparison.end();
    scenes::check::Flag f;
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
        scenes::check::same_values(f, scenes::check::Flag{name, {opt->get_default_str()}, {}})) {
      continue;
    }
    out.push_back(std::move(f));
  }
  return out;
}

// `xanim check MODEL --refs DIR <every flag that matters> --update`: what makes references
// from this very run, ready to paste.
std::string update_command(const CheckOptions& o, const std::vector<scenes::check::Flag>& flags) {
  std::vector<std::string> words = {"xanim", "check", o.render.model, "--refs", o.refs};
  for (const scenes::check::Flag& f : flags) {
    for (std::string& w : scenes::check::flag_words(f)) words.push_back(std::move(w));
  }
  for (const char* where : {"--out", "--images", "--report"}) {
    const CLI::Option* opt = o.command->get_option_no_throw(where);
    if (opt && opt->count() > 0) {
      for (std::string& w : scenes::check::flag_words(given_flag(opt)))
        words.push_back(std::move(w));
    }
  }
  words.push_back("--update");
  return scenes::check::command_line(words);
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
                  "compare the frames in this folder (same file names) instead of rendering; "
                  "one missing or unreadable there is that frame's error, the others are "
                  "compared")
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
  scenes::check::CheckRequest
      request;  // its clock starts now: the report says how long the check took
  RenderOptions& ro = o.render;
  if (!ro.pixel.empty()) {
    return report_error(
        "check", Error("--pixel writes nothing, so there is nothing to check", ErrorKind::usage));
  }
  // The references' settings: flags not given are taken from check.json before the job is made.
  const fs::path check_json = fs::path(o.refs) / scenes::check::kCheckJsonName;
  auto stored = scenes::check::read_check_json(check_json);
  if (!stored) return report_error("check", stored.error());
  const std::vector<scenes::check::Flag> given = given_flags(*o.command);
  std::vector<scenes::check::Flag> taken;
  if (*stored) {
    auto take = [&]() -> Expected<std::vector<scenes::check::Flag>> {
      if (auto valid = validate_stored(*o.command, **stored); !valid) {
        return unexpected(valid.error());
      }
      return scenes::check::flags_to_take(**stored, check_json.string(), given,
                                          flag_rules(*o.command), o.update);
    }();
    if (!take) return report_error("check", take.error());
    if (auto applied = apply_flags(*o.command, *take); !applied) {
      return report_error("check", applied.error());
    }
    taken = std::move(*take);
  }
  // After an error of the job, the settings check.json gave that it may stem from (its
  // comparison defaults aside).
  auto note_taken = [&] {
    std::vector<std::string> words;
    for (const scenes::check::Flag& f : effective_flags(o, {}, taken, false)) {
      for (std::string& w : scenes::check::flag_words(f)) words.push_back(std::move(w));
    }
    if (const std::string text = scenes::check::command_line(words); !text.empty()) {
      print_note("", "these flags came from " + check_json.string() + ": " + text);
    }
  };

  auto command = scenes::pipeline::resolve_command_job(command_request(ro));
  if (!command) {
    const int code = report_error("check", command.error());
    note_taken();
    return code;
  }
  request.refs = o.refs;
  request.images = o.images;
  request.update = o.update;
  request.report_dir = o.report_dir;
  request.junit = o.junit;
  request.channels = o.channels;
  request.thresholds = o.thresholds;
  request.state_tolerance = o.state_tolerance;
  request.stored = std::move(*stored);
  request.recorded_flags = effective_flags(o, given, taken, true);
  request.range_given = std::any_of(given.begin(), given.end(), [](const scenes::check::Flag& f) {
    return f.name == "frames" || f.name == "duration";
  });
  request.update_command = update_command(o, effective_flags(o, given, taken, false));

  CheckPrinter printer(ro.quiet);
  auto result = scenes::check::run_check(request, *command, &printer);
  if (!result) {
    const int code = report_error("check", result.error());
    if (printer.job_failed) note_taken();
    return code;
  }
  const scenes::check::CheckResult& r = *result;
  if (o.update) {
    std::printf(
        "check: wrote %ld references, timeline.json and %s to %s%s; review them in %s\n", r.frames,
        std::string(scenes::check::kCheckJsonName).c_str(), o.refs.c_str(),
        r.removed == 0 ? "" : (", removed " + std::to_string(r.removed) + " extra frames").c_str(),
        r.report.c_str());
    return kExitOk;
  }
  std::printf("check: %ld frames, %ld failing -> %s\n", r.frames, r.failing, r.report.c_str());
  if (r.failing > 0) {
    std::printf("check: review the report; to make these frames the references: %s\n",
                request.update_command.c_str());
  }
  // A difference outranks a frame that could not be compared.
  if (r.regression) return kExitFailed;
  if (r.unusable) return kExitInput;
  return kExitOk;
}

}  // namespace xanim::app
