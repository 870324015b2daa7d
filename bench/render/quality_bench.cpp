// SPDX-License-Identifier: MIT
// Quality benchmark (issue 25): the error of a render against a converged reference of the same
// frame, per sampler setting and sample count, with its render time, and the time each setting
// needs to reach the error of the old default (stratified, 8 spp).
// Usage: xanim_quality_bench [--quick] [--tiny PATH_TO_tiny.x] [--golden]
//   --quick   spp 1..8 only and one frame of each scene (a smoke run)
//   --tiny    tiny.x (default ../shared/xfiles/dxsdk/tiny.x beside the source tree; its frame is
//             skipped with a message when the file is absent)
//   --golden  instead: every golden frame (tests/golden/golden_cases.cpp, 160x90, 4 spp) with
//             the stratified and the Sobol sampler, the numbers the golden update commit lists
//
// The frames: the bundled spaceport (frames 0 and 300), tiny.x (frame 15) and the pipeline
// bench's 64-sphere hierarchy (frame 30), at 320x180 through the production path
// (scenes/pipeline run_render_job, as `xanim render` renders them, EXR written and read back).
// References: 1024 spp, stratified, another seed (so their noise is independent of every
// measured render's), rendered once and cached under the build folder as
// <build>/bench-cache/quality/<key>.exr, the key a hash of the frame, the size, the reference
// settings and version_string() (the binary's version), so a stale reference is never read.
//
// Measures, per frame (rgb = premultiplied linear RGB, ref the reference):
//   relMSE = mean over pixels and the R, G, B channels of (x - ref)^2 / (ref^2 + 1e-2)
//   SSIM   = mean SSIM of the luminance Y = 0.2126 R + 0.7152 G + 0.0722 B clamped to [0, 1]
//            (Wang et al. 2004: 11x11 Gaussian window, sigma 1.5, C1 = 0.01^2, C2 = 0.03^2)
//   time   = render() wall time of the frame (FrameReport::render_s), 2 threads or all
// Time-to-error: per frame, the target is the relMSE of stratified at 8 spp; for each sampler,
// the spp and the time at which its relMSE curve (straight lines between the measured points on
// log-log axes) first reaches the target.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "anim/xfile/writer.h"
#include "base/version.h"
#include "bench/render/hierarchy_model.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "scenes/file/scene_file.h"
#include "scenes/pipeline/render_job.h"
#include "scenes/pipeline/scene_render.h"
#ifdef XANIM_QUALITY_GOLDEN
#include "tests/golden/golden_cases.h"
#endif

namespace {

using namespace xanim;
namespace fs = std::filesystem;

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "xanim_quality_bench: %s\n", what.c_str());
  std::exit(1);  // a benchmark tool may exit; the libraries never do
}

// One measured frame: a scene file or a model, and the job's frame.
struct BenchFrame {
  std::string name;
  fs::path input;
  bool scene_file = false;
  long frame = 0;
  int width = 320, height = 180;
  // Motion blur (the golden spaceport_blur case).
  double shutter = 0.0;
  int motion_steps = 3;
  bool camera_blur = false;
};

// A named change of the render settings: one row of the tables for each sample count. Another
// row (a noise threshold, a sampler variant) is one line in kSettings.
struct Setting {
  const char* name;
  std::function<void(render::RenderSettings&)> apply;
};
const std::vector<Setting> kSettings = {
    {"stratified",
     [](render::RenderSettings& s) { s.sampler = render::sampling::Sampler::stratified; }},
    {"sobol", [](render::RenderSettings& s) { s.sampler = render::sampling::Sampler::sobol; }},
    // Adaptive sampling (--noise-threshold) over Sobol: spp is then the most a pixel takes.
    {"sobol_t0.02",
     [](render::RenderSettings& s) {
       s.sampler = render::sampling::Sampler::sobol;
       s.noise_threshold = 0.02f;
     }},
    {"sobol_t0.05",
     [](render::RenderSettings& s) {
       s.sampler = render::sampling::Sampler::sobol;
       s.noise_threshold = 0.05f;
     }},
    {"sobol_t0.1",
     [](render::RenderSettings& s) {
       s.sampler = render::sampling::Sampler::sobol;
       s.noise_threshold = 0.1f;
     }},
};
constexpr int kReferenceSpp = 1024;
constexpr uint32_t kReferenceSeed = 0x9e3779b9u;
// The old default the time-to-error table aims at.
constexpr const char* kTargetSetting = "stratified";
constexpr int kTargetSpp = 8;

struct Rendered {
  render::Framebuffer image;
  double render_s = 0.0;
};

class FrameTimer final : public scenes::pipeline::JobObserver {
 public:
  void on_warning(const std::string&) override {}
  void on_loaded(const anim::xfile::Model&) override {}
  void on_frame(const scenes::pipeline::FrameReport& r) override { render_s += r.render_s; }
  double render_s = 0.0;
};

