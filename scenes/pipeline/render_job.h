// SPDX-License-Identifier: MIT
//
// The render pipeline behind `xanim render`: load a model, play it through the shared frame
// loop (frame_loop.h), pose and ray-trace every frame of a range and write an EXR sequence
// (optionally PNGs and preview movies, MP4 or GIF).
//
// Per rendered frame k (t_k = start + k / fps): advance the controller (frames before the range
// are advanced, not rendered, so a chunk equals the same frames of a full render), world
// matrices in one parents-first pass, skinning, Embree update (instances moved, skinned meshes
// refitted, only the top level rebuilt), render, then hand the frame to a background writer so
// frame k is written while frame k+1 renders.
//
// The default camera is a turntable fitted to the posed model over the *framing range* (by
// default the shot, whatever frames are rendered, so every chunk of a shot frames identically).
// Its azimuth at frame k is
//   azimuth_deg + turntable_deg · (k − framing.first) / framing.count()
// so a 360° turntable over a loop of N frames comes back to the start on frame N. It orbits one
// target at one distance (render/framing.h), the closest from which every framing frame's posed
// vertices, seen from that frame's azimuth, are inside the image less the margin: the subject
// reaches the margin at the limiting edge in one frame at least and leaves the image in none. The
// vertices are found by a first cheap pass over the framing range on a clone of the controller
// (no Embree).
//
// Every option below is a plain value; a scene file's blocks and the command line's flags change
// them through one struct of optional fields (job_overrides.h). Units: seconds, degrees, pixels,
// world units.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "anim/xfile/animation_files.h"
#include "anim/xfile/model.h"
#include "base/expected.h"
#include "render/camera.h"
#include "render/framing.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "scenes/file/scene_compress.h"
#include "scenes/playback/frame_loop.h"
#include "scenes/playback/output_pattern.h"
#include "scenes/playback/overlays.h"
#include "scenes/playback/shutter.h"
#include "scenes/playback/up_axis.h"

namespace xanim::scenes::pipeline {

struct CameraOptions {
  // Explicit camera: eye position (world). Unset: the turntable camera.
  std::optional<glm::vec3> from;
  // Explicit camera's target; unset: the centre of the framing bound. Only with `from`.
  std::optional<glm::vec3> to;
  glm::vec3 up{0.0f, 1.0f, 0.0f};  // explicit camera only; not parallel to to − from
  float fov_deg = 40.0f;           // full vertical field of view, (0, 179]
  // Turntable camera only:
  // Degrees turned over the framing range; 0 = still camera. Unset: a full turn
  // (kStillModelTurntableDeg) for a still model (no animation, or a zero period: a preview of a
  // static export is a turntable), 0 for an animated one.
  std::optional<float> turntable_deg;
  float azimuth_deg = 0.0f;  // at the first framing frame; 0 = front (−Z), 90 = from +X
  // (−89, 89); positive looks down from above. Unset: kDefaultElevationDeg, a little above
  // eye level so flat and edge-on subjects show their top.
  std::optional<float> elevation_deg;
  // >= 0: room around the subject, a fraction of its projected half-extent: at the limiting
  // image edge the subject reaches 1 / (1 + margin) of the way from the centre to the edge (0.1:
  // a still camera's subject spans 1 / 1.1 = 91 % of the limiting image dimension in its
  // largest frame; render/framing.h).
  float margin = 0.1f;

