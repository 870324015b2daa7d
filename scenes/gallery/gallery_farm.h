// SPDX-License-Identifier: MIT
//
// A gallery on Slurm (`xanim farm slurm --gallery OUT DIR|FILE…`): one array task per file and
// an assembly job that writes the index once every task succeeded, as scenes/farm/ does for a
// shot's chunks. The files are found once, at submission, and listed in OUT/farm/files.json; a
// task's id is its file's index there.
//
//   OUT/farm/gallery.sbatch    sbatch --array=0-(N-1)[%K]: `xanim gallery ARGS --farm-task ID`
//                              (one file's work, its entry.json; exit 0 whatever the file's
//                              outcome, which the entry records, so one bad file never keeps the
//                              index from being written)
//   OUT/farm/index.sbatch      sbatch --dependency=afterok:<array>: `xanim gallery ARGS
//                              --farm-assemble` (index.html and gallery.json from the entries)
//   OUT/farm/files.json        the files, in task order
//   OUT/farm/logs/             gallery-<array>_<task>.log, index-<job>.log
//
// OUT, the inputs and the xanim binary must be on storage every node sees, at the same paths.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "base/expected.h"
#include "scenes/farm/slurm.h"
#include "scenes/gallery/gallery_files.h"

namespace xanim::scenes::gallery {

struct GalleryFarmRequest {
  std::string xanim;                   // absolute path of the program the jobs run
  std::filesystem::path out;           // the gallery's folder (absolute)
  std::vector<std::string> arguments;  // `xanim gallery`'s arguments (inputs, -o, flags), absolute
  std::vector<GalleryFile> files;      // found at submission
  std::filesystem::path chdir;         // the jobs' working folder
  int cpus_per_task = 1;               // each task's --cpus-per-task (and its renders' threads)
  long max_running = 0;                // %K; 0 = no cap
  std::string partition, time_limit, memory, account, qos;  // "" = the cluster's
};

// The two scripts (checked: a value sbatch cannot take is a usage error naming it).
Expected<std::string> gallery_task_script(const GalleryFarmRequest& request);
Expected<std::string> gallery_index_script(const GalleryFarmRequest& request);

// OUT/farm/files.json of `files` and back (an input error naming the file when it is missing or
// not one).
Expected<void> write_farm_files(const std::filesystem::path& out,
                                const std::vector<GalleryFile>& files);
Expected<std::vector<GalleryFile>> read_farm_files(const std::filesystem::path& out);

struct GallerySubmission {
  std::string array_job, index_job;
};

// Writes files.json and both scripts, creates logs/, and submits the array and the index job
// (external errors when sbatch fails: the message says whether the array was submitted).
Expected<GallerySubmission> submit_gallery(const GalleryFarmRequest& request,
                                           const farm::SlurmTools& tools = {});

}  // namespace xanim::scenes::gallery
