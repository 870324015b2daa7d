// SPDX-License-Identifier: MIT
//
// The render job: its checks, its preparation (load, set choice, range, conversion, framing) and
// the frame loop. The framing pass is in job_framing.cpp, the output folder in output_dir.cpp
// (output patterns are scenes/playback/output_pattern.h's).
#define XANIM_PIPELINE_INTERNAL  // scenes/pipeline/internal/ is private to scenes/pipeline/
#include "scenes/pipeline/render_job.h"

#include <algorithm>
#include <cassert>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <set>
#include <system_error>
#include <utility>

#include "anim/xfile/loader.h"
#include "base/version.h"
#include "render/burn_in.h"
#include "render/exr_check.h"
#include "render/image_io.h"
#include "render/overlay.h"
#include "render/preview_writer.h"
#include "render/writer_queue.h"
#include "scenes/file/scene_setup.h"
#include "scenes/pipeline/internal/render_job_parts.h"
#include "scenes/pipeline/model_scene.h"
#include "scenes/pipeline/overlay_layers.h"

namespace xanim::scenes::pipeline {
namespace {

namespace fs = std::filesystem;
using internal::fail;
using internal::framing_pass;
using internal::parent_or_dot;
using internal::prepare_output_dir;
using internal::Prepared;
using internal::remove_stale_temporaries;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

bool finite_vec(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Expected<void> validate_range(const playback::FrameRange& r, const char* what) {
  if (r.first < 0) return unexpected(std::string(what) + ": frame numbers must be >= 0");
  if (r.last < r.first) {
    return unexpected(std::string(what) + ": range " + std::to_string(r.first) + "-" +
                      std::to_string(r.last) + " is inverted (empty)");
  }
  return ok();
}

void warn(JobObserver* observer, const std::string& message) {
  if (observer) observer->on_warning(message);
}

// A mesh that draws something: one triangle of non-zero area at least.
bool has_area(const ConvertedMesh& mesh) {
  const std::vector<glm::vec3>& p = mesh.data.positions;
  for (const glm::uvec3& t : mesh.data.triangles) {
    const glm::vec3 n = glm::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
    if (glm::length(n) > 0.0f && std::isfinite(glm::length(n))) return true;
  }
  return false;
}

double period_of(const anim::xfile::Model& model) {
  return model.controller ? file::longest_enabled_period(*model.controller) : 0.0;
}

// The default range: the duration, else one period of the longest set on an enabled track,
// else (a still model) the still model's turntable.
playback::FrameRange default_range(const RenderJob& job, const anim::xfile::Model& model) {
  // Frames 0 .. round(period · fps) − 1: the frame at the period's end is the loop's first
  // again, so it is not rendered (a timeline, scene_setup.h, includes it).
  const double period_s = period_of(model);
  const double seconds = job.duration_s ? *job.duration_s
                         : period_s > 0 ? period_s
                                        : kStillModelDurationS;
  const long count = std::max(1L, std::lround(seconds * job.timeline.fps));
  return {0, count - 1};
}

xanim::Expected<std::unique_ptr<Prepared>> prepare(const RenderJob& job, JobObserver* observer) {
  if (auto valid = validate(job); !valid) {
    return unexpected(fail(ErrorKind::usage, std::move(valid).error().message));
  }
  anim::xfile::LoadOptions load;
  load.ticks_per_second = job.ticks_per_second;
  load.default_ticks_per_second = job.default_ticks_per_second;
  load.texture_paths = job.texture_paths;
  auto loaded = anim::xfile::load_file(job.model, load);
  if (!loaded) return unexpected(std::move(loaded).error());
  if (auto added = anim::xfile::add_animation_files(*loaded, job.animation_files, load); !added) {
    return unexpected(std::move(added).error());
  }
  auto p = std::make_unique<Prepared>();
  p->model = std::move(loaded).value();
  anim::xfile::Model& model = p->model;
  if (observer) observer->on_loaded(model);

  // The scene's set-up first, then --set over it (scene_render.h: a flag wins).
  if (job.configure) {
    if (auto configured = job.configure(model); !configured) return unexpected(configured.error());
  }
  if (job.set) {
    if (auto selected = file::select_set(model, *job.set); !selected)
      return unexpected(selected.error());
  }
  if (!job.compress.empty()) {
    std::deque<file::CompressedSetRecord> records;
    if (auto compressed = file::compress_sets(model, job.compress, records); !compressed) {
      return unexpected(compressed.error());
    }
  }
  p->plan.animated = model.controller != nullptr;
  if (model.controller) {
    if (auto set = model.controller->track_animation_set(0)) p->plan.set_name = set->name();
  }
  p->plan.frames = job.frames ? *job.frames : default_range(job, model);
  if (job.frames) p->plan.frame_list = job.frame_list;
  // The shot frames the camera, so a chunk's pictures do not depend on where the chunk lies.
  p->plan.shot = job.shot ? *job.shot : default_range(job, model);
  p->plan.framing = job.framing ? *job.framing : p->plan.shot;
  p->plan.turntable_deg = job.camera.from
                              ? 0.0f
                              : job.camera.turntable_deg.value_or(
                                    period_of(model) > 0 ? 0.0f : kStillModelTurntableDeg);

  // Output pattern before any heavy work, so a bad path fails fast.
  if (auto pattern = playback::OutputPattern::parse(job.output.pattern); !pattern) {
    return unexpected(fail(ErrorKind::usage, pattern.error().message));
  } else {
    p->pattern = *pattern;
  }
  if (!p->pattern->has_placeholder() && p->plan.frame_count() > 1) {
    return unexpected(fail(ErrorKind::usage, "--out " + job.output.pattern +
                                                 " has no frame number placeholder ('#' or "
                                                 "'%04d') but " +
                                                 std::to_string(p->plan.frame_count()) +
                                                 " frames are rendered"));
  }

  std::vector<std::string> warnings;
  ConvertOptions convert;
  convert.alpha_blend = job.alpha_blend;
  auto converted = convert_model(model, convert, &warnings);
  for (const std::string& w : warnings) warn(observer, w);
  if (!converted.has_value()) return unexpected(fail(ErrorKind::input, converted.error().message));
  p->converted = std::move(converted).value();
  p->plan.meshes = p->converted.meshes.size();
  for (const ConvertedMesh& m : p->converted.meshes) p->plan.skinned_meshes += m.data.skin ? 1 : 0;
  if (std::none_of(p->converted.meshes.begin(), p->converted.meshes.end(), has_area) &&
      !job.output.existing_only) {
    // 40 empty frames and exit 0 would pass for a render: ask for them explicitly.
    const std::string what =
        model.source_name + " has no mesh to render (" +
        (p->converted.meshes.empty() ? std::string("no mesh with triangles")
                                     : "no triangle of non-zero area in its " +
                                           std::to_string(p->converted.meshes.size()) + " meshes") +
        ")";
    if (!job.allow_empty) {
      return unexpected(fail(ErrorKind::input, what + "; give --allow-empty to render the empty "
                                                      "frames anyway"));
    }
    warn(observer, what + "; the frames are empty (--allow-empty)");
  }
  p->world_from_local.resize(model.hierarchy.size());

  // The bind pose's extent, in model space, against the up axis in use (up_axis.h).
  if (auto world = model.hierarchy.compute_world_from_local(p->world_from_local); world) {
    const render::Box bind = posed_bounds(p->converted, p->world_from_local);
    if (!bind.empty()) {
      if (auto lying = playback::lying_axis(anim::Vec3(bind.hi - bind.lo), job.up_axis)) {
        p->plan.up_axis_note =
            model.source_name + ": " + playback::lying_axis_hint(*lying, job.up_axis);
      }
    }
  }

  p->world_from_model = playback::world_from_model(job.up_axis);
  const bool needs_bound =
      !job.camera.from || !job.camera.to || job.settings.ground.mode != render::GroundMode::none;
  if (needs_bound) {
    auto pass = framing_pass(job, *p, /*fit=*/!job.camera.from);
    if (!pass) return unexpected(pass.error());
    const render::Box* box = &pass->box;
    p->plan.orbit = pass->orbit;
    if (box->empty()) {
      warn(observer, model.source_name + ": nothing visible in frames " +
                         std::to_string(p->plan.framing.first) + "-" +
                         std::to_string(p->plan.framing.last) + "; framing the unit sphere");
    }
    p->plan.bound = box->bounding_sphere();
    p->plan.ground_height = box->empty() ? 0.0f : box->lo.y;
  }

  render::RenderSettings& s = p->settings;
  s = job.settings;
  s.ground.height = p->plan.ground_height;
  // The overlays' depth test reads the frame's own depth, which costs the tracer a compare per
  // sample and leaves the colour alone; the EXRs get it only when asked for (run_render_job).
  if (job.overlays.wireframe || (job.overlays.skeleton && !job.overlays.skeleton_xray)) {
    s.aov_depth = true;
  }
  // Without a noise threshold every pixel takes spp samples: an spp channel would say nothing,
  // and the --aovs files stay as they were.
  if (s.noise_threshold == 0.0f) s.aov_spp = false;
  if (Expected<void> st = render::validate_settings(s); !st.has_value()) {
    return unexpected(fail(ErrorKind::usage, st.error().message));
  }
  // The camera is checked at its first and last frame (a turntable only turns in between).
  for (long k : {p->plan.frames.first, p->plan.frames.last}) {
    if (Expected<void> st = render::validate_camera(p->camera_at(job, k)); !st.has_value()) {
      return unexpected(fail(ErrorKind::usage,
                             "camera at frame " + std::to_string(k) + ": " + st.error().message));
    }
  }
  if (observer) observer->on_plan(p->plan);
  return p;
}

// The model at every shutter step of the sampler's current frame, placed in `scene` (one
// transform or vertex buffer per step). `step_world` holds steps × hierarchy matrices.
Expected<void> pose_shutter(playback::ShutterSampler& sampler, const Prepared& p,
                            std::vector<anim::Mat4>& step_world, std::size_t steps,
                            ModelScene& scene) {
  const std::size_t n = p.world_from_local.size();
  for (std::size_t i = 0; i < steps; ++i) {
    auto pose = sampler.pose(static_cast<int>(i));
    if (!pose)
      return unexpected(std::move(pose).error().with_context("shutter step " + std::to_string(i)));
    if (auto world = p.model.hierarchy.compute_world_from_local(
            *pose, std::span<anim::Mat4>(step_world).subspan(i * n, n), p.world_from_model);
        !world) {
      return unexpected(std::move(world).error().with_context("world matrix pass"));
    }
  }
  return scene.pose_steps(step_world, steps);
}

// The turntable camera at each shutter step of frame `k` with camera blur (render()'s camera
// per step), else none: the frame's own camera. A still camera (explicit, or a turntable that
// does not turn) gets none either: it is the same at every step.
void shutter_cameras(const RenderJob& job, const Prepared& p, long k,
                     std::vector<render::Camera>& cameras) {
  cameras.clear();
  if (!job.shutter.open() || !job.shutter.camera_blur || job.camera.from ||
      p.plan.turntable_deg == 0.0f) {
    return;
  }
  const double t = playback::frame_time_s(job.timeline, k);
  for (int i = 0; i < job.shutter.motion_steps; ++i) {
    // The turntable turns with the frame number; a shutter time is a fractional frame.
    const double frame =
        static_cast<double>(k) +
        (playback::shutter_time_s(job.timeline, job.shutter, k, i) - t) * job.timeline.fps;
    cameras.push_back(p.camera_at(job, frame));
  }
}

// "0.5 center, 3 steps" and ", camera blur": the xanim:shutter attribute of a blurred frame.
std::string shutter_text(const playback::ShutterSpec& shutter) {
  char fraction[32];
  std::snprintf(fraction, sizeof fraction, "%.17g", shutter.fraction);
  return std::string(fraction) + " " +
         std::string(playback::shutter_position_name(shutter.position)) + ", " +
         std::to_string(shutter.motion_steps) + " steps" +
         (shutter.camera_blur ? ", camera blur" : "");
}

// The noise threshold as the EXRs carry it: the float's shortest decimal read as a double, so that
// 0.05 reads 0.05 and not 0.05000000074505806.
double noise_threshold_attribute(float threshold) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text - 1, threshold).ptr;
  *end = '\0';
  return std::strtod(text, nullptr);
}

// Every attribute of frame_identity is written here with the same value: a resume keeps only
// frames that match it.
render::Metadata frame_metadata(const RenderJob& job, const Prepared& p, long frame, double time_s,
                                double global_time_s) {
  render::Metadata m;
  m.emplace_back("xanim:frame", static_cast<int>(frame));
  m.emplace_back("xanim:time_s", time_s);
  m.emplace_back("xanim:global_time_s", global_time_s);
  m.emplace_back("xanim:fps", job.timeline.fps);
  m.emplace_back("xanim:model", job.model.string());
  if (!job.scene.empty()) m.emplace_back("xanim:scene", job.scene);
  if (p.plan.animated) m.emplace_back("xanim:set", p.plan.set_name);
  m.emplace_back("xanim:spp", job.settings.spp);
  if (job.settings.sampler != render::sampling::Sampler::stratified) {
    m.emplace_back("xanim:sampler",
                   std::string(render::sampling::sampler_name(job.settings.sampler)));
  }
  if (job.shutter.open()) m.emplace_back("xanim:shutter", shutter_text(job.shutter));
  if (job.settings.noise_threshold > 0.0f) {
    m.emplace_back("xanim:noise_threshold",
                   noise_threshold_attribute(job.settings.noise_threshold));
  }
  if (job.overlays.any()) m.emplace_back("xanim:overlay", playback::overlays_text(job.overlays));
  return m;
}

}  // namespace