  float elevation() const;  // elevation_deg or its default
};

// The overlays' colours (linear RGB): a warm orange skeleton with yellow joints, which reads on
// the studio's neutral grey and its shadow, over most materials; a pale cyan wireframe.
inline constexpr glm::vec3 kSkeletonColor{1.0f, 0.32f, 0.02f};
inline constexpr glm::vec3 kJointColor{1.0f, 0.85f, 0.1f};
inline constexpr glm::vec3 kWireframeColor{0.25f, 0.75f, 1.0f};

// The studio defaults of the automatic camera and of a still model's preview.
inline constexpr float kDefaultElevationDeg = 20.0f;
inline constexpr float kStillModelTurntableDeg = 360.0f;
inline constexpr double kStillModelDurationS = 4.0;
// The key light's angular diameter in the job's settings (render::DirectionalLight).
inline constexpr float kStudioKeyAngularDiameterDeg = 8.0f;
// The rim light's radiance in the job's settings (render::Lighting::rim, off at the render level).
inline constexpr float kStudioRimRadiance = 0.35f;

// Where the frames go.
struct OutputOptions {
  std::string pattern = "out/frame.####.exr";  // OutputPattern (output_pattern.h)
  bool png = false;                            // an 8-bit sRGB PNG beside every EXR
  // Preview movies of the range at the timeline's fps, each ".mp4" (H.264) or ".gif" by its
  // extension (render/preview_writer.h); none by default. They are encoded while the frames
  // render, from the frames as their EXRs store them (half precision), and frames a resume
  // skips are read back from their EXRs, so a resumed render ends with the same movies.
  std::vector<std::string> previews;
  // Resume: keep a frame whose EXR is already there, whole (render::check_exr_file's structure
  // check: a file cut short is found) and this job's (frame_identity plus its xanim:frame and
  // xanim:time_s), and whose PNG exists when `png` is set. Any other file under the frame's
  // name is rendered again, and FrameReport::rendered_again says why. With previews, a kept
  // frame is read in full for the movies, and one that cannot be read is rendered again too.
  bool skip_existing = false;
  // The EXRs' compression (render/image_io.h); unset: render::default_exr_compression of the
  // frame size (zip up to 640x360, piz above; both lossless).
  std::optional<render::ExrCompression> compression;
  // Assembly (`xanim assemble`): render nothing; every frame of the range must exist (its EXR
  // and, with `png`, its PNG) and is read back for the movies. A missing frame is an input
  // error naming it. Implies skip_existing.
  bool existing_only = false;
  // Files the caller writes after the frames, checked before the first frame so a typo costs
  // nothing: the contact sheet ("" none) must end in .png (validate: a usage error) and its
  // folder must exist or be creatable and writable; the page's folder ("" none) must be
  // creatable and writable (run_render_job: output errors). Neither is written by the job.
  std::string contact_sheet;
  std::string page_dir;
  // A label (render/burn_in.h) in the display images — the PNGs and the preview movies — of
  // every frame: the model's file name and the set, the frame number, its time in seconds and
  // its SMPTE timecode (render::smpte_timecode: non-drop-frame at the fps rounded) — burn_in_lines.
  // Never in the EXRs, which stay the render (a frame's EXR is the same with or without it).
  bool burn_in = false;
  // With existing_only: each frame must also be whole and this job's, by skip_existing's rule;
  // a frame that is not is an input error naming it and why (`xanim assemble`). Off for
  // `xanim check --images`, which judges the frames it is given itself: then a missing frame is
  // no error either, but reported (FrameReport::missing) and passed over, unless `previews` are
  // written (a movie needs every frame: an input error naming it).
  bool existing_must_match = false;
};

// The job's render settings: RenderSettings' defaults with the studio look of a preview — 16
// samples per pixel, a shadow-catching ground under the subject, a soft key light and a rim.
render::RenderSettings default_job_settings();

// Per-frame observation of the controller, for reports that follow the animation (the timeline
// in EXR metadata). Called from the job's thread, in frame order, for every frame of the range
// (skipped frames included).
class FrameHook {
 public:
  virtual ~FrameHook() = default;
  // The handler that receives the callbacks of the advance that produces `frame` (may be null).
  virtual anim::CallbackHandler* callbacks_for(long frame) = 0;
  // After that advance: extra metadata for the frame's EXR, from the model's state then.
  virtual void after_advance(long frame, double time_s, const anim::xfile::Model& model,
                             render::Metadata& metadata) = 0;
};

struct RenderJob {
  std::filesystem::path model;             // the .X file
  std::string scene;                       // the scene file it came from, for metadata; "" for none
  std::optional<double> ticks_per_second;  // overrides every set's (LoadOptions)
  // For sets whose file has no AnimTicksPerSecond (a scene file's "ticks_per_second").
  std::optional<double> default_ticks_per_second;
  // Clip files whose sets are registered after the model's own, in order, right after loading
  // (before `set` and `configure`; anim/xfile/animation_files.h). A clip that cannot be used is
  // an input error naming it; its warnings reach the observer with the model's.
  std::vector<anim::xfile::AnimationFile> animation_files;
  // Puts this set (by name, "" for an unnamed one) alone on track 0, enabled, weight 1, speed
  // 1, position 0; the other tracks are emptied and disabled. Unset: the file's controller as
  // loaded (SEMANTICS 5.2: the last set on track 0), or as `configure` leaves it.
  std::optional<std::string> set;
  // Runs after loading, before the set choice (so `set` wins over it) and before anything is
  // played (a scene file's tracks and events). Returns nothing or an error (an input error: the
  // job fails with it).
  std::function<xanim::Expected<void>(anim::xfile::Model&)> configure;
  // Sets compressed after `configure` and `set`, in order, each put in its keyframed set's place
  // on every track that played it (scenes/file/scene_compress.h: a scene's "compress" entries
  // with the --compress flags merged in). Empty: nothing is compressed.
  std::vector<file::CompressRequest> compress;
  playback::FrameLoopSpec timeline;
  // The rendered frames: `frames`, else frames 0 .. round(duration_s · fps) − 1, else one
  // period of the longest set on an enabled track, else (a still model) kStillModelDurationS.
  std::optional<playback::FrameRange> frames;
  // Non-empty: only these frames of `frames` are rendered (sorted, unique, within `frames`; a
  // list such as 1,5,9-12 or 0-100x5); the others are still simulated. Needs `frames`.
  std::vector<long> frame_list;
  std::optional<double> duration_s;  // > 0
  // The shot: the frames a scene file's timeline names. Unset: the default range above as if
  // `frames` were unset (the duration, else one period, else kStillModelDurationS).
  std::optional<playback::FrameRange> shot;
  // The frames whose posed bound the automatic camera frames and over which the turntable turns.
  // Default: the shot, whatever `frames` selects, so frames A-B of a chunk are the same
  // pictures as frames A-B of the full render.
  std::optional<playback::FrameRange> framing;
  // The model axis that points up (scenes/playback/up_axis.h): the model is turned by
  // world_from_model(up_axis) before anything sees its world matrices (framing, ground,
  // turntable, explicit cameras, the rendered frames).
  playback::UpAxis up_axis = playback::UpAxis::pos_y;
  CameraOptions camera;
  // Size, samples, seed, threads, lighting, ground mode, background, packets and AOVs, checked
  // by render::validate_settings. ground.height is the job's: the lowest posed point (set by it).
  render::RenderSettings settings = default_job_settings();
  OutputOptions output;
  std::string isa;            // pins Embree's kernels (render/device.h); "" = the best available
  FrameHook* hook = nullptr;  // optional; not owned, must outlive run_render_job
  // Extra texture folders, searched in order after the model's own (LoadOptions::texture_paths:
  // the loader looks the textures up and reports those it cannot find).
  std::vector<std::filesystem::path> texture_paths;
  // Direct3D 9's alpha blending for the model's materials (ConvertOptions::alpha_blend): off,
  // D3D9's default, draws them opaque whatever their alpha; on makes alpha transparency (and
  // lets shadows and occlusion through).
  bool alpha_blend = false;
  // Drawn over every frame after it is traced (render/overlay.h), into the EXRs' colour (the
  // beauty) and so into everything made from them (PNGs, movies, contact sheets, a check's
  // comparison); the AOVs stay the surfaces'. Computed from the posed frame:
  // - skeleton: every frame of the hierarchy but the loader's synthetic top-level one is a
  //   joint, at its world matrix's origin; each joint whose parent is a joint gets a bone, a
  //   line to the parent's joint (2 px at 360 lines, scaled with the height, kSkeletonColor),
  //   and every joint a dot (kJointColor). Depth-tested against the surfaces (bones inside a
  //   body are hidden by it); skeleton_xray draws them over everything.
  // - wireframe: every edge of the posed triangles (what is traced: rigid meshes placed by their
  //   frame, skinned ones skinned), 1 px, kWireframeColor, depth-tested with a tolerance of 1 %
  //   of the framing bound's radius plus 2 pixel footprints, so the edges of visible faces
  //   survive their own surface while those behind the model stay hidden.
  // The depth test uses the frame's own view-axis depth (the Z AOV, filled for the test and
  // written only with --aovs), so the traced image is the same as without overlays.
  playback::Overlays overlays;
  // A model with no mesh to render (none, or only meshes without a triangle of non-zero area)
  // is an input error naming the file, unless this is set (--allow-empty): then its frames are
  // rendered empty, with a warning. An assembly (output.existing_only) renders nothing and
  // never asks.
  bool allow_empty = false;
  // Motion blur (scenes/playback/shutter.h): closed by default, frames are instants, as they
  // always were (bit for bit). Open: each frame is traced over its shutter interval, the
  // model posed at shutter.motion_steps times by clones of the controller (the controller
  // played, its callbacks, events and timeline are the same as without blur); rigid meshes get
  // one instance transform per step, skinned meshes one vertex buffer per step, and with
  // camera_blur the turntable camera one position per step (the explicit camera stands
  // still). The framing pass and the ground use the frames' own poses. The EXRs carry
  // xanim:shutter ("0.5 center, 3 steps", ", camera blur"), part of frame_identity.
  playback::ShutterSpec shutter;
};

// Nothing, or the first problem with the job's values (ranges, combinations). Touches no file.
xanim::Expected<void> validate(const RenderJob& job);

// The job's failures carry an ErrorKind (base/expected.h) saying what went wrong:
//   usage      the job's values (validate), the output pattern, a pixel outside the image
//   input      the model cannot be loaded or does not fit the job (unknown set, ...)
//   output     an output location cannot be created or written
//   runtime    a frame failed to render or write (the message names it)
//   cancelled  the cancel flag was raised; completed frames are kept

// What the job resolved before rendering.
struct JobPlan {
  playback::FrameRange frames;  // the rendered frames' range
  // Non-empty: only these frames of `frames` are rendered (RenderJob::frame_list).
  std::vector<long> frame_list;
  long frame_count() const {
    return frame_list.empty() ? frames.count() : static_cast<long>(frame_list.size());
  }
  // The i-th rendered frame, 0 <= i < frame_count().
  long frame_at(long i) const {
    return frame_list.empty() ? frames.first + i : frame_list[static_cast<std::size_t>(i)];
  }
  // "12-40", or "1,5,9-12" for a list (runs of consecutive frames joined).
  std::string frames_text() const;
  // The shot (RenderJob::shot resolved: a scene file's timeline frames, else the default range)
  // and the framing range (RenderJob::framing, else the shot).
  playback::FrameRange shot;
  playback::FrameRange framing;
  // CameraOptions::turntable_deg resolved; 0 with an explicit camera (it does not turn).
  float turntable_deg = 0.0f;
  // The turntable's turn at `frame`, degrees from the azimuth of the first framing frame:
  // turntable_deg · (frame − framing.first) / framing.count() (render_job.h's formula).
  double turn_deg(long frame) const;
  // For the plan line, "" without a turntable: what the turntable spans and, when the rendered
  // frames are not the framing range, how far they turn and how to make them a full turn:
  //   "turntable 360° over shot 0-90; these frames 0-59 turn 0°-233° (for a full turn over
  //   them: --framing 0-59)"; one frame: "turntable 360° over shot 0-90; frame 40 at 158°"
  std::string turntable_text() const;
  // Said once before rendering when the bind pose is more than kLyingRatio times longer along
  // another axis than along the up axis in use (scenes/playback/up_axis.h's lying_axis): the up
  // axis in use and how to change it. "" otherwise.
  std::string up_axis_note;
  render::Sphere bound;  // of the posed meshes over the framing range
  // The automatic camera's orbit (render/framing.h), fitted to the posed vertices over the
  // framing range; unused with an explicit camera.
  render::OrbitFit orbit;
  float ground_height = 0.0f;
  std::size_t meshes = 0;
  std::size_t skinned_meshes = 0;
  std::string set_name;   // track 0's set after configuration; "" when none
  bool animated = false;  // a controller drives the model (its period may still be 0)
};

struct FrameReport {
  long frame = 0;
  long index = 0;              // 0-based position among the rendered frames
  long count = 0;              // frames rendered (JobPlan::frame_count)
  double time_s = 0.0;         // t_k
  double global_time_s = 0.0;  // the controller's time after the advance
  bool skipped = false;        // --skip-existing found its outputs
  // existing_only without existing_must_match (`xanim check --images`): no file at `path`, so
  // the frame was neither read nor rendered (the caller judges it). Never with `skipped`.
  bool missing = false;
  // Rendered although a file was under its name (skip_existing): why that file was not kept,
  // "the file there was damaged (...)", "the file there was another job's frame (xanim:spp
  // is 4 there, 16 in this job)", "its PNG ... was missing". Empty otherwise.
  std::string rendered_again;
  double render_s = 0.0;  // render() wall time
  double update_s = 0.0;  // pose + Embree commit
  uint64_t rays = 0;      // primary + shadow + occlusion
  std::string path;       // the EXR (written by the time the job returns)
};

struct JobSummary {
  JobPlan plan;
  long rendered = 0;
  long skipped = 0;
  double setup_s = 0.0;   // load, conversion, framing pass, BVH builds: before the frame loop
  double wall_s = 0.0;    // the frame loop, from the first advance to the last file closed
  double render_s = 0.0;  // sum of FrameReport::render_s
  uint64_t rays = 0;
};

// Receives progress from the job's thread. All methods are optional.
class JobObserver {
 public:
  virtual ~JobObserver() = default;
  virtual void on_warning(const std::string& /*message*/) {}
  // Once, after the model and its animation files are loaded, before on_plan: the loader's
  // warnings (model.warnings, the list `xanim info` prints) and the animation files' summaries
  // (model.animation_files). Default: on_warning for each warning's message.
  virtual void on_loaded(const anim::xfile::Model& model);
  virtual void on_plan(const JobPlan& /*plan*/) {}
  // Just before `frame` renders (not for skipped frames): `progress` counts its tiles and may
  // be read from any thread until on_frame reports that frame (progress bars that move within
  // a long frame).
  virtual void on_frame_start(long /*frame*/, const render::RenderProgress& /*progress*/) {}
  virtual void on_frame(const FrameReport& /*report*/) {}
};

// What identifies the frames of `job` on disk, besides each frame's own xanim:frame and
// xanim:time_s: their size and the attributes every frame of the job carries with the same
// value (xanim:fps, xanim:model, xanim:scene — absent without a scene file —, xanim:set —
// absent for a model without animation —, xanim:spp and xanim:shutter — absent without motion
// blur). `plan` is the job's (plan_job). A
// frame whose EXR differs in any of them is another job's: a resume renders it again, an
// assembly refuses it, and a farm records this to judge its frames without the renderer.
// Camera, lighting and the scene file's contents are not part of it.
// With overlays, xanim:overlay (playback::overlays_text) too; with a noise threshold,
// xanim:noise_threshold (a double: the float's shortest decimal, 0.05).
render::ExrIdentity frame_identity(const RenderJob& job, const JobPlan& plan);

// The burn-in label of `frame` (OutputOptions::burn_in), two lines: the model's file name and,
// when a controller plays, track 0's set ("(unnamed)" for a set without a name); then
// "frame 12  0.400 s  00:00:00:12" — the frame number, its time t_k in seconds to the
// millisecond and its SMPTE timecode (render::smpte_timecode of the frame number at the fps).
std::vector<std::string> burn_in_lines(const RenderJob& job, const JobPlan& plan, long frame);

// Renders the job. `cancel` (optional) is polled before every frame (e.g. set by a signal
// handler). Output files appear only complete, under their final names (render/image_io.h);
// hidden temporaries left by a killed earlier run of the same pattern are removed when their
// process is gone.
xanim::Expected<JobSummary> run_render_job(const RenderJob& job, JobObserver* observer = nullptr,
                                           const std::atomic<bool>* cancel = nullptr);

// What run_render_job would render (the model loaded, the set chosen, the framing pass run),
// without rendering or writing anything: e.g. the frame range of a default job, for chunking.
xanim::Expected<JobPlan> plan_job(const RenderJob& job, JobObserver* observer = nullptr);

struct PixelReport {
  long frame = 0;
  int x = 0, y = 0;
  render::Camera camera;
  std::vector<render::SampleTrace> samples;
  glm::vec4 rgba{0.0f};  // the pixel as Render computes it with single rays
};

// Traces pixel (x, y) of the first frame of the job's range (render::trace_pixel) and writes no
// file.
xanim::Expected<PixelReport> trace_job_pixel(const RenderJob& job, int x, int y,
                                             JobObserver* observer = nullptr);

}  // namespace xanim::scenes::pipeline
