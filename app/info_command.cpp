// SPDX-License-Identifier: MIT
#include "app/info_command.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "anim/xfile/animation_files.h"
#include "anim/xfile/info.h"
#include "anim/xfile/loader.h"
#include "app/cli_parse.h"
#include "app/error_report.h"
#include "app/exit_codes.h"
#include "scenes/playback/up_axis.h"

namespace xanim::app {
namespace {

using namespace anim::xfile;

void print_text(const InfoReport& r) {
  std::printf("%s: .X %d.%d %.*s, %d-bit floats, %llu bytes\n", r.file.c_str(),
              r.format.major_version, r.format.minor_version,
              static_cast<int>(format_name(r.format).size()), format_name(r.format).data(),
              r.format.float_bits, static_cast<unsigned long long>(r.format.file_bytes));
  std::printf("frames: %zu (%zu named, %zu unnamed)\n", r.frames, r.named_frames, r.unnamed_frames);
  std::printf("meshes: %zu (%zu outside frames, %zu skinned with %zu SkinWeights)\n", r.meshes,
              r.meshes_outside_frames, r.skinned_meshes, r.skin_weights);
  std::printf("geometry: %zu vertices, %zu faces, %zu triangles\n", r.vertices, r.faces,
              r.triangles);
  std::printf("materials: %zu, texture references: %zu\n", r.materials, r.texture_references);
  if (r.bound_min && r.bound_max) {
    const anim::Vec3 lo = *r.bound_min, hi = *r.bound_max, e = hi - lo;
    std::printf("bind-pose bound: x %.6g .. %.6g, y %.6g .. %.6g, z %.6g .. %.6g\n", lo.x, hi.x,
                lo.y, hi.y, lo.z, hi.z);
    // A measurement, not an up-axis verdict: the hint only on the render's own criterion
    // against its default up axis (scenes/playback/up_axis.h's lying_axis).
    std::string hint;
    if (const auto lying = scenes::playback::lying_axis(e, scenes::playback::UpAxis::pos_y)) {
      const std::string axis(scenes::playback::up_axis_name(lying->suggested));
      char ratio[64] = "longer";  // than a flat model's 0
      if (std::isfinite(lying->ratio)) {
        std::snprintf(ratio, sizeof ratio, "%.3gx longer", lying->ratio);
      }
      hint = " (" + std::string(ratio) + " along " + axis.substr(1) +
             " than along Y, the render's default up axis: if the model lies on its side, render "
             "it with --up-axis " +
             axis + ")";
    }
    std::printf("extent: x %.6g, y %.6g, z %.6g%s\n", e.x, e.y, e.z, hint.c_str());
  } else {
    std::printf("bind-pose bound: none (no vertices)\n");
  }
  std::printf("animation sets: %zu\n", r.sets.size());
  for (const SetInfo& s : r.sets) {
    std::printf(
        "  %s: %.6g s (%.6g ticks at %.6g/s%s), %zu animations, keys S %zu R %zu T %zu, %s\n",
        s.name.empty() ? "(unnamed)" : s.name.c_str(), s.period_s, s.period_ticks,
        s.ticks_per_second,
        s.ticks_per_second_overridden  ? ", overridden"
        : s.ticks_per_second_defaulted ? ", defaulted"
                                       : "",
        s.animations, s.keys.scale, s.keys.rotation, s.keys.translation, s.playback.c_str());
    if (!s.file.empty()) std::printf("    from %s\n", s.file.c_str());
    if (!s.missing_targets.empty()) {
      // Listed in full: an animation file's unbound names are what a user checks against the
      // model's frames (a renamed bone, another rig's clip).
      std::string names;
      for (const std::string& n : s.missing_targets) {
        names += (names.empty() ? "" : ", ") + (n.empty() ? std::string("(unnamed)") : n);
      }
      std::printf("    %zu animations name no frame (they drive nothing): %s\n",
                  s.missing_targets.size(), names.c_str());
    }
  }
  if (!r.animation_file_summaries.empty()) {
    std::printf("animation files: %zu\n", r.animation_file_summaries.size());
    for (const std::string& line : r.animation_file_summaries) std::printf("  %s\n", line.c_str());
  }
  std::printf("warnings: %zu\n", r.warnings.size());
  for (const Warning& w : r.warnings) {
    std::printf("  %.*s: %s\n", static_cast<int>(to_string(w.kind).size()),
                to_string(w.kind).data(), w.message.c_str());
  }
}

}  // namespace

void setup_info(CLI::App& app, InfoOptions& o) {
  CLI::App* sub = app.add_subcommand("info", "Describe an .X file: hierarchy, meshes, sets");
  sub->add_option("file", o.file, "the .X file")->required();
  sub->add_flag("--json", o.json, "print the report as JSON (anim/xfile/INFO-JSON.md)");
  sub->add_option_function<double>(
         "--ticks-per-second", [&o](double v) { o.ticks_per_second = v; },
         "override every set's ticks per second")
      ->check(positive_finite_validator());
  add_anim_option(sub, o.anim_files, o.allow_unbound);
  // As on render: the textures info reports missing are the ones render would not find.
  add_texture_path_option(sub, o.texture_paths, kTexturePathHelp);
}

int run_info(const InfoOptions& o) {
  LoadOptions load;
  load.ticks_per_second = o.ticks_per_second;
  load.texture_paths.assign(o.texture_paths.begin(), o.texture_paths.end());
  auto model = load_file(o.file, load);
  if (!model) return report_error("info", model.error());
  if (auto added =
          add_animation_files(*model, animation_files(o.anim_files, o.allow_unbound), load);
      !added) {
    return report_error("info", added.error());
  }
  const InfoReport report = make_info(*model);
  if (!o.json) {
    print_text(report);
    return kExitOk;
  }
  auto json = info_to_json(report);
  if (!json) return report_error("info", json.error());
  std::printf("%s\n", json->c_str());
  return kExitOk;
}

}  // namespace xanim::app
