// SPDX-License-Identifier: MIT
//
// Slurm for farm jobs: submitting the scripts of farm_job.h, and asking Slurm what became of
// the tasks. What this relies on was measured on Slurm 22.05 (Debian 12) by
// tests/scenes/farm/slurm_behaviour_test.cpp:
//
// - `sbatch --parsable` prints "<job id>" or "<job id>;<cluster>"; an array's tasks are
//   "<job id>_<task id>" everywhere, and their own job ids (JobIDRaw) differ.
// - `--array` task ids must be < MaxArraySize (default 1001; `scontrol show config` says it);
//   sbatch refuses larger ones with only "Invalid job array specification". Task ids here are
//   chunk indices, so a shot needs as many ids as chunks, whatever its frame numbers.
// - A task that fails, is cancelled or killed makes an `afterok` dependency on its array
//   unsatisfiable for good: the dependent job stays PENDING with Reason
//   DependencyNeverSatisfied, even after the task is requeued and completes. Pointing the
//   dependency (scontrol update JobId=J Dependency=...) at a new submission releases it.
// - `afterok` takes single tasks too ("afterok:12_16:12_24:15"), so an assembly job can wait
//   for exactly the chunks still under way plus a resubmission.
// - squeue knows only jobs in the queue (with -r, one line per pending task); finished jobs
//   are in sacct when accounting (slurmdbd) runs, a few seconds late; without it `sacct` fails
//   ("Slurm accounting storage is disabled") and `scontrol show job` keeps finished jobs for
//   MinJobAge (300 s by default).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "base/expected.h"
#include "scenes/farm/farm_job.h"
#include "scenes/farm/frame_state.h"
#include "scenes/farm/process.h"

namespace xanim::scenes::farm {

// The Slurm client programs (names looked up in PATH, or paths) and how to run them (timeout,
// environment such as SLURM_CONF).
struct SlurmTools {
  std::string sbatch = "sbatch";
  std::string squeue = "squeue";
  std::string sacct = "sacct";
  std::string scontrol = "scontrol";
  ProcessOptions process;
};

// What Slurm says about one array task (or, with task_id -1, one plain job).
struct TaskRecord {
  std::string job_id;     // the array's job id ("12"), or the plain job's
  long task_id = -1;      // the array task id (FarmState::task_id of a chunk); -1 for a plain job
  std::string state;      // Slurm's word: PENDING, RUNNING, COMPLETED, FAILED, CANCELLED, ...
  std::string exit_code;  // "code:signal" as Slurm prints it ("0:9"); "" when not known
  std::string reason;     // why it waits ("Dependency", "DependencyNeverSatisfied"); "" if none
  std::string source;     // "squeue", "sacct" or "scontrol"
  friend bool operator==(const TaskRecord&, const TaskRecord&) = default;
};

enum class TaskPhase {
  waiting,    // PENDING, REQUEUED, SUSPENDED, REQUEUE_HOLD, ...
  running,    // RUNNING, COMPLETING, CONFIGURING, STAGE_OUT, RESIZING
  succeeded,  // COMPLETED
  failed,     // FAILED, CANCELLED, TIMEOUT, NODE_FAIL, OUT_OF_MEMORY, PREEMPTED, BOOT_FAIL, ...
};
TaskPhase phase_of(std::string_view state);

// --- parsers of the tools' output (pure) -------------------------------------------------

// The job id in `sbatch --parsable` output: "1234\n" or "1234;cluster\n" -> "1234".
Expected<std::string> parse_sbatch_job_id(std::string_view output);

// `squeue -h -r -o '%i|%T|%r'` lines: "12_8|RUNNING|None", "13|PENDING|Dependency".
Expected<std::vector<TaskRecord>> parse_squeue(std::string_view output);

// `sacct -X -n -P -o JobID,State,ExitCode,Reason` lines: "12_8|FAILED|0:9|None",
// "12_[16,24-40%2]|PENDING|0:0|JobArrayTaskLimit" (pending tasks, expanded; the step form
// "16-40:8" is read too), "13|CANCELLED by 0|0:0|None" (state "CANCELLED").
Expected<std::vector<TaskRecord>> parse_sacct(std::string_view output);

// `scontrol -o show job <id>` lines (one record per line): JobId=, ArrayJobId=, ArrayTaskId=
// (a single id, or pending ids "8,16-24%1"), JobState=, Reason=, ExitCode=.
Expected<std::vector<TaskRecord>> parse_scontrol(std::string_view output);

// "MaxArraySize = 1001" from `scontrol show config`.
Expected<long> parse_max_array_size(std::string_view config);

// Nothing, or a usage Error when the plan's chunks are more array tasks than `max_array_size`
// allows (task ids 0 .. max_array_size - 1), naming both numbers and the smallest chunk size
// that fits: "frames 0-2999 in chunks of 1 make 3000 array tasks (ids 0-2999), but this
// cluster's MaxArraySize is 1001 (ids 0-1000): give --chunk 3 or more (1000 tasks), or ask the
// administrator to raise MaxArraySize in slurm.conf". Pure.
Expected<void> check_array_size(const FarmPlan& plan, long max_array_size);

// --- talking to Slurm --------------------------------------------------------------------
//
// Errors from these are ErrorKind::external when Slurm refused or could not be asked (sbatch,
// scontrol failed, a client program is missing), usage when the request exceeds the cluster's
// limits, output when farm.json cannot be written.

// The cluster's MaxArraySize, from `scontrol show config`; an Error says why it is not known.
Expected<long> query_max_array_size(const SlurmTools& tools);

// Every record Slurm has for these jobs (array jobs expand to their tasks). squeue is asked
// first (it is current); jobs it no longer has come from sacct, or from scontrol when
// accounting is off. An Error only when Slurm cannot be asked at all (tool missing, controller
// unreachable); jobs Slurm has forgotten are simply absent.
Expected<std::vector<TaskRecord>> query_jobs(const std::vector<std::string>& job_ids,
                                             const SlurmTools& tools);

// Submits the whole shot as its scripts are on disk: the render array (every chunk) and the
// assembly job with --dependency=afterok on it, and records the submission in farm.json.
// Before submitting, refuses more chunks than the cluster's MaxArraySize allows
// (check_array_size; when the configuration cannot be read, sbatch judges), a shot submitted
// already, and a version 1 record (its scripts count tasks by first frame: write them again).
// When the array went in but the assembly job did not, the array is still recorded and the
// Error says so.
Expected<Submission> submit_farm(FarmState& state, const SlurmTools& tools);

// Submits again the chunks in `chunk_indices` (those a status found failed or missing) as a new
// array, and points the assembly job at what is left to wait for: the new tasks and the chunks
// still pending or running (`live`, from a status). A pending assembly job is updated in
// place (scontrol update); otherwise a new one is submitted. Files under final names that are
// not whole EXRs of this job (`set_aside`, from a status: incomplete ones and other jobs'
// frames) are renamed first to "<name>.damaged" or "<name>.other-job" ("-2", "-3", ... when
// taken), so that nothing of them is lost when the chunk is rendered again. Records the
// submission in farm.json.
Expected<Submission> resubmit_farm(FarmState& state, const std::vector<long>& chunk_indices,
                                   const std::vector<TaskRecord>& live,
                                   const std::vector<FrameCheck>& set_aside,
                                   const SlurmTools& tools);

}  // namespace xanim::scenes::farm
