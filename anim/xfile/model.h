// SPDX-License-Identifier: MIT
//
// A loaded .X file as runtime objects: the frame hierarchy, meshes, materials, skin data, the
// animation sets and the controller D3DXLoadMeshHierarchyFromX would return.
#pragma once

#include "anim/controller.h"
#include "anim/frame_hierarchy.h"
#include "anim/keyframed_set.h"
#include "anim/math.h"
#include "anim/xfile/raw.h"
#include "anim/xfile/source.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace xanim::anim::xfile {

using Vec2 = glm::dvec2;
using Vec4 = glm::dvec4;  // colours: r, g, b, a in [0, 1] as written (not clamped)

// Polygons with any number of corners, stored flat: face f uses corners
// [offsets[f], offsets[f+1]) of `indices`. A "corner" index is a position in `indices`.
struct PolygonList {
  std::vector<std::uint32_t> offsets{0};  // size() + 1 entries, offsets[0] == 0
  std::vector<std::uint32_t> indices;

  std::size_t size() const { return offsets.size() - 1; }
  std::span<const std::uint32_t> face(std::size_t f) const {
    return std::span<const std::uint32_t>(indices).subspan(offsets[f], offsets[f + 1] - offsets[f]);
  }
  friend bool operator==(const PolygonList&, const PolygonList&) = default;
};

// One triangle of the fan triangulation of face `face`: corners (0, i, i+1) of that polygon, as
// corner indices into Mesh::faces.indices (so normals, which are indexed per corner, follow).
// Winding is the file's (Direct3D: clockwise front faces in a left-handed space).
struct Triangle {
  std::uint32_t face = 0;
  std::array<std::uint32_t, 3> corners{};
  friend bool operator==(const Triangle&, const Triangle&) = default;
};

// A set of texture coordinates, one element of `dimension` values per vertex (2 for
// MeshTextureCoords and most DeclData/FVFData sets; 1, 3 or 4 occur in FVFData). V points down, as
// in the file.
struct TexcoordSet {
  std::uint32_t dimension = 2;
  std::vector<double> values;  // vertex v's coordinates: values[v*dimension .. +dimension)
  friend bool operator==(const TexcoordSet&, const TexcoordSet&) = default;
};

// SkinWeights: `vertices[i]` of the mesh is influenced by the bone with weight `weights[i]`.
// skinned position = Σ weight · (position · bone_from_mesh · world_from_bone) in D3DX row-vector
// terms; as GLM: world_from_bone * bone_from_mesh * position.
struct SkinWeights {
  std::string bone_name;
  std::size_t bone_frame = kNoFrame;    // hierarchy index of the frame named bone_name, if any
  std::vector<std::uint32_t> vertices;  // each < the mesh's vertex count (checked on load)
  std::vector<double> weights;          // same size as vertices
  Mat4 bone_from_mesh{1.0};             // the file's matrixOffset
  friend bool operator==(const SkinWeights&, const SkinWeights&) = default;
};

struct SkinHeader {
  std::uint32_t max_weights_per_vertex = 0;
  std::uint32_t max_weights_per_face = 0;
  std::uint32_t bones = 0;
  friend bool operator==(const SkinHeader&, const SkinHeader&) = default;
};

struct Mesh {
  std::string name;              // may be empty
  std::size_t frame = kNoFrame;  // hierarchy frame the mesh hangs from (see Model::top_level_frame)
  bool outside_frames = false;   // the file put it at the top level, outside any Frame

  std::vector<Vec3> positions;      // mesh space
  PolygonList faces;                // indices into positions (each checked < positions.size())
  std::vector<Triangle> triangles;  // fan triangulation of every face with ≥ 3 corners

  // MeshNormals: `normal_faces` has exactly the polygons of `faces` (same corner counts), its
  // indices point into `normals`. Empty when the file has no normals. DeclData normals
  // (per vertex) are expressed the same way, with normal_faces == faces.
  std::vector<Vec3> normals;
  PolygonList normal_faces;

  std::vector<TexcoordSet> texcoord_sets;  // MeshTextureCoords first, then DeclData, FVFData
  std::vector<Vec4> vertex_colors;         // per vertex; empty when none (unlisted ones: white)

