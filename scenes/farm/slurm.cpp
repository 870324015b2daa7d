// SPDX-License-Identifier: MIT
#include "scenes/farm/slurm.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>

namespace xanim::scenes::farm {
namespace {

namespace fs = std::filesystem;

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char separator) {
  std::vector<std::string_view> parts;
  for (;;) {
    const std::size_t at = s.find(separator);
    parts.push_back(s.substr(0, at));
    if (at == std::string_view::npos) return parts;
    s.remove_prefix(at + 1);
  }
}

std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> lines;
  for (std::string_view line : split(text, '\n')) {
    line = trim(line);
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

bool parse_long(std::string_view s, long& value) {
  if (s.empty()) return false;
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), value);
  return error == std::errc() && end == s.data() + s.size();
}

bool is_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Task ids as Slurm prints a set of them: "8", "8,16,24", "16-24", "16-40:8", each form
// optionally followed by "%K" (the throttle), optionally in brackets.
bool parse_task_list(std::string_view text, std::vector<long>& ids) {
  if (!text.empty() && text.front() == '[') {
    if (text.back() != ']') return false;
    text = text.substr(1, text.size() - 2);
  }
  text = text.substr(0, text.find('%'));
  for (std::string_view part : split(text, ',')) {
    long step = 1;
    if (const std::size_t colon = part.find(':'); colon != std::string_view::npos) {
      if (!parse_long(part.substr(colon + 1), step) || step < 1) return false;
      part = part.substr(0, colon);
    }
    long first = 0, last = 0;
    if (const std::size_t dash = part.find('-'); dash != std::string_view::npos) {
      if (!parse_long(part.substr(0, dash), first) || !parse_long(part.substr(dash + 1), last) ||
          last < first) {
        return false;
      }
    } else {
      if (!parse_long(part, first)) return false;
      last = first;
    }
    for (long id = first; id <= last; id += step) ids.push_back(id);
  }
  return true;
}

// "12_8" -> ("12", {8}); "12_[8,16]" -> ("12", {8, 16}); "13" -> ("13", {-1}).
bool parse_job_field(std::string_view text, std::string& job, std::vector<long>& tasks) {
  const std::size_t underscore = text.find('_');
  if (underscore == std::string_view::npos) {
    if (!is_digits(text)) return false;
    job = std::string(text);
    tasks = {-1};
    return true;
  }
  if (!is_digits(text.substr(0, underscore))) return false;
  job = std::string(text.substr(0, underscore));
  tasks.clear();
  return parse_task_list(text.substr(underscore + 1), tasks);
}

// "CANCELLED by 0" -> "CANCELLED".
std::string state_word(std::string_view state) {
  return std::string(state.substr(0, state.find(' ')));
}

std::string none_to_empty(std::string_view reason) {
  return reason == "None" || reason == "(null)" ? std::string() : std::string(reason);
}

Error bad_line(const std::string& tool, std::string_view line) {
  return Error("unexpected " + tool + " output line \"" + std::string(line) + "\"");
}

Expected<ProcessResult> run_tool(const std::string& program, std::vector<std::string> args,
                                 const SlurmTools& tools) {
  args.insert(args.begin(), program);
  auto result = run_process(args, tools.process);
  if (!result) {
    return unexpected(Error(result.error().message +
                                " (Slurm's client programs must be installed and in PATH; on "
                                "Debian: apt-get install slurm-client)",
                            ErrorKind::external));
  }
  return result;
}

bool says_invalid_job(const ProcessResult& r) {
  return r.err.find("Invalid job id specified") != std::string::npos;
}

std::string joined(const std::vector<std::string>& ids, char separator) {
  std::string out;
  for (const std::string& id : ids) {
    if (!out.empty()) out += separator;
    out += id;
  }
  return out;
}

// Refuses task ids that the cluster's MaxArraySize does not allow, before sbatch says only
// "Invalid job array specification". When the configuration cannot be read, sbatch judges.
Expected<void> check_task_ids(const std::vector<long>& ids, const SlurmTools& tools) {
  auto limit = query_max_array_size(tools);
  if (!limit) return ok();
  const long largest = *std::max_element(ids.begin(), ids.end());
  if (largest >= *limit) {
    return unexpected(Error("array task id " + std::to_string(largest) +
                                " is not below this cluster's MaxArraySize (" +
                                std::to_string(*limit) +
                                "): ask the administrator to raise MaxArraySize in slurm.conf, "
                                "or render the shot again in larger chunks",
                            ErrorKind::usage));
  }
  return ok();
}

