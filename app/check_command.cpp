// SPDX-License-Identifier: MIT
#include "app/check_command.h"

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
#include "render/output_file.h"
#include "scenes/check/frame_check.h"
#include "scenes/check/junit.h"
#include "scenes/check/report.h"
#include "scenes/file/timeline.h"
#include "scenes/pipeline/job_outputs.h"
#include "scenes/pipeline/output_pattern.h"
#include "scenes/pipeline/render_job.h"

namespace xanim::app {
namespace {

namespace fs = std::filesystem;
using check::Outcome;

// Warnings on stderr; one line when the render starts, nothing per frame (the verdicts follow).
class CheckObserver : public scenes::JobObserver {
 public:
  explicit CheckObserver(bool quiet) : quiet_(quiet) {}
  void on_warning(const std::string& message) override {
    std::fprintf(stderr, "warning: %s\n", message.c_str());
  }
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

// Writes `text` to `path` by the writers' atomic rule (render/output_file.h): a hidden
// temporary beside it, renamed into place when complete, so a reference is never half written.
Expected<void> write_text(const fs::path& path, const std::string& text) {
  if (auto written = render::write_text_file(path.string(), text); !written) {
    return unexpected(written.error().message, ErrorKind::output);
  }
  return ok();
}

// Copies `from` over `to` by the same rule.
Expected<void> copy_into_place(const fs::path& from, const fs::path& to) {
  auto temporary = render::temporary_path_for(to.string());
  if (!temporary) return unexpected(temporary.error().message, ErrorKind::output);
  std::error_code ec;
  fs::copy_file(from, *temporary, fs::copy_options::overwrite_existing, ec);
  if (ec) {
    render::remove_quietly(*temporary);
    return unexpected(to.string() + ": cannot write the reference: " + ec.message(),
                      ErrorKind::output);
  }
  if (auto renamed = render::rename_into_place(*temporary, to.string()); !renamed) {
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
  add_render_flags(sub, o.render);
  sub->add_option("--refs", o.refs,
                  "the references' folder: frames under the output pattern's file names, and "
                  "timeline.json")
      ->required();
  sub->add_option("--images", o.images,
                  "compare the frames in this folder (same file names) instead of rendering")
      ->check(CLI::ExistingDirectory);
  sub->add_flag("--update", o.update,
                "write the fresh frames and timeline into --refs (the only way references change)");
  sub->add_option("--report", o.report_dir,
                  "folder for report.html, its PNGs and the rendered frames")
      ->default_str(o.report_dir);
  sub->add_option("--junit", o.junit, "also write JUnit XML here (GitLab, Jenkins, GitHub)");
  sub->add_option("--channels", o.channels, "channels to compare, comma-separated")
      ->delimiter(',')
      ->default_str("R,G,B,A");
  render::CompareThresholds& t = o.thresholds;
  auto threshold = [&](const char* name, double& field, const char* help) {
    sub->add_option(name, field, help)->check(CLI::NonNegativeNumber)->default_str([&] {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", field);
      return std::string(buf);
    }());
  };
  threshold("--fail", t.fail, "a value fails when its error exceeds this (idiff -fail)");
  threshold("--failrelative", t.fail_relative,
            "... and also exceeds this fraction of the two values' mean (0: off)");
  threshold("--failpercent", t.fail_percent,
            "the frame fails when more than this percentage of its pixels fail");
  threshold("--hardfail", t.hard_fail, "the frame fails when any error exceeds this");
  sub->add_option("--allowfailures", t.allow_failures,
                  "this many failing pixels never fail the frame")
      ->check(CLI::NonNegativeNumber)
      ->default_str("0");
  threshold("--warn", t.warn,
            "a frame with failing pixels within the fail limits is a warning when more than "
            "--warnpercent of its pixels exceed this");
  threshold("--warnrelative", t.warn_relative, "relative warning threshold (0: off)");
  threshold("--warnpercent", t.warn_percent, "percentage of pixels that may be over --warn");
  sub->add_option("--hardwarn", t.hard_warn, "warn when any error exceeds this (default: off)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--state-tolerance", o.state_tolerance,
                  "controller state: numbers may differ by this, absolutely or relatively")
      ->check(CLI::NonNegativeNumber)
      ->default_str("1e-09");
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
  if (!o.update && !fs::is_directory(refs, ec)) {
    std::fprintf(stderr,
                 "xanim check: the references' folder %s does not exist (write it with "
                 "--update)\n",
                 o.refs.c_str());
    return kExitInput;
  }
  CommandJob command;
  if (int code = make_job(ro, command); code != kExitOk) return code;
  scenes::RenderJob& job = command.job;
  // A check writes its frames and its report; a scene file's preview movies are a render's
  // business (a --preview given to check is honoured).
  if (!ro.flags.previews) job.output.previews.clear();
  const fs::path file_pattern = fs::path(job.output.pattern).filename();
  const bool range_given = ro.flags.frames.has_value() || ro.flags.duration_s.has_value();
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
  CheckObserver observer(ro.quiet);
  auto summary = scenes::run_render_job(job, &observer);
  if (!summary) {
    std::fprintf(stderr, "xanim check: %s\n", summary.error().message.c_str());
    return exit_for(summary.error().kind);
  }
  const scenes::JobPlan& plan = summary->plan;
  const scenes::FrameRange range = plan.frames;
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
  const std::string case_name =
      file_pattern.string().substr(0, file_pattern.string().find_first_of(".#%"));

  // Reference frames the check did not produce: the shot got shorter, or the folder holds more.
  // Only a check of the whole default range can tell.
  std::set<long> extras;
  if (!range_given && fs::is_directory(refs, ec)) {
    for (const fs::directory_entry& e : fs::directory_iterator(refs, ec)) {
      const auto k = ref_pattern->frame_of(e.path().filename().string());
      if (k && (*k < range.first || *k > range.last)) extras.insert(*k);
    }
  }

  if (o.update) {
    fs::create_directories(refs, ec);
    for (long i = 0; i < plan.frame_count(); ++i) {
      const long k = plan.frame_at(i);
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
    std::printf("check: wrote %ld references and timeline.json to %s%s\n", plan.frame_count(),
                o.refs.c_str(),
                extras.empty()
                    ? ""
                    : (", removed " + std::to_string(extras.size()) + " extra frames").c_str());
    return kExitOk;
  }

  // The controller state.
  check::StateComparison state;
  std::vector<std::string> state_problem;  // why the state could not be compared
  if (!fs::is_regular_file(ref_timeline, ec)) {
    state_problem.push_back(ref_timeline.string() + " is missing: the state was not compared");
  } else if (auto text = read_text(ref_timeline); !text) {
    state_problem.push_back(text.error().message);
  } else if (auto compared = check::compare_timelines(fresh_timeline, *text, ref_timeline.string(),
                                                      o.state_tolerance);
             !compared) {
    state_problem.push_back(compared.error().message);
  } else {
    state = std::move(*compared);
  }

  check::FrameCheckSettings settings;
  settings.channels = o.channels;
  settings.thresholds = o.thresholds;
  settings.report_dir = o.report_dir;
  settings.case_name = case_name;
  fs::create_directories(o.report_dir, ec);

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
    row.frame = range.first;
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
  for (long i = 0; i < plan.frame_count(); ++i) {
    const long k = plan.frame_at(i);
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
                        std::to_string(range.first) + "-" + std::to_string(range.last) +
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

  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  suite.time_s = seconds;
  const long failing = std::count_if(rows.begin(), rows.end(), [](const check::ReportRow& r) {
    return check::is_failure(r.outcome);
  });
  const long frames_checked = plan.frame_count();
  check::ReportText text;
  text.title = "xanim check: " + case_name;
  text.update_command = "xanim check " + ro.model + " --refs " + o.refs + " --update";
  text.compared = "Channels " +
                  [&] {
                    std::string s;
                    for (const std::string& c : o.channels) s += (s.empty() ? "" : ",") + c;
                    return s;
                  }() +
                  " against " + o.refs + " (" + check::describe(o.thresholds) +
                  "); the controller state against timeline.json.";
  const fs::path report = fs::path(o.report_dir) / "report.html";
  if (std::string error = check::write_report(report.string(), rows, seconds, text);
      !error.empty()) {
    std::fprintf(stderr, "xanim check: %s\n", error.c_str());
    return kExitOutput;
  }
  if (!o.junit.empty()) {
    if (auto written = check::write_junit(o.junit, suite); !written) {
      std::fprintf(stderr, "xanim check: %s\n", written.error().message.c_str());
      return kExitOutput;
    }
  }
  std::printf("check: %ld frames, %ld failing -> %s\n", frames_checked, failing,
              report.string().c_str());
  if (regression) return kExitFailed;
  if (unusable) return kExitInput;
  return kExitOk;
}

}  // namespace xanim::app