  // Per face, an index into `materials`; empty when the mesh has no MeshMaterialList.
  std::vector<std::uint32_t> face_materials;
  std::vector<std::size_t> materials;  // indices into Model::materials

  std::optional<SkinHeader> skin_header;
  std::vector<SkinWeights> skin;

  // VertexDuplicationIndices: for vertex i, the original vertex it duplicates.
  std::vector<std::uint32_t> duplication_indices;
  std::uint32_t original_vertex_count = 0;
};

struct EffectParam {
  enum class Kind { floats, dword, string };
  Kind kind = Kind::string;
  std::string name;
  std::vector<double> floats;
  std::uint32_t dword = 0;
  std::string string;
  friend bool operator==(const EffectParam&, const EffectParam&) = default;
};

struct EffectInstance {
  std::string filename;
  std::vector<EffectParam> params;
  friend bool operator==(const EffectInstance&, const EffectInstance&) = default;
};

struct Material {
  std::string name;  // may be empty
  Vec4 face_color{1.0, 1.0, 1.0, 1.0};
  double power = 0.0;  // specular exponent; 0 = no specular
  Vec3 specular{0.0, 0.0, 0.0};
  Vec3 emissive{0.0, 0.0, 0.0};
  std::vector<std::string> texture_filenames;  // TextureFilename children, `\\` collapsed
  std::optional<EffectInstance> effect;
  friend bool operator==(const Material&, const Material&) = default;
};

// A texture path named by an effect parameter: EffectParamString whose name ends in "@Name"
// (D3DX's convention, "Texture0@Name") or contains "texture" (case-insensitive).
bool is_texture_param(const EffectParam& param);

// AnimationOptions as read (never applied, SEMANTICS 1.7).
struct AnimationOptionsSeen {
  std::string animation;               // the Animation's target frame name
  std::uint32_t open_closed = 0;       // 0 closed, 1 open
  std::uint32_t position_quality = 0;  // 0 spline, 1 linear
};

// What the file said about one animation set, beyond the set itself.
struct AnimationSetSource {
  bool ticks_per_second_defaulted = false;   // no AnimTicksPerSecond: 4800 (D3DX)
  bool ticks_per_second_overridden = false;  // LoadOptions::ticks_per_second was used
  std::uint32_t key_types = 0;               // bit k set: an AnimationKey of type k was read
  std::size_t matrix_keys = 0;               // keys of type 3/4 (each became one S, R, T key)
  std::vector<AnimationOptionsSeen> options;
  std::vector<std::string> missing_targets;  // animation names that are no frame
  // The clip file the set came from (add_animation_files, as that file's Model::source_name);
  // empty for the model's own sets.
  std::string file;
};

// Move-only: the controller writes into `hierarchy`'s matrices (their addresses survive moves).
struct Model {
  FormatInfo format;
  std::string source_name;

  FrameHierarchy hierarchy;
  // The frame's matrices as the file gave them (FrameTransformMatrix, identity when absent); the
  // controller overwrites hierarchy.parent_from_local() when it plays.
  std::vector<Mat4> file_parent_from_local;
  // Meshes written outside any Frame hang from one extra unnamed root frame with an identity
  // matrix, added after the file's root frames; this is its index (kNoFrame when the file has no
  // such mesh). Being unnamed, it is no animation output and find() never returns it.
  std::size_t top_level_frame = kNoFrame;

  std::vector<Mesh> meshes;         // MeshHandle = index into this
  std::vector<Material> materials;  // every Material object of the file, in file order

  std::vector<std::shared_ptr<KeyframedAnimationSet>> animation_sets;  // file order
  std::vector<AnimationSetSource> animation_set_sources;               // parallel to animation_sets
  // make_file_controller(hierarchy, animation_sets) (SEMANTICS 5.2); null without sets.
  std::unique_ptr<AnimationController> controller;

  std::vector<Warning> warnings;

  Model() = default;
  Model(Model&&) = default;
  Model& operator=(Model&&) = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
};

}  // namespace xanim::anim::xfile
