// SPDX-License-Identifier: MIT
#include "app/render_command.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include <unistd.h>

#include "anim/xfile/info.h"
#include "anim/xfile/loader.h"
#include "app/cli_parse.h"
#include "app/exit_codes.h"
#include "scenes/file/scene_setup.h"
#include "scenes/file/timeline.h"
#include "scenes/page/page_writer.h"
#include "scenes/pipeline/job_outputs.h"
#include "scenes/pipeline/scene_render.h"

namespace xanim::app {
namespace {

using Clock = std::chrono::steady_clock;

// Set by SIGINT/SIGTERM; the job stops before its next frame.
std::atomic<bool> g_cancel{false};

extern "C" void on_signal(int signal_number) {
  g_cancel.store(true);
  // A second signal ends the process the default way.
  std::signal(signal_number, SIG_DFL);
}

glm::vec3 vec3_of(const std::string& text) {
  const auto v = *parse_floats<3>(text);  // checked by the validator
  return {v[0], v[1], v[2]};
}

std::string clock(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

// Progress: a redrawn bar on a terminal, one plain line per frame otherwise.
class Progress : public scenes::JobObserver {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), terminal_(::isatty(STDOUT_FILENO) == 1) {}

  void on_warning(const std::string& message) override {
    ++warnings_;
    if (warnings_ <= kMaxWarnings) {
      end_bar();
      std::fprintf(stderr, "warning: %s\n", message.c_str());
    }
  }

  void on_plan(const scenes::JobPlan& plan) override {
    start_ = Clock::now();
    if (quiet_) return;
    std::printf("rendering frames %ld-%ld (%ld frames), %zu meshes (%zu skinned)%s%s\n",
                plan.frames.first, plan.frames.last, plan.frames.count(), plan.meshes,
                plan.skinned_meshes, plan.animated ? ", set " : ", no animation",
                plan.animated ? (plan.set_name.empty() ? "(unnamed)" : plan.set_name.c_str()) : "");
    std::fflush(stdout);
  }

  void on_frame(const scenes::FrameReport& r) override {
    rays_ += r.rays;
    render_s_ += r.render_s;
    if (!r.skipped) ++rendered_;
    if (quiet_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double mrays = render_s_ > 0 ? static_cast<double>(rays_) / render_s_ * 1e-6 : 0.0;
    const long done = r.index + 1;
    if (terminal_) {
      const double eta = rendered_ > 0 ? elapsed / done * static_cast<double>(r.count - done) : 0;
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(kWidth * done / r.count);
      std::printf("\r[%.*s%.*s] %ld/%ld frames  elapsed %s  ETA %s  %.1f Mrays/s ", filled,
                  "##############################", kWidth - filled,
                  "..............................", done, r.count, clock(elapsed).c_str(),
                  clock(eta).c_str(), mrays);
      std::fflush(stdout);
      bar_open_ = true;
      if (done == r.count) end_bar();
    } else if (r.skipped) {
      std::printf("frame %ld (%ld/%ld) t=%.4fs: exists, skipped %s\n", r.frame, done, r.count,
                  r.time_s, r.path.c_str());
    } else {
      const double frame_mrays =
          r.render_s > 0 ? static_cast<double>(r.rays) / r.render_s * 1e-6 : 0;
      std::printf("frame %ld (%ld/%ld) t=%.4fs: render %.3fs, %.1f Mrays/s -> %s\n", r.frame, done,
                  r.count, r.time_s, r.render_s, frame_mrays, r.path.c_str());
    }
    if (!terminal_) std::fflush(stdout);
  }

  void end_bar() {
    if (bar_open_) std::printf("\n");
    bar_open_ = false;
    std::fflush(stdout);
  }

  // Ends the bar and reports the warnings that were not shown.
  void finish() {
    end_bar();
    if (warnings_ > kMaxWarnings) {
      std::fprintf(stderr, "warning: ... and %zu more warnings\n", warnings_ - kMaxWarnings);
    }
  }

 private:
  static constexpr std::size_t kMaxWarnings = 20;
  bool quiet_;
  bool terminal_;
  bool bar_open_ = false;
  std::size_t warnings_ = 0;
  Clock::time_point start_ = Clock::now();
  uint64_t rays_ = 0;
  double render_s_ = 0;
  long rendered_ = 0;
};

int run_pixel(const RenderOptions& o, const scenes::RenderJob& job) {
  const auto xy = *parse_pixel(o.pixel);
  Progress progress(/*quiet=*/true);
  auto report = scenes::trace_job_pixel(job, xy[0], xy[1], &progress);
  if (!report) {
    std::fprintf(stderr, "xanim render: %s\n", report.error().message.c_str());
    return exit_for(report.error().kind);
  }
  const scenes::PixelReport& r = *report;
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
  return kExitOk;
}

// An option whose value goes straight into an optional field: not given, the field stays unset.
template <typename T>
CLI::Option* add_optional(CLI::App* sub, const std::string& name, std::optional<T>& field,
                          const std::string& help) {
  return sub->add_option_function<T>(
      name, [&field](const T& value) { field = value; }, help);
}

// The same for a vector flag given as text ("X,Y,Z"), checked by its validator first.
CLI::Option* add_vec3(CLI::App* sub, const std::string& name, std::optional<glm::vec3>& field,
                      const std::string& help, const std::string& what) {
  return sub
      ->add_option_function<std::string>(
          name, [&field](const std::string& text) { field = vec3_of(text); }, help)
      ->check(floats_validator(3, what));
}

CLI::Option* add_bool_flag(CLI::App* sub, const std::string& name, std::optional<bool>& field,
                           const std::string& help) {
  return sub->add_flag_function(
      name, [&field](std::int64_t /*count*/) { field = true; }, help);
}

}  // namespace

namespace {

// The flags `render` and `page` share.
void add_render_flags(CLI::App* sub, RenderOptions& o) {
  scenes::JobOverrides& f = o.flags;
  const scenes::RenderJob defaults;
  auto text = [](auto value) {
    std::ostringstream out;
    out << value;
    return out.str();
  };
  sub->add_option("model", o.model, "the .X file, or a scene file (.json)")->required();
  add_optional(sub, "--set", f.set,
               "play this animation set alone on track 0 (default: the file's controller as "
               "loaded)");
  add_optional(sub, "--ticks-per-second", f.ticks_per_second,
               "override every set's ticks per second")
      ->check(positive_finite_validator());
  add_optional(sub, "--fps", f.fps, "frames per second of the timeline")
      ->check(positive_finite_validator())
      ->default_str(text(defaults.timeline.fps));
  add_optional(sub, "--start", f.start_s, "time of frame 0 in seconds")
      ->check(CLI::NonNegativeNumber)
      ->check(finite_validator())
      ->default_str(text(defaults.timeline.start_s));
  auto range_check = CLI::Validator(
      [](std::string& v) -> std::string {
        auto r = scenes::parse_frame_range(v);
        return r ? std::string() : r.error().message;
      },
      "A-B");
  auto add_range = [&](const std::string& name, std::optional<scenes::FrameRange>& field,
                       const std::string& help) {
    return sub
        ->add_option_function<std::string>(
            name, [&field](const std::string& v) { field = *scenes::parse_frame_range(v); }, help)
        ->check(range_check);
  };
  CLI::Option* frames = add_range("--frames", f.frames,
                                  "frames to render, inclusive (A-B or A); earlier frames are "
                                  "simulated, not rendered");
  CLI::Option* duration =
      add_optional(sub, "--duration", f.duration_s,
                   "render frames 0 .. round(S * fps) - 1 (default: one period of the playing set)")
          ->check(positive_finite_validator());
  frames->excludes(duration);
  add_range("--framing", f.framing,
            "frames whose bound frames the automatic camera and over which the turntable turns "
            "(default: the rendered frames; give the whole shot when rendering chunks)");
  sub->add_option_function<std::string>(
         "--size",
         [&f](const std::string& v) {
           const auto size = *parse_size(v);
           f.width = size[0];
           f.height = size[1];
         },
         "image size WxH")
      ->check(size_validator())
      ->default_str(text(defaults.settings.width) + "x" + text(defaults.settings.height));
  add_optional(sub, "--spp", f.spp, "samples per pixel (stratified)")
      ->check(CLI::Range(1, render::kMaxSpp))
      ->default_str(text(defaults.settings.spp));
  add_optional(sub, "--threads", f.threads, "render threads, 0 = all (never changes the image)")
      ->check(CLI::Range(0, 1024))
      ->default_str(text(defaults.settings.threads));
  add_optional(sub, "--seed", f.seed, "noise seed")->default_str(text(defaults.settings.seed));
  add_optional(sub, "--out", f.out,
               "output pattern; a run of # (or %04d) is the zero-padded frame number "
               "(default out/<model>.####.exr)");
  add_bool_flag(sub, "--aovs", f.aovs, "add Z, N and id (frame index) channels");
  CLI::Option* png = add_bool_flag(sub, "--png", f.png, "also write 8-bit sRGB PNGs");
  CLI::Option* preview = add_optional(sub, "--preview", f.preview_gif,
                                      "write an animated GIF of the range at the fps");
  CLI::Option* skip = add_bool_flag(sub, "--skip-existing", f.skip_existing,
                                    "keep frames whose files exist (resume a render)");

  // Camera.
  CLI::Option* from = add_vec3(sub, "--camera-from", f.camera_from,
                               "explicit camera position X,Y,Z (world)", "X,Y,Z");
  add_vec3(sub, "--camera-to", f.camera_to,
           "explicit camera target X,Y,Z (default: the centre of the bound)", "X,Y,Z")
      ->needs(from);
  add_vec3(sub, "--up", f.up, "explicit camera up vector X,Y,Z (default 0,1,0)", "X,Y,Z")
      ->needs(from);
  add_optional(sub, "--fov", f.fov_deg, "vertical field of view in degrees")
      ->check(CLI::Range(0.001f, 179.0f))
      ->default_str(text(defaults.camera.fov_deg));
  CLI::Option* turntable = add_optional(sub, "--turntable", f.turntable_deg,
                                        "degrees the automatic camera turns around the model "
                                        "over the framing range (0 = still)")
                               ->check(finite_validator());
  CLI::Option* azimuth = add_optional(sub, "--azimuth", f.azimuth_deg,
                                      "automatic camera's start azimuth (0 = front, from -Z)")
                             ->check(finite_validator());
  CLI::Option* elevation = add_optional(sub, "--elevation", f.elevation_deg,
                                        "automatic camera's elevation in degrees, in (-89, 89)")
                               ->check(CLI::Range(-88.999f, 88.999f));
  CLI::Option* margin =
      add_optional(sub, "--margin", f.margin,
                   "room around the subject at the limiting image edge, a fraction of its "
                   "projected half-size (it reaches 1/(1+F) of the way to the edge)")
          ->check(CLI::NonNegativeNumber)
          ->default_str(text(defaults.camera.margin));
  for (CLI::Option* auto_only : {turntable, azimuth, elevation, margin}) from->excludes(auto_only);
  sub->add_option_function<std::string>(
         "--up-axis", [&f](const std::string& v) { f.up_axis = *scenes::parse_up_axis(v); },
         "the model's axis that points up (" + std::string(scenes::kUpAxisValues) +
             "): the model is turned so it points up (world +Y) before framing, the ground and "
             "the turntable; +Z for Z-up exports (3ds Max)")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return scenes::parse_up_axis(v) ? std::string()
                                            : "'" + v + "' is not an axis: expected one of " +
                                                  std::string(scenes::kUpAxisValues);
          },
          "AXIS"))
      ->default_str("+Y");