Rendered render_frame(const BenchFrame& f, int spp,
                      const std::function<void(render::RenderSettings&)>& apply, uint32_t seed,
                      const fs::path& dir) {
  std::unique_ptr<scenes::pipeline::SceneRender> sr;
  scenes::pipeline::RenderJob plain;
  scenes::pipeline::RenderJob* job = &plain;
  if (f.scene_file) {
    auto spec = scenes::file::load_scene_file(f.input);
    if (!spec) die(spec.error().message);
    auto made = scenes::pipeline::SceneRender::create(std::move(*spec));
    if (!made) die(made.error().message);
    sr = std::move(*made);
    job = &sr->job();
  } else {
    plain.model = f.input;
  }
  job->frames = scenes::playback::FrameRange{f.frame, f.frame};
  job->frame_list.clear();
  job->duration_s.reset();
  job->settings.width = f.width;
  job->settings.height = f.height;
  job->settings.spp = spp;
  job->settings.seed = seed;
  job->settings.threads = 0;
  apply(job->settings);
  job->shutter.fraction = f.shutter;
  job->shutter.motion_steps = f.motion_steps;
  job->shutter.camera_blur = f.camera_blur;
  job->output.png = false;
  job->output.previews.clear();
  job->output.skip_existing = false;
  job->output.burn_in = false;
  fs::create_directories(dir);
  job->output.pattern = (dir / "q.####.exr").string();
  FrameTimer timer;
  auto done = scenes::pipeline::run_render_job(*job, &timer);
  if (!done) die(f.name + ": " + done.error().message);
  char stem[32];
  std::snprintf(stem, sizeof stem, "q.%04ld.exr", f.frame);
  auto image = render::read_exr((dir / stem).string());
  if (!image) die(image.error().message);
  fs::remove(dir / stem);
  return Rendered{std::move(*image), timer.render_s};
}

// FNV-1a over the text that names a reference.
std::string cache_key(const BenchFrame& f) {
  char text[512];
  std::snprintf(text, sizeof text,
                "%s|%s|%ld|%dx%d|%d spp stratified seed %u|shutter %.17g %d %d|%s", f.name.c_str(),
                fs::absolute(f.input).lexically_normal().string().c_str(), f.frame, f.width,
                f.height, kReferenceSpp, kReferenceSeed, f.shutter, f.motion_steps,
                f.camera_blur ? 1 : 0, version_string().c_str());
  uint64_t h = 1469598103934665603ull;
  for (const char* p = text; *p; ++p) h = (h ^ static_cast<unsigned char>(*p)) * 1099511628211ull;
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return f.name + "-" + out;
}

render::Framebuffer reference(const BenchFrame& f, const fs::path& cache, const fs::path& scratch) {
  const fs::path path = cache / (cache_key(f) + ".exr");
  if (fs::exists(path)) {
    auto image = render::read_exr(path.string());
    if (image && image->width == f.width && image->height == f.height) return std::move(*image);
  }
  std::printf("  (rendering the %d spp reference of %s frame %ld: %s)\n", kReferenceSpp,
              f.name.c_str(), f.frame, path.string().c_str());
  std::fflush(stdout);
  Rendered r = render_frame(
      f, kReferenceSpp,
      [](render::RenderSettings& s) { s.sampler = render::sampling::Sampler::stratified; },
      kReferenceSeed, scratch);
  fs::create_directories(cache);
  const fs::path tmp = cache / (cache_key(f) + ".tmp.exr");
  if (auto w = render::write_exr(tmp.string(), r.image); !w) die(w.error().message);
  fs::rename(tmp, path);
  return std::move(r.image);
}

double rel_mse(const render::Framebuffer& x, const render::Framebuffer& ref) {
  double sum = 0.0;
  for (std::size_t i = 0; i < ref.rgba.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(x.rgba[i][c]) - ref.rgba[i][c];
      sum += d * d / (static_cast<double>(ref.rgba[i][c]) * ref.rgba[i][c] + 1e-2);
    }
  }
  return sum / (3.0 * static_cast<double>(ref.rgba.size()));
}

