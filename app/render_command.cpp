// SPDX-License-Identifier: MIT
#include "app/render_command.h"

#include <atomic>
#include <csignal>
#include <cstdio>

#include "app/cli_parse.h"
#include "app/error_report.h"
#include "app/exit_codes.h"
#include "app/progress.h"
#include "scenes/pipeline/command_job.h"

namespace xanim::app {
namespace {

// Set by SIGINT/SIGTERM; the job stops before its next frame.
std::atomic<bool> g_cancel{false};

extern "C" void on_signal(int signal_number) {
  g_cancel.store(true);
  // A second signal ends the process the default way.
  std::signal(signal_number, SIG_DFL);
}

void print_pixel(const scenes::pipeline::PixelReport& r, const scenes::pipeline::RenderJob& job) {
  std::printf("pixel %d,%d of frame %ld (%dx%d, %d spp)\n", r.x, r.y, r.frame, job.settings.width,
              job.settings.height, job.settings.spp);
  std::printf("camera from (%g, %g, %g) to (%g, %g, %g) up (%g, %g, %g) fov %g\n", r.camera.from.x,
              r.camera.from.y, r.camera.from.z, r.camera.to.x, r.camera.to.y, r.camera.to.z,
              r.camera.up.x, r.camera.up.y, r.camera.up.z, r.camera.vertical_fov_deg);
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const render::SampleTrace& s = r.samples[i];
    std::printf("sample %zu: at (%.4f, %.4f) dir (%.5f, %.5f, %.5f) rgba (%.6g, %.6g, %.6g, %.6g) ",
                i, s.position.x, s.position.y, s.direction.x, s.direction.y, s.direction.z,
                s.rgba.r, s.rgba.g, s.rgba.b, s.rgba.a);
    if (s.id == render::kNoInstanceId) {
      std::printf("miss\n");
    } else {
      std::printf("depth %.6g frame %u\n", s.depth, s.id);
    }
  }
  std::printf("pixel rgba (%.6g, %.6g, %.6g, %.6g)\n", r.rgba.r, r.rgba.g, r.rgba.b, r.rgba.a);
}

CLI::Option* add_page_outputs(CLI::App* sub, RenderOptions& o) {
  return sub
      ->add_option("--outputs", o.page_outputs,
                   "outputs (animated frame names) whose S, R and T the page plots over time")
      ->delimiter(',');
}

}  // namespace

void setup_render(CLI::App& app, RenderOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "render", "Render a model's animation to an OpenEXR sequence (Embree ray tracer)");
  add_render_flags(sub, o);
  CLI::Option* page = sub->add_option(
      "--page", o.page,
      "also write the behaviour page: DIR/index.html with the frames, the controller's state "
      "at each, the timeline plot and the model's tables (implies --png)");
  add_page_outputs(sub, o)->needs(page);
}

void setup_page(CLI::App& app, RenderOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "page",
      "Render a model's animation and write its behaviour page (DIR/index.html): the frames "
      "with a scrubber, the controller's state at each frame, the timeline plot, the tables");
  o.frames_in_page = true;
  o.verb = "page";
  add_render_flags(sub, o);
  sub->add_option("-o,--output-dir", o.page, "the page's folder (frames go to DIR/frames/)")
      ->required();
  add_page_outputs(sub, o);
  sub->add_flag("--split", o.split,
                "add the range editor (Lab 10.2): mark clip ranges on the frames (i / o), loop "
                "them, and get the `xanim split` command and the ranges.json `split --ranges` "
                "takes; for a model's set (--set when it has several), not a scene file");
}

int run_render(RenderOptions& o) {
  auto command = scenes::pipeline::resolve_command_job(command_request(o));
  if (!command) return report_error(o.verb, command.error());
  const scenes::pipeline::RenderJob& job = command->job;
  if (!o.pixel.empty()) {
    const auto xy = *parse_pixel(o.pixel);  // validated
    Progress progress(/*quiet=*/true);
    auto report = scenes::pipeline::trace_job_pixel(job, xy[0], xy[1], &progress);
    if (!report) return report_error(o.verb, report.error());
    print_pixel(*report, job);
    return kExitOk;
  }

  g_cancel.store(false);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  Progress progress(o.quiet);
  auto summary = scenes::pipeline::run_render_job(job, &progress, &g_cancel);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  progress.finish();
  if (!summary) return report_error(o.verb, summary.error());
  auto files = scenes::pipeline::finish_command_job(*command, *summary);
  if (!files) return report_error(o.verb, files.error());
  if (files->page && !o.quiet) {
    std::printf("page: %s (%zu frames, %zu images)\n", files->page->index_html.c_str(),
                files->page->frames, files->page->images);
  }
  if (!o.quiet) {
    const scenes::pipeline::JobSummary& s = *summary;
    const double mrays = s.render_s > 0 ? static_cast<double>(s.rays) / s.render_s * 1e-6 : 0;
    std::printf("rendered %ld frames, skipped %ld, in %.3f s (render %.3f s, %.1f Mrays/s) -> %s\n",
                s.rendered, s.skipped, s.wall_s, s.render_s, mrays, job.output.pattern.c_str());
  }
  return kExitOk;
}

}  // namespace xanim::app
