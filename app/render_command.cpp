// SPDX-License-Identifier: MIT
#include "app/render_command.h"

#include <atomic>
#include <chrono>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <unistd.h>

#include "app/cli_parse.h"
#include "app/exit_codes.h"
#include "render/contact_sheet.h"
#include "scenes/pipeline/scene_render.h"
#include "scenes/file/timeline.h"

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

// Fills the job's remaining fields from the text-valued flags (already validated).
void finish_job(RenderOptions& o) {
  scenes::RenderJob& job = o.job;
  job.model = o.model;
  if (!o.frames.empty()) job.frames = *scenes::parse_frame_range(o.frames);
  if (!o.framing.empty()) job.framing = *scenes::parse_frame_range(o.framing);
  const auto size = *parse_size(o.size);
  job.render.width = size[0];
  job.render.height = size[1];
  if (!o.camera_from.empty()) job.camera.from = vec3_of(o.camera_from);
  if (!o.camera_to.empty()) job.camera.to = vec3_of(o.camera_to);
  if (!o.up.empty()) job.camera.up = vec3_of(o.up);
  job.render.ground = o.ground == "shadow"    ? render::GroundMode::shadow_catcher
                      : o.ground == "visible" ? render::GroundMode::visible
                                              : render::GroundMode::none;
  render::Lighting& l = job.render.lighting;
  if (!o.key_dir.empty()) l.key.direction_to_light = vec3_of(o.key_dir);
  if (!o.key_radiance.empty()) l.key.radiance = vec3_of(o.key_radiance);
  if (!o.fill_radiance.empty()) l.fill.radiance = vec3_of(o.fill_radiance);
  if (!o.sky.empty()) l.sky = vec3_of(o.sky);
  if (!o.background.empty()) {
    const auto b = *parse_floats<4>(o.background);
    // Given straight (unpremultiplied); the renderer takes premultiplied colour.
    job.render.background = glm::vec4(b[0] * b[3], b[1] * b[3], b[2] * b[3], b[3]);
  }
  if (job.render.out.empty()) {
    job.render.out = "out/" + std::filesystem::path(o.model).stem().string() + ".####.exr";
  }
}

int run_pixel(RenderOptions& o) {
  const auto xy = *parse_pixel(o.pixel);
  Progress progress(/*quiet=*/true);
  auto report = scenes::trace_job_pixel(o.job, xy[0], xy[1], &progress);
  if (!report) {
    std::fprintf(stderr, "xanim render: %s\n", report.error().message.c_str());
    return exit_for(report.error().kind);
  }
  const scenes::PixelReport& r = *report;
  std::printf("pixel %d,%d of frame %ld (%dx%d, %d spp)\n", r.x, r.y, r.frame, o.job.render.width,
              o.job.render.height, o.job.render.spp);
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

}  // namespace