  // Lighting and ground.
  sub->add_option_function<std::string>(
         "--ground",
         [&f](const std::string& v) {
           f.ground = v == "shadow"    ? render::GroundMode::shadow_catcher
                      : v == "visible" ? render::GroundMode::visible
                                       : render::GroundMode::none;
         },
         "ground plane at the bound's lowest point: none, shadow (catches shadows, otherwise "
         "transparent) or visible")
      ->check(CLI::IsMember({"none", "shadow", "visible"}))
      ->default_str("none");
  add_vec3(sub, "--key-dir", f.key_direction,
           "direction to the key light in camera space X,Y,Z (+X right, +Y up, +Z forward)",
           "X,Y,Z");
  add_vec3(sub, "--key-radiance", f.key_radiance, "key light R,G,B (>= 0)", "R,G,B");
  add_vec3(sub, "--fill-radiance", f.fill_radiance, "fill light R,G,B (>= 0)", "R,G,B");
  add_vec3(sub, "--sky", f.sky, "sky ambient R,G,B (>= 0)", "R,G,B");
  add_optional(sub, "--ao-samples", f.ao_samples,
               "ambient occlusion rays per sample (0 = unoccluded sky)")
      ->check(CLI::Range(0, render::kMaxAoSamples))
      ->default_str(text(defaults.settings.lighting.ao_samples));
  add_optional(sub, "--soft-shadow", f.key_angular_diameter_deg,
               "key light's angular diameter in degrees (0 = hard shadows)")
      ->check(CLI::Range(0.0f, render::kMaxKeyAngularDiameterDeg))
      ->default_str(text(defaults.settings.lighting.key.angular_diameter_deg));
  sub->add_option_function<std::string>(
         "--background",
         [&f](const std::string& v) {
           const auto b = *parse_floats<4>(v);
           // Given straight (unpremultiplied); the renderer takes premultiplied colour.
           f.background = glm::vec4(b[0] * b[3], b[1] * b[3], b[2] * b[3], b[3]);
         },
         "background R,G,B,A (straight alpha; default transparent)")
      ->check(floats_validator(4, "R,G,B,A"));

