// SPDX-License-Identifier: MIT
//
// A farm job: one shot of `xanim render` cut into chunks, the batch scripts that render the
// chunks and then assemble the shot, and the job's record on disk.
//
// Everything lives beside the frames, in OUTDIR/farm/ (OUTDIR = the folder of the output
// pattern, one shot per folder as for timeline.json):
//
//   OUTDIR/frame.0000.exr ...     the frames (written by the tasks, complete or absent)
//   OUTDIR/farm/render.sbatch     one Slurm array; task id = first frame of its chunk; each task
//                                 runs `xanim render INPUT ARGS --out PATTERN --frames A-B
//                                 --threads $SLURM_CPUS_PER_TASK --skip-existing`
//   OUTDIR/farm/assemble.sbatch   `xanim assemble OUTDIR`, submitted afterok on the chunks
//   OUTDIR/farm/logs/             render-<array job>_<task>.log, assemble-<job>.log
//   OUTDIR/farm/farm.json         the request and every submission (job ids, chunks)
//
// The scripts hold absolute paths only and quote every word, so they run the same from any
// folder on any node that sees the same filesystem (Slurm moves no files: OUTDIR, the input and
// the xanim binary must be on storage shared by the nodes).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "base/expected.h"
#include "scenes/farm/chunks.h"

namespace xanim::farm {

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
  // Further arguments of the assembly command, after `xanim assemble OUTDIR`.
  std::vector<std::string> assemble_args;
  std::filesystem::path working_dir;  // "" = the current folder; the tasks run there
};

// A request checked and resolved: absolute, normalised paths and the chunks.
struct FarmPlan {
  FarmRequest request;            // paths absolute, job_name and working_dir filled in
  std::filesystem::path out_dir;  // the folder of request.out
  std::vector<Chunk> chunks;

  std::filesystem::path farm_dir() const { return out_dir / "farm"; }
  std::filesystem::path logs_dir() const { return farm_dir() / "logs"; }
  std::filesystem::path render_script_path() const { return farm_dir() / "render.sbatch"; }
  std::filesystem::path assemble_script_path() const { return farm_dir() / "assemble.sbatch"; }
  std::filesystem::path manifest_path() const { return farm_dir() / "farm.json"; }
  // The EXR of `frame` (OutputPattern::exr_path of request.out).
  std::string frame_path(long frame) const;
};

// Checks the request (every problem is an Error naming the value) and resolves it. Looks at
// the filesystem only to resolve paths and to check that xanim and the input exist.
Expected<FarmPlan> plan_farm(FarmRequest request);

// The argv that renders `chunk` with `threads` threads: what one task runs (for engines that
// run commands directly, and for tests).
std::vector<std::string> chunk_command(const FarmPlan& plan, const Chunk& chunk,
                                       const std::string& threads);

// The texts of the two batch scripts (bash with #SBATCH lines). The render script, submitted
// as is, runs every chunk; `sbatch --array=<first frames> render.sbatch` runs some of them
// again. A task whose id is not the first frame of a chunk exits 2 without rendering.
std::string render_script(const FarmPlan& plan);
std::string assemble_script(const FarmPlan& plan);

// One submission of render tasks: the array job, the chunks it renders (by first frame = task
// id) and the assembly job waiting for it.
struct Submission {
  std::string render_job;          // Slurm's job id of the array, e.g. "1234"
  std::vector<long> chunk_firsts;  // ascending
  std::string assemble_job;        // "" when no assembly job was submitted with it
  std::string submitted_utc;       // "2026-12-17T16:05:11Z"
  friend bool operator==(const Submission&, const Submission&) = default;
};

// A farm job as recorded in farm.json: the plan and its submissions, oldest first.
struct FarmState {
  FarmPlan plan;
  std::vector<Submission> submissions;
};

// Creates OUTDIR/farm and its logs folder and writes both scripts and farm.json. When farm.json
// already exists it must hold the same request (then its submissions are kept and returned);
// a different request is an Error, so one folder never mixes two shots' records.
Expected<FarmState> write_farm_files(const FarmPlan& plan);

// Writes farm.json (atomically: a reader sees the old or the new file, never a mix).
Expected<void> save_manifest(const FarmState& state);

// Reads OUTDIR/farm/farm.json (or the farm.json given). Errors name the file and the field.
Expected<FarmState> load_farm(const std::filesystem::path& out_dir_or_manifest);

// The current time as "YYYY-MM-DDTHH:MM:SSZ".
std::string utc_now();

}  // namespace xanim::farm
