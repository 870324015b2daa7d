// SPDX-License-Identifier: MIT
//
// `xanim farm status`: where a farm job stands, from the frames on disk first and from Slurm's
// records second. The frames decide what is done (a chunk is done when each of its frames is a
// complete EXR of this job — FarmRequest::frame_identity —, whatever Slurm says); Slurm's record
// of a chunk's latest submission (array task id = FarmState::task_id of the chunk) tells the
// rest apart:
//
//   every frame complete                           -> done
//   latest task PENDING / REQUEUED / SUSPENDED     -> pending
//   latest task RUNNING / COMPLETING / ...         -> running
//   latest task ended otherwise, or COMPLETED but
//   frames missing or damaged                      -> failed
//   no record (never submitted, or forgotten)      -> missing
//
// Failed and missing chunks are what a resubmission renders again.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scenes/farm/chunks.h"
#include "scenes/farm/farm_job.h"
#include "scenes/farm/frame_state.h"
#include "scenes/farm/slurm.h"

namespace xanim::scenes::farm {

enum class ChunkState { done, running, pending, failed, missing };
const char* to_string(ChunkState state);

struct ChunkStatus {
  Chunk chunk;
  ChunkState state = ChunkState::missing;
  long frames_complete = 0;
  std::vector<long> missing_frames;  // no file under the final name
  // A file that is not a complete EXR of this job: state incomplete (damaged) or other_job.
  std::vector<FrameCheck> damaged;
  std::optional<TaskRecord> task;  // Slurm's record of the chunk's latest submission
};

struct FarmStatus {
  FrameRange frames;
  long chunk_size = 0;
  std::vector<ChunkStatus> chunks;
  long frames_complete = 0;
  std::optional<TaskRecord> assembly;  // the latest assembly job, when Slurm has it
  std::string assembly_job;            // its id ("" when none was submitted)
  std::string slurm_problem;  // "" when Slurm answered (or was not asked); else why it did not

  long count(ChunkState state) const;
  bool all_done() const { return count(ChunkState::done) == static_cast<long>(chunks.size()); }
  std::vector<Chunk> to_resubmit() const;         // the failed and missing chunks
  std::vector<TaskRecord> live_tasks() const;     // records of pending and running chunks
  std::vector<FrameCheck> damaged_files() const;  // every damaged or other job's frame file
};

// Checks every frame of the plan's range on disk (against request.frame_identity when set).
std::vector<FrameCheck> check_frames(const FarmPlan& plan, ExrCheck mode = ExrCheck::full);

// The status from frame checks (one per frame of the range, any order) and Slurm's records
// (query_jobs). Pure.
FarmStatus summarize_farm(const FarmState& state, const std::vector<FrameCheck>& frames,
                          const std::vector<TaskRecord>& records, std::string slurm_problem = "");

// check_frames + query_jobs (of every submission's jobs) + summarize_farm. With `tools` null,
// or when Slurm cannot be asked, the status comes from the disk alone (slurm_problem says
// why), so it still tells done from not done.
FarmStatus farm_status(const FarmState& state, const SlurmTools* tools,
                       ExrCheck mode = ExrCheck::full);

// A report for people: a summary line, one line per chunk that is not done (all chunks with
// `every_chunk`), the assembly job, and what a resubmission would render.
std::string status_text(const FarmStatus& status, bool every_chunk = false);

// The same as JSON (`xanim farm status --json`):
//   {"frames": {"first", "last"}, "chunk_size", "frames_complete", "frames_total",
//    "counts": {"done", "running", "pending", "failed", "missing"},
//    "chunks": [{"index", "first", "last", "state", "frames_complete", "missing_frames": [..],
//                "damaged": [{"frame", "path", "state", "problem"}],
//                "task": {"job_id", "task_id", "state", "exit_code", "reason", "source"} | null}],
//    "assembly": {"job_id", "state", "reason"} | null, "slurm_problem": "",
//    "resubmit": [first frames of the chunks to render again]}
// ("state" of a damaged file: "incomplete" or "another job's").
std::string status_json(const FarmStatus& status);

// Nothing, when every frame of the shot is a complete EXR of this job (check_frames), so an
// assembly may read them; else an input error listing the first 20 that are not (frame, path,
// state, problem), how many more, and how to render them (`xanim farm status OUT_DIR
// --resubmit`, `out_dir` as the user named the folder). One line per frame after the first.
Expected<void> check_assembly(const FarmState& state, const std::string& out_dir);

// Renders the failed and missing chunks of `status` again (resubmit_farm with its live tasks
// and damaged frames). An Error when there is nothing to resubmit, when Slurm could not be
// asked, and when farm.json records no submission (jobs submitted by hand are not known: a
// chunk that looks missing may be running).
Expected<Submission> resubmit_failed(FarmState& state, const FarmStatus& status,
                                     const SlurmTools& tools);

}  // namespace xanim::scenes::farm
