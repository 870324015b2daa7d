// SPDX-License-Identifier: MIT
//
// PRIVATE to anim/xfile/: the loader's builder, which turns parsed objects into a Model, split by
// concern over loader.cpp (the plan: run, warnings, errors), loader_materials.cpp,
// loader_frames.cpp, loader_mesh.cpp (mesh, DeclData and FVFData decoding), loader_skin.cpp and
// loader_animation.cpp. Not part of the library's API (anim/xfile/loader.h is): only those files
// include it, each defining XANIM_XFILE_INTERNAL first, and it refuses to compile anywhere else.
#pragma once

#ifndef XANIM_XFILE_INTERNAL
#error "anim/xfile/internal/ headers are private to anim/xfile/: include anim/xfile/loader.h"
#endif

#include "anim/file_controller.h"
#include "anim/xfile/loader.h"
#include "anim/xfile/parser.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

namespace xanim::anim::xfile::internal {

// Standard templates the builder interprets, resolved once (fixed standard templates are never
// replaced by a file's declaration, so these pointers identify objects).
struct StandardTypes {
  const Template* frame;
  const Template* frame_transform;
  const Template* mesh;
  const Template* mesh_normals;
  const Template* mesh_texcoords;
  const Template* mesh_vertex_colors;
  const Template* mesh_material_list;
  const Template* material;
  const Template* texture_filename;
  const Template* effect_instance;
  const Template* effect_floats;
  const Template* effect_string;
  const Template* effect_dword;
  const Template* decl_data;
  const Template* fvf_data;
  const Template* duplication;
  const Template* skin_header;
  const Template* skin_weights;
  const Template* ticks;
  const Template* animation_set;
  const Template* animation;
  const Template* animation_key;
  const Template* animation_options;

  static const StandardTypes& get() {
    static const StandardTypes kTypes = [] {
      const TemplateRegistry& r = standard_templates();
      StandardTypes t{};
      t.frame = r.find("Frame");
      t.frame_transform = r.find("FrameTransformMatrix");
      t.mesh = r.find("Mesh");
      t.mesh_normals = r.find("MeshNormals");
      t.mesh_texcoords = r.find("MeshTextureCoords");
      t.mesh_vertex_colors = r.find("MeshVertexColors");
      t.mesh_material_list = r.find("MeshMaterialList");
      t.material = r.find("Material");
      t.texture_filename = r.find("TextureFilename");
      t.effect_instance = r.find("EffectInstance");
      t.effect_floats = r.find("EffectParamFloats");
      t.effect_string = r.find("EffectParamString");
      t.effect_dword = r.find("EffectParamDWord");
      t.decl_data = r.find("DeclData");
      t.fvf_data = r.find("FVFData");
      t.duplication = r.find("VertexDuplicationIndices");
      t.skin_header = r.find("XSkinMeshHeader");
      t.skin_weights = r.find("SkinWeights");
      t.ticks = r.find("AnimTicksPerSecond");
      t.animation_set = r.find("AnimationSet");
      t.animation = r.find("Animation");
      t.animation_key = r.find("AnimationKey");
      t.animation_options = r.find("AnimationOptions");
      return t;
    }();
    return kTypes;
  }
};

inline std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Sequential reader over an object's flattened numbers, with bounds-checked access.
class Values {
 public:
  Values(const DataObject& o) : o_(o) {}
  bool has(std::size_t n) const { return o_.numbers.size() - pos_ >= n; }
  double next() { return o_.numbers[pos_++]; }
  std::uint32_t next_u32() { return static_cast<std::uint32_t>(o_.numbers[pos_++]); }
  std::size_t offset_of_next() const {
    return pos_ < o_.number_offsets.size() ? o_.number_offsets[pos_] : o_.offset;
  }
  std::size_t offset_of_last() const {
    return pos_ > 0 && pos_ - 1 < o_.number_offsets.size() ? o_.number_offsets[pos_ - 1]
                                                           : o_.offset;
  }
  Vec3 vec3() {
    double x = next(), y = next(), z = next();
    return {x, y, z};
  }
  Mat4 mat4() {
    Mat4 m(1.0);
    double* p = glm::value_ptr(m);
    for (int i = 0; i < 16; ++i) p[i] = next();  // D3DX file order = GLM storage order (math.h)
    return m;
  }

 private:
  const DataObject& o_;
  std::size_t pos_ = 0;
};

inline std::string label(const DataObject& o) {
  return o.name.empty() ? std::string("'") + o.type + "'"
                        : std::string("'") + o.type + std::string(" ") + o.name + "'";
}

inline bool is_identity_scale(const Vec3& s) {
  return std::fabs(s.x - 1) < 1e-5 && std::fabs(s.y - 1) < 1e-5 && std::fabs(s.z - 1) < 1e-5;
}
class Builder {
 public:
  Builder(const Source& src, const ParsedFile& parsed, const LoadOptions& options)
      : src_(src), parsed_(parsed), options_(options), std_(StandardTypes::get()) {}