void setup_render(CLI::App& app, RenderOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "render", "Render a model's animation to an OpenEXR sequence (Embree ray tracer)");
  scenes::RenderJob& job = o.job;
  job.render.out.clear();  // default derived from the model name
  o.command = sub;
  sub->add_option("model", o.model, "the .X file, or a scene file (.json)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option_function<std::string>(
      "--set", [&job](const std::string& name) { job.set = name; },
      "play this animation set alone on track 0 (default: the file's controller as loaded)");
  sub->add_option_function<double>(
         "--ticks-per-second", [&job](double v) { job.ticks_per_second = v; },
         "override every set's ticks per second")
      ->check(positive_finite_validator());
  sub->add_option("--fps", job.timeline.fps, "frames per second of the timeline")
      ->check(positive_finite_validator())
      ->capture_default_str();
  sub->add_option("--start", job.timeline.start_s, "time of frame 0 in seconds")
      ->check(CLI::NonNegativeNumber)
      ->check(finite_validator())
      ->capture_default_str();
  auto range_check = CLI::Validator(
      [](std::string& v) -> std::string {
        auto r = scenes::parse_frame_range(v);
        return r ? std::string() : r.error().message;
      },
      "A-B");
  CLI::Option* frames = sub->add_option("--frames", o.frames,
                                        "frames to render, inclusive (A-B or A); earlier frames "
                                        "are simulated, not rendered")
                            ->check(range_check);
  CLI::Option* duration =
      sub->add_option_function<double>(
             "--duration", [&job](double v) { job.duration_s = v; },
             "render frames 0 .. round(S * fps) - 1 (default: one period of the playing set)")
          ->check(positive_finite_validator());
  frames->excludes(duration);
  sub->add_option("--framing", o.framing,
                  "frames whose bound frames the automatic camera and over which the turntable "
                  "turns (default: the rendered frames; give the whole shot when rendering chunks)")
      ->check(range_check);
  sub->add_option("--size", o.size, "image size WxH")
      ->check(size_validator())
      ->capture_default_str();
  sub->add_option("--spp", job.render.spp, "samples per pixel (stratified)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  sub->add_option("--threads", job.render.threads,
                  "render threads, 0 = all (never changes the image)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  sub->add_option("--seed", job.render.seed, "noise seed")->capture_default_str();
  sub->add_option("--out", job.render.out,
                  "output pattern; a run of # (or %04d) is the zero-padded frame number "
                  "(default out/<model>.####.exr)");
  sub->add_flag("--aovs", job.render.aovs, "add Z, N and id (frame index) channels");
  CLI::Option* png = sub->add_flag("--png", job.render.png, "also write 8-bit sRGB PNGs");
  CLI::Option* preview = sub->add_option("--preview", job.render.preview_gif,
                                         "write an animated GIF of the range at the fps");
  CLI::Option* skip = sub->add_flag("--skip-existing", job.render.skip_existing,
                                    "keep frames whose files exist (resume a render)");

  // Camera.
  CLI::Option* from =
      sub->add_option("--camera-from", o.camera_from, "explicit camera position X,Y,Z (world)")
          ->check(floats_validator(3, "X,Y,Z"));
  sub->add_option("--camera-to", o.camera_to,
                  "explicit camera target X,Y,Z (default: the centre of the bound)")
      ->check(floats_validator(3, "X,Y,Z"))
      ->needs(from);
  sub->add_option("--up", o.up, "explicit camera up vector X,Y,Z (default 0,1,0)")
      ->check(floats_validator(3, "X,Y,Z"))
      ->needs(from);
  sub->add_option("--fov", job.camera.fov_deg, "vertical field of view in degrees")
      ->check(CLI::Range(0.001f, 179.0f))
      ->capture_default_str();
  CLI::Option* turntable =
      sub->add_option("--turntable", job.camera.turntable_deg,
                      "degrees the automatic camera turns around the model over the framing "
                      "range (0 = still)")
          ->check(finite_validator());
  CLI::Option* azimuth = sub->add_option("--azimuth", job.camera.azimuth_deg,
                                         "automatic camera's start azimuth (0 = front, from -Z)")
                             ->check(finite_validator());
  CLI::Option* elevation = sub->add_option("--elevation", job.camera.elevation_deg,
                                           "automatic camera's elevation in degrees, in (-89, 89)")
                               ->check(CLI::Range(-88.999f, 88.999f));
  CLI::Option* margin = sub->add_option("--margin", job.camera.margin,
                                        "room around the bound, a fraction of its radius")
                            ->check(CLI::NonNegativeNumber)
                            ->capture_default_str();
  for (CLI::Option* auto_only : {turntable, azimuth, elevation, margin}) from->excludes(auto_only);

  // Lighting and ground.
  sub->add_option("--ground", o.ground,
                  "ground plane at the bound's lowest point: none, shadow (catches shadows, "
                  "otherwise transparent) or visible")
      ->check(CLI::IsMember({"none", "shadow", "visible"}))
      ->capture_default_str();
  sub->add_option("--key-dir", o.key_dir,
                  "direction to the key light in camera space X,Y,Z (+X right, +Y up, +Z forward)")
      ->check(floats_validator(3, "X,Y,Z"));
  sub->add_option("--key-radiance", o.key_radiance, "key light R,G,B (>= 0)")
      ->check(floats_validator(3, "R,G,B"));
  sub->add_option("--fill-radiance", o.fill_radiance, "fill light R,G,B (>= 0)")
      ->check(floats_validator(3, "R,G,B"));
  sub->add_option("--sky", o.sky, "sky ambient R,G,B (>= 0)")->check(floats_validator(3, "R,G,B"));
  sub->add_option("--ao-samples", job.render.lighting.ao_samples,
                  "ambient occlusion rays per sample (0 = unoccluded sky)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  sub->add_option("--soft-shadow", job.render.lighting.key.angular_diameter_deg,
                  "key light's angular diameter in degrees (0 = hard shadows)")
      ->check(CLI::Range(0.0f, 30.0f))
      ->capture_default_str();
  sub->add_option("--background", o.background,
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

namespace {

bool is_scene_file(const std::string& path) {
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
}

// A scene's job with the flags that were given on the command line applied over it.
scenes::RenderJob scene_job_with_flags(const RenderOptions& o, scenes::RenderJob job) {
  const scenes::RenderJob& flags = o.job;  // FinishJob has run: defaults + given flags
  auto given = [&](const char* name) { return o.command->count(name) > 0; };
  if (given("--set")) job.set = flags.set;
  if (given("--ticks-per-second")) job.ticks_per_second = flags.ticks_per_second;
  if (given("--fps")) job.timeline.fps = flags.timeline.fps;
  if (given("--start")) job.timeline.start_s = flags.timeline.start_s;
  if (given("--frames")) {
    job.frames = flags.frames;
    job.duration_s.reset();
  }
  if (given("--duration")) {
    job.duration_s = flags.duration_s;
    job.frames.reset();
  }
  if (given("--framing")) job.framing = flags.framing;
  if (given("--size")) {
    job.render.width = flags.render.width;
    job.render.height = flags.render.height;
  }
  if (given("--spp")) job.render.spp = flags.render.spp;
  if (given("--threads")) job.render.threads = flags.render.threads;
  if (given("--seed")) job.render.seed = flags.render.seed;
  if (given("--out")) job.render.out = flags.render.out;
  if (given("--aovs")) job.render.aovs = flags.render.aovs;
  if (given("--png")) job.render.png = flags.render.png;
  if (given("--preview")) job.render.preview_gif = flags.render.preview_gif;
  if (given("--skip-existing")) job.render.skip_existing = flags.render.skip_existing;
  if (given("--camera-from")) job.camera.from = flags.camera.from;
  if (given("--camera-to")) job.camera.to = flags.camera.to;
  if (given("--up")) job.camera.up = flags.camera.up;
  if (given("--fov")) job.camera.fov_deg = flags.camera.fov_deg;
  if (given("--turntable")) job.camera.turntable_deg = flags.camera.turntable_deg;
  if (given("--azimuth")) job.camera.azimuth_deg = flags.camera.azimuth_deg;
  if (given("--elevation")) job.camera.elevation_deg = flags.camera.elevation_deg;
  if (given("--margin")) job.camera.margin = flags.camera.margin;
  if (given("--ground")) job.render.ground = flags.render.ground;
  if (given("--background")) job.render.background = flags.render.background;
  for (const char* light : {"--key-dir", "--key-radiance", "--fill-radiance", "--sky",
                            "--ao-samples", "--soft-shadow"}) {
    if (given(light)) job.render.lighting = flags.render.lighting;
  }
  if (!given("--out") && job.render.out == scenes::RenderOptions{}.out) {
    // Neither the scene nor a flag named the output: out/<the scene's folder>.####.exr.
    const std::string name = std::filesystem::path(o.model).parent_path().filename().string();
    job.render.out = "out/" + (name.empty() ? std::string("scene") : name) + ".####.exr";
  }
  return job;
}

// Up to 24 frames spread over the range, each labelled with its frame, time and callbacks.
Expected<void> write_contact_sheet(const RenderOptions& o, const scenes::Timeline& timeline) {
  const auto& frames = timeline.frames;
  if (frames.empty()) return unexpected("no frames to put on the contact sheet");
  constexpr std::size_t kMaxTiles = 24;
  const std::size_t n = std::min(frames.size(), kMaxTiles);
  auto pattern = scenes::OutputPattern::parse(o.job.render.out);
  if (!pattern) return unexpected(pattern.error());
  std::vector<scenes::SheetFrame> tiles;
  std::size_t previous = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t index = n == 1 ? 0 : i * (frames.size() - 1) / (n - 1);
    // The callbacks since the previous tile, so none is lost between tiles.
    std::string fired;
    for (std::size_t j = i == 0 ? 0 : previous + 1; j <= index; ++j) {
      for (const scenes::CallbackRecord& c : frames[j].callbacks) {
        if (!fired.empty()) fired.append(", ");
        fired.append(c.label ? *c.label : c.set);
      }
    }
    previous = index;
    char head[96];
    std::snprintf(head, sizeof head, "frame %ld   t = %.3f s", frames[index].frame,
                  frames[index].time_s);
    auto tile = scenes::read_sheet_frame(
        pattern->exr_path(frames[index].frame),
        {head, std::string("callbacks: ").append(fired.empty() ? "none" : fired)});
    if (!tile) return unexpected(tile.error());
    tiles.push_back(std::move(*tile));
  }
  scenes::ContactSheetOptions options;
  options.tile_width = std::min(320, o.job.render.width);
  auto written = scenes::write_contact_sheet(o.contact_sheet, tiles, options);
  if (!written) return unexpected(written.error());
  return ok();
}

// timeline.json beside the images: written to a temporary and renamed, like the frames.
bool write_timeline_file(const scenes::RenderJob& job, const scenes::Timeline& timeline) {
  const std::filesystem::path dir = std::filesystem::path(job.render.out).parent_path();
  const std::filesystem::path path = (dir.empty() ? "." : dir) / "timeline.json";
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << scenes::timeline_json(timeline, false);
    if (!out) return false;
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) std::filesystem::remove(temporary, ec);
  return !ec;
}

}  // namespace

