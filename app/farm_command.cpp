// SPDX-License-Identifier: MIT
#include "app/farm_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "app/cli_parse.h"
#include "app/error_report.h"
#include "app/exit_codes.h"
#include "app/gallery_command.h"
#include "app/render_command.h"
#include "scenes/farm/chunks.h"
#include "scenes/farm/farm_job.h"
#include "scenes/farm/farm_status.h"
#include "scenes/farm/slurm.h"
#include "scenes/pipeline/render_job.h"

namespace xanim::app {
namespace {

namespace fs = std::filesystem;

// Parses `args` (the model first, then render flags) as `xanim render` would, into `o`: a usage
// error with CLI11's message when it would not take them.
Expected<void> parse_render_args(const std::string& verb, const std::vector<std::string>& args,
                                 RenderOptions& o) {
  CLI::App parser{"xanim " + verb + " (render flags)"};
  add_render_flags(&parser, o);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    parser.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return unexpected(e.what(), ErrorKind::usage);
  }
  o.verb = verb;
  return ok();
}

// The job of `o` and the frames it renders (its --frames, else the shot), the model loaded.
Expected<std::pair<scenes::pipeline::CommandJob, scenes::pipeline::JobPlan>> shot_of(
    const RenderOptions& o) {
  auto command = scenes::pipeline::resolve_command_job(command_request(o));
  if (!command) return unexpected(command.error());
  auto plan = scenes::pipeline::plan_frame_range(command->job);
  if (!plan) return unexpected(plan.error());
  return std::pair{std::move(*command), std::move(*plan)};
}

void print_submission(const scenes::farm::FarmPlan& plan, const scenes::farm::Submission& s) {
  const scenes::playback::FrameRange& f = plan.request.frames;
  std::printf("render array job %s (%zu chunks of %ld frames, frames %ld-%ld)\n",
              s.render_job.c_str(), plan.chunks.size(), plan.request.chunk_size, f.first, f.last);
  std::printf("assembly job %s (after the array succeeds)\n", s.assemble_job.c_str());
  std::printf("status: xanim farm status %s\n", plan.job_folder().c_str());
}

CLI::Option* add_chunk_flag(CLI::App* sub, long& chunk) {
  return sub->add_option("--chunk", chunk, "frames per chunk (the last chunk may be shorter)")
      ->check(CLI::Range(1L, 1000000000L));
}

}  // namespace

void setup_chunks(CLI::App& app, ChunksOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "chunks", "Print the shot's frame ranges for a batch engine, one 'A-B' per line (or --json)");
  add_render_flags(sub, o.render);
  add_chunk_flag(sub, o.chunk)->required();
  sub->add_flag("--json", o.json, "print the chunks as JSON");
}

int run_chunks(ChunksOptions& o) {
  o.render.verb = "chunks";
  auto shot = shot_of(o.render);
  if (!shot) return report_error("chunks", shot.error());
  const scenes::playback::FrameRange frames = shot->second.frames;
  auto chunks = scenes::farm::make_chunks(frames, o.chunk);
  if (!chunks) return report_error("chunks", chunks.error());
  const std::string text = o.json ? scenes::farm::chunks_json(frames, o.chunk, *chunks)
                                  : scenes::farm::chunks_text(*chunks);
  std::fputs(text.c_str(), stdout);
  return kExitOk;
}