Expected<std::string> sbatch(const std::vector<std::string>& args, const std::string& what,
                             const SlurmTools& tools) {
  std::vector<std::string> full = {"--parsable"};
  full.insert(full.end(), args.begin(), args.end());
  auto result = run_tool(tools.sbatch, full, tools);
  if (!result) return unexpected(result.error());
  if (!result->succeeded()) {
    return unexpected(
        Error("sbatch (" + what + ") failed: " + describe_failure(*result, tools.process),
              ErrorKind::external));
  }
  auto id = parse_sbatch_job_id(result->out);
  if (!id) {
    return unexpected(Error("sbatch (" + what + "): " + id.error().message, ErrorKind::external));
  }
  return id;
}

Error not_recorded(const std::string& job, const Error& why) {
  return Error("render job " + job + " was submitted but not recorded: " + why.message, why.where,
               ErrorKind::output);
}

Error assembly_not_submitted(const std::string& job, const Error& why) {
  return Error("render job " + job + " was submitted, the assembly job was not: " + why.message,
               why.kind);
}

}  // namespace

TaskPhase phase_of(std::string_view state) {
  static const std::set<std::string_view> kWaiting = {"PENDING",     "REQUEUED",  "REQUEUE_HOLD",
                                                      "REQUEUE_FED", "SUSPENDED", "RESV_DEL_HOLD"};
  static const std::set<std::string_view> kRunning = {"RUNNING",   "COMPLETING", "CONFIGURING",
                                                      "STAGE_OUT", "RESIZING",   "SIGNALING"};
  const std::string word = state_word(state);
  if (word == "COMPLETED") return TaskPhase::succeeded;
  if (kWaiting.count(word)) return TaskPhase::waiting;
  if (kRunning.count(word)) return TaskPhase::running;
  return TaskPhase::failed;
}

Expected<std::string> parse_sbatch_job_id(std::string_view output) {
  const std::vector<std::string_view> lines = lines_of(output);
  if (lines.size() == 1) {
    const std::string_view id = lines[0].substr(0, lines[0].find(';'));
    if (is_digits(id)) return std::string(id);
  }
  return unexpected("no job id in sbatch's output \"" + std::string(trim(output)) + "\"");
}

Expected<std::vector<TaskRecord>> parse_squeue(std::string_view output) {
  std::vector<TaskRecord> records;
  for (std::string_view line : lines_of(output)) {
    const std::vector<std::string_view> f = split(line, '|');
    std::string job;
    std::vector<long> tasks;
    if (f.size() != 3 || !parse_job_field(f[0], job, tasks)) {
      return unexpected(bad_line("squeue", line));
    }
    for (long task : tasks) {
      records.push_back({job, task, state_word(f[1]), "", none_to_empty(f[2]), "squeue"});
    }
  }
  return records;
}

Expected<std::vector<TaskRecord>> parse_sacct(std::string_view output) {
  std::vector<TaskRecord> records;
  for (std::string_view line : lines_of(output)) {
    const std::vector<std::string_view> f = split(line, '|');
    if (f.size() < 3) return unexpected(bad_line("sacct", line));
    // Job steps ("12_8.batch", "13.0") would appear without -X; they are not chunks.
    if (f[0].find('.') != std::string_view::npos) continue;
    std::string job;
    std::vector<long> tasks;
    if (!parse_job_field(f[0], job, tasks)) return unexpected(bad_line("sacct", line));
    const std::string reason = f.size() > 3 ? none_to_empty(f[3]) : "";
    for (long task : tasks) {
      records.push_back({job, task, state_word(f[1]), std::string(f[2]), reason, "sacct"});
    }
  }
  return records;
}