// SSIM of the luminance (the header's formula), Gaussian windows as separable blurs.
double ssim(const render::Framebuffer& a, const render::Framebuffer& b) {
  const int w = a.width, h = a.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  auto luma = [](const glm::vec4& p) {
    return std::clamp(0.2126 * p.r + 0.7152 * p.g + 0.0722 * p.b, 0.0, 1.0);
  };
  std::vector<double> x(n), y(n), xx(n), yy(n), xy(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = luma(a.rgba[i]);
    y[i] = luma(b.rgba[i]);
    xx[i] = x[i] * x[i];
    yy[i] = y[i] * y[i];
    xy[i] = x[i] * y[i];
  }
  double kernel[11], total = 0.0;
  for (int k = 0; k < 11; ++k) total += kernel[k] = std::exp(-(k - 5) * (k - 5) / (2 * 1.5 * 1.5));
  for (double& k : kernel) k /= total;
  // Clamped at the edges: every window holds 11x11 weights.
  auto blur = [&](std::vector<double>& v) {
    std::vector<double> t(n);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        double s = 0.0;
        for (int k = 0; k < 11; ++k) s += kernel[k] * v[r * w + std::clamp(c + k - 5, 0, w - 1)];
        t[r * w + c] = s;
      }
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        double s = 0.0;
        for (int k = 0; k < 11; ++k) s += kernel[k] * t[std::clamp(r + k - 5, 0, h - 1) * w + c];
        v[r * w + c] = s;
      }
  };
  for (auto* v : {&x, &y, &xx, &yy, &xy}) blur(*v);
  constexpr double kC1 = 0.01 * 0.01, kC2 = 0.03 * 0.03;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double vx = xx[i] - x[i] * x[i], vy = yy[i] - y[i] * y[i], cxy = xy[i] - x[i] * y[i];
    sum += (2 * x[i] * y[i] + kC1) * (2 * cxy + kC2) /
           ((x[i] * x[i] + y[i] * y[i] + kC1) * (vx + vy + kC2));
  }
  return sum / static_cast<double>(n);
}

struct Point {
  int spp;
  double rel_mse, ssim, time_s;
};

// Where the log-log polyline through `pts` (ascending spp) first reaches `target`: the spp and
// the time there, each interpolated in log space along the crossing segment. nullopt when it
// never does within the measured range.
struct Crossing {
  double spp, time_s;
};
std::optional<Crossing> reach(const std::vector<Point>& pts, double target) {
  if (pts.empty()) return std::nullopt;
  if (pts[0].rel_mse <= target) return Crossing{static_cast<double>(pts[0].spp), pts[0].time_s};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (pts[i].rel_mse > target) continue;
    const double a = std::log(pts[i - 1].rel_mse), b = std::log(pts[i].rel_mse);
    const double u = (std::log(target) - a) / (b - a);
    auto lerp_log = [u](double p, double q) {
      return std::exp(std::log(p) + u * (std::log(q) - std::log(p)));
    };
    return Crossing{lerp_log(pts[i - 1].spp, pts[i].spp),
                    lerp_log(std::max(pts[i - 1].time_s, 1e-6), std::max(pts[i].time_s, 1e-6))};
  }
  return std::nullopt;
}

int run_quality(const std::vector<BenchFrame>& frames, const std::vector<int>& spps,
                const fs::path& cache, const fs::path& scratch) {
  std::printf(
      "relMSE = mean over pixels and R,G,B of (x - ref)^2 / (ref^2 + 1e-2); SSIM of the "
      "luminance; reference %d spp stratified, seed %#x; time = render() wall time\n",
      kReferenceSpp, kReferenceSeed);
  // results[frame][setting] = the curve over spps
  std::vector<std::vector<std::vector<Point>>> results(frames.size());
  for (std::size_t fi = 0; fi < frames.size(); ++fi) {
    const BenchFrame& f = frames[fi];
    const render::Framebuffer ref = reference(f, cache, scratch);
    std::printf("\n%s frame %ld, %dx%d\n", f.name.c_str(), f.frame, f.width, f.height);
    std::printf("  %-12s %5s %12s %8s %10s\n", "sampler", "spp", "relMSE", "SSIM", "time ms");
    results[fi].resize(kSettings.size());
    for (std::size_t si = 0; si < kSettings.size(); ++si) {
      for (int spp : spps) {
        // The faster of two runs: a frame takes milliseconds, and the machine is shared.
        Rendered r = render_frame(f, spp, kSettings[si].apply, 0, scratch);
        const double again = render_frame(f, spp, kSettings[si].apply, 0, scratch).render_s;
        const Point p{spp, rel_mse(r.image, ref), ssim(r.image, ref), std::min(r.render_s, again)};
        results[fi][si].push_back(p);
        std::printf("  %-12s %5d %12.6f %8.4f %10.2f\n", kSettings[si].name, spp, p.rel_mse, p.ssim,
                    p.time_s * 1e3);
        std::fflush(stdout);
      }
    }
  }
  std::size_t target_setting = 0;
  for (std::size_t si = 0; si < kSettings.size(); ++si)
    if (std::string(kSettings[si].name) == kTargetSetting) target_setting = si;
  std::printf(
      "\ntime-to-error: the spp and time at which each sampler reaches the relMSE of %s "
      "%d spp (log-log interpolation; ratio = time / %s's time)\n",
      kTargetSetting, kTargetSpp, kTargetSetting);
  std::printf("  %-22s %-12s %12s %8s %10s %7s\n", "frame", "sampler", "target", "spp", "time ms",
              "ratio");
  for (std::size_t fi = 0; fi < frames.size(); ++fi) {
    const auto& base = results[fi][target_setting];
    double target = -1.0;
    for (const Point& p : base)
      if (p.spp == kTargetSpp) target = p.rel_mse;
    if (target < 0) continue;
    const std::optional<Crossing> own = reach(base, target);
    char label[64];
    std::snprintf(label, sizeof label, "%s %ld", frames[fi].name.c_str(), frames[fi].frame);
    for (std::size_t si = 0; si < kSettings.size(); ++si) {
      const std::optional<Crossing> c = reach(results[fi][si], target);
      if (!c) {
        std::printf("  %-22s %-12s %12.6f %8s %10s %7s\n", label, kSettings[si].name, target,
                    "> max", "-", "-");
        continue;
      }
      std::printf("  %-22s %-12s %12.6f %8.2f %10.2f %7.3f\n", label, kSettings[si].name, target,
                  c->spp, c->time_s * 1e3, own ? c->time_s / own->time_s : 0.0);
    }
  }
  return 0;
}

