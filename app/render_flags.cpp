// SPDX-License-Identifier: MIT
#include "app/render_flags.h"

#include <cstdint>
#include <optional>
#include <sstream>

#include "anim/xfile/animation_files.h"
#include "app/cli_parse.h"
#include "base/limits.h"
#include "render/preview_writer.h"

namespace xanim::app {
namespace {

glm::vec3 vec3_of(const std::string& text) {
  const auto v = *parse_floats<3>(text);  // checked by the validator
  return {v[0], v[1], v[2]};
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

void add_render_flags(CLI::App* sub, RenderOptions& o) {
  scenes::pipeline::JobOverrides& f = o.flags;
  const scenes::pipeline::RenderJob defaults;
  auto text = [](auto value) {
    std::ostringstream out;
    out << value;
    return out.str();
  };
  add_model_argument(sub, o.model, "model", kModelHelp);
  add_optional(sub, "--set", f.set,
               "play this animation set alone on track 0; \"(unnamed)\" selects a set without "
               "a name, as `info` prints it (default: the file's controller as loaded; refused "
               "with a scene file that has \"tracks\")");
  add_optional(sub, "--ticks-per-second", f.ticks_per_second,
               "override every set's ticks per second")
      ->check(positive_finite_validator());
  add_anim_option(sub, o.anim_files, o.allow_unbound);
  add_compress_option(sub, f.compress);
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
        auto r = scenes::playback::parse_frame_range(v);
        return r ? std::string() : r.error().message;
      },
      "A-B");
  auto list_check = CLI::Validator(
      [](std::string& v) -> std::string {
        auto r = scenes::playback::parse_frame_list(v);
        return r ? std::string() : r.error().message;
      },
      "LIST");
  auto add_range = [&](const std::string& name, std::optional<scenes::playback::FrameRange>& field,
                       const std::string& help) {
    return sub
        ->add_option_function<std::string>(
            name,
            [&field](const std::string& v) { field = *scenes::playback::parse_frame_range(v); },
            help)
        ->check(range_check);
  };
  CLI::Option* frames =
      sub->add_option_function<std::string>(
             "--frames",
             [&f](const std::string& v) {
               const std::vector<long> list = *scenes::playback::parse_frame_list(v);
               f.frames = scenes::playback::FrameRange{list.front(), list.back()};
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
  add_optional(sub, "--spp", f.spp, "samples per pixel")
      ->check(CLI::Range(1, kMaxSpp))
      ->default_str(text(defaults.settings.spp));
  add_optional(sub, "--noise-threshold", f.noise_threshold,
               "adaptive sampling: a pixel stops taking samples once its noise estimate is below "
               "this (relative to the square root of its brightness; 0.01 fine, 0.05 a preview; "
               "0 = off, every pixel takes --spp)")
      ->check(CLI::Range(0.0, 1000.0))
      ->check(finite_validator())
      ->default_str("0");
  sub->add_option_function<std::string>(
         "--sampler",
         [&f](const std::string& v) { f.sampler = *render::sampling::parse_sampler(v); },
         "sample pattern: sobol (Owen-scrambled Sobol, less noise at the same spp) or "
         "stratified (the images of xanim before sobol, bit for bit)")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return render::sampling::parse_sampler(v)
                       ? std::string()
                       : "'" + v + "' is not a sampler: expected sobol or stratified";
          },
          "SAMPLER"))
      ->default_str(render::sampling::sampler_name(defaults.settings.sampler));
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
                               ->default_str(text(scenes::pipeline::kDefaultElevationDeg));
  CLI::Option* margin =
      add_optional(sub, "--margin", f.margin,
                   "room around the subject at the limiting image edge, a fraction of its "
                   "projected half-size (it reaches 1/(1+F) of the way to the edge)")
          ->check(CLI::NonNegativeNumber)
          ->default_str(text(defaults.camera.margin));
  for (CLI::Option* auto_only : {turntable, azimuth, elevation, margin}) from->excludes(auto_only);
  sub->add_option_function<std::string>(
         "--up-axis",
         [&f](const std::string& v) { f.up_axis = *scenes::playback::parse_up_axis(v); },
         "the model's axis that points up (" + std::string(scenes::playback::kUpAxisValues) +
             "): the model is turned so it points up (world +Y) before framing, the ground and "
             "the turntable; +Z for Z-up exports (3ds Max)")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return scenes::playback::parse_up_axis(v)
                       ? std::string()
                       : "'" + v + "' is not an axis: expected one of " +
                             std::string(scenes::playback::kUpAxisValues);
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
  add_vec3(sub, "--rim-radiance", f.rim_radiance,
           "rim light from behind R,G,B (>= 0; default " +
               text(scenes::pipeline::kStudioRimRadiance) + " each)",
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
  add_texture_path_option(sub, o.texture_paths, kTexturePathHelp);
  sub->add_option_function<std::vector<std::string>>(
         "--overlay",
         [&f](const std::vector<std::string>& lists) {
           // Given once or more (and each a comma list): together they replace the scene's.
           scenes::playback::Overlays overlays;
           for (const std::string& list : lists) {
             (void)scenes::playback::add_overlays(list, overlays);  // checked by the validator
           }
           f.overlays = overlays;
         },
         "draw over every frame (the EXRs' colour too): skeleton (bones and joints, hidden "
         "behind surfaces), skeleton-xray (over everything), wireframe (the posed triangles' "
         "edges); a comma list or repeated; none for no overlay")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->delimiter(',')
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            auto parsed = scenes::playback::parse_overlays(v);
            return parsed ? std::string() : parsed.error().message;
          },
          "NAME[,NAME]"));
  add_bool_flag(sub, "--burn-in", f.burn_in,
                "label the PNGs and preview movies with the file, set, frame, time and SMPTE "
                "timecode (non-drop-frame; the EXRs stay clean)");
  add_bool_flag(sub, "--alpha-blend", f.alpha_blend,
                "draw material, texture and vertex-colour alpha as transparency, as Direct3D 9 "
                "does with D3DRS_ALPHABLENDENABLE on (default off, D3D9's default: opaque)");

  // Motion blur (scenes/playback/shutter.h).
  add_optional(sub, "--shutter", f.shutter,
               "motion blur: the shutter stays open this fraction of the frame interval, 0 to 1 "
               "(0 = off, frames are instants; 0.5 = a 180-degree shutter); the poses come from "
               "clones of the controller, so callbacks, events and the timeline do not change")
      ->check(CLI::Range(0.0, 1.0))
      ->check(finite_validator())
      ->default_str("0");
  sub->add_option_function<std::string>(
         "--shutter-position",
         [&f](const std::string& v) {
           f.shutter_position = *scenes::playback::parse_shutter_position(v);
         },
         "where the shutter interval lies around a frame's time: start, center or end")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return scenes::playback::parse_shutter_position(v)
                       ? std::string()
                       : "'" + v + "' is not a shutter position: expected one of " +
                             std::string(scenes::playback::kShutterPositionValues);
          },
          "POSITION"))
      ->default_str("center");
  add_optional(sub, "--motion-steps", f.motion_steps,
               "poses per frame over the shutter interval (more for fast rotations)")
      ->check(CLI::Range(2, kMaxMotionSteps))
      ->default_str(std::to_string(scenes::playback::kDefaultMotionSteps));
  add_bool_flag(sub, "--camera-blur", f.camera_blur,
                "the turntable camera blurs too (default: only the subject's motion blurs)");

  CLI::Option* sheet = sub->add_option(
      "--contact-sheet", o.contact_sheet,
      "also write a PNG grid of frames spread over the range (--tiles), each labelled with its "
      "frame number and time, and the callbacks that fired where some did (F.png; its folder "
      "is checked before the first frame)");
  sub->add_option("--tiles", o.sheet.tiles, "frames on the contact sheet, at most")
      ->check(CLI::Range(1, scenes::pipeline::kMaxSheetTiles))
      ->default_str(std::to_string(scenes::pipeline::JobSheetOptions{}.tiles))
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

scenes::pipeline::CommandRequest command_request(const RenderOptions& o) {
  scenes::pipeline::CommandRequest r;
  r.input = o.model;
  r.flags = o.flags;
  r.texture_paths.assign(o.texture_paths.begin(), o.texture_paths.end());
  r.animation_files = anim::xfile::animation_files(o.anim_files, o.allow_unbound);
  r.allow_unbound = o.allow_unbound;
  r.trace_pixel = !o.pixel.empty();
  r.contact_sheet = o.contact_sheet;
  r.sheet = o.sheet;
  r.page = o.page;
  r.page_outputs = o.page_outputs;
  r.frames_in_page = o.frames_in_page;
  r.split = o.split;
  r.assemble_only = o.assemble_only;
  return r;
}

}  // namespace xanim::app