void JobObserver::on_loaded(const anim::xfile::Model& model) {
  for (const anim::xfile::Warning& w : model.warnings) on_warning(w.message);
}

std::vector<std::string> burn_in_lines(const RenderJob& job, const JobPlan& plan, long frame) {
  char time[48];
  std::snprintf(time, sizeof time, "%.3f s", playback::frame_time_s(job.timeline, frame));
  std::string first = job.model.filename().string();
  if (plan.animated) first += "  " + (plan.set_name.empty() ? "(unnamed)" : plan.set_name);
  return {first, "frame " + std::to_string(frame) + "  " + time + "  " +
                     render::smpte_timecode(frame, job.timeline.fps)};
}

render::ExrIdentity frame_identity(const RenderJob& job, const JobPlan& plan) {
  render::ExrIdentity id;
  id.width = job.settings.width;
  id.height = job.settings.height;
  id.attributes = {
      {"xanim:fps", job.timeline.fps},
      {"xanim:model", job.model.string(), /*is_path=*/true},
      {"xanim:scene",
       job.scene.empty() ? std::nullopt : std::optional<render::MetadataValue>(job.scene),
       /*is_path=*/true},
      {"xanim:set",
       plan.animated ? std::optional<render::MetadataValue>(plan.set_name) : std::nullopt},
      {"xanim:spp", job.settings.spp},
      // Absent for the stratified sampler, as in every EXR made before the Sobol sampler (whose
      // frames were all stratified): a resume keeps those with --sampler stratified.
      {"xanim:sampler", job.settings.sampler != render::sampling::Sampler::stratified
                            ? std::optional<render::MetadataValue>(
                                  std::string(render::sampling::sampler_name(job.settings.sampler)))
                            : std::nullopt},
      // Absent without blur, so a resume of blurred frames without it renders them again.
      {"xanim:shutter", job.shutter.open()
                            ? std::optional<render::MetadataValue>(shutter_text(job.shutter))
                            : std::nullopt},
  };
  // Only when drawn, so that farm.json records of jobs without overlays stay as they were; a
  // resume without overlays still refuses frames that have some (run_render_job).
  if (job.overlays.any()) {
    id.attributes.push_back({"xanim:overlay", playback::overlays_text(job.overlays)});
  }
  // The same for adaptive sampling: only when on (a resume without it refuses frames that have
  // it, run_render_job).
  if (job.settings.noise_threshold > 0.0f) {
    id.attributes.push_back(
        {"xanim:noise_threshold", noise_threshold_attribute(job.settings.noise_threshold)});
  }
  return id;
}

