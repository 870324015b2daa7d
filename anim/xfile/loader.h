// SPDX-License-Identifier: MIT
//
// Loading an .X file into a Model: source (header, MSZIP) → parser (raw objects) → this
// validating builder → runtime objects.
//
// What the builder decides (beyond the format itself):
// - Frames without FrameTransformMatrix are identity; the first FrameTransformMatrix of a frame
//   is used (a second one is reported). Meshes outside any Frame hang from one synthetic unnamed
//   identity root frame added after the file's roots (Model::top_level_frame).
// - Meshes: every index is bounds-checked (an error names the place). MeshNormals must have one
//   face per mesh face with the same corner counts. A MeshMaterialList with one face index
//   applies it to every face; a shorter list is padded with its last index, a longer one cut
//   (both reported). Material references `{ name }` / `{ <guid> }` resolve against every Material
//   of the file; an unresolved one becomes a default material (reported). DeclData supplies
//   normals (FLOAT3, when there is no MeshNormals) and texture coordinates (FLOAT1–4); FVFData
//   supplies texture coordinate sets per its TEXCOUNT/TEXCOORDSIZE bits. SkinWeights vertex
//   indices out of range are an error; bones that name no frame are kept (bone_frame = kNoFrame)
//   and reported.
// - Animation (SEMANTICS 1.1, 1.5–1.7): an Animation is named after the frame it references
//   (`{ name }`, or `{ <guid> }` of a Frame); one whose frame does not exist is kept, reported and
//   drives no output; one without a reference is kept under the empty name. A second Animation
//   for the same name in a set is dropped (reported). Keys of types 0 (rotation, stored as the
//   file's w,x,y,z), 1 (scale), 2 (translation) and 3/4 (matrix: decomposed with srt_from_matrix
//   into one S, R, T key per matrix, the R key stored as the conjugate of the decomposed
//   rotation) are sorted stably by time; keys that were out of order are reported per animation
//   and AnimationKey type, with how many (WarningKind::key_order, AnimationSetSource::
//   sorted_keys). AnimationKeys of another type, and keys whose value count is wrong for their
//   type, are dropped (reported). Sets play LOOP; AnimationOptions is recorded in
//   Model::animation_set_sources, never applied. An empty AnimationSet is kept (period 0).
// - The period: when one animation's last key lies more than 10 % of the next-longest
//   animation's last key and more than 1/30 s (a frame at 30 fps) past it, that animation is
//   named (WarningKind::period, AnimationSetSource::period_set_by): the set would otherwise play,
//   then hold still (or move that one frame) for the rest of every loop without a word.
//   Animations whose keys all lie at one time (held poses) take no part in the comparison.
// - Ticks per second: a set uses the nearest AnimTicksPerSecond before it in the file, else the
//   first after it, else LoadOptions::default_ticks_per_second or 4800 (D3DX's default; flagged
//   as defaulted either way); LoadOptions::ticks_per_second overrides all.
// - Warnings (Model::warnings) never fail a load: unknown templates, restriction violations,
//   missing targets and bones, channels an animation lacks although its frame's own matrix has a
//   non-identity component there (the channel plays as identity, SEMANTICS 1.4), and what a
//   renderer cannot use as written (file_checks.h): textures found in none of the folders looked
//   in, normals in use that are zero or not finite, a mesh without triangles, vertex colours or
//   skin weights outside their range. They are the one list every consumer reports (`xanim
//   info`, its JSON, `render`, the behaviour page); the renderer adds only its own.
// - Objects the builder does not interpret — a file's own templates (BumpMapFilename,
//   ObjectMatrixComment, KeyValuePair) and standard ones without a meaning here — are kept as
//   .X text where they sit in a Material, Mesh or Frame or at the top level (model.h,
//   CarriedObject), so the writer carries them over. What it keeps nowhere (objects of
//   undeclared templates, DeclData elements other than normals and texture coordinates, data
//   references it ignores, objects inside Animations) is listed in Model::not_kept. A clip
//   (LoadOptions::animation_target) keeps none of this, and its textures are not looked up.
#pragma once

#include "anim/d3dx_status.h"
#include "anim/xfile/model.h"
#include "base/expected.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace xanim::anim::xfile {

inline constexpr double kDefaultTicksPerSecond = 4800.0;

struct LoadOptions {
  // Replaces every set's ticks per second (finite, > 0), e.g. for files whose key times are frame
  // numbers at 30 fps. An invalid value is an error.
  std::optional<double> ticks_per_second;
  // Used instead of D3DX's 4800 for sets the file gives no AnimTicksPerSecond (finite, > 0; a
  // scene file's "ticks_per_second"); such sets are still flagged as defaulted.
  std::optional<double> default_ticks_per_second;
  // Load the file as a clip for this model (animation_files.h): its animations are judged
  // against the target's frames instead of the file's own (a missing target is one the target
  // lacks; a missing channel is one the target frame's matrix has). Not owned; must outlive the
  // load. The file's own frames and meshes are still loaded.
  const Model* animation_target = nullptr;
  // Texture lookup (file_checks.h, look_up_textures; Model::textures): extra folders searched
  // after the model's own, in order (the CLI's --texture-path).
  std::vector<std::filesystem::path> texture_paths;
  // The model's folder for the lookup. Unset: load_file uses the file's folder ("." for a bare
  // name); load_memory looks up no texture (Model::textures.done stays false).
  std::optional<std::filesystem::path> texture_dir;
  std::size_t max_depth = 256;  // object nesting limit (see ParseOptions)
  std::uint64_t max_file_bytes = std::uint64_t{1} << 30;
  std::uint64_t max_decompressed_bytes = std::uint64_t{1} << 30;
};

// Reads and loads a file. The error message names the file and, for bad content, the line:column
// (text) or byte offset (binary, compressed) and what was expected.
Expected<Model> load_file(const std::filesystem::path& path, const LoadOptions& options = {});

// The same for bytes in memory; `display_name` stands for the file in messages.
Expected<Model> load_memory(std::string bytes, std::string display_name,
                            const LoadOptions& options = {});

// Replaces model.controller by make_file_controller(model.hierarchy, model.animation_sets) (null
// when there are no sets), after the sets were edited or replaced. Frame matrices are reset to
// file_parent_from_local first. An error (make_file_controller's) if the controller cannot be made.
Expected<void> rebuild_controller(Model& model);

}  // namespace xanim::anim::xfile