int run_render(RenderOptions& o) {
  finish_job(o);
  std::unique_ptr<scenes::SceneRender> scene;
  std::unique_ptr<scenes::TimelineHook> model_hook;
  if (is_scene_file(o.model)) {
    auto spec = scenes::load_scene_file(o.model);
    if (!spec) {
      std::fprintf(stderr, "xanim render: %s\n", spec.error().message.c_str());
      return kExitInput;
    }
    scenes::SceneOverrides overrides;
    if (o.command->count("--fps") > 0) overrides.fps = o.job.timeline.fps;
    if (o.command->count("--ticks-per-second") > 0) {
      overrides.ticks_per_second = o.job.ticks_per_second;
    }
    auto created = scenes::SceneRender::create(std::move(*spec), overrides);
    if (!created) {
      std::fprintf(stderr, "xanim render: %s\n", created.error().message.c_str());
      return kExitInput;
    }
    scene = std::move(*created);
    o.job = scene_job_with_flags(o, scene->job());
  } else {
    model_hook =
        std::make_unique<scenes::TimelineHook>(nullptr, o.job.timeline.fps, o.job.timeline.start_s);
    o.job.hook = model_hook.get();
  }
  const scenes::TimelineHook& hook = scene ? scene->timeline_hook() : *model_hook;
  if (auto valid = scenes::validate(o.job); !valid) {
    std::fprintf(stderr, "xanim render: %s\n", valid.error().message.c_str());
    return kExitUsage;
  }
  if (!o.pixel.empty()) return run_pixel(o);

  g_cancel.store(false);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  Progress progress(o.quiet);
  auto summary = scenes::run_render_job(o.job, &progress, &g_cancel);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  progress.finish();
  if (!summary) {
    std::fprintf(stderr, "xanim render: %s\n", summary.error().message.c_str());
    return exit_for(summary.error().kind);
  }
  if (!write_timeline_file(o.job, hook.timeline())) {
    std::fprintf(stderr, "xanim render: cannot write timeline.json beside %s\n",
                 o.job.render.out.c_str());
    return kExitOutput;
  }
  if (!o.contact_sheet.empty()) {
    if (auto written = write_contact_sheet(o, hook.timeline()); !written) {
      std::fprintf(stderr, "xanim render: contact sheet: %s\n", written.error().message.c_str());
      return kExitOutput;
    }
  }
  if (!o.quiet) {
    const scenes::JobSummary& s = *summary;
    const double mrays = s.render_s > 0 ? static_cast<double>(s.rays) / s.render_s * 1e-6 : 0;
    std::printf("rendered %ld frames, skipped %ld, in %.3f s (render %.3f s, %.1f Mrays/s) -> %s\n",
                s.rendered, s.skipped, s.wall_s, s.render_s, mrays, o.job.render.out.c_str());
  }
  return kExitOk;
}

}  // namespace xanim::app