float CameraOptions::elevation() const {
  return elevation_deg.value_or(kDefaultElevationDeg);
}

render::RenderSettings default_job_settings() {
  render::RenderSettings settings;
  settings.spp = 16;
  settings.ground.mode = render::GroundMode::shadow_catcher;
  // A soft key: shadows with a visible penumbra read as studio light, not as noon sun.
  settings.lighting.key.angular_diameter_deg = kStudioKeyAngularDiameterDeg;
  // A rim from behind separates the silhouette from the background.
  settings.lighting.rim.radiance = glm::vec3(kStudioRimRadiance);
  return settings;
}

Expected<void> validate(const RenderJob& job) {
  if (job.model.empty()) return unexpected("no model file given");
  if (auto valid = validate(job.timeline); !valid) return valid;
  if (job.ticks_per_second &&
      !(std::isfinite(*job.ticks_per_second) && *job.ticks_per_second > 0)) {
    return unexpected("ticks per second must be a number > 0");
  }
  if (job.frames && job.duration_s)
    return unexpected("give either a frame range or a duration, not both");
  if (job.frames) {
    if (auto valid = validate_range(*job.frames, "frames"); !valid) return valid;
  }
  if (!job.frame_list.empty()) {
    if (!job.frames) return unexpected("a frame list needs its frame range");
    if (!std::is_sorted(job.frame_list.begin(), job.frame_list.end()) ||
        std::adjacent_find(job.frame_list.begin(), job.frame_list.end()) != job.frame_list.end() ||
        job.frame_list.front() < job.frames->first || job.frame_list.back() > job.frames->last) {
      return unexpected("a frame list must be sorted, unique and within its range");
    }
    const bool consecutive = job.frame_list.back() - job.frame_list.front() + 1 ==
                             static_cast<long>(job.frame_list.size());
    if (!consecutive && !job.output.previews.empty()) {
      return unexpected(
          "a preview movie shows consecutive frames at the fps: give a range A-B, not a frame "
          "list, with --preview");
    }
  }
  if (job.framing) {
    if (auto valid = validate_range(*job.framing, "framing"); !valid) return valid;
  }
  if (job.shot) {
    if (auto valid = validate_range(*job.shot, "shot"); !valid) return valid;
  }
  if (job.duration_s && !(std::isfinite(*job.duration_s) && *job.duration_s > 0.0)) {
    return unexpected("duration must be a number of seconds > 0");
  }
  const CameraOptions& c = job.camera;
  if (!(c.fov_deg > 0.0f && c.fov_deg <= 179.0f))
    return unexpected("fov must be in (0, 179] degrees");
  if (c.to && !c.from) return unexpected("a camera target needs a camera position (--camera-from)");
  if (c.from && !finite_vec(*c.from)) return unexpected("camera position must be finite");
  if (c.to && !finite_vec(*c.to)) return unexpected("camera target must be finite");
  if (!finite_vec(c.up) || glm::length(c.up) == 0.0f)
    return unexpected("up must be a finite non-zero vector");
  // A value that changes nothing (a still turntable, eye level) is no conflict.
  if (c.from && (c.turntable_deg.value_or(0.0f) != 0.0f || c.elevation_deg.value_or(0.0f) != 0.0f ||
                 c.azimuth_deg != 0.0f)) {
    return unexpected(
        "turntable, azimuth and elevation apply to the automatic camera, not to an explicit "
        "--camera-from");
  }
  if (!std::isfinite(c.turntable_deg.value_or(0.0f)) || !std::isfinite(c.azimuth_deg)) {
    return unexpected("turntable and azimuth must be finite");
  }
  if (!(c.elevation() > -89.0f && c.elevation() < 89.0f)) {
    return unexpected("elevation must be in (-89, 89) degrees");
  }
  if (!(c.margin >= 0.0f && std::isfinite(c.margin))) return unexpected("margin must be >= 0");
  if (auto valid = playback::validate(job.shutter); !valid) return valid;
  // The settings' own ranges: the renderer's one validator (the ground height comes later).
  if (auto valid = render::validate_settings(job.settings); !valid) return valid;
  const OutputOptions& r = job.output;
  // Checked here, before anything renders, rather than by the writer at the first frame. The
  // default (zip or piz) is lossless.
  if (job.settings.aov_cryptomatte && r.compression && !render::keeps_float_bits(*r.compression)) {
    return unexpected("--compression " + std::string(render::exr_compression_name(*r.compression)) +
                      " is lossy on 32-bit float channels and would corrupt the Cryptomatte ids "
                      "and coverages that --aovs writes; use none, rle, zips, zip, piz, auto (the "
                      "default), b44 or b44a (lossy on half colour only), or drop --aovs");
  }
  if (!r.previews.empty()) {
    std::set<std::string> seen;
    for (const std::string& movie : r.previews) {
      if (!render::is_preview_path(movie)) {
        return unexpected("preview \"" + movie + "\": the file must end in .mp4 or .gif");
      }
      if (!seen.insert(fs::path(movie).lexically_normal().string()).second) {
        return unexpected("preview \"" + movie + "\" is given twice");
      }
    }
    if (auto rate = render::frame_rate_from_fps(job.timeline.fps); !rate) {
      return unexpected(rate.error().with_context("preview"));
    }
  }
  if (!r.contact_sheet.empty()) {
    std::string ext = fs::path(r.contact_sheet).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (ext != ".png") {
      return unexpected("contact sheet " + r.contact_sheet + ": the file must end in .png");
    }
  }
  if (auto pattern = playback::OutputPattern::parse(r.pattern); !pattern)
    return unexpected(pattern.error());
  return ok();
}

