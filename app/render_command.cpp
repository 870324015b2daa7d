// SPDX-License-Identifier: MIT
#include "app/render_command.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cinttypes>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "anim/xfile/animation_files.h"
#include "anim/xfile/info.h"
#include "anim/xfile/loader.h"
#include "app/cli_parse.h"
#include "app/exit_codes.h"
#include "base/limits.h"
#include "render/preview_writer.h"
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

// Progress: a redrawn bar on a terminal, one plain line per frame otherwise. On a terminal a
// ticker thread also redraws the bar while a frame renders (from its finished tiles), so a long
// frame shows movement; piped output stays one line per frame.
class Progress : public scenes::JobObserver {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), terminal_(::isatty(STDOUT_FILENO) == 1) {}
  ~Progress() override { stop_ticker(); }

  void on_warning(const std::string& message) override {
    std::lock_guard<std::mutex> lock(mutex_);
    detail_locked(message, {});
  }

  // The loader's findings, most useful first: one line per animation file (how it binds), then
  // the warnings a render must not hide (anim::xfile::is_important: a texture not found, a
  // defaulted rate, a period one animation stretches, a file that binds nothing), then the rest,
  // of which at most kMaxWarnings are shown (with the renderer's own) and the others counted.
  void on_loaded(const anim::xfile::Model& model) override {
    std::lock_guard<std::mutex> lock(mutex_);
    end_bar_locked();
    for (const anim::xfile::AnimationFileSummary& summary : model.animation_files) {
      std::fprintf(stderr, "animation file: %s\n",
                   anim::xfile::summary_line(summary, model.source_name).c_str());
    }
    for (const anim::xfile::Warning& w : model.warnings) {
      if (anim::xfile::is_important(w.kind)) {
        std::fprintf(stderr, "warning: %s\n", w.message.c_str());
      }
    }
    for (const anim::xfile::Warning& w : model.warnings) {
      if (!anim::xfile::is_important(w.kind)) {
        detail_locked(w.message, std::string(anim::xfile::to_string(w.kind)));
      }
    }
  }

  void on_plan(const scenes::JobPlan& plan) override {
    std::lock_guard<std::mutex> lock(mutex_);
    start_ = Clock::now();
    count_ = plan.frame_count();
    // Advice about a possibly wrong picture, so on stderr even with --quiet, as warnings are.
    if (!plan.up_axis_note.empty()) std::fprintf(stderr, "note: %s\n", plan.up_axis_note.c_str());
    if (quiet_) return;
    const std::string turntable = plan.turntable_text();
    std::printf("rendering frames %s (%ld frames), %zu meshes (%zu skinned)%s%s%s%s\n",
                plan.frames_text().c_str(), plan.frame_count(), plan.meshes, plan.skinned_meshes,
                plan.animated ? ", set " : ", no animation",
                plan.animated ? (plan.set_name.empty() ? "(unnamed)" : plan.set_name.c_str()) : "",
                turntable.empty() ? "" : "; ", turntable.c_str());
    std::fflush(stdout);
  }

  void on_frame_start(long /*frame*/, const render::RenderProgress& progress) override {
    if (quiet_ || !terminal_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = &progress;
    if (!ticker_.joinable()) ticker_ = std::thread([this] { tick(); });
  }

  void on_frame(const scenes::FrameReport& r) override {
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = nullptr;
    rays_ += r.rays;
    render_s_ += r.render_s;
    done_ = r.index + 1;
    count_ = r.count;
    if (quiet_) return;
    // A file under the frame's name that --skip-existing did not trust.
    const std::string again =
        r.rendered_again.empty() ? "" : " (rendered again: " + r.rendered_again + ")";
    if (terminal_) {
      if (!again.empty()) {
        end_bar_locked();
        std::printf("frame %ld: %s%s\n", r.frame, r.path.c_str(), again.c_str());
      }
      draw_locked(static_cast<double>(done_));
      if (done_ == r.count) end_bar_locked();
    } else if (r.skipped) {
      std::printf("frame %ld (%ld/%ld) t=%.4fs: exists, skipped %s\n", r.frame, done_, r.count,
                  r.time_s, r.path.c_str());
    } else {
      const double frame_mrays =
          r.render_s > 0 ? static_cast<double>(r.rays) / r.render_s * 1e-6 : 0;
      std::printf("frame %ld (%ld/%ld) t=%.4fs: render %.3fs, %.1f Mrays/s -> %s%s\n", r.frame,
                  done_, r.count, r.time_s, r.render_s, frame_mrays, r.path.c_str(), again.c_str());
    }
    if (!terminal_) std::fflush(stdout);
  }

  // Ends the bar and reports the warnings that were not shown: how many, of which kinds.
  void finish() {
    stop_ticker();
    std::lock_guard<std::mutex> lock(mutex_);
    end_bar_locked();
    if (hidden_ == 0) return;
    std::string kinds;
    for (const auto& [kind, count] : hidden_kinds_) {
      kinds += (kinds.empty() ? "" : ", ") + std::to_string(count) + " " + kind;
    }
    std::fprintf(stderr,
                 "warning: ... and %zu more warnings (%s); `xanim info` lists every "
                 "loader warning\n",
                 hidden_, kinds.c_str());
  }

 private:
  static constexpr std::size_t kMaxWarnings = 20;

  // A warning that may be cut from a long list; `kind` groups the hidden ones ("" = the
  // renderer's own).
  void detail_locked(const std::string& message, const std::string& kind) {
    if (shown_details_ < kMaxWarnings) {
      ++shown_details_;
      end_bar_locked();
      std::fprintf(stderr, "warning: %s\n", message.c_str());
      return;
    }
    ++hidden_;
    ++hidden_kinds_[kind.empty() ? std::string("from the renderer") : kind];
  }
  static constexpr auto kTick = std::chrono::milliseconds(250);

  void tick() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      wakeup_.wait_for(lock, kTick, [this] { return stopping_; });
      if (stopping_ || !current_) continue;
      const int64_t total = current_->tiles_total.load(std::memory_order_relaxed);
      const int64_t tiles = current_->tiles_done.load(std::memory_order_relaxed);
      if (total <= 0) continue;
      draw_locked(static_cast<double>(done_) +
                  static_cast<double>(std::min(tiles, total)) / static_cast<double>(total));
    }
  }

  void stop_ticker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wakeup_.notify_all();
    if (ticker_.joinable()) ticker_.join();
  }

  // `frames` done so far, the current frame's part included.
  void draw_locked(double frames) {
    if (count_ <= 0) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double mrays = render_s_ > 0 ? static_cast<double>(rays_) / render_s_ * 1e-6 : 0.0;
    const double eta = frames > 0 ? elapsed / frames * (static_cast<double>(count_) - frames) : 0;
    constexpr int kWidth = 30;
    const int filled =
        std::clamp(static_cast<int>(kWidth * frames / static_cast<double>(count_)), 0, kWidth);
    std::printf("\r[%.*s%.*s] %ld/%ld frames  elapsed %s  ETA %s  %.1f Mrays/s ", filled,
                "##############################", kWidth - filled, "..............................",
                done_, count_, clock(elapsed).c_str(), frames > 0 ? clock(eta).c_str() : "-:--",
                mrays);
    std::fflush(stdout);
    bar_open_ = true;
  }

  void end_bar_locked() {
    if (bar_open_) std::printf("\n");
    bar_open_ = false;
    std::fflush(stdout);
  }

  bool quiet_;
  bool terminal_;
  std::mutex mutex_;  // guards everything below; the ticker and the job's thread both draw
  std::condition_variable wakeup_;
  std::thread ticker_;
  bool stopping_ = false;
  const render::RenderProgress* current_ = nullptr;  // the frame rendering now, if any
  bool bar_open_ = false;
  std::size_t shown_details_ = 0, hidden_ = 0;
  std::map<std::string, std::size_t> hidden_kinds_;
  Clock::time_point start_ = Clock::now();
  uint64_t rays_ = 0;
  double render_s_ = 0;
  long done_ = 0;
  long count_ = 0;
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
               "play this animation set alone on track 0; \"(unnamed)\" selects a set without "
               "a name, as `info` prints it (default: the file's controller as loaded; refused "
               "with a scene file that has \"tracks\")");
  add_optional(sub, "--ticks-per-second", f.ticks_per_second,
               "override every set's ticks per second")
      ->check(positive_finite_validator());
  add_anim_option(sub, o.anim_files, o.allow_unbound);
  sub->add_option_function<std::string>(
         "--fps", [&f](const std::string& v) { f.fps = *parse_fps(v); },
         "frames per second of the timeline, a number or a fraction such as 30000/1001")
      ->check(fps_validator())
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
  auto list_check = CLI::Validator(
      [](std::string& v) -> std::string {
        auto r = scenes::parse_frame_list(v);
        return r ? std::string() : r.error().message;
      },
      "LIST");
  auto add_range = [&](const std::string& name, std::optional<scenes::FrameRange>& field,
                       const std::string& help) {
    return sub
        ->add_option_function<std::string>(
            name, [&field](const std::string& v) { field = *scenes::parse_frame_range(v); }, help)
        ->check(range_check);
  };
  CLI::Option* frames =
      sub->add_option_function<std::string>(
             "--frames",
             [&f](const std::string& v) {
               const std::vector<long> list = *scenes::parse_frame_list(v);
               f.frames = scenes::FrameRange{list.front(), list.back()};
               // A list of consecutive frames is just their range.
               if (list.back() - list.front() + 1 == static_cast<long>(list.size())) {
                 f.frame_list.reset();
               } else {
                 f.frame_list = list;
               }
             },
             "frames to render: A-B (inclusive), A, a list 1,5,9-12 or a step 0-100x5; frames "
             "in between are simulated, not rendered")
          ->check(list_check);
  CLI::Option* duration =
      add_optional(sub, "--duration", f.duration_s,
                   "render frames 0 .. round(S * fps) - 1 (default: one period of the playing set)")
          ->check(positive_finite_validator());
  frames->excludes(duration);
  add_range("--framing", f.framing,
            "frames whose bound frames the automatic camera and over which the turntable turns "
            "(default: the shot, a scene file's timeline frames, else the default range, "
            "whatever --frames selects, so chunks equal the full render)");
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
      ->check(CLI::Range(1, kMaxSpp))
      ->default_str(text(defaults.settings.spp));
  add_optional(sub, "--threads", f.threads, "render threads, 0 = all (never changes the image)")
      ->check(CLI::Range(0, 1024))
      ->default_str(text(defaults.settings.threads));
  add_optional(sub, "--seed", f.seed, "noise seed")->default_str(text(defaults.settings.seed));
  add_optional(sub, "--out", f.out,
               "output pattern; a run of # (or %04d) is the zero-padded frame number "
               "(default out/<model>.####.exr)");
  add_bool_flag(
      sub, "--aovs", f.aovs,
      "add Z (view-axis depth), N (world normal) and CryptoObject (Cryptomatte) channels");
  sub->add_option_function<std::string>(
         "--compression",
         [&f](const std::string& v) {
           if (v == "auto") {
             f.compression.reset();
           } else {
             f.compression = *render::exr_compression_named(v);
           }
         },
         "EXR compression: auto (zip up to 640x360 pixels, piz above), " +
             render::exr_compression_names() + " (pxr24, b44, b44a, dwaa and dwab are lossy)")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return v == "auto" || render::exr_compression_named(v)
                       ? std::string()
                       : "'" + v + "' is not an EXR compression: expected auto or one of " +
                             render::exr_compression_names();
          },
          "NAME"))
      ->default_str("auto");
  CLI::Option* png = add_bool_flag(sub, "--png", f.png, "also write 8-bit sRGB PNGs");
  CLI::Option* preview =
      sub->add_option_function<std::vector<std::string>>(
             "--preview",
             [&f](const std::vector<std::string>& movies) {
               if (!f.previews) f.previews.emplace();
               f.previews->insert(f.previews->end(), movies.begin(), movies.end());
             },
             "write a preview movie of the range at the fps: F.mp4 (H.264) or F.gif, by the "
             "extension; repeat for both")
          ->expected(1)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
          ->check(CLI::Validator(
              [](std::string& v) -> std::string {
                return render::is_preview_path(v)
                           ? std::string()
                           : "a preview movie must end in .mp4 or .gif, got '" + v + "'";
              },
              "F.mp4|F.gif"));
  CLI::Option* skip = add_bool_flag(sub, "--skip-existing", f.skip_existing,
                                    "keep frames whose files exist (resume a render)");

  // Camera.
  CLI::Option* from = add_vec3(sub, "--camera-from", f.camera_from,
                               "explicit camera position X,Y,Z (world)", "X,Y,Z");
  // Without ->needs(from): a scene file's camera.from is an explicit camera too (apply_flags
  // refuses them without one).
  add_vec3(sub, "--camera-to", f.camera_to,
           "explicit camera target X,Y,Z (default: the centre of the bound; needs --camera-from "
           "or a scene file's camera.from)",
           "X,Y,Z");
  add_vec3(sub, "--up", f.up,
           "explicit camera up vector X,Y,Z (default 0,1,0; needs --camera-from or a scene "
           "file's camera.from)",
           "X,Y,Z");
  add_optional(sub, "--fov", f.fov_deg, "vertical field of view in degrees")
      ->check(CLI::Range(0.001f, 179.0f))
      ->default_str(text(defaults.camera.fov_deg));
  CLI::Option* turntable = add_optional(sub, "--turntable", f.turntable_deg,
                                        "degrees the automatic camera turns around the model "
                                        "over the framing range (0 = still; default 360 for a "
                                        "model without animation, else 0)")
                               ->check(finite_validator());
  CLI::Option* azimuth = add_optional(sub, "--azimuth", f.azimuth_deg,
                                      "automatic camera's start azimuth (0 = front, from -Z)")
                             ->check(finite_validator())
                             ->default_str(text(defaults.camera.azimuth_deg));
  CLI::Option* elevation = add_optional(sub, "--elevation", f.elevation_deg,
                                        "automatic camera's elevation in degrees, in (-89, 89)")
                               ->check(CLI::Range(-88.999f, 88.999f))
                               ->default_str(text(scenes::kDefaultElevationDeg));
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
      ->default_str("shadow");
  add_vec3(sub, "--key-dir", f.key_direction,
           "direction to the key light in camera space X,Y,Z (+X right, +Y up, +Z forward)",
           "X,Y,Z");
  add_vec3(sub, "--key-radiance", f.key_radiance, "key light R,G,B (>= 0)", "R,G,B");
  add_vec3(sub, "--fill-radiance", f.fill_radiance, "fill light R,G,B (>= 0)", "R,G,B");
  add_vec3(
      sub, "--rim-radiance", f.rim_radiance,
      "rim light from behind R,G,B (>= 0; default " + text(scenes::kStudioRimRadiance) + " each)",
      "R,G,B");
  add_vec3(sub, "--sky", f.sky, "sky ambient R,G,B (>= 0)", "R,G,B");
  add_optional(sub, "--ao-samples", f.ao_samples,
               "ambient occlusion rays per sample (0 = unoccluded sky)")
      ->check(CLI::Range(0, kMaxAoSamples))
      ->default_str(text(defaults.settings.lighting.ao_samples));
  add_optional(sub, "--soft-shadow", f.key_angular_diameter_deg,
               "key light's angular diameter in degrees (0 = hard shadows)")
      ->check(CLI::Range(0.0f, kMaxKeyAngularDiameterDeg))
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
  // One folder per occurrence (so it never swallows the model argument); a missing folder is a
  // usage error naming it.
  sub->add_option("--texture-path", o.texture_paths,
                  "a folder to search for textures after the model's own; repeatable, searched "
                  "in the order given")
      ->check(CLI::ExistingDirectory)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  add_bool_flag(sub, "--alpha-blend", f.alpha_blend,
                "draw material, texture and vertex-colour alpha as transparency, as Direct3D 9 "
                "does with D3DRS_ALPHABLENDENABLE on (default off, D3D9's default: opaque)");

  CLI::Option* sheet = sub->add_option(
      "--contact-sheet", o.contact_sheet,
      "also write a PNG grid of frames spread over the range (--tiles), each labelled with its "
      "frame number and time, and the callbacks that fired where some did (F.png; its folder "
      "is checked before the first frame)");
  sub->add_option("--tiles", o.sheet.tiles, "frames on the contact sheet, at most")
      ->check(CLI::Range(1, scenes::kMaxSheetTiles))
      ->default_str(std::to_string(scenes::JobSheetOptions{}.tiles))
      ->needs(sheet);
  sub->add_option("--tile-size", o.sheet.tile_width,
                  "contact sheet tile width in pixels (the height keeps the image's aspect; "
                  "default min(320, image width), at least 16)")
      ->check(CLI::Range(16, render::kMaxSheetTileWidth))
      ->needs(sheet);
  CLI::Option* pixel =
      sub->add_option("--pixel", o.pixel,
                      "trace pixel X,Y of the first frame, print its samples, write nothing")
          ->check(pixel_validator());
  for (CLI::Option* output_only : {png, preview, skip, sheet}) pixel->excludes(output_only);
  add_bool_flag(sub, "--allow-empty", f.allow_empty,
                "render a model with no mesh to render (empty frames) instead of failing");
  sub->add_flag("--quiet,-q", o.quiet, "no progress output");
}