  CLI::Option* sheet = sub->add_option(
      "--contact-sheet", o.contact_sheet,
      "also write a PNG grid of up to 24 frames of the range, each labelled with its "
      "frame number, time and the callbacks that fired");
  CLI::Option* pixel =
      sub->add_option("--pixel", o.pixel,
                      "trace pixel X,Y of the first frame, print its samples, write nothing")
          ->check(pixel_validator());
  for (CLI::Option* output_only : {png, preview, skip, sheet}) pixel->excludes(output_only);
  sub->add_flag("--quiet,-q", o.quiet, "no progress output");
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
  add_render_flags(sub, o);
  sub->add_option("-o,--output-dir", o.page, "the page's folder (frames go to DIR/frames/)")
      ->required();
  add_page_outputs(sub, o);
}

namespace {

bool is_scene_file(const std::string& path) {
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
}

// The behaviour page of a finished render. The frame states are recorded again on a fresh set-up
// of the same scene (the path `xanim timeline --json` takes) with the job's frame loop and range,
// so the page shows exactly what `timeline --json` prints for those frames, outputs included.
int write_behaviour_page(const RenderOptions& o, const scenes::RenderJob& job,
                         const scenes::JobSummary& summary, const scenes::OutputPattern& pattern) {
  scenes::SceneOverrides overrides;
  overrides.ticks_per_second = o.flags.ticks_per_second;
  overrides.fps = job.timeline.fps;
  overrides.first_frame = summary.plan.frames.first;
  overrides.last_frame = summary.plan.frames.last;
  auto prepared = [&]() -> xanim::Expected<scenes::PreparedScene> {
    if (!is_scene_file(o.model)) return scenes::prepare_model(job.model, overrides);
    auto spec = scenes::load_scene_file(o.model);
    if (!spec) return xanim::unexpected(std::move(spec).error());
    return scenes::prepare_scene(std::move(*spec), overrides);
  }();
  if (!prepared) {
    std::fprintf(stderr, "xanim: page: %s\n", prepared.error().message.c_str());
    return kExitInput;
  }
  prepared->loop = job.timeline;
  prepared->first_frame = summary.plan.frames.first;
  prepared->last_frame = summary.plan.frames.last;
  auto timeline = scenes::record_timeline(*prepared, !o.page_outputs.empty());
  if (!timeline) {
    std::fprintf(stderr, "xanim: page: %s\n", timeline.error().message.c_str());
    return kExitInput;
  }
  for (const std::string& name : o.page_outputs) {
    if (timeline->frames.empty()) break;  // write_page refuses an empty timeline
    const std::vector<scenes::OutputSrt>& held = timeline->frames.front().outputs;
    if (std::none_of(held.begin(), held.end(),
                     [&](const scenes::OutputSrt& out) { return out.name == name; })) {
      std::string names;
      for (const scenes::OutputSrt& out : held) names += (names.empty() ? "" : ", ") + out.name;
      std::fprintf(stderr, "xanim: page: --outputs %s: the model has no output of that name (%s)\n",
                   name.c_str(), names.empty() ? "it has none" : ("it has: " + names).c_str());
      return kExitUsage;
    }
  }
  auto file_model = anim::xfile::load_file(prepared->spec.model);
  if (!file_model) {
    std::fprintf(stderr, "xanim: page: %s\n", file_model.error().message.c_str());
    return kExitInput;
  }
  const anim::xfile::InfoReport info = anim::xfile::make_info(*file_model);
  scenes::PageInput input = scenes::page_input_for(*prepared, *timeline, &info);
  for (long k = summary.plan.frames.first; k <= summary.plan.frames.last; ++k) {
    const std::filesystem::path png = pattern.png_path(k);
    if (std::filesystem::is_regular_file(png)) input.images.push_back({k, png});
  }
  if (!job.output.preview_gif.empty() && std::filesystem::is_regular_file(job.output.preview_gif)) {
    input.movie = job.output.preview_gif;
  }
  input.outputs = o.page_outputs;
  auto written = scenes::write_page(input, o.page);
  if (!written) {
    std::fprintf(stderr, "xanim: page: %s: %s\n", o.page.c_str(), written.error().message.c_str());
    return kExitOutput;
  }
  if (!o.quiet) {
    std::printf("page: %s (%zu frames, %zu images)\n", written->index_html.c_str(), written->frames,
                written->images);
  }
  return kExitOk;
}

}  // namespace