// The outputs written after the frames (OutputOptions::contact_sheet, page_dir), checked before
// the first frame so that a typo costs nothing.
Expected<void> check_later_outputs(const OutputOptions& out) {
  if (!out.contact_sheet.empty()) {
    std::error_code ec;
    if (fs::is_directory(out.contact_sheet, ec)) {
      return unexpected(fail(ErrorKind::output,
                             "contact sheet " + out.contact_sheet + " is a folder, not a file"));
    }
    if (auto dir = prepare_output_dir(parent_or_dot(out.contact_sheet)); !dir) {
      return unexpected(dir.error().with_context("contact sheet " + out.contact_sheet));
    }
  }
  if (!out.page_dir.empty()) {
    if (auto dir = prepare_output_dir(out.page_dir); !dir) {
      return unexpected(dir.error().with_context("page " + out.page_dir));
    }
  }
  return ok();
}

xanim::Expected<JobSummary> run_render_job(const RenderJob& job, JobObserver* observer,
                                           const std::atomic<bool>* cancel) {
  const auto setup_start = Clock::now();
  auto prepared = prepare(job, observer);
  if (!prepared) return unexpected(prepared.error());
  Prepared& p = **prepared;
  anim::xfile::Model& model = p.model;
  const playback::FrameRange range = p.plan.frames;
  const playback::OutputPattern& pattern = *p.pattern;

  // Output folders are made and probed before the device exists, so a bad path costs nothing.
  if (auto later = check_later_outputs(job.output); !later) return unexpected(later.error());
  const fs::path out_dir = parent_or_dot(pattern.exr_path(range.first));
  if (auto prepared_dir = prepare_output_dir(out_dir); !prepared_dir)
    return unexpected(prepared_dir.error());
  {
    std::set<std::string> stems;
    for (long k = range.first; k <= range.last; ++k) {
      stems.insert(fs::path(pattern.exr_path(k)).stem().string());
      if (job.output.png) stems.insert(fs::path(pattern.png_path(k)).stem().string());
    }
    remove_stale_temporaries(out_dir, stems);
  }
  std::unique_ptr<render::PreviewWriter> preview;
  if (!job.output.previews.empty()) {
    for (const std::string& movie : job.output.previews) {
      if (auto prepared_dir = prepare_output_dir(parent_or_dot(movie)); !prepared_dir) {
        return unexpected(prepared_dir.error());
      }
    }
    // validate() checked that the rate is one a movie can hold.
    const render::FrameRate rate = *render::frame_rate_from_fps(job.timeline.fps);
    auto opened =
        render::PreviewWriter::open(job.output.previews, p.settings.width, p.settings.height, rate);
    if (!opened.has_value()) return unexpected(fail(ErrorKind::output, opened.error().message));
    preview = std::make_unique<render::PreviewWriter>(std::move(opened).value());
  }

  // An assembly renders nothing, so it builds no Embree device or BVHs.
  std::optional<ModelScene> scene;
  if (!job.output.existing_only) {
    render::DeviceOptions device_options;
    device_options.isa = job.isa;
    auto device = render::Device::create(device_options);
    if (!device.has_value()) return unexpected(fail(ErrorKind::input, device.error().message));
    std::vector<std::string> warnings;
    // The framing pass left a pose of the model there: it places the fixed meshes.
    auto created = ModelScene::create(*device, p.converted, &warnings, p.world_from_local);
    for (const std::string& w : warnings) warn(observer, model.source_name + ": " + w);
    if (!created.has_value()) {
      return unexpected(fail(ErrorKind::input, model.source_name + ": " + created.error().message));
    }
    scene.emplace(std::move(created).value());
  }

  JobSummary summary;
  summary.plan = p.plan;
  const auto start = Clock::now();
  summary.setup_s = seconds(setup_start, start);
  // Without blur the loop alone plays the controller, as it always did; with it the sampler
  // runs the same loop and poses each frame's shutter steps on clones (shutter.h).
  std::optional<playback::FrameLoop> loop;
  std::unique_ptr<playback::ShutterSampler> sampler;
  if (model.controller && job.shutter.open()) {
    auto made = playback::ShutterSampler::create(*model.controller, model.hierarchy, job.timeline,
                                                 job.shutter);
    if (!made) {
      return unexpected(fail(ErrorKind::input,
                             model.source_name + ": the shutter's clone: " + made.error().message));
    }
    sampler = std::move(made).value();
  } else if (model.controller) {
    loop.emplace(*model.controller, job.timeline);
  }
  const std::size_t steps = static_cast<std::size_t>(job.shutter.steps());
  const std::size_t hierarchy_size = p.world_from_local.size();
  std::vector<anim::Mat4> step_world(sampler ? steps * hierarchy_size : 0);
  std::vector<render::Camera> cameras;  // one per step with camera blur, else none
  render::WriterQueue queue(2);
  render::RenderProgress tile_progress;
  // framesPerSecond as the rational the fps stands for (30000/1001 for 29.97); a rate no
  // fraction matches, or one beyond int, leaves the attribute out (xanim:fps has it anyway).
  std::optional<std::pair<int, int>> exr_rate;
  if (auto rate = render::frame_rate_from_fps(job.timeline.fps);
      rate && rate->numerator <= INT32_MAX && rate->denominator <= INT32_MAX) {
    exr_rate =
        std::pair<int, int>(static_cast<int>(rate->numerator), static_cast<int>(rate->denominator));
  }
  // What every frame of this job carries; a resume and an assembly trust frames that match it.
  const render::ExrIdentity job_identity = frame_identity(job, p.plan);
  auto frame_error = [&](long k, const std::string& message) {
    (void)queue.drain();  // let writes of earlier frames finish; their errors are secondary
    return unexpected(fail(ErrorKind::runtime, "frame " + std::to_string(k) + ": " + message));
  };

  for (long index = 0; index < p.plan.frame_count(); ++index) {
    const long k = p.plan.frame_at(index);
    if (cancel && cancel->load()) {
      Expected<void> drained = queue.drain();
      std::string message = "interrupted before frame " + std::to_string(k);
      if (index > 0 && p.plan.frame_list.empty()) {
        message += "; frames " + std::to_string(range.first) + "-" + std::to_string(k - 1) +
                   " are complete";
      } else if (index > 0) {
        message += "; the " + std::to_string(index) + " listed frames before it are complete";
      }
      if (!drained.has_value()) message += " (" + drained.error().message + ")";
      return unexpected(fail(ErrorKind::cancelled, message));
    }
    // Frames before k are advanced silently; frame k's own advance reports to the hook.
    if (loop) {
      auto advanced = loop->skip_to(k - 1);
      if (advanced) advanced = loop->next(job.hook ? job.hook->callbacks_for(k) : nullptr);
      if (!advanced) return frame_error(k, advanced.error().message);
    } else if (sampler) {
      auto advanced = sampler->skip_to(k - 1);
      if (advanced) advanced = sampler->next(job.hook ? job.hook->callbacks_for(k) : nullptr);
      if (!advanced) return frame_error(k, advanced.error().message);
    }
    render::Metadata hook_metadata;
    if (job.hook)
      job.hook->after_advance(k, playback::frame_time_s(job.timeline, k), model, hook_metadata);
    FrameReport report;
    report.frame = k;
    report.index = index;
    report.count = p.plan.frame_count();
    report.time_s = playback::frame_time_s(job.timeline, k);
    report.global_time_s = model.controller ? model.controller->time_s() : 0.0;
    report.path = pattern.exr_path(k);
    const std::string png_path = job.output.png ? pattern.png_path(k) : std::string();

    std::error_code ec;
    const bool png_missing = !png_path.empty() && !fs::exists(png_path, ec);
    auto missing_error = [&] {
      (void)queue.drain();
      return unexpected(
          fail(ErrorKind::input, "frame " + std::to_string(k) + ": " + report.path +
                                     " is missing (assembly reads rendered frames only: render it "
                                     "first; `xanim farm status` lists what is missing)"));
    };
    // A file under the frame's name is kept (a resume skips it, an assembly reads it) only when
    // it is whole and this job's; otherwise a resume renders the frame again and says why.
    bool keep = false;
    std::optional<render::Framebuffer> kept_pixels;  // for the movies
    if (job.output.existing_only && !job.output.existing_must_match) {
      // `xanim check --images` judges the frames itself, a missing one too (it is that frame's
      // error there); only a movie, which needs every frame, cannot do without it.
      if (!fs::exists(report.path, ec)) {
        if (preview) {
          (void)queue.drain();
          return unexpected(
              fail(ErrorKind::input, "frame " + std::to_string(k) + ": " + report.path +
                                         " is missing, and the preview movie needs every frame"));
        }
        report.missing = true;
        if (observer) observer->on_frame(report);
        continue;
      }
      keep = true;
    } else if (job.output.skip_existing || job.output.existing_only) {
      render::ExrIdentity identity = job_identity;
      identity.attributes.insert(identity.attributes.begin(), {{"xanim:frame", static_cast<int>(k)},
                                                               {"xanim:time_s", report.time_s}});
      if (!job.overlays.any()) identity.attributes.push_back({"xanim:overlay", std::nullopt});
      if (job.settings.noise_threshold == 0.0f) {
        identity.attributes.push_back({"xanim:noise_threshold", std::nullopt});
      }
      const render::ExrFileCheck found =
          render::check_exr_file(report.path, render::ExrCheckDepth::structure, &identity);
      if (found.state == render::ExrFileState::missing) {
        if (job.output.existing_only) return missing_error();
      } else if (found.state == render::ExrFileState::damaged) {
        report.rendered_again = "the EXR there was damaged (" + found.problem + ")";
      } else if (found.state == render::ExrFileState::other_job) {
        report.rendered_again = "the EXR there was another job's frame (" + found.problem + ")";
      } else if (png_missing && !job.output.existing_only) {
        report.rendered_again = "its PNG was missing";
      } else {
        keep = true;
      }
    }
    if (keep && preview) {
      // The movies need every pixel: the frame is read in full now, so a file damaged in the
      // middle is rendered again instead of failing the movie later.
      auto fb = render::read_exr(report.path);
      if (fb) {
        kept_pixels = std::move(fb).value();
      } else {
        keep = false;
        report.rendered_again = "the EXR there could not be read (" + fb.error().message + ")";
      }
    }
    if (job.output.existing_only && !keep) {
      (void)queue.drain();
      return unexpected(fail(
          ErrorKind::input,
          "frame " + std::to_string(k) + " (" + report.path +
              ") cannot be used: " + report.rendered_again +
              (job.output.existing_must_match
                   ? "; assembly reads this job's rendered frames only: render it again (`xanim "
                     "farm status` lists what is not done)"
                   : "; the preview movie needs every frame")));
    }
    if (job.output.existing_only && png_missing) {
      // An assembly that needs PNGs (a page) makes them from the EXRs: the same pixels a
      // render would have written beside them, up to the EXR's half precision.
      queue.submit([path = report.path, png_path, k, judged = !job.output.existing_must_match,
                    label = job.output.burn_in ? burn_in_lines(job, p.plan, k)
                                               : std::vector<std::string>{}]() -> Expected<void> {
        auto fb = render::read_exr(path);
        // `xanim check --images` reports a frame it cannot read as that frame's error.
        if (!fb.has_value() && judged) return ok();
        if (!fb.has_value())
          return unexpected(fb.error().with_context("frame " + std::to_string(k)));
        if (auto s = render::write_png(png_path, *fb, label); !s.has_value())
          return unexpected(s.error().with_context("frame " + std::to_string(k)));
        return ok();
      });
    }
    std::vector<std::string> label;
    if (job.output.burn_in) label = burn_in_lines(job, p.plan, k);
    if (keep) {
      report.skipped = true;
      ++summary.skipped;
      if (preview) {
        const int width = p.settings.width, height = p.settings.height;
        queue.submit([fb = std::move(*kept_pixels), path = report.path, g = preview.get(), k, width,
                      height, label = std::move(label)]() -> Expected<void> {
          if (fb.width != width || fb.height != height) {
            return unexpected("frame " + std::to_string(k) + ": existing " + path + " is " +
                              std::to_string(fb.width) + "x" + std::to_string(fb.height) +
                              ", not " + std::to_string(width) + "x" + std::to_string(height));
          }
          if (auto appended = g->append(fb, label); !appended) {
            return unexpected(
                appended.error().with_context("frame " + std::to_string(k) + ": preview"));
          }
          return ok();
        });
      }
      if (observer) observer->on_frame(report);
      continue;
    }

    assert(scene);  // existing_only never gets here: every frame is read back or missing
    const auto update_start = Clock::now();
    if (sampler) {
      if (auto posed = pose_shutter(*sampler, p, step_world, steps, *scene); !posed)
        return frame_error(k, posed.error().message);
    } else {
      if (auto world = p.world_matrices(); !world) return frame_error(k, world.error().message);
      if (Expected<void> s = scene->pose(p.world_from_local); !s.has_value())
        return frame_error(k, s.error().message);
    }
    report.update_s = seconds(update_start, Clock::now());

    const render::Camera camera = p.camera_at(job, k);
    shutter_cameras(job, p, k, cameras);
    render::Framebuffer fb;
    if (observer) observer->on_frame_start(k, tile_progress);
    auto stats = cameras.empty()
                     ? render::render(scene->scene(), camera, p.settings, static_cast<uint32_t>(k),
                                      fb, &tile_progress)
                     : render::render(scene->scene(), std::span<const render::Camera>(cameras),
                                      p.settings, static_cast<uint32_t>(k), fb, &tile_progress);
    if (!stats.has_value()) return frame_error(k, stats.error().message);
    report.render_s = stats->seconds;
    report.rays = stats->primary_rays + stats->shadow_rays + stats->occlusion_rays;
    if (stats->nonfinite_pixels > 0) {
      warn(observer, "frame " + std::to_string(k) + ": " + std::to_string(stats->nonfinite_pixels) +
                         " non-finite pixels, the first at " +
                         std::to_string(stats->first_nonfinite.x) + "," +
                         std::to_string(stats->first_nonfinite.y) + " (see --pixel)");
    }
    if (job.overlays.any()) {
      // After the trace, from the pose it traced (world_from_local, the scene's bound).
      const float radius = scene->scene().world_bounds().bounding_sphere().radius;
      for (const render::OverlayLayer& layer : overlay_layers(
               job.overlays, model, p.converted, p.world_from_local, radius, fb.height)) {
        if (auto drawn = render::draw_overlay(fb, camera, layer); !drawn) {
          return frame_error(k, drawn.error().message);
        }
      }
      if (!job.settings.aov_depth) fb.depth.clear();
    }
    // The previous frame's write ran while this one rendered; collect its result before
    // queueing the next, so an error stops the job one frame later at most.
    if (Expected<void> s = queue.drain(); !s.has_value()) {
      return unexpected(fail(ErrorKind::runtime, s.error().message));
    }
    render::ExrOptions exr;
    exr.software = "xanim " + version_string();
    exr.compression = job.output.compression.value_or(
        render::default_exr_compression(job.settings.width, job.settings.height));
    if (exr_rate) exr.frames_per_second = exr_rate;
    if (p.settings.aov_cryptomatte) exr.cryptomatte = scene->cryptomatte_layer();
    render::set_camera_matrices(exr, camera, fb.width, fb.height);
    exr.metadata = frame_metadata(job, p, k, report.time_s, report.global_time_s);
    exr.metadata.insert(exr.metadata.end(), hook_metadata.begin(), hook_metadata.end());
    queue.submit([fb = std::move(fb), exr = std::move(exr), path = report.path, png_path,
                  g = preview.get(), k, label = std::move(label)]() mutable -> Expected<void> {
      const std::string where = "frame " + std::to_string(k);
      if (Expected<void> s = render::write_exr(path, fb, exr); !s.has_value())
        return unexpected(s.error().with_context(where));
      if (!png_path.empty()) {
        if (Expected<void> s = render::write_png(png_path, fb, label); !s.has_value())
          return unexpected(s.error().with_context(where));
      }
      if (g) {
        // The movies get the frame as the EXR holds it, so a resume or an assembly from the
        // files on disk encodes the same pictures.
        render::round_to_exr_precision(fb);
        if (auto appended = g->append(fb, label); !appended) {
          return unexpected(appended.error().with_context(where + ": preview"));
        }
      }
      return ok();
    });
    ++summary.rendered;
    summary.render_s += report.render_s;
    summary.rays += report.rays;
    if (observer) observer->on_frame(report);
  }
  if (Expected<void> s = queue.drain(); !s.has_value()) {
    return unexpected(fail(ErrorKind::runtime, s.error().message));
  }
  if (preview) {
    if (Expected<void> s = preview->close(); !s.has_value()) {
      return unexpected(fail(ErrorKind::output, s.error().message));
    }
  }
  summary.wall_s = seconds(start, Clock::now());
  return summary;
}

