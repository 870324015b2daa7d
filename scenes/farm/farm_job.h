// SPDX-License-Identifier: MIT
//
// A farm job: one shot of `xanim render` cut into chunks, the batch scripts that render the
// chunks and then assemble the shot, and the job's record on disk.
//
// Everything lives beside the frames, in OUTDIR/farm/ (OUTDIR = the folder of the output
// pattern, one shot per folder as for timeline.json), or in the folder `--write-only DIR` names:
//
//   OUTDIR/frame.0000.exr ...     the frames (written by the tasks, complete or absent)
//   OUTDIR/farm/render.sbatch     one Slurm array; task id = the chunk's index (0, 1, ...; the
//                                 script computes its frames); each task runs `xanim render
//                                 INPUT ARGS --out PATTERN --frames A-B --threads
//                                 $SLURM_CPUS_PER_TASK --skip-existing`
//   OUTDIR/farm/assemble.sbatch   `xanim assemble OUTDIR`, submitted afterok on the chunks
//   OUTDIR/farm/submit.sh         submits both as written (`xanim farm submit`), for scripts
//                                 edited before they are submitted
//   OUTDIR/farm/logs/             render-<array job>_<task>.log, assemble-<job>.log
//   OUTDIR/farm/farm.json         the request and every submission (job ids, chunks)
//
// Task ids are chunk indices, not first frames, so a shot of any length needs only as many ids
// as it has chunks: Slurm refuses ids from MaxArraySize on (1001 by default).
//
// The scripts hold absolute paths only and quote every word, so they run the same from any
// folder on any node that sees the same filesystem (Slurm moves no files: OUTDIR, the input and
// the xanim binary must be on storage shared by the nodes).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.h"
#include "render/exr_check.h"
#include "scenes/farm/chunks.h"

namespace xanim::scenes::farm {

// What `xanim farm slurm` asks for. Relative paths are taken relative to `working_dir`.
struct FarmRequest {
  std::filesystem::path xanim;  // the xanim binary the tasks run; must exist and be executable
  std::filesystem::path input;  // SCENE.json or MODEL.x; must be a file
  // Further `xanim render` flags, verbatim and in order (paths in them are not rewritten: give
  // them absolute, or relative to working_dir, where the tasks run). The farm owns --frames,
  // --duration, --threads, --skip-existing and --out, and the outputs of the whole shot
  // (--preview, --contact-sheet) belong to the assembly step; --pixel renders nothing. Any of
  // these here is an Error.
  std::vector<std::string> render_args;
  std::string out;        // the output pattern ("out/frame.####.exr", OutputPattern rules)
  FrameRange frames;      // the shot's frames
  long chunk_size = 0;    // frames per task, >= 1
  std::string partition;  // "" = the cluster's default partition
  int cpus_per_task = 1;  // >= 1: Slurm's --cpus-per-task and the tasks' --threads
  long max_running = 0;   // >= 0: at most this many tasks at once ("%K"); 0 = no cap
  std::string job_name;   // "" = "xanim-<name of the pattern>"
  // Slurm's limits and accounting for every job of the shot (the render tasks and the
  // assembly), "" = the cluster's default: --time (minutes, M:S, H:M:S, D-H, D-H:M, D-H:M:S,
  // or UNLIMITED / INFINITE), --mem (a whole number with an optional K, M, G or T; MB without),
  // --account and --qos (one word of letters, digits and _ . - + @ :). Anything else is an Error.
  std::string time_limit;
  std::string memory;
  std::string account;
  std::string qos;
  // Further sbatch options for both scripts, each "--name" or "--name=value" (the long form;
  // the value may hold spaces and quotes but no line break, backslash or NUL: it is quoted on
  // its own #SBATCH line, so it cannot add lines to the script). Options the farm sets itself
  // or takes from the fields above — and their abbreviations, which sbatch also accepts — are
  // an Error naming the flag to use instead.
  std::vector<std::string> sbatch_args;
  // Further arguments of the assembly command, after `xanim assemble OUTDIR`.
  std::vector<std::string> assemble_args;
  std::filesystem::path working_dir;  // "" = the current folder; the tasks run there
  // What every frame of the shot carries (scenes::pipeline::frame_identity of the tasks' render
  // job): a frame on disk that differs is another job's, not done. Unset: frames are judged whole
  // or not.
  std::optional<render::ExrIdentity> frame_identity;
  // Where the scripts, logs and farm.json go; "" = OUTDIR/farm. Not recorded in farm.json: a
  // record's folder is the one it is read from.
  std::filesystem::path farm_dir;
};

// A request checked and resolved: absolute, normalised paths and the chunks.
struct FarmPlan {
  FarmRequest request;             // paths absolute, job_name and working_dir filled in
  std::filesystem::path out_dir;   // the folder of request.out
  std::filesystem::path farm_dir;  // request.farm_dir made absolute, or out_dir / "farm"
  std::vector<Chunk> chunks;