int run_render(RenderOptions& o) {
  scenes::RenderJob job;
  std::unique_ptr<scenes::SceneRender> scene;
  std::unique_ptr<scenes::TimelineHook> model_hook;
  bool out_given = o.flags.out.has_value();
  std::string default_name;
  if (is_scene_file(o.model)) {
    auto spec = scenes::load_scene_file(o.model);
    if (!spec) {
      std::fprintf(stderr, "xanim render: %s\n", spec.error().message.c_str());
      return kExitInput;
    }
    // The controller set-up needs the flags' fps and ticks too (scene_setup.h).
    scenes::SceneOverrides overrides;
    overrides.fps = o.flags.fps;
    overrides.ticks_per_second = o.flags.ticks_per_second;
    auto created = scenes::SceneRender::create(std::move(*spec), overrides);
    if (!created) {
      std::fprintf(stderr, "xanim render: %s\n", created.error().message.c_str());
      return kExitInput;
    }
    scene = std::move(*created);
    job = scene->job();
    out_given = out_given || scene->from_scene().out.has_value();
    // Neither the scene nor a flag names the output: out/<the scene's folder>.####.exr.
    default_name = std::filesystem::path(o.model).parent_path().filename().string();
    if (default_name.empty()) default_name = "scene";
  } else {
    job.model = o.model;
    default_name = std::filesystem::path(o.model).stem().string();
  }
  scenes::apply(o.flags, job);
  if (!out_given) {
    job.output.pattern =
        o.frames_in_page
            ? (std::filesystem::path(o.page) / "frames" / (default_name + ".####.exr")).string()
            : "out/" + default_name + ".####.exr";
  }
  if (!o.page.empty()) {
    if (!o.pixel.empty()) {
      std::fprintf(stderr, "xanim: --pixel writes nothing, so it cannot make a page\n");
      return kExitUsage;
    }
    // The page records the frames' states on the file's own controller or the scene's; --set
    // replaces that controller, which only a scene file can say the same way.
    if (!scene && job.set) {
      std::fprintf(stderr,
                   "xanim: the page documents the model's own controller or a scene file's; "
                   "--set cannot be combined with it (write a scene file with the set on a "
                   "track)\n");
      return kExitUsage;
    }
    job.output.png = true;
  }
  if (!scene) {
    model_hook =
        std::make_unique<scenes::TimelineHook>(nullptr, job.timeline.fps, job.timeline.start_s);
    job.hook = model_hook.get();
  }
  const scenes::TimelineHook& hook = scene ? scene->timeline_hook() : *model_hook;
  if (auto valid = scenes::validate(job); !valid) {
    std::fprintf(stderr, "xanim render: %s\n", valid.error().message.c_str());
    return kExitUsage;
  }
  if (!o.pixel.empty()) return run_pixel(o, job);

  g_cancel.store(false);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  Progress progress(o.quiet);
  auto summary = scenes::run_render_job(job, &progress, &g_cancel);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  progress.finish();
  if (!summary) {
    std::fprintf(stderr, "xanim render: %s\n", summary.error().message.c_str());
    return exit_for(summary.error().kind);
  }
  // validate() has parsed the pattern already.
  const scenes::OutputPattern pattern = *scenes::OutputPattern::parse(job.output.pattern);
  if (auto written = scenes::write_timeline_file(pattern, hook.timeline()); !written) {
    std::fprintf(stderr, "xanim render: %s\n", written.error().message.c_str());
    return kExitOutput;
  }
  if (!o.contact_sheet.empty()) {
    if (auto written = scenes::write_job_contact_sheet(o.contact_sheet, pattern, hook.timeline(),
                                                       job.settings.width);
        !written) {
      std::fprintf(stderr, "xanim render: contact sheet: %s\n", written.error().message.c_str());
      return kExitOutput;
    }
  }
  if (!o.page.empty()) {
    if (int code = write_behaviour_page(o, job, *summary, pattern); code != kExitOk) return code;
  }
  if (!o.quiet) {
    const scenes::JobSummary& s = *summary;
    const double mrays = s.render_s > 0 ? static_cast<double>(s.rays) / s.render_s * 1e-6 : 0;
    std::printf("rendered %ld frames, skipped %ld, in %.3f s (render %.3f s, %.1f Mrays/s) -> %s\n",
                s.rendered, s.skipped, s.wall_s, s.render_s, mrays, job.output.pattern.c_str());
  }
  return kExitOk;
}

}  // namespace xanim::app
