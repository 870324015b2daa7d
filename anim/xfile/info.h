// SPDX-License-Identifier: MIT
//
// The `xanim info` report: what a loaded .X file holds, as a struct and as JSON. The JSON schema
// (stable; fields are only ever added) is documented in anim/xfile/INFO-JSON.md, with
// tiny.x as the example.
#pragma once

#include "anim/xfile/model.h"
#include "base/expected.h"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace xanim::anim::xfile {

struct ChannelKeyCounts {
  std::size_t scale = 0;
  std::size_t rotation = 0;
  std::size_t translation = 0;
};

struct SetInfo {
  std::string name;  // may be empty
  double ticks_per_second = 0;
  bool ticks_per_second_defaulted = false;   // none in the file: 4800
  bool ticks_per_second_overridden = false;  // LoadOptions::ticks_per_second
  double period_s = 0;
  double period_ticks = 0;
  std::size_t animations = 0;
  ChannelKeyCounts keys;        // summed over the set's animations, after loading
  std::size_t matrix_keys = 0;  // file keys of type 3/4 (each is one S, R and T key above)
  std::vector<int> key_types;   // AnimationKey types present in the file, ascending
  std::string playback;         // "loop", "once", "pingpong"
  std::vector<AnimationOptionsSeen> options;
  std::vector<std::string> missing_targets;  // animations that name no frame (drive nothing)
  std::string file;  // the animation file it came from (AnimationSetSource::file); "" = the model
  std::optional<PeriodSetBy> period_set_by;  // AnimationSetSource::period_set_by
  std::vector<SortedKeys> sorted_keys;       // AnimationSetSource::sorted_keys
};

// A texture name of the materials and the file found for it (Model::textures).
struct TextureInfo {
  std::string name;  // as written
  std::string file;  // the file found; "" when none
};

// One frame of the hierarchy, in the hierarchy's storage order (parents first, depth-first
// pre-order, children in file order), so `parent` is always a smaller index.
struct FrameInfo {
  std::string name;                   // may be empty (an unnamed Frame)
  std::optional<std::size_t> parent;  // index into InfoReport::frame_tree; nullopt for a root
  std::size_t meshes = 0;             // meshes hanging from this frame
  // The loader's extra unnamed root for meshes written outside any Frame (Model::top_level_frame);
  // not a Frame object of the file, so not counted in InfoReport::frames.
  bool synthetic = false;
};

// One mesh, in file order (the model's mesh handles).
struct MeshInfo {
  std::string name;  // may be empty
  // Index into InfoReport::frame_tree of the frame it hangs from; nullopt only for a model built
  // by hand without one (the loader always hangs a mesh from a frame).
  std::optional<std::size_t> frame;
  bool outside_frames = false;
  std::size_t vertices = 0;
  std::size_t faces = 0;      // polygons as written
  std::size_t triangles = 0;  // after fan triangulation
  std::size_t skin_weights = 0;
};

struct InfoReport {
  std::string file;
  FormatInfo format;
  // Frame objects of the file (the synthetic frame for top-level meshes is not counted).
  std::size_t frames = 0;
  std::size_t named_frames = 0;
  std::size_t unnamed_frames = 0;
  std::size_t meshes = 0;
  std::size_t meshes_outside_frames = 0;
  std::size_t skinned_meshes = 0;  // meshes with at least one SkinWeights
  std::size_t skin_weights = 0;    // SkinWeights objects
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t triangles = 0;
  std::size_t materials = 0;           // Material objects
  std::size_t texture_references = 0;  // TextureFilename objects + effect texture parameters
  std::vector<SetInfo> sets;
  // The loader's warnings (Model::warnings: the model's, then its animation files'): the one list
  // `xanim info`, `info --json`, `render` and the behaviour page all show.
  std::vector<Warning> warnings;
  // The hierarchy itself (JSON "frame_tree"): every frame including the synthetic one, so the
  // per-frame mesh counts add up to `meshes`.
  std::vector<FrameInfo> frame_tree;
  std::vector<MeshInfo> mesh_list;  // JSON "mesh_list"
  // The bind-pose bound (JSON "bound"): every mesh vertex posed as the renderer poses it with
  // the frames' own matrices (the file's pose, no animation): rigid vertices by their frame's
  // world matrix, skinned ones by their bones' (Σ weight · world_from_bone · bone_from_mesh),
  // in the file's units. Tells which axis is up: a figure is tallest along
  // it (+Y in D3DX files, +Z in 3ds Max exports: `xanim render --up-axis`). Unset when the model
  // has no vertex or a world matrix fails (a hierarchy the loader would not build).
  std::optional<Vec3> bound_min, bound_max;
  // The animation files added (Model::animation_files) and their summary lines (summary_line).
  std::vector<AnimationFileSummary> animation_files;
  std::vector<std::string> animation_file_summaries;
  bool textures_looked_up = false;    // Model::textures.done
  std::vector<TextureInfo> textures;  // by name
};

InfoReport make_info(const Model& model);

// The report as JSON text (see INFO-JSON.md); `indent` < 0 gives one line.
Expected<std::string> info_to_json(const InfoReport& report, int indent = 2);

}  // namespace xanim::anim::xfile
