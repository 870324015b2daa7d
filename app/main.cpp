// SPDX-License-Identifier: MIT
// xanim: the command-line tool. Each subcommand has an options struct, a CLI11 setup function
// and a run function; main only dispatches and is the one place that exits. Exit codes:
// app/exit_codes.h.
#include "app/cli_docs.h"
#include "app/demo_command.h"
#include "app/error_report.h"
#include "app/exit_codes.h"

#if XANIM_HAVE_XFILE
#include "app/compress_command.h"
#include "app/info_command.h"
#include "app/merge_command.h"
#include "app/split_command.h"
#include "app/timeline_command.h"
#endif
#if XANIM_HAVE_RENDER
#include "app/check_command.h"
#include "app/farm_command.h"
#include "app/gallery_command.h"
#include "app/render_command.h"
#endif

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include "app/cli_parse.h"
#include "base/version.h"

int main(int argc, char** argv) {
  CLI::App app{"xanim: render and document D3DX9-style animation sequences"};
  app.require_subcommand(1);
  app.set_version_flag("--version", xanim::app::version_text,
                       "Print the version, the git revision and the libraries' versions and exit");
  xanim::app::DemoOptions demo;
  xanim::app::setup_demo(app, demo);
#if XANIM_HAVE_XFILE
  xanim::app::InfoOptions info;
  xanim::app::setup_info(app, info);
  xanim::app::SplitOptions split;
  xanim::app::setup_split(app, split);
  xanim::app::MergeOptions merge;
  xanim::app::setup_merge(app, merge);
  xanim::app::CompressOptions compress;
  xanim::app::setup_compress(app, compress);
  xanim::app::TimelineOptions timeline;
  xanim::app::setup_timeline(app, timeline);
#endif
#if XANIM_HAVE_RENDER
  xanim::app::RenderOptions render;
  xanim::app::setup_render(app, render);
  xanim::app::RenderOptions page;
  xanim::app::setup_page(app, page);
  xanim::app::ChunksOptions chunks;
  xanim::app::setup_chunks(app, chunks);
  xanim::app::FarmSlurmOptions farm_slurm;
  xanim::app::FarmSubmitOptions farm_submit;
  xanim::app::FarmStatusOptions farm_status;
  xanim::app::setup_farm(app, farm_slurm, farm_submit, farm_status);
  xanim::app::AssembleOptions assemble;
  xanim::app::setup_assemble(app, assemble);
  xanim::app::CheckOptions check;
  xanim::app::setup_check(app, check);
  xanim::app::GalleryOptions gallery;
  xanim::app::setup_gallery(app, gallery);
#endif
  xanim::app::add_doc_flags(app, xanim::version_string());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError& e) {
    // An argument nobody takes: usually a mistyped command or flag. Name the nearest one.
    const CLI::App* where = &app;
    for (const CLI::App* sub : app.get_subcommands()) where = sub;
    // CLI11 lists them after the colon, separated by spaces; hint at the first flag among them,
    // else the first word.
    const std::string what = e.what();
    std::istringstream listed(
        what.substr(what.find(':') == std::string::npos ? 0 : what.find(':') + 1));
    std::string word, extra;
    while (listed >> word) {
      if (extra.empty() || (word.starts_with("-") && !extra.starts_with("-"))) extra = word;
    }
    std::fprintf(stderr, "%s%s\n", e.what(), xanim::app::did_you_mean(*where, extra).c_str());
    return xanim::app::kExitUsage;
  } catch (const CLI::RequiredError& e) {
    // `xanim rendr`: no subcommand matched, and the word is near one.
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
      const std::string hint = xanim::app::did_you_mean(app, argv[1]);
      if (!hint.empty()) {
        return xanim::app::report_error(
            "", xanim::Error("unknown command '" + std::string(argv[1]) + "'" + hint,
                             xanim::ErrorKind::usage));
      }
    }
    return app.exit(e) == 0 ? xanim::app::kExitOk : xanim::app::kExitUsage;
  } catch (const CLI::ParseError& e) {
    // Help and version requests exit 0; every other parse error is a usage error.
    return app.exit(e) == 0 ? xanim::app::kExitOk : xanim::app::kExitUsage;
  }
  if (app.got_subcommand("demo")) return xanim::app::run_demo(demo);
#if XANIM_HAVE_XFILE
  if (app.got_subcommand("info")) return xanim::app::run_info(info);
  if (app.got_subcommand("split")) return xanim::app::run_split(split);
  if (app.got_subcommand("merge")) return xanim::app::run_merge(merge);
  if (app.got_subcommand("compress")) return xanim::app::run_compress(compress);
  if (app.got_subcommand("timeline")) return xanim::app::run_timeline(timeline);
#endif
#if XANIM_HAVE_RENDER
  if (app.got_subcommand("render")) return xanim::app::run_render(render);
  if (app.got_subcommand("page")) return xanim::app::run_render(page);
  if (app.got_subcommand("chunks")) return xanim::app::run_chunks(chunks);
  if (app.got_subcommand("assemble")) return xanim::app::run_assemble(assemble);
  if (app.got_subcommand("check")) return xanim::app::run_check(check);
  if (app.got_subcommand("gallery")) {
    // Each file's work runs this very binary.
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    return xanim::app::run_gallery(gallery, ec ? std::string(argv[0]) : self.string());
  }
  if (CLI::App* farm = app.get_subcommand("farm"); farm->parsed()) {
    if (CLI::App* slurm = farm->get_subcommand("slurm"); slurm->parsed()) {
      farm_slurm.raw = slurm->remaining();
      // The tasks run this very binary.
      std::error_code ec;
      const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
      return xanim::app::run_farm_slurm(farm_slurm, ec ? std::string(argv[0]) : self.string());
    }
    if (farm->get_subcommand("submit")->parsed()) return xanim::app::run_farm_submit(farm_submit);
    return xanim::app::run_farm_status(farm_status);
  }
#endif
  return xanim::app::kExitUsage;
}