namespace {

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
}

namespace {

bool is_scene_file(const std::string& path) {
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
}

// The page's set-up of what `job` plays, the path `xanim timeline --json` takes: the scene file
// (as SceneRender has it), or the bare model with its own controller, and --set that set alone
// on track 0 after the set-up (scenes::apply_scene, as the render job plays it). Made before the
// render; --outputs must name outputs of it. The frame loop and range are the job's, set once
// the render knows them (write_behaviour_page).
int prepare_page_scene(const RenderOptions& o, CommandJob& out) {
  const scenes::RenderJob& job = out.job;
  scenes::SceneOverrides overrides;
  overrides.ticks_per_second = o.flags.ticks_per_second;
  overrides.animation_files = anim::xfile::animation_files(o.anim_files, o.allow_unbound);
  overrides.allow_unbound = o.allow_unbound;
  overrides.fps = job.timeline.fps;
  overrides.start_s = job.timeline.start_s;
  overrides.set = job.set;  // as the job plays it (scenes/pipeline/scene_render.h)
  auto prepared = out.scene ? scenes::prepare_scene(out.scene->spec(), overrides)
                            : scenes::prepare_model(job.model, overrides);
  if (!prepared) {
    std::fprintf(stderr, "xanim %s: %s\n", o.verb.c_str(), prepared.error().message.c_str());
    return kExitInput;
  }
  for (const std::string& name : o.page_outputs) {
    const std::deque<scenes::OutputSrt>& held = prepared->outputs;
    if (std::none_of(held.begin(), held.end(),
                     [&](const scenes::OutputSrt& output) { return output.name == name; })) {
      std::string names;
      for (const scenes::OutputSrt& output : held) {
        names += (names.empty() ? "" : ", ") + output.name;
      }
      std::fprintf(stderr, "xanim %s: --outputs %s: %s has no output of that name (%s)\n",
                   o.verb.c_str(), name.c_str(), prepared->model.source_name.c_str(),
                   names.empty() ? "it has none: no named frame" : ("it has: " + names).c_str());
      return kExitUsage;
    }
  }
  out.page_scene = std::make_unique<scenes::PreparedScene>(std::move(*prepared));
  return kExitOk;
}

// The behaviour page of a finished render. The frame states are recorded on the page's own
// set-up (prepare_page_scene, still fresh) with the job's frame loop and range, so the page shows
// exactly what `xanim timeline --json` prints for those frames, outputs included.
int write_behaviour_page(const RenderOptions& o, const scenes::RenderJob& job,
                         const scenes::JobSummary& summary, const scenes::OutputPattern& pattern,
                         scenes::PreparedScene& prepared) {
  prepared.loop = job.timeline;
  prepared.first_frame = summary.plan.frames.first;
  prepared.last_frame = summary.plan.frames.last;
  auto timeline = scenes::record_timeline(prepared, !o.page_outputs.empty());
  if (!timeline) {
    std::fprintf(stderr, "xanim %s: page: %s\n", o.verb.c_str(), timeline.error().message.c_str());
    return kExitInput;
  }
  // The model's tables: the file as loaded, with the same animation files, rates and texture
  // folders as the render's (so its loader warnings are the render's, and `xanim info`'s).
  scenes::SceneOverrides clips;
  clips.ticks_per_second = o.flags.ticks_per_second;
  clips.animation_files = anim::xfile::animation_files(o.anim_files, o.allow_unbound);
  clips.allow_unbound = o.allow_unbound;
  anim::xfile::LoadOptions load = scenes::scene_load_options(prepared.spec, clips);
  load.texture_paths.assign(job.texture_paths.begin(), job.texture_paths.end());
  auto file_model = anim::xfile::load_file(prepared.spec.model, load);
  if (file_model) {
    if (auto added = anim::xfile::add_animation_files(
            *file_model, scenes::scene_animation_files(prepared.spec, clips), load);
        !added) {
      file_model = xanim::unexpected(std::move(added).error());
    }
  }
  if (!file_model) {
    std::fprintf(stderr, "xanim %s: page: %s\n", o.verb.c_str(),
                 file_model.error().message.c_str());
    return kExitInput;
  }
  const anim::xfile::InfoReport info = anim::xfile::make_info(*file_model);
  scenes::PageInput input = scenes::page_input_for(prepared, *timeline, &info);
  for (long k = summary.plan.frames.first; k <= summary.plan.frames.last; ++k) {
    const std::filesystem::path png = pattern.png_path(k);
    if (std::filesystem::is_regular_file(png)) input.images.push_back({k, png});
  }
  // The page shows one movie: the MP4 when there is one (it is the smaller and sharper).
  for (const std::string& movie : job.output.previews) {
    if (!std::filesystem::is_regular_file(movie)) continue;
    if (!input.movie || std::filesystem::path(movie).extension() == ".mp4") input.movie = movie;
  }
  input.outputs = o.page_outputs;
  auto written = scenes::write_page(input, o.page);
  if (!written) {
    std::fprintf(stderr, "xanim %s: page: %s: %s\n", o.verb.c_str(), o.page.c_str(),
                 written.error().message.c_str());
    return kExitOutput;
  }
  if (!o.quiet) {
    std::printf("page: %s (%zu frames, %zu images)\n", written->index_html.c_str(), written->frames,
                written->images);
  }
  return kExitOk;
}

}  // namespace