Expected<std::vector<TaskRecord>> parse_scontrol(std::string_view output) {
  std::vector<TaskRecord> records;
  for (std::string_view line : lines_of(output)) {
    std::map<std::string, std::string, std::less<>> fields;
    for (std::string_view word : split(line, ' ')) {
      const std::size_t eq = word.find('=');
      if (eq == std::string_view::npos) continue;
      // The first occurrence wins: later free-text fields (Command=, Comment=) may hold '='.
      fields.emplace(std::string(word.substr(0, eq)), std::string(word.substr(eq + 1)));
    }
    const auto job_id = fields.find("JobId");
    const auto state = fields.find("JobState");
    if (job_id == fields.end() || state == fields.end()) {
      return unexpected(bad_line("scontrol", line));
    }
    const auto array_job = fields.find("ArrayJobId");
    const auto array_task = fields.find("ArrayTaskId");
    std::string job = job_id->second;
    std::vector<long> tasks = {-1};
    if (array_job != fields.end() && array_task != fields.end()) {
      job = array_job->second;
      tasks.clear();
      if (!parse_task_list(array_task->second, tasks)) {
        return unexpected(bad_line("scontrol", line));
      }
    }
    if (!is_digits(job)) return unexpected(bad_line("scontrol", line));
    const auto exit_code = fields.find("ExitCode");
    const auto reason = fields.find("Reason");
    for (long task : tasks) {
      records.push_back({job, task, state_word(state->second),
                         exit_code == fields.end() ? "" : exit_code->second,
                         reason == fields.end() ? "" : none_to_empty(reason->second), "scontrol"});
    }
  }
  return records;
}

Expected<long> parse_max_array_size(std::string_view config) {
  for (std::string_view line : lines_of(config)) {
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos || trim(line.substr(0, eq)) != "MaxArraySize") continue;
    long value = 0;
    if (parse_long(trim(line.substr(eq + 1)), value) && value > 0) return value;
    return unexpected("MaxArraySize line \"" + std::string(line) + "\" holds no number");
  }
  return unexpected("no MaxArraySize in the Slurm configuration");
}

Expected<void> check_array_size(const FarmPlan& plan, long max_array_size) {
  const long tasks = static_cast<long>(plan.chunks.size());
  if (tasks <= max_array_size) return ok();
  const FrameRange& f = plan.request.frames;
  // The smallest chunk that cuts the frames into at most max_array_size chunks.
  const long frames = f.count();
  const long chunk = (frames + max_array_size - 1) / max_array_size;
  const long fitting = (frames + chunk - 1) / chunk;
  return unexpected(
      Error("frames " + std::to_string(f.first) + "-" + std::to_string(f.last) + " in chunks of " +
                std::to_string(plan.request.chunk_size) + " make " + std::to_string(tasks) +
                " array tasks (ids 0-" + std::to_string(tasks - 1) +
                "), but this cluster's MaxArraySize is " + std::to_string(max_array_size) +
                " (ids 0-" + std::to_string(max_array_size - 1) + "): give --chunk " +
                std::to_string(chunk) + " or more (" + std::to_string(fitting) +
                " tasks), or ask the administrator to raise MaxArraySize in slurm.conf",
            ErrorKind::usage));
}

Expected<long> query_max_array_size(const SlurmTools& tools) {
  auto config = run_tool(tools.scontrol, {"show", "config"}, tools);
  if (!config) return unexpected(config.error());
  if (!config->succeeded()) {
    return unexpected(
        Error("scontrol show config failed: " + describe_failure(*config, tools.process),
              ErrorKind::external));
  }
  auto limit = parse_max_array_size(config->out);
  if (!limit) return unexpected(Error(limit.error().message, ErrorKind::external));
  return limit;
}