#ifdef XANIM_QUALITY_GOLDEN
// Every golden frame at the golden settings: relMSE against its converged reference with each
// sampler (the golden update commit's numbers).
int run_golden(const fs::path& source, const fs::path& cache, const fs::path& scratch) {
  std::printf("golden frames at %dx%d, %d spp: relMSE against a %d spp stratified reference\n",
              golden::kWidth, golden::kHeight, golden::kSpp, kReferenceSpp);
  std::printf("  %-28s", "frame");
  for (const Setting& s : kSettings) std::printf(" %12s", s.name);
  std::printf("\n");
  for (const golden::GoldenCase& c : golden::golden_cases()) {
    if (c.smoke) continue;
    for (const golden::FrameCheck& fc : c.frames) {
      BenchFrame f{c.name,         source / "scenes" / "bundled" / c.scene / "scene.json",
                   true,           fc.frame,
                   golden::kWidth, golden::kHeight,
                   c.shutter,      c.motion_steps,
                   c.camera_blur};
      const render::Framebuffer ref = reference(f, cache, scratch);
      char label[64];
      std::snprintf(label, sizeof label, "%s.%04ld", c.name.c_str(), fc.frame);
      std::printf("  %-28s", label);
      for (const Setting& s : kSettings) {
        std::printf(" %12.6f",
                    rel_mse(render_frame(f, golden::kSpp, s.apply, 0, scratch).image, ref));
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  return 0;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, golden_mode = false;
  const fs::path source = XANIM_SOURCE_DIR;
  fs::path tiny = source / "../shared/xfiles/dxsdk/tiny.x";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--quick") {
      quick = true;
    } else if (arg == "--golden") {
      golden_mode = true;
    } else if (arg == "--tiny" && i + 1 < argc) {
      tiny = argv[++i];
    } else {
      die("usage: xanim_quality_bench [--quick] [--tiny PATH_TO_tiny.x] [--golden]");
    }
  }
  const fs::path cache = fs::path(XANIM_BENCH_CACHE_DIR) / "quality";
  const fs::path scratch =
      fs::temp_directory_path() / ("xanim_quality_bench_" + std::to_string(::getpid()));
  std::printf("xanim_quality_bench %s%s\n", version_string().c_str(), quick ? " (quick)" : "");
  int rc = 0;
  if (golden_mode) {
#ifdef XANIM_QUALITY_GOLDEN
    rc = run_golden(source, cache, scratch);
#else
    die("--golden needs the golden cases (a build with the tests)");
#endif
  } else {
    std::vector<BenchFrame> frames;
    const fs::path spaceport = source / "scenes/bundled/spaceport/scene.json";
    frames.push_back({"spaceport", spaceport, true, 0});
    if (!quick) frames.push_back({"spaceport", spaceport, true, 300});
    if (fs::exists(tiny)) {
      frames.push_back({"tiny", tiny, false, 15});
    } else {
      std::printf("(tiny.x skipped: %s not found)\n", tiny.string().c_str());
    }
    // The pipeline bench's scene, written once as an .X file beside the references.
    fs::create_directories(cache);
    const fs::path pipeline = cache / "pipeline_hierarchy.x";
    if (auto saved = anim::xfile::save_text_file(bench::hierarchy_model(50, 50), pipeline); !saved)
      die(saved.error().message);
    frames.push_back({"pipeline", pipeline, false, 30});
    const std::vector<int> spps =
        quick ? std::vector<int>{1, 2, 4, 8} : std::vector<int>{1, 2, 4, 8, 16, 32};
    rc = run_quality(frames, spps, cache, scratch);
  }
  fs::remove_all(scratch);
  return rc;
}