int make_job(RenderOptions& o, CommandJob& out) {
  scenes::RenderJob& job = out.job;
  bool out_given = o.flags.out.has_value();
  std::string default_name;
  if (is_scene_file(o.model)) {
    auto spec = scenes::load_scene_file(o.model);
    if (!spec) {
      std::fprintf(stderr, "xanim %s: %s\n", o.verb.c_str(), spec.error().message.c_str());
      return kExitInput;
    }
    // The flags meet the scene there (scenes/pipeline/scene_render.h: a flag wins, or is
    // refused naming the scene's field).
    auto created = scenes::SceneRender::create(
        std::move(*spec), o.flags, anim::xfile::animation_files(o.anim_files, o.allow_unbound),
        o.allow_unbound);
    if (!created) {
      std::fprintf(stderr, "xanim %s: %s\n", o.verb.c_str(), created.error().message.c_str());
      return exit_for(created.error().kind);
    }
    out.scene = std::move(*created);
    job = out.scene->job();
    out_given = out_given || out.scene->from_scene().out.has_value();
  } else {
    job.model = o.model;
    job.animation_files = anim::xfile::animation_files(o.anim_files, o.allow_unbound);
    if (auto applied = scenes::apply_flags(o.flags, job); !applied) {
      std::fprintf(stderr, "xanim %s: %s\n", o.verb.c_str(), applied.error().message.c_str());
      return exit_for(applied.error().kind);
    }
  }
  // Neither the scene nor a flag names the output: out/<name>.####.exr.
  default_name = scenes::default_output_name(o.model);
  job.texture_paths.insert(job.texture_paths.end(), o.texture_paths.begin(), o.texture_paths.end());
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
    job.output.png = true;
  }
  if (!out.scene) {
    out.model_hook =
        std::make_unique<scenes::TimelineHook>(nullptr, job.timeline.fps, job.timeline.start_s);
    job.hook = out.model_hook.get();
  }
  out.hook = out.scene ? &out.scene->timeline_hook() : out.model_hook.get();
  if (o.assemble_only) {
    // Only whole frames of this job are assembled (the rule of --skip-existing).
    job.output.existing_only = true;
    job.output.existing_must_match = true;
  }
  // Written after the frames by run_render, checked by the job before the first frame.
  job.output.contact_sheet = o.contact_sheet;
  job.output.page_dir = o.page;
  if (auto valid = scenes::validate(job); !valid) {
    std::fprintf(stderr, "xanim %s: %s\n", o.verb.c_str(), valid.error().message.c_str());
    return kExitUsage;
  }
  if (!o.page.empty()) {
    if (int code = prepare_page_scene(o, out); code != kExitOk) return code;
  }
  return kExitOk;
}

