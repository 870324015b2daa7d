// SPDX-License-Identifier: MIT
// `xanim gallery DIR|FILE… -o OUT [--glob P]… [--sets all|default|NAME,…] [--pages] [-j N]
// [--file-timeout S] [--compare OTHER] [--quiet] [render flags]`: a preview movie per animation
// set, a poster and a contact sheet of every .X file under the folders, OUT/index.html and
// OUT/gallery.json (scenes/gallery/). Render flags go to every file's render as they are given.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/render_flags.h"

namespace xanim::app {

struct GalleryOptions {
  std::vector<std::string> inputs;  // folders and files
  std::string out;                  // -o: the gallery's folder
  std::vector<std::string> globs;
  std::vector<std::string> sets{"all"};  // "all", "default" or set names
  bool pages = false;
  int jobs = 1;
  double file_timeout_s = 600;
  std::string compare;  // --compare OTHER: a folder or file rendered beside the input, same camera
  long farm_task = -1;  // --farm-task I: file I of OUT/farm/files.json alone
  bool farm_assemble = false;  // --farm-assemble: the index from the entries, nothing rendered
  RenderOptions render;        // the render flags given (validated by their own parser)
  // The options add_render_flags made, in order: those given are passed on.
  std::vector<const CLI::Option*> render_flag_options;
};

void setup_gallery(CLI::App& app, GalleryOptions& options);

// Returns an exit code (app/exit_codes.h): 0 every file ok (warnings allowed), 1 some file
// failed, 2 bad command line, 3 no file found or an input missing, 4 OUT not writable,
// 5 interrupted. `xanim_binary` is the program each file's work runs (this one).
int run_gallery(GalleryOptions& options, const std::string& xanim_binary);

// `xanim farm slurm --gallery OUT DIR|FILE… [gallery and render flags]`: `args` are the gallery's
// arguments (the inputs, the flags), submitted as one array task per file and an index job
// (scenes/gallery/gallery_farm.h). Returns an exit code.
struct GalleryFarmOptions {
  std::string out;
  std::vector<std::string> args;
  int cpus_per_task = 1;
  long max_running = 0;
  std::string partition, time_limit, memory, account, qos;
  bool dry_run = false;
};
int run_gallery_farm(const GalleryFarmOptions& options, const std::string& xanim_binary);

}  // namespace xanim::app