Expected<std::vector<TaskRecord>> query_jobs(const std::vector<std::string>& job_ids,
                                             const SlurmTools& tools) {
  if (job_ids.empty()) return std::vector<TaskRecord>{};
  const std::string list = joined(job_ids, ',');

  auto queue = run_tool(tools.squeue, {"-h", "-r", "-j", list, "-o", "%i|%T|%r"}, tools);
  if (!queue) return unexpected(queue.error());
  std::vector<TaskRecord> live;
  if (queue->succeeded()) {
    auto parsed = parse_squeue(queue->out);
    if (!parsed) return unexpected(parsed.error());
    live = std::move(*parsed);
  } else if (!says_invalid_job(*queue)) {  // "invalid": none of them is queued any more
    return unexpected("squeue failed: " + describe_failure(*queue, tools.process));
  }

  std::vector<TaskRecord> finished;
  auto accounting = run_tool(
      tools.sacct, {"-X", "-n", "-P", "-j", list, "-o", "JobID,State,ExitCode,Reason"}, tools);
  if (accounting && accounting->succeeded()) {
    auto parsed = parse_sacct(accounting->out);
    if (!parsed) return unexpected(parsed.error());
    finished = std::move(*parsed);
  } else {
    // No accounting (sacct says "Slurm accounting storage is disabled"), or slurmdbd is down:
    // the controller still knows jobs that ended less than MinJobAge ago.
    for (const std::string& id : job_ids) {
      auto shown = run_tool(tools.scontrol, {"-o", "show", "job", id}, tools);
      if (!shown) return unexpected(shown.error());
      if (!shown->succeeded()) {
        if (says_invalid_job(*shown)) continue;
        return unexpected("scontrol show job " + id +
                          " failed: " + describe_failure(*shown, tools.process));
      }
      auto parsed = parse_scontrol(shown->out);
      if (!parsed) return unexpected(parsed.error());
      finished.insert(finished.end(), parsed->begin(), parsed->end());
    }
  }

  // squeue is current; sacct lags by seconds but has the exit codes.
  std::map<std::pair<std::string, long>, TaskRecord> merged;
  for (TaskRecord& r : finished) merged[{r.job_id, r.task_id}] = std::move(r);
  for (TaskRecord& r : live) {
    auto [it, inserted] = merged.try_emplace({r.job_id, r.task_id}, r);
    if (!inserted) {
      const std::string exit_code = it->second.exit_code;
      it->second = std::move(r);
      it->second.exit_code = exit_code;
    }
  }
  std::vector<TaskRecord> records;
  for (auto& [key, r] : merged) records.push_back(std::move(r));
  return records;
}

Expected<Submission> submit_farm(FarmState& state, const SlurmTools& tools) {
  const FarmPlan& plan = state.plan;
  const FileLocation record{plan.manifest_path().string()};
  if (!state.submissions.empty()) {
    return unexpected(Error("the shot was submitted already (render job " +
                                state.submissions.front().render_job +
                                "); ask for its status, and resubmit what failed",
                            record, ErrorKind::usage));
  }
  if (state.task_ids != TaskIds::chunk_index) {
    return unexpected(
        Error("written by an older xanim (version 1: its scripts count array tasks "
              "by first frame); write the scripts again with `xanim farm slurm "
              "--write-only " +
                  plan.farm_dir.string() + "`",
              record, ErrorKind::usage));
  }
  if (auto limit = query_max_array_size(tools); limit) {
    if (auto fits = check_array_size(plan, *limit); !fits) return unexpected(fits.error());
  }
  auto render_job = sbatch({plan.render_script_path().string()}, "render chunks", tools);
  if (!render_job) return unexpected(render_job.error());

  std::vector<long> indices;
  for (const Chunk& c : plan.chunks) indices.push_back(c.index);
  state.submissions.push_back({*render_job, indices, "", utc_now()});
  if (auto saved = save_manifest(state); !saved) {
    return unexpected(not_recorded(*render_job, saved.error()));
  }
  auto assemble_job =
      sbatch({"--dependency=afterok:" + *render_job, plan.assemble_script_path().string()},
             "assembly", tools);
  if (!assemble_job) return unexpected(assembly_not_submitted(*render_job, assemble_job.error()));
  state.submissions.back().assemble_job = *assemble_job;
  if (auto saved = save_manifest(state); !saved) {
    return unexpected(Error(saved.error().message, saved.error().where, ErrorKind::output));
  }
  return state.submissions.back();
}