  bool farm_dir_is_default() const { return farm_dir == out_dir / "farm"; }
  std::filesystem::path logs_dir() const { return farm_dir / "logs"; }
  std::filesystem::path render_script_path() const { return farm_dir / "render.sbatch"; }
  std::filesystem::path assemble_script_path() const { return farm_dir / "assemble.sbatch"; }
  std::filesystem::path submit_script_path() const { return farm_dir / "submit.sh"; }
  std::filesystem::path manifest_path() const { return farm_dir / "farm.json"; }
  // What `xanim assemble`, `farm status` and `farm submit` take to find this job: OUTDIR, or
  // the farm folder when it is not OUTDIR/farm.
  std::filesystem::path job_folder() const { return farm_dir_is_default() ? out_dir : farm_dir; }
  // The EXR of `frame` (OutputPattern::exr_path of request.out).
  std::string frame_path(long frame) const;
};

// Checks the request (every problem is a usage error naming the value) and resolves it. Looks
// at the filesystem only to resolve paths and to check that xanim and the input exist.
Expected<FarmPlan> plan_farm(FarmRequest request);

// A `farm slurm` command line's render flags as typed ("--flag value" or "--flag=value", in
// order), sorted by who takes them: `shot` the flags that decide the shot and the pattern the
// tasks write (--frames, --duration, --out: the farm gives each task its own), `assembly` those
// that make outputs of the whole shot (--preview, --contact-sheet, --tiles, --tile-size, --page,
// --outputs: the assembly job's), `task` every other (FarmRequest::render_args). A flag of the
// first two groups takes the next word as its value unless it has one after '='.
struct RenderArgs {
  std::vector<std::string> task, shot, assembly;
};
RenderArgs sort_render_args(const std::vector<std::string>& args);

// The argv that renders `chunk` with `threads` threads: what one task runs (for engines that
// run commands directly, and for tests).
std::vector<std::string> chunk_command(const FarmPlan& plan, const Chunk& chunk,
                                       const std::string& threads);

// The texts of the batch scripts (bash with #SBATCH lines). The render script, submitted as
// is, runs every chunk; `sbatch --array=<chunk indices> render.sbatch` runs some of them again.
// A task whose id is not a chunk index exits 2 without rendering. The submit script runs
// `xanim farm submit` on the job's folder (its comments give the sbatch commands it runs).
std::string render_script(const FarmPlan& plan);
std::string assemble_script(const FarmPlan& plan);
std::string submit_script(const FarmPlan& plan);

// The sbatch commands a submission of the whole shot runs, in order, for people (`--write-only`
// prints them): "sbatch --parsable RENDER" and "sbatch --parsable --dependency=afterok:JOB
// ASSEMBLE", JOB standing for the first one's job id.
std::vector<std::string> sbatch_commands(const FarmPlan& plan);

// One submission of render tasks: the array job, the chunks it renders (by index) and the
// assembly job waiting for it.
struct Submission {
  std::string render_job;     // Slurm's job id of the array, e.g. "1234"
  std::vector<long> chunks;   // chunk indices, ascending
  std::string assemble_job;   // "" when no assembly job was submitted with it
  std::string submitted_utc;  // "2026-12-17T16:05:11Z"
  friend bool operator==(const Submission&, const Submission&) = default;
};

// What a record's array task ids are: chunk indices (farm.json version 2), or the chunks'
// first frames (version 1, written by earlier xanims, whose render.sbatch expects them).
enum class TaskIds { chunk_index, first_frame };

// A farm job as recorded in farm.json: the plan and its submissions, oldest first.
struct FarmState {
  FarmPlan plan;
  std::vector<Submission> submissions;
  TaskIds task_ids = TaskIds::chunk_index;

  // The array task id of `chunk` in this record's scripts.
  long task_id(const Chunk& chunk) const {
    return task_ids == TaskIds::chunk_index ? chunk.index : chunk.first;
  }
};

// Creates the farm folder and its logs folder and writes the scripts and farm.json. When
// farm.json already exists, it must hold the same request and no submission (then it is
// written again; a version 1 record without submissions is replaced): a different request, or
// a shot already submitted, is an Error, so one folder never mixes two shots' records and
// scripts of running jobs are never rewritten.
Expected<FarmState> write_farm_files(const FarmPlan& plan);

// Writes farm.json (atomically: a reader sees the old or the new file, never a mix).
Expected<void> save_manifest(const FarmState& state);

// Reads a job's record: the farm.json given, DIR/farm.json, or DIR/farm/farm.json (DIR is the
// farm folder or OUTDIR). Versions 1 and 2 are read; errors name the file and the field
// (not valid JSON: at its line and column).
Expected<FarmState> load_farm(const std::filesystem::path& folder_or_manifest);

// The farm.json that load_farm reads for `folder_or_manifest` (it may not exist).
std::filesystem::path manifest_for(const std::filesystem::path& folder_or_manifest);

// The current time as "YYYY-MM-DDTHH:MM:SSZ".
std::string utc_now();

}  // namespace xanim::scenes::farm