double JobPlan::turn_deg(long frame) const {
  return static_cast<double>(turntable_deg) * static_cast<double>(frame - framing.first) /
         static_cast<double>(framing.count());
}

namespace {

// "360°", "22.5°": a value as given.
std::string degrees(double deg) {
  char text[48];
  std::snprintf(text, sizeof text, "%g°", deg);
  return text;
}

// "233°": a turn worked out, to the whole degree.
std::string whole_degrees(double deg) {
  char text[48];
  // + 0.0 turns a rounded -0 into 0.
  std::snprintf(text, sizeof text, "%.0f°", std::round(deg) + 0.0);
  return text;
}

std::string range_text(const playback::FrameRange& r) {
  return r.first == r.last ? std::to_string(r.first)
                           : std::to_string(r.first) + "-" + std::to_string(r.last);
}

}  // namespace

std::string JobPlan::turntable_text() const {
  if (turntable_deg == 0.0f) return "";
  const bool on_shot = framing.first == shot.first && framing.last == shot.last;
  std::string text = "turntable " + degrees(turntable_deg) + " over " +
                     (on_shot ? "shot " : "framing ") + range_text(framing);
  if (!on_shot) text += " (shot " + range_text(shot) + ")";
  if (frames.first == frames.last) {
    text +=
        "; frame " + std::to_string(frames.first) + " at " + whole_degrees(turn_deg(frames.first));
  } else if (frames.first != framing.first || frames.last != framing.last) {
    const std::string to = whole_degrees(turn_deg(frames.last));
    text += "; these frames " + range_text(frames) + " turn " +
            whole_degrees(turn_deg(frames.first)) + (to[0] == '-' ? " to " : "-") + to +
            " (for a full turn over them: --framing " + std::to_string(frames.first) + "-" +
            std::to_string(frames.last) + ")";
  }
  return text;
}

