// SPDX-License-Identifier: MIT
// The verbs that split a shot for many machines and put it back together (scenes/farm/):
//
//   xanim chunks SCENE|MODEL --chunk N [render flags] [--json]
//       the shot's frame ranges, one "A-B" per line, for any batch engine
//   xanim farm slurm SCENE|MODEL --chunk N [--partition P] [--cpus-per-task C]
//       [--max-running K] [--time T] [--mem M] [--account A] [--qos Q] [--sbatch-arg=OPT]...
//       [--dry-run | --write-only DIR] [render flags]
//       writes OUTDIR/farm/{render,assemble}.sbatch, submit.sh and farm.json, submits one job
//       array (task id = chunk index) and an afterok assembly job, prints the job ids
//       (--dry-run prints the scripts instead; --write-only DIR writes them to DIR and submits
//       nothing). More chunks than the cluster's MaxArraySize are refused before anything else.
//   xanim farm slurm --gallery OUT DIR|FILE… [gallery flags] [--partition P] [--cpus-per-task C]
//       [--max-running K] [--time T] [--mem M] [--account A] [--qos Q] [--dry-run] [render flags]
//       `xanim gallery` on Slurm: one array task per file, an index job after all of them
//   xanim farm submit DIR
//       submits a folder written by --write-only, as its scripts are, and records the jobs
//   xanim farm status OUTDIR|DIR [--json] [--all] [--resubmit]
//       chunks done / running / pending / failed / missing, from the frames on disk and Slurm
//   xanim assemble OUTDIR [--preview F]... [--contact-sheet F [--tiles N] [--tile-size W]]
//       [--page DIR [--outputs A,B]]
//       builds the shot's timeline.json and its previews from the frames already rendered (the
//       farm's assembly job runs it); every frame must be present and complete
//
// The shot is the render's: the frames `--frames` names, else the scene file's timeline, else
// one period of the playing set (a still model: its 4 s turntable).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/render_flags.h"

namespace xanim::app {

struct ChunksOptions {
  RenderOptions render;  // the render flags decide the shot
  long chunk = 0;
  bool json = false;
};

struct FarmSlurmOptions {
  RenderOptions render;
  long chunk = 0;
  std::string partition;
  int cpus_per_task = 1;
  long max_running = 0;
  std::string time_limit, memory, account, qos;  // sbatch's --time, --mem, --account, --qos
  std::vector<std::string> sbatch_args;          // further sbatch options, "--name[=value]"
  bool dry_run = false;
  std::string write_only;        // a folder: write the scripts there, submit nothing
  std::vector<std::string> raw;  // every render flag as given, in order
  // --gallery OUT: the model and `raw` are a gallery's inputs and flags (app/gallery_command.h),
  // submitted as one array task per file and an index job; "" = a shot in chunks.
  std::string gallery;
};

struct FarmSubmitOptions {
  std::string folder;  // written by `farm slurm --write-only DIR` (or OUTDIR)
};

struct FarmStatusOptions {
  std::string out_dir;
  bool json = false;
  bool every_chunk = false;
  bool resubmit = false;
};

struct AssembleOptions {
  std::string out_dir;
  RenderOptions outputs;  // --preview, --contact-sheet, --tiles, --tile-size, --page, --outputs
};

void setup_chunks(CLI::App& app, ChunksOptions& options);
void setup_farm(CLI::App& app, FarmSlurmOptions& slurm, FarmSubmitOptions& submit,
                FarmStatusOptions& status);
void setup_assemble(CLI::App& app, AssembleOptions& options);

// Each returns an exit code (app/exit_codes.h).
int run_chunks(ChunksOptions& options);
int run_farm_slurm(FarmSlurmOptions& options, const std::string& xanim_binary);
int run_farm_submit(const FarmSubmitOptions& options);
int run_farm_status(const FarmStatusOptions& options);
int run_assemble(AssembleOptions& options);

}  // namespace xanim::app