void setup_farm(CLI::App& app, FarmSlurmOptions& s, FarmSubmitOptions& sub, FarmStatusOptions& st) {
  CLI::App* farm = app.add_subcommand("farm", "Render a shot on a batch system in chunks");
  farm->require_subcommand(1);

  CLI::App* slurm = farm->add_subcommand(
      "slurm",
      "Submit the shot to Slurm: one job array of chunks (task id = chunk index) and an "
      "assembly job that runs after all of them succeeded");
  add_model_argument(slurm, s.render.model, "model", kModelHelp);
  // Required for a shot (checked in run_farm_slurm); a gallery has no chunks.
  CLI::Option* chunk = add_chunk_flag(slurm, s.chunk);
  slurm
      ->add_option("--gallery", s.gallery,
                   "submit `xanim gallery` instead: the gallery's folder; the model and the "
                   "further arguments are its inputs and flags; one array task per file and "
                   "an index job")
      ->excludes(chunk);
  slurm->add_option("--partition", s.partition, "Slurm partition (default: the cluster's)");
  slurm->add_option("--cpus-per-task", s.cpus_per_task, "CPUs per task, also its --threads")
      ->check(CLI::Range(1, 1024));
  slurm->add_option("--max-running", s.max_running, "at most this many tasks at once (0: no cap)")
      ->check(CLI::Range(0L, 1000000L));
  slurm->add_option("--time", s.time_limit,
                    "time limit of every job (sbatch --time: minutes, H:M:S, D-H:M, ...)");
  slurm->add_option("--mem", s.memory, "memory of every job (sbatch --mem: 4G, 500M, ...)");
  slurm->add_option("--account", s.account, "account to charge (sbatch --account)");
  slurm->add_option("--qos", s.qos, "quality of service (sbatch --qos)");
  slurm
      ->add_option("--sbatch-arg", s.sbatch_args,
                   "a further sbatch option for every job, as --sbatch-arg=--name=value "
                   "(repeatable; long form, no line breaks)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  CLI::Option* dry =
      slurm->add_flag("--dry-run", s.dry_run, "print the batch scripts; write and submit nothing");
  slurm
      ->add_option("--write-only", s.write_only,
                   "write the scripts and farm.json into this folder to edit and submit later "
                   "(xanim farm submit DIR); submit nothing")
      ->excludes(dry);
  // Everything else is a render flag, checked below by the render command's own parser.
  slurm->allow_extras();
  slurm->footer(
      "Render flags (see `xanim render --help`) go to every task; --preview, --contact-sheet, "
      "--tiles, --tile-size, --page and --outputs go to the assembly job. Exit 6 when sbatch "
      "refuses the submission.");

  CLI::App* submit = farm->add_subcommand(
      "submit",
      "Submit a folder written by `farm slurm --write-only DIR` as its scripts are, and record "
      "the jobs in its farm.json");
  submit->add_option("folder", sub.folder, "the folder given to --write-only (or OUTDIR)")
      ->required();

  CLI::App* status = farm->add_subcommand(
      "status", "Report a farm job's chunks from the frames on disk and from Slurm");
  status
      ->add_option("outdir", st.out_dir,
                   "the folder of the frames (it holds farm/farm.json), or a --write-only folder")
      ->required();
  status->add_flag("--json", st.json, "print the status as JSON");
  status->add_flag("--all", st.every_chunk, "list every chunk, not only those not done");
  status->add_flag("--resubmit", st.resubmit,
                   "submit the failed and missing chunks again (the assembly job follows them)");
}

int run_farm_slurm(FarmSlurmOptions& o, const std::string& xanim_binary) {
  const std::string verb = "farm slurm";
  if (!o.gallery.empty()) {
    if (!o.write_only.empty() || !o.sbatch_args.empty()) {
      return report_error(verb, Error("--write-only and --sbatch-arg are for a shot, not with "
                                      "--gallery",
                                      ErrorKind::usage));
    }
    GalleryFarmOptions g;
    g.out = o.gallery;
    g.args = {o.render.model};
    g.args.insert(g.args.end(), o.raw.begin(), o.raw.end());
    g.cpus_per_task = o.cpus_per_task;
    g.max_running = o.max_running;
    g.partition = o.partition;
    g.time_limit = o.time_limit;
    g.memory = o.memory;
    g.account = o.account;
    g.qos = o.qos;
    g.dry_run = o.dry_run;
    return run_gallery_farm(g, xanim_binary);
  }
  if (o.chunk <= 0) return report_error(verb, Error("--chunk is required", ErrorKind::usage));
  // The tasks' flags, the shot's and the assembly's, sorted out of the raw render flags.
  const scenes::farm::RenderArgs sorted = scenes::farm::sort_render_args(o.raw);
  // The whole command line must be one `xanim render` would take. The input is made absolute
  // as the tasks get it, so that the job's frame identity is theirs.
  std::error_code ec;
  const std::string input = fs::absolute(o.render.model, ec).lexically_normal().string();
  std::vector<std::string> all = {input};
  all.insert(all.end(), o.raw.begin(), o.raw.end());
  RenderOptions checked;
  if (auto parsed = parse_render_args(verb, all, checked); !parsed) {
    return report_error(verb, parsed.error());
  }
  auto job_and_shot = shot_of(checked);
  if (!job_and_shot) return report_error(verb, job_and_shot.error());
  const scenes::pipeline::CommandJob& command = job_and_shot->first;
  const scenes::pipeline::JobPlan& shot = job_and_shot->second;

  scenes::farm::FarmRequest request;
  request.xanim = xanim_binary;
  request.input = input;
  request.render_args = sorted.task;
  request.out = command.job.output.pattern;
  request.frames = shot.frames;
  request.chunk_size = o.chunk;
  request.partition = o.partition;
  request.cpus_per_task = o.cpus_per_task;
  request.max_running = o.max_running;
  request.time_limit = o.time_limit;
  request.memory = o.memory;
  request.account = o.account;
  request.qos = o.qos;
  request.sbatch_args = o.sbatch_args;
  request.assemble_args = sorted.assembly;
  request.frame_identity = scenes::pipeline::frame_identity(command.job, shot);
  request.farm_dir = o.write_only;
  auto plan = scenes::farm::plan_farm(std::move(request));
  if (!plan) return report_error(verb, plan.error());
  // More chunks than the cluster takes are refused before anything is written or submitted.
  const scenes::farm::SlurmTools tools;
  if (auto limit = scenes::farm::query_max_array_size(tools); limit) {
    if (auto fits = scenes::farm::check_array_size(*plan, *limit); !fits) {
      return report_error(verb, fits.error());
    }
  } else if (o.dry_run || !o.write_only.empty()) {
    print_note(verb, "the " + std::to_string(plan->chunks.size()) +
                         " array tasks were not checked against the cluster's MaxArraySize (" +
                         to_string(limit.error()) + ")");
  }
  if (o.dry_run) {
    std::printf("# %s\n%s\n# %s\n%s", plan->render_script_path().c_str(),
                scenes::farm::render_script(*plan).c_str(), plan->assemble_script_path().c_str(),
                scenes::farm::assemble_script(*plan).c_str());
    return kExitOk;
  }
  auto state = scenes::farm::write_farm_files(*plan);
  if (!state) return report_error(verb, state.error());
  if (!o.write_only.empty()) {
    const std::vector<std::string> commands = scenes::farm::sbatch_commands(*plan);
    std::printf(
        "wrote %s, assemble.sbatch, submit.sh and farm.json (%zu chunks of %ld frames, frames "
        "%ld-%ld); nothing was submitted\n"
        "submit them as they are then (edit the .sbatch files first if you like) with\n"
        "  %s farm submit %s\n"
        "(or run %s), which runs\n"
        "  %s    -> JOB\n"
        "  %s\n"
        "and records the jobs in farm.json for `xanim farm status %s`\n",
        plan->render_script_path().c_str(), plan->chunks.size(), o.chunk, shot.frames.first,
        shot.frames.last, xanim_binary.c_str(), plan->job_folder().c_str(),
        plan->submit_script_path().c_str(), commands[0].c_str(), commands[1].c_str(),
        plan->job_folder().c_str());
    return kExitOk;
  }
  auto submitted = scenes::farm::submit_farm(*state, tools);
  if (!submitted) return report_error(verb, submitted.error());
  print_submission(*plan, *submitted);
  return kExitOk;
}

int run_farm_submit(const FarmSubmitOptions& o) {
  auto state = scenes::farm::load_farm(o.folder);
  if (!state) return report_error("farm submit", state.error());
  const scenes::farm::SlurmTools tools;
  auto submitted = scenes::farm::submit_farm(*state, tools);
  if (!submitted) return report_error("farm submit", submitted.error());
  print_submission(state->plan, *submitted);
  return kExitOk;
}

int run_farm_status(const FarmStatusOptions& o) {
  auto state = scenes::farm::load_farm(o.out_dir);
  if (!state) return report_error("farm status", state.error());
  const scenes::farm::SlurmTools tools;
  const scenes::farm::FarmStatus status = scenes::farm::farm_status(*state, &tools);
  const std::string report =
      o.json ? scenes::farm::status_json(status) : scenes::farm::status_text(status, o.every_chunk);
  std::fputs(report.c_str(), stdout);
  if (o.resubmit) {
    auto again = scenes::farm::resubmit_failed(*state, status, tools);
    if (!again) return report_error("farm status", again.error());
    std::printf("resubmitted %zu chunks as job %s; assembly job %s\n", again->chunks.size(),
                again->render_job.c_str(), again->assemble_job.c_str());
  }
  return kExitOk;
}

void setup_assemble(CLI::App& app, AssembleOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "assemble",
      "Build a shot's timeline.json and previews (movies, contact sheet, behaviour page) from "
      "frames already rendered, e.g. by a farm; nothing is rendered");
  sub->add_option("outdir", o.out_dir, "the folder of the frames (it holds farm/farm.json)")
      ->required();
  RenderOptions& r = o.outputs;
  sub->add_option_function<std::vector<std::string>>(
         "--preview",
         [&r](const std::vector<std::string>& movies) {
           if (!r.flags.previews) r.flags.previews.emplace();
           r.flags.previews->insert(r.flags.previews->end(), movies.begin(), movies.end());
         },
         "a preview movie of the shot: F.mp4 or F.gif; repeat for both")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  CLI::Option* sheet =
      sub->add_option("--contact-sheet", r.contact_sheet, "a PNG grid of frames of the shot");
  sub->add_option("--tiles", r.sheet.tiles, "frames on the contact sheet, at most")
      ->check(CLI::Range(1, scenes::pipeline::kMaxSheetTiles))
      ->needs(sheet);
  sub->add_option("--tile-size", r.sheet.tile_width, "contact sheet tile width in pixels")
      ->check(CLI::Range(16, render::kMaxSheetTileWidth))
      ->needs(sheet);
  CLI::Option* page = sub->add_option("--page", r.page, "the behaviour page's folder");
  sub->add_option("--outputs", r.page_outputs, "outputs whose S, R and T the page plots")
      ->delimiter(',')
      ->needs(page);
  sub->add_flag("--quiet,-q", r.quiet, "no progress output");
}