std::string JobPlan::frames_text() const {
  if (frame_list.empty()) {
    return frames.first == frames.last
               ? std::to_string(frames.first)
               : std::to_string(frames.first) + "-" + std::to_string(frames.last);
  }
  std::string text;
  for (std::size_t i = 0; i < frame_list.size();) {
    std::size_t j = i;
    while (j + 1 < frame_list.size() && frame_list[j + 1] == frame_list[j] + 1) ++j;
    if (!text.empty()) text += ",";
    text += std::to_string(frame_list[i]);
    // Appends only: g++ 12 warns falsely (-Wrestrict) on `"-" + std::to_string(…)` here.
    if (j > i) text.append("-").append(std::to_string(frame_list[j]));
    i = j + 1;
  }
  return text;
}

xanim::Expected<JobPlan> plan_job(const RenderJob& job, JobObserver* observer) {
  auto prepared = prepare(job, observer);
  if (!prepared) return unexpected(prepared.error());
  return (*prepared)->plan;
}

xanim::Expected<PixelReport> trace_job_pixel(const RenderJob& job, int x, int y,
                                             JobObserver* observer) {
  auto prepared = prepare(job, observer);
  if (!prepared) return unexpected(prepared.error());
  Prepared& p = **prepared;
  if (x < 0 || y < 0 || x >= p.settings.width || y >= p.settings.height) {
    return unexpected(fail(ErrorKind::usage, "pixel " + std::to_string(x) + "," +
                                                 std::to_string(y) + " is outside the " +
                                                 std::to_string(p.settings.width) + "x" +
                                                 std::to_string(p.settings.height) + " image"));
  }
  const long k = p.plan.frames.first;
  std::unique_ptr<playback::ShutterSampler> sampler;
  if (p.model.controller && job.shutter.open()) {
    auto made = playback::ShutterSampler::create(*p.model.controller, p.model.hierarchy,
                                                 job.timeline, job.shutter);
    if (!made) return unexpected(fail(ErrorKind::input, made.error().message));
    sampler = std::move(made).value();
    auto advanced = sampler->skip_to(k - 1);
    if (advanced) advanced = sampler->next();
    if (!advanced) {
      return unexpected(
          fail(ErrorKind::runtime, "frame " + std::to_string(k) + ": " + advanced.error().message));
    }
  } else if (p.model.controller) {
    playback::FrameLoop loop(*p.model.controller, job.timeline);
    if (auto advanced = loop.skip_to(k); !advanced) {
      return unexpected(
          fail(ErrorKind::runtime, "frame " + std::to_string(k) + ": " + advanced.error().message));
    }
  }
  auto device = render::Device::create({job.isa, ""});
  if (!device.has_value()) return unexpected(fail(ErrorKind::input, device.error().message));
  auto scene = ModelScene::create(*device, p.converted, nullptr, p.world_from_local);
  if (!scene.has_value()) return unexpected(fail(ErrorKind::input, scene.error().message));
  if (sampler) {
    std::vector<anim::Mat4> step_world(static_cast<std::size_t>(job.shutter.steps()) *
                                       p.world_from_local.size());
    if (auto posed = pose_shutter(*sampler, p, step_world,
                                  static_cast<std::size_t>(job.shutter.steps()), *scene);
        !posed) {
      return unexpected(
          fail(ErrorKind::runtime, "frame " + std::to_string(k) + ": " + posed.error().message));
    }
  } else {
    if (auto world = p.world_matrices(); !world) {
      return unexpected(fail(ErrorKind::runtime, world.error().message));
    }
    if (Expected<void> s = scene->pose(p.world_from_local); !s.has_value()) {
      return unexpected(
          fail(ErrorKind::runtime, "frame " + std::to_string(k) + ": " + s.error().message));
    }
  }
  PixelReport report;
  report.frame = k;
  report.x = x;
  report.y = y;
  report.camera = p.camera_at(job, k);
  std::vector<render::Camera> cameras;
  shutter_cameras(job, p, k, cameras);
  auto samples = cameras.empty()
                     ? render::trace_pixel(scene->scene(), report.camera, p.settings,
                                           static_cast<uint32_t>(k), x, y)
                     : render::trace_pixel(scene->scene(), std::span<const render::Camera>(cameras),
                                           p.settings, static_cast<uint32_t>(k), x, y);
  if (!samples.has_value()) return unexpected(fail(ErrorKind::runtime, samples.error().message));
  report.samples = std::move(samples).value();
  // TracePixel's contract: the pixel is the in-order sum times 1/spp.
  for (const render::SampleTrace& s : report.samples) report.rgba += s.rgba;
  report.rgba *= 1.0f / static_cast<float>(p.settings.spp);
  return report;
}

}  // namespace xanim::scenes::pipeline