  Expected<Model> run();

 private:
  Unexpected fail() { return unexpected(error_ ? *error_ : src_.error("load failed")); }

  bool fail_at(std::size_t offset, const std::string& message);

  void warn(WarningKind kind, std::string message);
  void warn_at(WarningKind kind, std::size_t offset, const std::string& message);

  void index_objects(const std::vector<DataObject>& objects);

  void collect_materials(const DataObject& o);

  Material build_material(const DataObject& o);

  bool build_frame(const DataObject& o, std::size_t parent);

  bool read_polygons(Values& v, std::size_t count, std::uint32_t index_limit, PolygonList& out,
                     const std::string& what);

  bool build_mesh(const DataObject& o, std::size_t frame_builder_id, bool top_level);

  void read_decl_data(const DataObject& d, Mesh& mesh, std::uint32_t nv, const std::string& what);

  static std::size_t o_numbers_base(const DataObject&, std::uint32_t ne);

  void read_fvf_data(const DataObject& d, Mesh& mesh, std::uint32_t nv, const std::string& what);

  bool build_material_list(const DataObject& list, Mesh& mesh, std::uint32_t nf,
                           const std::string& what);

  std::size_t resolve_material(const DataObject& ref);

  void read_skin_header(const DataObject& c, Mesh& mesh);
  bool read_skin_weights(const DataObject& c, Mesh& mesh, std::uint32_t nv,
                         const std::string& what);
  void resolve_skin_bones();

  // --- Animation -------------------------------------------------------------------------------

  struct TicksSeen {
    std::size_t sequence;
    double value;
    std::size_t offset;
  };
  struct SetSeen {
    std::size_t sequence;
    const DataObject* object;
  };

  void collect_animation(const std::vector<DataObject>& objects);

  bool build_sets();

  bool build_set(const DataObject& so, double tps, AnimationSetSource& info);

  bool build_animation(const DataObject& a, KeyframedAnimationSet& set,
                       const std::string& set_label, AnimationSetSource& info);

  // The set's PeriodSetBy and its warning, when one animation ends well after every other.
  void check_period(const DataObject& so, const KeyframedAnimationSet& set,
                    const std::string& set_label, AnimationSetSource& info,
                    const std::vector<std::size_t>& animation_offsets);

  // --- Objects kept for the writer, and what is not kept (loader_carried.cpp) ------------------

  struct ValueCursor {
    std::size_t number = 0;
    std::size_t string = 0;
  };

  // Appends `o`, an object the loader does not interpret, to `into` as .X text (CarriedObject)
  // with the declarations it needs (Model::carried_templates); one that cannot be written as
  // text goes to Model::not_kept, naming it and `where` it was. Nothing for a clip, and nothing for
  // an object that is, or holds, one the loader takes wherever it stands (loaded_anywhere).
  void carry(const DataObject& o, std::vector<CarriedObject>& into, const std::string& where);
  // Whether `o` or an object inside it is a Material, AnimationSet, Animation or
  // AnimTicksPerSecond: the loader's collectors take those at any depth, so a carried copy would
  // load a second time from a written file (a set twice).
  bool loaded_anywhere(const DataObject& o) const;
  // Records what the model keeps nowhere (Model::not_kept), naming the file and the place.
  void not_kept(std::size_t offset, const std::string& what, bool in_animation_set = false);
  void need_template(const Template& t);
  bool object_text(const DataObject& o, const std::string& pad, std::string& out, std::string& why);
  bool instance_text(const Template& t, const DataObject& o, ValueCursor& at, std::string& out,
                     std::string& why);
  std::set<std::string> declared_;  // lower-case names in Model::carried_templates
  bool carried_float64_ = false;    // the object's text holds a non-float value (carry)

  // --- File checks beyond the format (loader_mesh.cpp, file_checks.h) ---------------------------

  void check_mesh(const DataObject& o, const Mesh& mesh, const std::string& what);

  const Source& src_;
  const ParsedFile& parsed_;
  const LoadOptions& options_;
  const StandardTypes& std_;
  Model model_;
  std::optional<Error> error_;
  FrameHierarchyBuilder frames_;
  std::vector<std::size_t> mesh_builder_frame_;
  std::unordered_map<std::string, const DataObject*> by_guid_;
  std::unordered_map<const DataObject*, std::size_t> material_of_;
  std::map<std::string, std::size_t> material_by_name_;
  std::vector<TicksSeen> ticks_;
  std::vector<SetSeen> sets_;
  std::size_t sequence_ = 0;
  std::vector<std::pair<std::size_t, CarriedObject>> frame_carried_;  // by frame builder id
  // Per animation registered in the set being built: the AnimationKey types it was read from.
  std::vector<std::uint32_t> animation_key_types_;
};

}  // namespace xanim::anim::xfile::internal