Expected<Submission> resubmit_farm(FarmState& state, const std::vector<long>& chunk_indices,
                                   const std::vector<TaskRecord>& live,
                                   const std::vector<FrameCheck>& set_aside,
                                   const SlurmTools& tools) {
  const FarmPlan& plan = state.plan;
  if (chunk_indices.empty()) return unexpected(Error("no chunk to resubmit", ErrorKind::usage));
  std::vector<long> indices = chunk_indices;
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  const long count = static_cast<long>(plan.chunks.size());
  if (indices.front() < 0 || indices.back() >= count) {
    const long bad = indices.front() < 0 ? indices.front() : indices.back();
    return unexpected(Error("chunk " + std::to_string(bad) + " does not exist (chunks 0-" +
                                std::to_string(count - 1) + ")",
                            ErrorKind::usage));
  }
  std::vector<long> ids;
  for (long i : indices) ids.push_back(state.task_id(plan.chunks[static_cast<std::size_t>(i)]));
  if (auto limit = check_task_ids(ids, tools); !limit) return unexpected(limit.error());

  for (const FrameCheck& frame : set_aside) {
    const std::string suffix = frame.state == FrameState::other_job ? ".other-job" : ".damaged";
    std::error_code ec;
    fs::path aside = frame.path + suffix;
    for (int n = 2; fs::exists(aside, ec); ++n) {
      aside = frame.path + suffix + "-" + std::to_string(n);
    }
    fs::rename(frame.path, aside, ec);
    if (ec) {
      return unexpected(
          Error("cannot move " + frame.path + " aside: " + ec.message(), ErrorKind::output));
    }
  }

  // Version 1 scripts take first frames as ids, a chunk size apart.
  const long step = state.task_ids == TaskIds::chunk_index ? 1 : plan.request.chunk_size;
  const std::string array = "--array=" + slurm_array_spec(ids, step, plan.request.max_running);
  auto render_job = sbatch({array, plan.render_script_path().string()}, "render chunks", tools);
  if (!render_job) return unexpected(render_job.error());
  state.submissions.push_back({*render_job, indices, "", utc_now()});
  if (auto saved = save_manifest(state); !saved) {
    return unexpected(not_recorded(*render_job, saved.error()));
  }

  // The assembly must wait for the new tasks and for the tasks still under way; chunks whose
  // frames are on disk need no waiting, and naming long-gone jobs would be refused.
  std::string dependency = "afterok";
  for (const TaskRecord& r : live) {
    const TaskPhase phase = phase_of(r.state);
    if (phase != TaskPhase::waiting && phase != TaskPhase::running) continue;
    dependency += ":" + r.job_id + (r.task_id >= 0 ? "_" + std::to_string(r.task_id) : "");
  }
  dependency += ":" + *render_job;

  std::string pending_assembly;
  for (auto it = state.submissions.rbegin(); it != state.submissions.rend(); ++it) {
    if (it->assemble_job.empty()) continue;
    auto shown = run_tool(tools.squeue, {"-h", "-j", it->assemble_job, "-o", "%T"}, tools);
    if (shown && shown->succeeded() && trim(shown->out) == "PENDING") {
      pending_assembly = it->assemble_job;
    }
    break;
  }
  if (!pending_assembly.empty()) {
    auto updated = run_tool(
        tools.scontrol, {"update", "JobId=" + pending_assembly, "Dependency=" + dependency}, tools);
    if (!updated || !updated->succeeded()) {
      // Never a second assembly job beside a waiting one: the shot would be assembled twice.
      return unexpected(
          Error("render job " + *render_job + " was submitted, but the waiting assembly job " +
                    pending_assembly + " could not be pointed at it: " +
                    (updated ? describe_failure(*updated, tools.process) : updated.error().message),
                ErrorKind::external));
    }
    state.submissions.back().assemble_job = pending_assembly;
  } else {
    auto assemble_job = sbatch({"--dependency=" + dependency, plan.assemble_script_path().string()},
                               "assembly", tools);
    if (!assemble_job) {
      return unexpected(assembly_not_submitted(*render_job, assemble_job.error()));
    }
    state.submissions.back().assemble_job = *assemble_job;
  }
  if (auto saved = save_manifest(state); !saved) {
    return unexpected(Error(saved.error().message, saved.error().where, ErrorKind::output));
  }
  return state.submissions.back();
}

}  // namespace xanim::scenes::farm
