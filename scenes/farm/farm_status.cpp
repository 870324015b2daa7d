// SPDX-License-Identifier: MIT
#include "scenes/farm/farm_status.h"

#include <algorithm>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

namespace xanim::scenes::farm {
namespace {

using Json = nlohmann::ordered_json;

// "3-5,9" from sorted frame numbers.
std::string ranges_of(const std::vector<long>& frames) {
  std::string out;
  for (std::size_t i = 0; i < frames.size();) {
    std::size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(frames[i]);
    if (j > i) out += '-' + std::to_string(frames[j]);
    i = j + 1;
  }
  return out;
}

std::string task_name(const TaskRecord& r) {
  return r.task_id >= 0 ? r.job_id + "_" + std::to_string(r.task_id) : r.job_id;
}

Json task_json(const TaskRecord& r) {
  return {{"job_id", r.job_id},       {"task_id", r.task_id}, {"state", r.state},
          {"exit_code", r.exit_code}, {"reason", r.reason},   {"source", r.source}};
}

}  // namespace

const char* to_string(ChunkState state) {
  switch (state) {
    case ChunkState::done:
      return "done";
    case ChunkState::running:
      return "running";
    case ChunkState::pending:
      return "pending";
    case ChunkState::failed:
      return "failed";
    case ChunkState::missing:
      return "missing";
  }
  return "?";
}

long FarmStatus::count(ChunkState state) const {
  return static_cast<long>(std::count_if(chunks.begin(), chunks.end(),
                                         [&](const ChunkStatus& c) { return c.state == state; }));
}

std::vector<Chunk> FarmStatus::to_resubmit() const {
  std::vector<Chunk> again;
  for (const ChunkStatus& c : chunks) {
    if (c.state == ChunkState::failed || c.state == ChunkState::missing) again.push_back(c.chunk);
  }
  return again;
}

std::vector<TaskRecord> FarmStatus::live_tasks() const {
  std::vector<TaskRecord> live;
  for (const ChunkStatus& c : chunks) {
    if ((c.state == ChunkState::running || c.state == ChunkState::pending) && c.task) {
      live.push_back(*c.task);
    }
  }
  return live;
}

std::vector<FrameCheck> FarmStatus::damaged_files() const {
  std::vector<FrameCheck> files;
  for (const ChunkStatus& c : chunks) files.insert(files.end(), c.damaged.begin(), c.damaged.end());
  return files;
}

std::vector<FrameCheck> check_frames(const FarmPlan& plan, ExrCheck mode) {
  std::vector<FrameCheck> checks;
  const FrameRange& frames = plan.request.frames;
  checks.reserve(static_cast<std::size_t>(frames.count()));
  const render::ExrIdentity* identity =
      plan.request.frame_identity ? &*plan.request.frame_identity : nullptr;
  for (long f = frames.first; f <= frames.last; ++f) {
    checks.push_back(check_frame(f, plan.frame_path(f), mode, identity));
  }
  return checks;
}

FarmStatus summarize_farm(const FarmState& state, const std::vector<FrameCheck>& frames,
                          const std::vector<TaskRecord>& records, std::string slurm_problem) {
  const FarmPlan& plan = state.plan;
  FarmStatus status;
  status.frames = plan.request.frames;
  status.chunk_size = plan.request.chunk_size;
  status.slurm_problem = std::move(slurm_problem);

  std::map<long, const FrameCheck*> by_frame;
  for (const FrameCheck& f : frames) by_frame[f.frame] = &f;
  std::map<std::pair<std::string, long>, const TaskRecord*> by_task;
  for (const TaskRecord& r : records) by_task[{r.job_id, r.task_id}] = &r;

  for (const Chunk& chunk : plan.chunks) {
    ChunkStatus c;
    c.chunk = chunk;
    for (long f = chunk.first; f <= chunk.last; ++f) {
      const auto it = by_frame.find(f);
      if (it == by_frame.end() || it->second->state == FrameState::missing) {
        c.missing_frames.push_back(f);
      } else if (it->second->state == FrameState::incomplete ||
                 it->second->state == FrameState::other_job) {
        c.damaged.push_back(*it->second);
      } else {
        ++c.frames_complete;
      }
    }
    // Only the chunk's latest submission counts: an older failure was rendered again since.
    for (auto s = state.submissions.rbegin(); s != state.submissions.rend(); ++s) {
      if (std::find(s->chunks.begin(), s->chunks.end(), chunk.index) == s->chunks.end()) {
        continue;
      }
      if (const auto it = by_task.find({s->render_job, state.task_id(chunk)});
          it != by_task.end()) {
        c.task = *it->second;
      }
      break;
    }
    if (c.frames_complete == chunk.count()) {
      c.state = ChunkState::done;
    } else if (!c.task) {
      c.state = ChunkState::missing;
    } else {
      switch (phase_of(c.task->state)) {
        case TaskPhase::waiting:
          c.state = ChunkState::pending;
          break;
        case TaskPhase::running:
          c.state = ChunkState::running;
          break;
        case TaskPhase::succeeded:  // ran to the end, yet frames are missing or damaged
        case TaskPhase::failed:
          c.state = ChunkState::failed;
          break;
      }
    }
    status.frames_complete += c.frames_complete;
    status.chunks.push_back(std::move(c));
  }

  for (auto s = state.submissions.rbegin(); s != state.submissions.rend(); ++s) {
    if (s->assemble_job.empty()) continue;
    status.assembly_job = s->assemble_job;
    if (const auto it = by_task.find({s->assemble_job, -1}); it != by_task.end()) {
      status.assembly = *it->second;
    }
    break;
  }
  return status;
}

FarmStatus farm_status(const FarmState& state, const SlurmTools* tools, ExrCheck mode) {
  const std::vector<FrameCheck> frames = check_frames(state.plan, mode);
  std::vector<TaskRecord> records;
  std::string problem;
  if (tools && !state.submissions.empty()) {
    std::set<std::string> ids;
    for (const Submission& s : state.submissions) {
      ids.insert(s.render_job);
      if (!s.assemble_job.empty()) ids.insert(s.assemble_job);
    }
    auto queried = query_jobs({ids.begin(), ids.end()}, *tools);
    if (queried) {
      records = std::move(*queried);
    } else {
      problem = queried.error().message;
    }
  }
  return summarize_farm(state, frames, records, problem);
}

std::string status_text(const FarmStatus& s, bool every_chunk) {
  std::string out = "frames " + std::to_string(s.frames.first) + "-" +
                    std::to_string(s.frames.last) + " in " + std::to_string(s.chunks.size()) +
                    " chunks of " + std::to_string(s.chunk_size) + ": ";
  bool first = true;
  for (ChunkState state : {ChunkState::done, ChunkState::running, ChunkState::pending,
                           ChunkState::failed, ChunkState::missing}) {
    if (!first) out += ", ";
    out += std::to_string(s.count(state));
    out += ' ';
    out += to_string(state);
    first = false;
  }
  out += " (" + std::to_string(s.frames_complete) + " of " + std::to_string(s.frames.count()) +
         " frames complete)\n";
  for (const ChunkStatus& c : s.chunks) {
    if (c.state == ChunkState::done && !every_chunk) continue;
    std::string line = "  " + frames_argument(c.chunk);
    line.resize(std::max<std::size_t>(line.size() + 1, 16), ' ');
    line += to_string(c.state);
    line.resize(std::max<std::size_t>(line.size() + 1, 26), ' ');
    std::vector<std::string> notes;
    if (c.task) {
      std::string note = task_name(*c.task) + " " + c.task->state;
      if (!c.task->exit_code.empty() && c.task->exit_code != "0:0") {
        note += " exit " + c.task->exit_code;
      }
      // Slurm keeps the last reason a job waited for; it only explains a job still waiting.
      if (!c.task->reason.empty() && phase_of(c.task->state) == TaskPhase::waiting) {
        note += " (" + c.task->reason + ")";
      }
      notes.push_back(note);
    }
    if (c.state != ChunkState::done) {
      notes.push_back(std::to_string(c.frames_complete) + " of " + std::to_string(c.chunk.count()) +
                      " frames");
    }
    if (!c.missing_frames.empty() && c.frames_complete > 0) {
      notes.push_back("missing " + ranges_of(c.missing_frames));
    }
    for (const FrameCheck& f : c.damaged) {
      notes.push_back((f.state == FrameState::other_job ? "another job's frame " : "damaged ") +
                      f.path + ": " + f.problem);
    }
    for (std::size_t i = 0; i < notes.size(); ++i) {
      if (i > 0) line += "; ";
      line += notes[i];
    }
    out += line + "\n";
  }
  if (!s.assembly_job.empty()) {
    out += "assembly job " + s.assembly_job + ": ";
    if (s.assembly) {
      out += s.assembly->state;
      if (!s.assembly->reason.empty() && phase_of(s.assembly->state) == TaskPhase::waiting) {
        out += " (" + s.assembly->reason + ")";
      }
    } else {
      out += "not known to Slurm";
    }
    out += "\n";
  }
  if (!s.slurm_problem.empty()) {
    out += "Slurm was not asked (" + s.slurm_problem + "): the states come from the frames only\n";
  }
  const std::vector<Chunk> again = s.to_resubmit();
  if (!again.empty()) {
    out += "to render again: " + std::to_string(again.size()) + " chunk" +
           (again.size() == 1 ? "" : "s") + " starting at ";
    for (std::size_t i = 0; i < again.size(); ++i) {
      if (i > 0) out += ',';
      out += std::to_string(again[i].first);
    }
    out += "\n";
  }
  return out;
}

std::string status_json(const FarmStatus& s) {
  Json j;
  j["frames"] = {{"first", s.frames.first}, {"last", s.frames.last}};
  j["chunk_size"] = s.chunk_size;
  j["frames_complete"] = s.frames_complete;
  j["frames_total"] = s.frames.count();
  Json counts;
  for (ChunkState state : {ChunkState::done, ChunkState::running, ChunkState::pending,
                           ChunkState::failed, ChunkState::missing}) {
    counts[to_string(state)] = s.count(state);
  }
  j["counts"] = counts;
  Json chunks = Json::array();
  for (const ChunkStatus& c : s.chunks) {
    Json damaged = Json::array();
    for (const FrameCheck& f : c.damaged) {
      damaged.push_back({{"frame", f.frame},
                         {"path", f.path},
                         {"state", to_string(f.state)},
                         {"problem", f.problem}});
    }
    chunks.push_back({{"index", c.chunk.index},
                      {"first", c.chunk.first},
                      {"last", c.chunk.last},
                      {"state", to_string(c.state)},
                      {"frames_complete", c.frames_complete},
                      {"missing_frames", c.missing_frames},
                      {"damaged", damaged},
                      {"task", c.task ? task_json(*c.task) : Json(nullptr)}});
  }
  j["chunks"] = chunks;
  if (!s.assembly_job.empty()) {
    j["assembly"] = {{"job_id", s.assembly_job},
                     {"state", s.assembly ? s.assembly->state : ""},
                     {"reason", s.assembly ? s.assembly->reason : ""}};
  } else {
    j["assembly"] = nullptr;
  }
  j["slurm_problem"] = s.slurm_problem;
  std::vector<long> resubmit;
  for (const Chunk& c : s.to_resubmit()) resubmit.push_back(c.first);
  j["resubmit"] = resubmit;
  return j.dump(2) + "\n";
}

Expected<void> check_assembly(const FarmState& state, const std::string& out_dir) {
  std::vector<std::string> problems;
  for (const FrameCheck& f : check_frames(state.plan)) {
    if (f.state != FrameState::complete) {
      problems.push_back("frame " + std::to_string(f.frame) + " (" + f.path +
                         "): " + to_string(f.state) + (f.problem.empty() ? "" : ", " + f.problem));
    }
  }
  if (problems.empty()) return ok();
  constexpr std::size_t kListed = 20;
  std::string message = std::to_string(problems.size()) + " of " +
                        std::to_string(state.plan.request.frames.count()) +
                        " frames are not complete EXRs of this job:";
  for (std::size_t i = 0; i < problems.size() && i < kListed; ++i) {
    message += "\n  " + problems[i];
  }
  if (problems.size() > kListed) {
    message += "\n  ... and " + std::to_string(problems.size() - kListed) + " more";
  }
  message += "\nrender them first (xanim farm status " + out_dir + " --resubmit)";
  return unexpected(message, ErrorKind::input);
}

Expected<Submission> resubmit_failed(FarmState& state, const FarmStatus& status,
                                     const SlurmTools& tools) {
  if (!status.slurm_problem.empty()) {
    // A "missing" chunk may be running where we cannot see it; rendering it twice is waste
    // and two assembly jobs would race.
    return unexpected(Error("Slurm's view of the job is unknown (" + status.slurm_problem +
                                "), so nothing is resubmitted",
                            ErrorKind::external));
  }
  if (state.submissions.empty()) {
    return unexpected(
        Error("farm.json records no submission, so nothing is resubmitted: jobs submitted by hand "
              "are not known, and a chunk that looks missing may be running; submit the shot with "
              "`xanim farm submit " +
                  state.plan.job_folder().string() + "`",
              ErrorKind::usage));
  }
  const std::vector<Chunk> again = status.to_resubmit();
  if (again.empty()) {
    return unexpected(
        Error("nothing to resubmit: every chunk is done, pending or running", ErrorKind::usage));
  }
  std::vector<long> indices;
  for (const Chunk& c : again) indices.push_back(c.index);
  return resubmit_farm(state, indices, status.live_tasks(), status.damaged_files(), tools);
}

}  // namespace xanim::scenes::farm
