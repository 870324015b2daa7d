// SPDX-License-Identifier: MIT
#include "scenes/check/check_run.h"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/output_file.h"
#include "base/version.h"
#include "render/exr_check.h"
#include "render/image_compare.h"
#include "scenes/check/frame_check.h"
#include "scenes/check/junit.h"
#include "scenes/file/timeline.h"
#include "scenes/playback/output_pattern.h"

namespace xanim::scenes::check {
namespace {

namespace fs = std::filesystem;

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
    Error e = std::move(written).error();
    e.kind = ErrorKind::output;
    return unexpected(std::move(e));
  }
  return ok();
}

// Copies `from` over `to` by the same rule.
Expected<void> copy_into_place(const fs::path& from, const fs::path& to) {
  auto temporary = temporary_path_for(to.string());
  if (!temporary) {
    Error e = std::move(temporary).error();
    e.kind = ErrorKind::output;
    return unexpected(std::move(e));
  }
  std::error_code ec;
  fs::copy_file(from, *temporary, fs::copy_options::overwrite_existing, ec);
  if (ec) {
    remove_quietly(*temporary);
    return unexpected(to.string() + ": cannot write the reference: " + ec.message(),
                      ErrorKind::output);
  }
  if (auto renamed = rename_into_place(*temporary, to.string()); !renamed) {
    Error e = std::move(renamed).error();
    e.kind = ErrorKind::output;
    return unexpected(std::move(e));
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

// The frames the references' folder holds under the references' file names.
std::set<long> reference_frames(const fs::path& refs,
                                const scenes::playback::OutputPattern& pattern) {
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

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The frames' name without its frame number and extension ("walk.v2.####.exr": "walk.v2").
std::string case_name_of(const fs::path& file_pattern) {
  std::string name = file_pattern.string();
  const std::size_t number = name.find_first_of("#%");
  name = number == std::string::npos ? fs::path(name).stem().string() : name.substr(0, number);
  while (!name.empty() && (name.back() == '.' || name.back() == '_' || name.back() == '-')) {
    name.pop_back();
  }
  return name.empty() ? std::string("frames") : name;
}

// Collects the render's warnings for the report and passes everything on to the caller's
// observer (the loader's warnings as on_warning, so both see the same list).
class Forwarding final : public scenes::pipeline::JobObserver {
 public:
  explicit Forwarding(CheckObserver* to) : to_(to) {}
  void on_warning(const std::string& message) override {
    warnings.push_back(message);
    if (to_) to_->on_warning(message);
  }
  void on_plan(const scenes::pipeline::JobPlan& plan) override {
    if (to_) to_->on_plan(plan);
  }
  void on_frame_start(long frame, const render::RenderProgress& progress) override {
    if (to_) to_->on_frame_start(frame, progress);
  }
  void on_frame(const scenes::pipeline::FrameReport& report) override {
    if (to_) to_->on_frame(report);
  }
  std::vector<std::string> warnings;

 private:
  CheckObserver* to_;
};

// What a check knows once its frames are there, for the update or the comparison.
struct Checked {
  const CheckRequest& request;
  scenes::pipeline::CommandJob& command;
  CheckObserver* observer;
  fs::path refs;
  fs::path file_pattern;  // the frames' file name pattern (the references' too)
  scenes::playback::OutputPattern fresh, ref;
  std::set<long> frames_before;  // the references' frames before the run
  std::vector<long> checked;     // the frames rendered (or read) now, in order
  std::set<long> extras;         // reference frames outside a whole-shot run
  std::string fresh_timeline;
  fs::path ref_timeline;
  std::string case_name;
  FrameCheckSettings settings;
  fs::path report;
  ReportText text;
};

Expected<void> write_report_file(const Checked& c, const std::vector<ReportRow>& rows) {
  const std::string error =
      write_report(c.report.string(), rows, seconds_since(c.request.started), c.text);
  if (!error.empty()) return unexpected(error, ErrorKind::output);
  return ok();
}

Expected<CheckResult> update_references(Checked& c, const scenes::pipeline::JobPlan& plan) {
  const CheckRequest& request = c.request;
  const scenes::pipeline::RenderJob& job = c.command.job;
  std::error_code ec;
  // An update from --images copies every frame of the range: one missing there (which a check
  // reports as that frame's error) leaves the references as they are.
  if (!request.images.empty()) {
    for (long k : c.checked) {
      if (!fs::is_regular_file(c.fresh.exr_path(k), ec)) {
        return unexpected(Error("frame " + std::to_string(k) + ": " + c.fresh.exr_path(k) +
                                    " is missing; --update --images copies every frame of the "
                                    "range from " +
                                    request.images + " into " + request.refs,
                                ErrorKind::input));
      }
    }
  }
  fs::create_directories(c.refs, ec);
  for (long k : c.checked) {
    if (auto copied = copy_into_place(c.fresh.exr_path(k), c.ref.exr_path(k)); !copied) {
      return unexpected(copied.error());
    }
  }
  for (long k : c.extras) fs::remove(c.ref.exr_path(k), ec);
  if (auto written = write_text(c.ref_timeline, merged_timeline(c.fresh_timeline, c.ref_timeline));
      !written) {
    return unexpected(written.error());
  }
  // check.json: what was made, and the flags it was made with.
  const std::set<long> frames_after = reference_frames(c.refs, c.ref);
  CheckJson made;
  made.xanim = version_string();
  made.command = request.update_command;
  made.input = c.command.request.input;
  made.files = c.file_pattern.string();
  made.frames.assign(frames_after.begin(), frames_after.end());
  if (request.images.empty()) {
    made.width = job.settings.width;
    made.height = job.settings.height;
    made.spp = job.settings.spp;
    made.sampler = render::sampling::sampler_name(job.settings.sampler);
  } else if (auto first = render::read_channels(c.ref.exr_path(c.checked.front()), {}); first) {
    made.width = first->width;  // the images' own size; their samples are not known
    made.height = first->height;
  }
  const Flag* stored_range = nullptr;
  if (request.stored) {
    for (const Flag& f : request.stored->flags) {
      if (f.name == "frames" || f.name == "duration") stored_range = &f;
    }
  }
  std::vector<Flag> flags = request.recorded_flags;
  const auto range_flag = std::find_if(flags.begin(), flags.end(), [](const Flag& f) {
    return f.name == "frames" || f.name == "duration";
  });
  const std::optional<Flag> kept_range =
      frames_after_update(range_flag == flags.end() ? nullptr : &*range_flag, request.range_given,
                          stored_range, c.frames_before, c.checked, frames_after);
  if (range_flag != flags.end()) {
    if (kept_range) {
      *range_flag = *kept_range;
    } else {
      flags.erase(range_flag);
    }
  }
  made.flags = std::move(flags);
  if (auto written = write_check_json(c.refs / kCheckJsonName, made); !written) {
    return unexpected(written.error());
  }
  std::vector<ReportRow> rows;
  for (long k : c.checked) {
    rows.push_back(updated_frame({k, scenes::playback::frame_time_s(job.timeline, k),
                                  c.fresh.exr_path(k), c.ref.exr_path(k)},
                                 c.settings));
  }
  c.text.updated_refs = request.refs;
  if (auto written = write_report_file(c, rows); !written) return unexpected(written.error());
  CheckResult result;
  result.report = c.report.string();
  result.frames = plan.frame_count();
  result.removed = static_cast<long>(c.extras.size());
  return result;
}

Expected<CheckResult> compare_with_references(Checked& c, const scenes::pipeline::JobPlan& plan) {
  const CheckRequest& request = c.request;
  const scenes::pipeline::RenderJob& job = c.command.job;
  std::error_code ec;
  // The controller state.
  StateComparison state;
  std::vector<std::string> state_problem;  // why the state could not be compared
  if (!fs::is_regular_file(c.ref_timeline, ec)) {
    state_problem.push_back(c.ref_timeline.string() + " is missing: the state was not compared");
  } else if (auto ref_text = read_text(c.ref_timeline); !ref_text) {
    state_problem.push_back(to_string(ref_text.error()));
  } else if (auto compared = compare_timelines(c.fresh_timeline, *ref_text, c.ref_timeline.string(),
                                               request.state_tolerance);
             !compared) {
    state_problem.push_back(to_string(compared.error()));
  } else {
    state = std::move(*compared);
  }

  std::vector<ReportRow> rows;
  JunitSuite suite;
  suite.name = "xanim check " + c.case_name;
  suite.timestamp = timestamp_now();
  CheckResult result;
  // A regression is a difference found; anything else that fails is a frame not comparable.
  auto tally = [&](Outcome outcome) {
    result.regression =
        result.regression || outcome == Outcome::failed || outcome == Outcome::state;
    result.unusable = result.unusable || (is_failure(outcome) && outcome != Outcome::failed &&
                                          outcome != Outcome::state);
  };
  auto add = [&](ReportRow row, JunitCase junit) {
    tally(row.outcome);
    if (c.observer) c.observer->on_row(row);
    suite.cases.push_back(std::move(junit));
    rows.push_back(std::move(row));
  };

  if (!state_problem.empty() || !state.global.empty()) {
    ReportRow row;
    row.case_name = c.case_name + " (timeline.json)";
    row.frame = -1;  // the whole shot
    row.outcome = state_problem.empty()                     ? Outcome::state
                  : fs::is_regular_file(c.ref_timeline, ec) ? Outcome::unreadable
                                                            : Outcome::no_reference;
    row.notes = state_problem.empty() ? state.global : state_problem;
    JunitCase junit;
    junit.name = "controller state";
    junit.class_name = "xanim.check." + c.case_name;
    junit.result =
        row.outcome == Outcome::state ? JunitCase::Result::failure : JunitCase::Result::error;
    junit.message = std::string(label(row.outcome)) + ": " + row.notes.front();
    for (const std::string& n : row.notes) junit.details += n + "\n";
    add(std::move(row), std::move(junit));
  }
  const std::vector<std::string> no_differences;
  for (long k : c.checked) {
    FrameFiles files;
    files.frame = k;
    files.time_s = scenes::playback::frame_time_s(job.timeline, k);
    files.fresh = c.fresh.exr_path(k);
    files.ref = c.ref.exr_path(k);
    const auto it = state.frames.find(k);
    FrameCheck frame =
        check_frame(files, c.settings, it == state.frames.end() ? no_differences : it->second);
    add(std::move(frame.row), std::move(frame.junit));
  }
  const scenes::playback::FrameRange range = plan.frames;
  for (long k : c.extras) {
    ReportRow row;
    row.case_name = c.case_name;
    row.frame = k;
    row.outcome = Outcome::extra_reference;
    row.notes.push_back(c.ref.exr_path(k) + " is a reference for frame " + std::to_string(k) +
                        ", outside the checked frames " +
                        (c.checked.size() == static_cast<std::size_t>(range.count())
                             ? std::to_string(range.first) + "-" + std::to_string(range.last)
                             : frame_list_text(c.checked)) +
                        " (the shot is shorter than the references; --update removes it)");
    JunitCase junit;
    junit.name = "frame " + std::to_string(k);
    junit.class_name = "xanim.check." + c.case_name;
    junit.result = JunitCase::Result::error;
    junit.message = "EXTRA REFERENCE: " + row.notes.front();
    junit.details = row.notes.front();
    add(std::move(row), std::move(junit));
  }

  suite.time_s = seconds_since(request.started);
  result.failing = std::count_if(rows.begin(), rows.end(),
                                 [](const ReportRow& r) { return is_failure(r.outcome); });
  c.text.update_command = request.update_command;
  if (auto written = write_report_file(c, rows); !written) return unexpected(written.error());
  if (!request.junit.empty()) {
    if (auto written = write_junit(request.junit, suite); !written) {
      return unexpected(written.error());
    }
  }
  result.report = c.report.string();
  result.frames = plan.frame_count();
  return result;
}

}  // namespace

Expected<CheckResult> run_check(const CheckRequest& request, scenes::pipeline::CommandJob& command,
                                CheckObserver* observer) {
  std::error_code ec;
  const fs::path refs(request.refs);
  const bool refs_exist = fs::is_directory(refs, ec);
  std::vector<std::string> notes;  // for the console and the report
  auto note = [&](const std::string& text) {
    if (observer) observer->on_note(text);
    notes.push_back(text);
  };

  scenes::pipeline::RenderJob& job = command.job;
  // A check writes its frames and its report; a scene file's preview movies are a render's
  // business (a --preview given to check is honoured).
  if (!command.request.flags.previews) job.output.previews.clear();
  const fs::path file_pattern = fs::path(job.output.pattern).filename();
  if (!request.images.empty()) {
    job.output.pattern = (fs::path(request.images) / file_pattern).string();
    job.output.existing_only = true;
  } else if (!command.request.flags.out) {
    job.output.pattern = (fs::path(request.report_dir) / "frames" / file_pattern).string();
  }
  auto fresh_pattern = scenes::playback::OutputPattern::parse(job.output.pattern);
  auto ref_pattern = scenes::playback::OutputPattern::parse((refs / file_pattern).string());
  if (!fresh_pattern || !ref_pattern) {
    Error e = (!fresh_pattern ? fresh_pattern : ref_pattern).error();
    e.kind = ErrorKind::usage;
    return unexpected(std::move(e));
  }

  // References change only with --update: a check never renders (or writes PNGs) into them.
  {
    const fs::path fresh_dir = fs::path(fresh_pattern->exr_path(0)).parent_path();
    const bool into_refs = fs::weakly_canonical(fresh_dir.empty() ? "." : fresh_dir, ec) ==
                           fs::weakly_canonical(refs, ec);
    if (into_refs && request.images.empty()) {
      return unexpected(Error("--out " + job.output.pattern +
                                  " would render into the references' folder " + request.refs +
                                  "; render elsewhere (the default is " + request.report_dir +
                                  "/frames/) and use --update to replace references",
                              ErrorKind::usage));
    }
    if (into_refs) job.output.png = false;
  }

  const std::set<long> frames_before = reference_frames(refs, *ref_pattern);
  if (!request.update) {
    if (!refs_exist) {
      note("the references' folder " + request.refs +
           " does not exist (write it with --update): every frame is reported missing");
    } else if (frames_before.empty()) {
      note("the references' folder " + request.refs + " holds no " + file_pattern.string() +
           " references (write them with --update): every frame is reported missing");
    }
  }
  const fs::path check_json = refs / kCheckJsonName;
  if (request.stored && !request.stored->files.empty() &&
      request.stored->files != file_pattern.string()) {
    note(check_json.string() + " names the references " + request.stored->files +
         ", this run names its frames " + file_pattern.string() +
         " (after the model or scene folder, or --out): " +
         (request.update ? "the old references stay beside the new ones; remove them"
                         : "give --out with their name, or make new references with --update"));
  }
  // Another version may render differently (a fixed bug, a new sampler): say so beside any
  // failure it explains, but never fail for it.
  if (request.stored && !request.stored->xanim.empty() &&
      request.stored->xanim != version_string() && !request.update) {
    note("the references in " + request.refs + " were made by xanim " + request.stored->xanim +
         ", this is xanim " + version_string() + " (" + check_json.string() +
         "): a difference may come from the version");
  }
  if (!request.stored && !frames_before.empty() && !request.update) {
    note(request.refs + " has no " + std::string(kCheckJsonName) +
         " (references made before xanim check recorded their settings): the flags given are "
         "all the settings; --update writes one");
    // Their sampler is in their EXRs (xanim:sampler, absent for stratified, as in every frame
    // made before the Sobol sampler): say which flag renders them the same way.
    const std::string first = ref_pattern->exr_path(*frames_before.begin());
    const char* sampler = render::sampling::sampler_name(job.settings.sampler);
    render::ExrIdentity identity;
    identity.attributes.push_back(
        {"xanim:sampler", job.settings.sampler == render::sampling::Sampler::stratified
                              ? std::nullopt
                              : std::optional<render::MetadataValue>(std::string(sampler))});
    if (render::check_exr_file(first, render::ExrCheckDepth::structure, nullptr).state ==
        render::ExrFileState::complete) {
      if (auto read = render::read_channels(first, {}); read) {
        identity.width = read->width;
        identity.height = read->height;
      }
      const render::ExrFileCheck same =
          render::check_exr_file(first, render::ExrCheckDepth::structure, &identity);
      if (same.state == render::ExrFileState::other_job) {
        note(first + " was made by another sampler than this run's " + std::string(sampler) + " (" +
             same.problem + "): give --sampler " +
             (job.settings.sampler == render::sampling::Sampler::stratified ? "sobol"
                                                                            : "stratified") +
             " to render the frames as they were made");
      }
    }
  }

  Forwarding forwarding(observer);
  auto summary = scenes::pipeline::run_render_job(job, &forwarding);
  if (!summary) {
    if (observer) observer->on_job_failed();
    return unexpected(summary.error());
  }
  const scenes::pipeline::JobPlan& plan = summary->plan;
  std::vector<long> checked;
  for (long i = 0; i < plan.frame_count(); ++i) checked.push_back(plan.frame_at(i));
  // A check keeps the state in its report, not in a timeline.json beside the fresh frames.
  if (auto written =
          scenes::pipeline::finish_command_job(command, *summary, /*timeline_file=*/false);
      !written) {
    return unexpected(written.error());
  }

  Checked c{request,
            command,
            observer,
            refs,
            file_pattern,
            *fresh_pattern,
            *ref_pattern,
            frames_before,
            checked,
            {},
            scenes::file::timeline_json(command.hook->timeline(), false),
            refs / "timeline.json",
            case_name_of(file_pattern),
            {},
            {},
            {}};
  // Reference frames the check did not produce: the shot got shorter, or the folder holds more.
  // Only a check of the whole set (the default range, or the frames check.json keeps) can tell.
  if (!request.range_given) {
    const std::set<long> wanted(checked.begin(), checked.end());
    for (long k : frames_before) {
      if (!wanted.contains(k)) c.extras.insert(k);
    }
  }
  c.settings.channels = request.channels;
  c.settings.thresholds = request.thresholds;
  c.settings.report_dir = request.report_dir;
  c.settings.case_name = c.case_name;
  if (!fs::is_directory(request.report_dir, ec)) fs::create_directories(request.report_dir, ec);
  c.report = fs::path(request.report_dir) / "report.html";
  c.text.title = "xanim check: " + c.case_name;
  c.text.notes = notes;
  c.text.warnings = forwarding.warnings;
  std::string channels;
  for (const std::string& name : request.channels) {
    channels += (channels.empty() ? "" : ",") + name;
  }
  c.text.compared = "Channels " + channels + " against " + request.refs + " (" +
                    describe(request.thresholds) + "); the controller state against timeline.json.";
  return request.update ? update_references(c, plan) : compare_with_references(c, plan);
}

}  // namespace xanim::scenes::check