int run_assemble(AssembleOptions& o) {
  auto state = scenes::farm::load_farm(o.out_dir);
  if (!state) {
    Error e = std::move(state).error();
    e.message +=
        " (assemble works on a farm job's folder; for a render on one machine, run the "
        "same `xanim render` again with --skip-existing)";
    e.kind = ErrorKind::input;
    return report_error("assemble", e);
  }
  const scenes::farm::FarmRequest& request = state->plan.request;
  // Every frame first, so a damaged file or another job's frame is named before anything is
  // written.
  if (auto whole = scenes::farm::check_assembly(*state, o.out_dir); !whole) {
    return report_error("assemble", whole.error());
  }
  // The render of the whole shot as the tasks ran it, turned into an assembly: every frame is
  // read back, none rendered.
  std::vector<std::string> args = {request.input.string()};
  args.insert(args.end(), request.render_args.begin(), request.render_args.end());
  args.insert(args.end(),
              {"--out", request.out, "--frames",
               std::to_string(request.frames.first) + "-" + std::to_string(request.frames.last)});
  RenderOptions r;
  if (auto parsed = parse_render_args("assemble", args, r); !parsed) {
    return report_error("assemble", parsed.error());
  }
  r.flags.previews = o.outputs.flags.previews;
  r.contact_sheet = o.outputs.contact_sheet;
  r.sheet = o.outputs.sheet;
  r.page = o.outputs.page;
  r.page_outputs = o.outputs.page_outputs;
  r.quiet = r.quiet || o.outputs.quiet;
  r.assemble_only = true;
  return run_render(r);
}

}  // namespace xanim::app
