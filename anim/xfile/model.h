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
#include <filesystem>
#include <map>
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

// An object of a template the loader does not interpret — a file's own (BumpMapFilename,
// ObjectMatrixComment, KeyValuePair) or a standard one that means nothing here (MeshFaceWraps) —
// kept as .X text so that a file written from the model carries it over verbatim (writer.h): its
// members as the template lays them out, its child objects and references, its name. Numbers are
// written back exactly (a FLOAT as the float it is).
struct CarriedObject {
  std::string type;  // its template's name
  std::string text;  // "Type [name] {" … "}", lines joined by '\n', without indentation
  // A path the object names, for an object of one STRING member whose template's name ends in
  // "Filename" (BumpMapFilename, NormalmapFilename: exporters' own TextureFilename twins) and
  // that has no children: the writer rewrites it relative to the written file, as it does
  // TextureFilename's. Empty otherwise.
  std::string texture;
  std::string name;  // the object's name (for rewriting `texture`), may be empty
  // Whether `text` holds a FLOAT or DOUBLE value that a 32-bit float does not hold exactly (it
  // came from a file of 64-bit floats): the writer then writes the whole file with 64-bit floats
  // (header 0064), or the value would not read back (2e52 overflows a float).
  bool float64 = false;
  friend bool operator==(const CarriedObject&, const CarriedObject&) = default;
};

// The declaration of a template that carried objects use (their own, their members' and their
// children's), as .X text ("template Name {" … "}").
struct CarriedTemplate {
  std::string name;
  std::string declaration;
  friend bool operator==(const CarriedTemplate&, const CarriedTemplate&) = default;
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

  std::vector<CarriedObject> carried;  // child objects the loader does not interpret, in order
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
  std::vector<CarriedObject> carried;  // child objects the loader does not interpret, in order
  friend bool operator==(const Material&, const Material&) = default;
};

// A texture path named by an effect parameter: EffectParamString whose name ends in "@Name"
// (D3DX's convention, "Texture0@Name") or contains "texture" (case-insensitive).
bool is_texture_param(const EffectParam& param);

// The texture paths the materials name, looked up on disk (file_checks.h, look_up_textures) in
// the model's folder and the extra folders, so that the renderer, `xanim info` and the writer
// (which rewrites them relative to the written file) agree on what was found.
struct TextureLookup {
  bool done = false;                // false: never looked up (a model not loaded from a folder)
  std::filesystem::path model_dir;  // relative names resolve against this first
  std::vector<std::filesystem::path> extra_dirs;  // then against these, in order
  // Every texture name of every material (TextureFilename values, effect texture parameters and
  // carried "…Filename" objects' paths, as written) → the file found for it, or an empty path
  // when none exists.
  std::map<std::string, std::filesystem::path> found;
};

// AnimationOptions as read (never applied, SEMANTICS 1.7).
struct AnimationOptionsSeen {
  std::string animation;               // the Animation's target frame name
  std::uint32_t open_closed = 0;       // 0 closed, 1 open
  std::uint32_t position_quality = 0;  // 0 spline, 1 linear
};

// The animation whose last key sets a set's period when it ends well after every other one
// (loader.h says when): the set then holds still, or moves only that frame, for the rest of each
// loop — a curve left behind by an exporter, typically.
struct PeriodSetBy {
  std::string animation;          // its name (the frame it targets)
  std::uint32_t key_types = 0;    // bit k: an AnimationKey of type k ends at last_key_ticks
  double last_key_ticks = 0;      // the period
  double next_longest_ticks = 0;  // the latest last key of every other animation with keys
  bool constant = false;          // every key of its channels that reach the end has one value
};

// Keys an AnimationKey object held out of time order (the loader sorts them).
struct SortedKeys {
  std::string animation;
  std::uint32_t key_type = 0;    // the file's AnimationKey type: 0 R, 1 S, 2 T, 3/4 matrix
  std::size_t keys = 0;          // keys of that type in the animation
  std::size_t out_of_order = 0;  // of which earlier than a key before them in the file
};

// What the file said about one animation set, beyond the set itself.
struct AnimationSetSource {
  bool ticks_per_second_defaulted = false;   // no AnimTicksPerSecond: 4800 (D3DX)
  bool ticks_per_second_overridden = false;  // LoadOptions::ticks_per_second was used
  std::uint32_t key_types = 0;               // bit k set: an AnimationKey of type k was read
  std::size_t matrix_keys = 0;               // keys of type 3/4 (each became one S, R, T key)
  std::vector<AnimationOptionsSeen> options;
  std::vector<std::string> missing_targets;  // animation names that are no frame
  std::optional<PeriodSetBy> period_set_by;  // see PeriodSetBy; unset for most sets
  std::vector<SortedKeys> sorted_keys;       // in file order
  // The clip file the set came from (add_animation_files, as that file's Model::source_name);
  // empty for the model's own sets.
  std::string file;
};

// One animation file added to the model (animation_files.h): how well it fits the model.
struct AnimationFileSummary {
  std::string file;  // the clip's Model::source_name (the path as given)
  std::size_t sets = 0;
  std::size_t animations = 0;        // over its sets
  std::size_t bound = 0;             // of which name a frame of the model
  std::size_t keys = 0;              // S, R and T keys over its sets, after loading
  std::size_t unbound_keys = 0;      // of which in animations that name no frame (drive nothing)
  std::vector<std::string> unbound;  // those animations' names, in order, each once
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

  // The loader's warnings: the file's, then the animation files' (add_animation_files). The one
  // list `xanim info` (text and JSON), `render` and the behaviour page report (loader.h).
  std::vector<Warning> warnings;

  // The animation files added (add_animation_files), in order.
  std::vector<AnimationFileSummary> animation_files;

  // Textures looked up (LoadOptions, look_up_textures).
  TextureLookup textures;

  // Objects the loader does not interpret, kept for the writer (CarriedObject): per hierarchy
  // frame (frame_carried[f], sized like the hierarchy), at the top level, and the declarations
  // they need (dependencies first; standard templates included).
  std::vector<std::vector<CarriedObject>> frame_carried;
  std::vector<CarriedObject> top_level_carried;
  std::vector<CarriedTemplate> carried_templates;

  // What the file holds that the model keeps nowhere (objects of undeclared templates, DeclData
  // elements other than normals and texture coordinates, references the loader ignores, …), so
  // a file written from the model lacks it: each names the file, the place and the object.
  struct NotKept {
    std::string message;
    bool in_animation_set = false;  // inside an AnimationSet (an animation file's concern too)
  };
  std::vector<NotKept> not_kept;

  Model() = default;
  Model(Model&&) = default;
  Model& operator=(Model&&) = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
};

}  // namespace xanim::anim::xfile