int run_render(RenderOptions& o) {
  CommandJob command;
  if (int code = make_job(o, command); code != kExitOk) return code;
  scenes::RenderJob& job = command.job;
  const scenes::TimelineHook& hook = *command.hook;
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
    std::fprintf(stderr, "xanim %s: %s\n", o.verb.c_str(), summary.error().message.c_str());
    return exit_for(summary.error().kind);
  }
  // validate() has parsed the pattern already.
  const scenes::OutputPattern pattern = *scenes::OutputPattern::parse(job.output.pattern);
  if (auto written = scenes::write_timeline_file(pattern, hook.timeline()); !written) {
    std::fprintf(stderr, "xanim %s: %s\n", o.verb.c_str(), written.error().message.c_str());
    return kExitOutput;
  }
  if (!o.contact_sheet.empty()) {
    if (auto written =
            scenes::write_job_contact_sheet(o.contact_sheet, pattern, hook.timeline(), o.sheet);
        !written) {
      std::fprintf(stderr, "xanim %s: contact sheet: %s\n", o.verb.c_str(),
                   written.error().message.c_str());
      return kExitOutput;
    }
  }
  if (!o.page.empty()) {
    if (int code = write_behaviour_page(o, job, *summary, pattern, *command.page_scene);
        code != kExitOk) {
      return code;
    }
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
