// SPDX-License-Identifier: MIT
#include "anim/xfile/loader.h"

#include "anim/file_controller.h"
#include "anim/xfile/parser.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <new>
#include <sstream>
#include <unordered_map>

#include <glm/gtc/type_ptr.hpp>

namespace xanim::anim::xfile {

bool is_texture_param(const EffectParam& param) {
  if (param.kind != EffectParam::Kind::string) return false;
  std::string lname;
  for (char c : param.name) lname += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lname.ends_with("@name") || lname.find("texture") != std::string::npos;
}

namespace {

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
    static const StandardTypes kS = [] {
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
    return kS;
  }
};

std::string fmt(double v) {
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

std::string label(const DataObject& o) {
  return o.name.empty() ? std::string("'") + o.type + "'"
                        : std::string("'") + o.type + std::string(" ") + o.name + "'";
}

bool is_identity_scale(const Vec3& s) {
  return std::fabs(s.x - 1) < 1e-5 && std::fabs(s.y - 1) < 1e-5 && std::fabs(s.z - 1) < 1e-5;
}

class Builder {
 public:
  Builder(const Source& src, const ParsedFile& parsed, const LoadOptions& options)
      : src_(src), parsed_(parsed), options_(options), std_(StandardTypes::get()) {}

  Expected<Model> run() {
    model_.format = src_.format();
    model_.source_name = src_.display_name();
    if (!((model_.format.major_version == 3 && model_.format.minor_version == 2) ||
          (model_.format.major_version == 3 && model_.format.minor_version == 3))) {
      warn(WarningKind::syntax, src_.display_name() + ": byte 4: version " +
                                    std::to_string(model_.format.major_version) + "." +
                                    std::to_string(model_.format.minor_version) +
                                    " is neither 3.2 nor 3.3; read as 3.3");
    }
    for (const Warning& w : parsed_.warnings) model_.warnings.push_back(w);

    index_objects(parsed_.objects);
    for (const DataObject& o : parsed_.objects) collect_materials(o);

    // Frames and the meshes inside them.
    for (const DataObject& o : parsed_.objects) {
      if (o.is_reference) continue;
      if (o.type_template == std_.frame) {
        if (!build_frame(o, kNoFrame)) return fail();
      }
    }
    std::vector<std::size_t> top_meshes;
    for (const DataObject& o : parsed_.objects) {
      if (!o.is_reference && o.type_template == std_.mesh) {
        if (!build_mesh(o, kNoFrame, true)) return fail();
        top_meshes.push_back(model_.meshes.size() - 1);
      }
    }
    std::size_t top_builder_id = kNoFrame;
    if (!top_meshes.empty()) {
      top_builder_id = frames_.add_frame(kNoFrame, "", Mat4(1.0));
      for (std::size_t m : top_meshes) {
        mesh_builder_frame_[m] = top_builder_id;
        frames_.attach_mesh(top_builder_id, static_cast<MeshHandle>(m));
      }
    }
    std::vector<std::size_t> builder_to_frame;
    auto built = frames_.build(&builder_to_frame);
    if (!built)
      return unexpected(
          src_.error("the frame hierarchy could not be built (" + built.error().message + ")"));
    model_.hierarchy = std::move(*built);
    model_.file_parent_from_local.assign(model_.hierarchy.parent_from_local_all().begin(),
                                         model_.hierarchy.parent_from_local_all().end());
    if (top_builder_id != kNoFrame) model_.top_level_frame = builder_to_frame[top_builder_id];
    for (std::size_t m = 0; m < model_.meshes.size(); ++m) {
      model_.meshes[m].frame = builder_to_frame[mesh_builder_frame_[m]];
    }
    resolve_skin_bones();

    // Animation: AnimTicksPerSecond and AnimationSet objects in file order, wherever they are.
    collect_animation(parsed_.objects);
    if (!build_sets()) return fail();
    if (!model_.animation_sets.empty()) {
      if (auto rebuilt = rebuild_controller(model_); !rebuilt) {
        return unexpected(src_.error("the animation controller could not be made (" +
                                     rebuilt.error().message + ")"));
      }
    }
    return std::move(model_);
  }

 private:
  Unexpected fail() { return unexpected(error_ ? *error_ : src_.error("load failed")); }

  bool fail_at(std::size_t offset, const std::string& message) {
    if (!error_) error_ = src_.error_at(offset, message);
    return false;
  }

  void warn(WarningKind kind, std::string message) {
    if (model_.warnings.size() >= 2000) return;
    model_.warnings.push_back({kind, std::move(message)});
  }
  void warn_at(WarningKind kind, std::size_t offset, const std::string& message) {
    warn(kind, src_.display_name() + std::string(":") + src_.describe(offset) + std::string(": ") +
                   message);
  }

  // Named and GUID-carrying objects, for references (Wine searches every object, nested too).
  void index_objects(const std::vector<DataObject>& objects) {
    for (const DataObject& o : objects) {
      if (o.is_reference) continue;
      if (o.guid) by_guid_.emplace(to_string(*o.guid), &o);
      index_objects(o.children);
    }
  }

  void collect_materials(const DataObject& o) {
    if (o.is_reference) return;
    if (o.type_template == std_.material) {
      std::size_t index = model_.materials.size();
      model_.materials.push_back(build_material(o));
      material_of_.emplace(&o, index);
      if (!o.name.empty()) material_by_name_.emplace(o.name, index);
      return;
    }
    for (const DataObject& c : o.children) collect_materials(c);
  }

  Material build_material(const DataObject& o) {
    Material m;
    m.name = o.name;
    Values v(o);
    // The template guarantees 11 numbers.
    double r = v.next(), g = v.next(), b = v.next(), a = v.next();
    m.face_color = Vec4(r, g, b, a);
    m.power = v.next();
    m.specular = v.vec3();
    m.emissive = v.vec3();
    for (const DataObject& c : o.children) {
      if (c.is_reference) continue;
      if (c.type_template == std_.texture_filename) {
        m.texture_filenames.push_back(c.strings.empty() ? std::string() : c.strings[0]);
      } else if (c.type_template == std_.effect_instance) {
        EffectInstance e;
        e.filename = c.strings.empty() ? std::string() : c.strings[0];
        for (const DataObject& p : c.children) {
          if (p.is_reference) continue;
          EffectParam param;
          if (p.type_template == std_.effect_floats) {
            param.kind = EffectParam::Kind::floats;
            param.name = p.strings[0];
            param.floats.assign(p.numbers.begin() + 1, p.numbers.end());
          } else if (p.type_template == std_.effect_string) {
            param.kind = EffectParam::Kind::string;
            param.name = p.strings[0];
            param.string = p.strings[1];
          } else if (p.type_template == std_.effect_dword) {
            param.kind = EffectParam::Kind::dword;
            param.name = p.strings[0];
            param.dword = static_cast<std::uint32_t>(p.numbers[0]);
          } else {
            continue;
          }
          e.params.push_back(std::move(param));
        }
        m.effect = std::move(e);
      }
    }
    return m;
  }

  bool build_frame(const DataObject& o, std::size_t parent) {
    const DataObject* matrix = nullptr;
    for (const DataObject& c : o.children) {
      if (c.is_reference || c.type_template != std_.frame_transform) continue;
      if (matrix) {
        warn_at(WarningKind::ignored_object, c.offset,
                std::string("a second FrameTransformMatrix in frame '") + o.name + "' is ignored");
        continue;
      }
      matrix = &c;
    }
    Mat4 parent_from_local(1.0);
    if (matrix) {
      Values v(*matrix);
      parent_from_local = v.mat4();
    }
    std::size_t id = frames_.add_frame(parent, o.name, parent_from_local);
    for (const DataObject& c : o.children) {
      if (c.is_reference) {
        warn_at(WarningKind::ignored_object, c.offset,
                std::string("a data reference inside frame '") + o.name + "' is ignored");
        continue;
      }
      if (c.type_template == std_.frame) {
        if (!build_frame(c, id)) return false;
      } else if (c.type_template == std_.mesh) {
        if (!build_mesh(c, id, false)) return false;
        frames_.attach_mesh(id, static_cast<MeshHandle>(model_.meshes.size() - 1));
      }
    }
    return true;
  }

  bool read_polygons(Values& v, std::size_t count, std::uint32_t index_limit, PolygonList& out,
                     const std::string& what) {
    out.offsets.assign(1, 0);
    out.indices.clear();
    out.offsets.reserve(count + 1);
    for (std::size_t f = 0; f < count; ++f) {
      std::uint32_t n = v.next_u32();
      for (std::uint32_t k = 0; k < n; ++k) {
        std::uint32_t idx = v.next_u32();
        if (idx >= index_limit) {
          return fail_at(v.offset_of_last(), what + std::string(" face ") + std::to_string(f) +
                                                 std::string(" corner ") + std::to_string(k) +
                                                 std::string(": index ") + std::to_string(idx) +
                                                 " is out of range (" +
                                                 std::to_string(index_limit) + " available)");
        }
        out.indices.push_back(idx);
      }
      out.offsets.push_back(static_cast<std::uint32_t>(out.indices.size()));
    }
    return true;
  }

  bool build_mesh(const DataObject& o, std::size_t frame_builder_id, bool top_level) {
    Mesh mesh;
    mesh.name = o.name;
    mesh.outside_frames = top_level;
    const std::string what = std::string("mesh ") + label(o);
    Values v(o);
    std::uint32_t nv = v.next_u32();
    mesh.positions.reserve(nv);
    for (std::uint32_t i = 0; i < nv; ++i) mesh.positions.push_back(v.vec3());
    std::uint32_t nf = v.next_u32();
    if (!read_polygons(v, nf, nv, mesh.faces, what)) return false;
    for (std::uint32_t f = 0; f < nf; ++f) {
      std::uint32_t begin = mesh.faces.offsets[f], end = mesh.faces.offsets[f + 1];
      for (std::uint32_t c = begin + 1; c + 1 < end; ++c) {
        mesh.triangles.push_back(Triangle{f, {begin, c, c + 1}});
      }
    }

    const DataObject* normals = nullptr;
    const DataObject* materials = nullptr;
    std::vector<const DataObject*> decls, fvfs;
    for (const DataObject& c : o.children) {
      if (c.is_reference) {
        warn_at(WarningKind::ignored_object, c.offset,
                std::string("a data reference inside ") + what + " is ignored");
        continue;
      }
      const Template* t = c.type_template;
      if (t == std_.mesh_normals) {
        if (normals) {
          warn_at(WarningKind::mesh, c.offset,
                  std::string("a second MeshNormals in ") + what + " is ignored");
        } else {
          normals = &c;
        }
      } else if (t == std_.mesh_texcoords) {
        Values tv(c);
        std::uint32_t n = tv.next_u32();
        if (n < nv) {
          return fail_at(c.offset, std::string("MeshTextureCoords of ") + what +
                                       std::string(" has ") + std::to_string(n) +
                                       std::string(" coordinates, the mesh has ") +
                                       std::to_string(nv) + " vertices");
        }
        if (n > nv) {
          warn_at(WarningKind::mesh, c.offset,
                  std::string("MeshTextureCoords of ") + what + std::string(" has ") +
                      std::to_string(n) + std::string(" coordinates for ") + std::to_string(nv) +
                      " vertices; the extra are ignored");
        }
        TexcoordSet set;
        set.dimension = 2;
        set.values.reserve(2 * std::size_t{nv});
        for (std::uint32_t i = 0; i < 2 * nv; ++i) set.values.push_back(tv.next());
        mesh.texcoord_sets.push_back(std::move(set));
      } else if (t == std_.mesh_vertex_colors) {
        Values cv(c);
        std::uint32_t n = cv.next_u32();
        mesh.vertex_colors.assign(nv, Vec4(1.0));
        for (std::uint32_t i = 0; i < n; ++i) {
          std::uint32_t idx = cv.next_u32();
          if (idx >= nv) {
            return fail_at(cv.offset_of_last(), std::string("MeshVertexColors of ") + what +
                                                    ": vertex index " + std::to_string(idx) +
                                                    " is out of range (" + std::to_string(nv) +
                                                    " vertices)");
          }
          double r = cv.next(), g = cv.next(), b = cv.next(), a = cv.next();
          mesh.vertex_colors[idx] = Vec4(r, g, b, a);
        }
      } else if (t == std_.mesh_material_list) {
        if (materials) {
          warn_at(WarningKind::mesh, c.offset,
                  std::string("a second MeshMaterialList in ") + what + " is ignored");
        } else {
          materials = &c;
        }
      } else if (t == std_.skin_header) {
        Values hv(c);
        SkinHeader h;
        h.max_weights_per_vertex = hv.next_u32();
        h.max_weights_per_face = hv.next_u32();
        h.bones = hv.next_u32();
        mesh.skin_header = h;
      } else if (t == std_.skin_weights) {
        Values sv(c);
        SkinWeights w;
        w.bone_name = c.strings.empty() ? std::string() : c.strings[0];
        std::uint32_t n = sv.next_u32();
        w.vertices.reserve(n);
        for (std::uint32_t i = 0; i < n; ++i) {
          std::uint32_t idx = sv.next_u32();
          if (idx >= nv) {
            return fail_at(sv.offset_of_last(), std::string("SkinWeights '") + w.bone_name +
                                                    std::string("' of ") + what +
                                                    ": vertex index " + std::to_string(idx) +
                                                    std::string(" is out of range (") +
                                                    std::to_string(nv) + " vertices)");
          }
          w.vertices.push_back(idx);
        }
        w.weights.reserve(n);
        for (std::uint32_t i = 0; i < n; ++i) w.weights.push_back(sv.next());
        w.bone_from_mesh = sv.mat4();
        mesh.skin.push_back(std::move(w));
      } else if (t == std_.duplication) {
        Values dv(c);
        std::uint32_t n = dv.next_u32();
        mesh.original_vertex_count = dv.next_u32();
        mesh.duplication_indices.reserve(n);
        bool bad = false;
        for (std::uint32_t i = 0; i < n; ++i) {
          std::uint32_t idx = dv.next_u32();
          bad = bad || idx >= nv;
          mesh.duplication_indices.push_back(idx);
        }
        if (n != nv || bad) {
          warn_at(WarningKind::mesh, c.offset,
                  std::string("VertexDuplicationIndices of ") + what +
                      " does not match the mesh's vertices (kept as written; informational)");
        }
      } else if (t == std_.decl_data) {
        decls.push_back(&c);
      } else if (t == std_.fvf_data) {
        fvfs.push_back(&c);
      }
    }

    if (normals) {
      Values nvv(*normals);
      std::uint32_t nn = nvv.next_u32();
      mesh.normals.reserve(nn);
      for (std::uint32_t i = 0; i < nn; ++i) mesh.normals.push_back(nvv.vec3());
      std::uint32_t nfn = nvv.next_u32();
      if (nfn != nf) {
        return fail_at(normals->offset, std::string("MeshNormals of ") + what +
                                            std::string(" has ") + std::to_string(nfn) +
                                            std::string(" faces, the mesh has ") +
                                            std::to_string(nf));
      }
      if (!read_polygons(nvv, nfn, nn, mesh.normal_faces, std::string("MeshNormals of ") + what))
        return false;
      for (std::uint32_t f = 0; f < nf; ++f) {
        if (mesh.normal_faces.face(f).size() != mesh.faces.face(f).size()) {
          return fail_at(normals->offset, std::string("MeshNormals of ") + what +
                                              std::string(": face ") + std::to_string(f) + " has " +
                                              std::to_string(mesh.normal_faces.face(f).size()) +
                                              " corners, the mesh face has " +
                                              std::to_string(mesh.faces.face(f).size()));
        }
      }
    }
    for (const DataObject* d : decls) read_decl_data(*d, mesh, nv, what);
    for (const DataObject* d : fvfs) read_fvf_data(*d, mesh, nv, what);
    if (materials && !build_material_list(*materials, mesh, nf, what)) return false;

    model_.meshes.push_back(std::move(mesh));
    mesh_builder_frame_.push_back(frame_builder_id);
    return true;
  }

  void read_decl_data(const DataObject& d, Mesh& mesh, std::uint32_t nv, const std::string& what) {
    // D3DDECLTYPE sizes in bytes, indexed by type.
    static constexpr std::uint32_t kTypeBytes[] = {4, 8, 12, 16, 4, 4, 4, 8, 4,
                                                   4, 8, 4,  8,  4, 4, 4, 8};
    constexpr std::uint32_t kUsageNormal = 3, kUsageTexcoord = 5;
    Values v(d);
    std::uint32_t ne = v.next_u32();
    struct Element {
      std::uint32_t type, usage, usage_index, offset_dwords;
    };
    std::vector<Element> elements;
    std::uint32_t stride_bytes = 0;
    bool known = true;
    for (std::uint32_t i = 0; i < ne; ++i) {
      std::uint32_t type = v.next_u32();
      v.next_u32();  // method
      std::uint32_t usage = v.next_u32();
      std::uint32_t usage_index = v.next_u32();
      if (type >= std::size(kTypeBytes)) {
        known = false;
        continue;
      }
      elements.push_back({type, usage, usage_index, stride_bytes / 4});
      stride_bytes += kTypeBytes[type];
    }
    std::uint32_t ndw = v.next_u32();
    std::uint64_t expect = std::uint64_t{stride_bytes / 4} * nv;
    if (!known || ndw != expect) {
      warn_at(WarningKind::mesh, d.offset,
              std::string("DeclData of ") + what + std::string(" holds ") + std::to_string(ndw) +
                  " DWORDs, its " + std::to_string(ne) + std::string(" elements need ") +
                  std::to_string(expect) + "; ignored");
      return;
    }
    std::size_t base = o_numbers_base(d, ne);
    auto dword = [&](std::size_t vertex, std::uint32_t at) {
      return std::bit_cast<float>(
          static_cast<std::uint32_t>(d.numbers[base + vertex * (stride_bytes / 4) + at]));
    };
    for (const Element& e : elements) {
      if (e.usage == kUsageNormal && e.type == 2 && mesh.normals.empty()) {
        mesh.normals.reserve(nv);
        for (std::uint32_t i = 0; i < nv; ++i) {
          mesh.normals.push_back(Vec3(dword(i, e.offset_dwords), dword(i, e.offset_dwords + 1),
                                      dword(i, e.offset_dwords + 2)));
        }
        mesh.normal_faces = mesh.faces;
      } else if (e.usage == kUsageTexcoord && e.type <= 3) {
        TexcoordSet set;
        set.dimension = e.type + 1;
        set.values.reserve(std::size_t{nv} * set.dimension);
        for (std::uint32_t i = 0; i < nv; ++i) {
          for (std::uint32_t k = 0; k < set.dimension; ++k) {
            set.values.push_back(dword(i, e.offset_dwords + k));
          }
        }
        mesh.texcoord_sets.push_back(std::move(set));
      }
    }
  }

  // Index of the first data DWORD: after nElements, 4 per element, nDWords.
  static std::size_t o_numbers_base(const DataObject&, std::uint32_t ne) {
    return 1 + 4 * std::size_t{ne} + 1;
  }

  void read_fvf_data(const DataObject& d, Mesh& mesh, std::uint32_t nv, const std::string& what) {
    Values v(d);
    std::uint32_t fvf = v.next_u32();
    std::uint32_t ndw = v.next_u32();
    std::uint32_t sets = (fvf >> 8) & 0xf;
    std::vector<std::uint32_t> dims;
    std::uint32_t stride = 0;
    for (std::uint32_t i = 0; i < sets && i < 8; ++i) {
      // D3DFVF_TEXCOORDSIZEn: 0 → 2 floats, 1 → 3, 2 → 4, 3 → 1.
      static constexpr std::uint32_t kSize[] = {2, 3, 4, 1};
      std::uint32_t dim = kSize[(fvf >> (16 + 2 * i)) & 3];
      dims.push_back(dim);
      stride += dim;
    }
    if (sets == 0 || sets > 8 || std::uint64_t{stride} * nv != ndw) {
      warn_at(WarningKind::mesh, d.offset,
              std::string("FVFData of ") + what + std::string(" (FVF ") + std::to_string(fvf) +
                  std::string(", ") + std::to_string(ndw) +
                  std::string(" DWORDs) does not hold texture coordinates for ") +
                  std::to_string(nv) + " vertices; ignored");
      return;
    }
    std::uint32_t at = 0;
    for (std::uint32_t dim : dims) {
      TexcoordSet set;
      set.dimension = dim;
      set.values.reserve(std::size_t{nv} * dim);
      for (std::uint32_t i = 0; i < nv; ++i) {
        for (std::uint32_t k = 0; k < dim; ++k) {
          set.values.push_back(std::bit_cast<float>(
              static_cast<std::uint32_t>(d.numbers[2 + std::size_t{i} * stride + at + k])));
        }
      }
      at += dim;
      mesh.texcoord_sets.push_back(std::move(set));
    }
  }

  bool build_material_list(const DataObject& list, Mesh& mesh, std::uint32_t nf,
                           const std::string& what) {
    Values v(list);
    std::uint32_t nmat = v.next_u32();
    std::uint32_t nidx = v.next_u32();
    std::vector<std::uint32_t> indices;
    indices.reserve(nidx);
    for (std::uint32_t i = 0; i < nidx; ++i) indices.push_back(v.next_u32());
    for (const DataObject& c : list.children) {
      if (c.is_reference) {
        std::size_t index = resolve_material(c);
        if (index == kNoFrame) {
          warn_at(WarningKind::material, c.offset,
                  std::string("material reference '") +
                      (c.name.empty() ? to_string(*c.guid) : c.name) + std::string("' in ") + what +
                      " names no Material; a default material is used");
          index = model_.materials.size();
          model_.materials.push_back(Material{});
        }
        mesh.materials.push_back(index);
      } else if (c.type_template == std_.material) {
        mesh.materials.push_back(material_of_.at(&c));
      }
    }
    if (mesh.materials.size() != nmat) {
      warn_at(WarningKind::mesh, list.offset,
              std::string("MeshMaterialList of ") + what + std::string(" declares ") +
                  std::to_string(nmat) + std::string(" materials and holds ") +
                  std::to_string(mesh.materials.size()));
    }
    if (nf == 0) return true;
    if (indices.empty()) {
      if (mesh.materials.empty()) return true;
      warn_at(
          WarningKind::mesh, list.offset,
          std::string("MeshMaterialList of ") + what + " has no face indices; material 0 is used");
      indices.push_back(0);
    }
    if (indices.size() == 1 && nf > 1) {
      indices.assign(nf, indices[0]);  // one index = every face (assimp; D3DX files rely on it)
    } else if (indices.size() < nf) {
      warn_at(WarningKind::mesh, list.offset,
              std::string("MeshMaterialList of ") + what + std::string(" has ") +
                  std::to_string(indices.size()) + std::string(" face indices for ") +
                  std::to_string(nf) + " faces; the last one is repeated");
      indices.resize(nf, indices.back());
    } else if (indices.size() > nf) {
      warn_at(WarningKind::mesh, list.offset,
              std::string("MeshMaterialList of ") + what + std::string(" has ") +
                  std::to_string(indices.size()) + std::string(" face indices for ") +
                  std::to_string(nf) + " faces; the extra are ignored");
      indices.resize(nf);
    }
    for (std::uint32_t f = 0; f < nf; ++f) {
      if (indices[f] >= mesh.materials.size()) {
        return fail_at(list.offset, std::string("MeshMaterialList of ") + what +
                                        std::string(": face ") + std::to_string(f) +
                                        std::string(" uses material ") +
                                        std::to_string(indices[f]) + ", only " +
                                        std::to_string(mesh.materials.size()) + " are given");
      }
    }
    mesh.face_materials = std::move(indices);
    return true;
  }

  std::size_t resolve_material(const DataObject& ref) {
    if (!ref.name.empty()) {
      auto it = material_by_name_.find(ref.name);
      if (it != material_by_name_.end()) return it->second;
      for (const auto& [name, index] : material_by_name_) {
        if (iequals(name, ref.name)) return index;
      }
    }
    if (ref.guid) {
      auto it = by_guid_.find(to_string(*ref.guid));
      if (it != by_guid_.end()) {
        auto m = material_of_.find(it->second);
        if (m != material_of_.end()) return m->second;
      }
    }
    return kNoFrame;
  }

  void resolve_skin_bones() {
    std::map<std::string, bool> reported;
    for (Mesh& mesh : model_.meshes) {
      for (SkinWeights& w : mesh.skin) {
        w.bone_frame = model_.hierarchy.find(w.bone_name);
        if (w.bone_frame == kNoFrame && !reported[w.bone_name]) {
          reported[w.bone_name] = true;
          warn(WarningKind::missing_skin_bone,
               src_.display_name() + std::string(": SkinWeights bone '") + w.bone_name +
                   "' names no frame; its weights follow no bone");
        }
      }
    }
  }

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

  void collect_animation(const std::vector<DataObject>& objects) {
    for (const DataObject& o : objects) {
      if (o.is_reference) continue;
      if (o.type_template == std_.ticks) {
        ticks_.push_back({sequence_++, o.numbers[0], o.offset});
        continue;
      }
      if (o.type_template == std_.animation_set) {
        sets_.push_back({sequence_++, &o});
        continue;
      }
      if (o.type_template == std_.animation) {
        warn_at(WarningKind::ignored_object, o.offset,
                "an Animation outside any AnimationSet is ignored");
        continue;
      }
      collect_animation(o.children);
    }
  }

  bool build_sets() {
    std::vector<TicksSeen> valid;
    for (const TicksSeen& t : ticks_) {
      if (t.value <= 0) {
        warn_at(WarningKind::ticks_per_second, t.offset,
                "AnimTicksPerSecond 0 is invalid and ignored");
      } else {
        valid.push_back(t);
      }
    }
    for (const TicksSeen& t : valid) {
      if (t.value != valid.front().value) {
        warn_at(WarningKind::ticks_per_second, t.offset,
                std::string("AnimTicksPerSecond ") + fmt(t.value) + " differs from the earlier " +
                    fmt(valid.front().value) + "; each set uses the nearest one before it");
        break;
      }
    }
    if (options_.ticks_per_second &&
        !(std::isfinite(*options_.ticks_per_second) && *options_.ticks_per_second > 0)) {
      error_ = src_.error("the ticks-per-second override must be finite and > 0");
      return false;
    }
    for (const SetSeen& s : sets_) {
      AnimationSetSource info;
      double tps = kDefaultTicksPerSecond;
      const TicksSeen* chosen = nullptr;
      for (const TicksSeen& t : valid) {
        if (t.sequence < s.sequence) chosen = &t;
      }
      if (!chosen && !valid.empty()) chosen = &valid.front();
      if (chosen) {
        tps = chosen->value;
      } else {
        info.ticks_per_second_defaulted = true;
      }
      if (options_.ticks_per_second) {
        tps = *options_.ticks_per_second;
        info.ticks_per_second_overridden = true;
      }
      if (!build_set(*s.object, tps, info)) return false;
    }
    return true;
  }

  bool build_set(const DataObject& so, double tps, AnimationSetSource& info) {
    std::size_t animations = 0;
    for (const DataObject& c : so.children) {
      if (!c.is_reference && c.type_template == std_.animation) ++animations;
    }
    auto created = KeyframedAnimationSet::create(so.name, tps, Playback::loop,
                                                 std::max<std::size_t>(1, animations));
    if (!created) {
      return fail_at(so.offset, std::string("AnimationSet '") + so.name +
                                    "' could not be created (" + created.error().message + ")");
    }
    std::shared_ptr<KeyframedAnimationSet> set = std::move(*created);
    const std::string set_label = so.name.empty() ? "the unnamed AnimationSet"
                                                  : std::string("AnimationSet '") + so.name + "'";
    for (const DataObject& a : so.children) {
      if (a.is_reference || a.type_template != std_.animation) {
        warn_at(WarningKind::ignored_object, a.offset,
                (a.is_reference ? std::string("a data reference") : label(a)) + " in " + set_label +
                    " is ignored");
        continue;
      }
      if (!build_animation(a, *set, set_label, info)) return false;
    }
    model_.animation_sets.push_back(std::move(set));
    model_.animation_set_sources.push_back(std::move(info));
    return true;
  }

  bool build_animation(const DataObject& a, KeyframedAnimationSet& set,
                       const std::string& set_label, AnimationSetSource& info) {
    std::string target;
    bool has_target = false;
    std::vector<VectorKey> scale, translation;
    std::vector<QuaternionKey> rotation;
    std::vector<AnimationOptionsSeen> options;
    for (const DataObject& c : a.children) {
      if (c.is_reference) {
        if (has_target) {
          warn_at(WarningKind::ignored_object, c.offset,
                  std::string("a second frame reference in an Animation of ") + set_label +
                      " is ignored");
          continue;
        }
        has_target = true;
        if (!c.name.empty()) {
          target = c.name;
        } else {
          auto it = by_guid_.find(to_string(*c.guid));
          if (it != by_guid_.end() && it->second->type_template == std_.frame) {
            target = it->second->name;
          } else {
            warn_at(WarningKind::missing_animation_target, c.offset,
                    std::string("reference <") + to_string(*c.guid) + std::string("> in ") +
                        set_label + " names no Frame");
          }
        }
        continue;
      }
      if (c.type_template == std_.animation_options) {
        AnimationOptionsSeen seen;
        seen.open_closed = static_cast<std::uint32_t>(c.numbers[0]);
        seen.position_quality = static_cast<std::uint32_t>(c.numbers[1]);
        options.push_back(seen);
        continue;
      }
      if (c.type_template != std_.animation_key) continue;
      Values v(c);
      std::uint32_t type = v.next_u32();
      std::uint32_t n = v.next_u32();
      if (type > 4) {
        warn_at(WarningKind::animation_key, c.offset,
                std::string("AnimationKey type ") + std::to_string(type) + std::string(" in ") +
                    set_label + " is not 0-4; its keys are ignored");
        continue;
      }
      info.key_types |= 1u << type;
      static constexpr std::uint32_t kValues[] = {4, 3, 3, 16, 16};
      std::size_t dropped = 0;
      for (std::uint32_t k = 0; k < n; ++k) {
        double time = v.next();
        std::uint32_t count = v.next_u32();
        if (count != kValues[type]) {
          for (std::uint32_t i = 0; i < count; ++i) v.next();
          ++dropped;
          continue;
        }
        switch (type) {
          case 0: {
            double w = v.next(), x = v.next(), y = v.next(), z = v.next();
            rotation.push_back({time, Quat(w, x, y, z)});
            break;
          }
          case 1:
            scale.push_back({time, v.vec3()});
            break;
          case 2:
            translation.push_back({time, v.vec3()});
            break;
          default: {
            Srt srt = srt_from_matrix(v.mat4());
            scale.push_back({time, srt.scale});
            rotation.push_back({time, glm::conjugate(srt.rotation)});
            translation.push_back({time, srt.translation});
            ++info.matrix_keys;
            break;
          }
        }
      }
      if (dropped > 0) {
        warn_at(WarningKind::animation_key, c.offset,
                std::to_string(dropped) + std::string(" key(s) of type ") + std::to_string(type) +
                    " in " + set_label + std::string(" do not have ") +
                    std::to_string(kValues[type]) + " values and are ignored");
      }
    }
    for (AnimationOptionsSeen& o : options) {
      o.animation = target;
      info.options.push_back(o);
    }
    const std::string anim_label =
        std::string("animation '") + target + std::string("' of ") + set_label;
    std::size_t existing = 0;
    if (set.animation_index(target, &existing) == D3dxStatus::ok) {
      warn_at(WarningKind::duplicate_animation, a.offset,
              std::string("a second ") + anim_label + " is dropped (the first one is kept)");
      return true;
    }
    auto by_time = [](const auto& x, const auto& y) { return x.time_ticks < y.time_ticks; };
    std::stable_sort(scale.begin(), scale.end(), by_time);
    std::stable_sort(rotation.begin(), rotation.end(), by_time);
    std::stable_sort(translation.begin(), translation.end(), by_time);
    D3dxStatus st = set.register_animation_srt_keys(target, scale, rotation, translation);
    if (st != D3dxStatus::ok) {
      return fail_at(a.offset, std::string("the keys of ") + anim_label + " were rejected (" +
                                   std::string(to_string(st)) + ")");
    }
    std::size_t frame = model_.hierarchy.find(target);
    if (frame == kNoFrame) {
      info.missing_targets.push_back(target);
      warn_at(WarningKind::missing_animation_target, a.offset,
              has_target ? anim_label + " names no frame; it is kept and drives no output"
                         : std::string("an Animation without a frame reference in ") + set_label +
                               " is kept and drives no output");
      return true;
    }
    Srt bind = srt_from_matrix(model_.file_parent_from_local[frame]);
    auto missing = [&](const char* channel, const std::string& value) {
      warn_at(WarningKind::missing_channel, a.offset,
              anim_label + std::string(" has no ") + channel +
                  std::string(" keys but the frame's matrix has ") + channel + std::string(" ") +
                  value + "; the channel plays as identity");
    };
    if (scale.empty() && !is_identity_scale(bind.scale)) {
      missing("scale", std::string("(") + fmt(bind.scale.x) + std::string(", ") +
                           fmt(bind.scale.y) + ", " + fmt(bind.scale.z) + ")");
    }
    if (rotation.empty() && std::fabs(std::fabs(bind.rotation.w) - 1.0) > 1e-6) {
      missing("rotation", std::string("(w ") + fmt(bind.rotation.w) + std::string(", x ") +
                              fmt(bind.rotation.x) + ", y " + fmt(bind.rotation.y) +
                              std::string(", z ") + fmt(bind.rotation.z) + ")");
    }
    if (translation.empty() && glm::length(bind.translation) > 1e-6) {
      missing("translation", std::string("(") + fmt(bind.translation.x) + std::string(", ") +
                                 fmt(bind.translation.y) + std::string(", ") +
                                 fmt(bind.translation.z) + ")");
    }
    return true;
  }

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
};

Expected<Model> load_source(const Source& src, const LoadOptions& options) {
  ParseOptions po;
  po.max_depth = options.max_depth;
  auto parsed = parse(src, po);
  if (!parsed) return unexpected(parsed.error());
  Builder b(src, *parsed, options);
  return b.run();
}

}  // namespace

Expected<void> rebuild_controller(Model& model) {
  model.controller.reset();
  for (std::size_t i = 0; i < model.file_parent_from_local.size() && i < model.hierarchy.size();
       ++i) {
    model.hierarchy.parent_from_local(i) = model.file_parent_from_local[i];
  }
  if (model.animation_sets.empty()) return ok();
  std::vector<std::shared_ptr<AnimationSet>> sets(model.animation_sets.begin(),
                                                  model.animation_sets.end());
  auto c = make_file_controller(model.hierarchy, sets);
  if (!c) return unexpected(std::move(c).error());
  model.controller = std::move(*c);
  return ok();
}

Expected<Model> load_memory(std::string bytes, std::string display_name,
                            const LoadOptions& options) {
  try {
    SourceLimits limits;
    limits.max_decompressed_bytes = options.max_decompressed_bytes;
    auto src = open_source(std::move(bytes), std::move(display_name), limits);
    if (!src) return unexpected(src.error());
    return load_source(*src, options);
  } catch (const std::bad_alloc&) {
    return unexpected(Error{"out of memory while loading"});
  } catch (const std::exception& e) {
    return unexpected(Error{std::string("internal error while loading: ") + e.what()});
  }
}

Expected<Model> load_file(const std::filesystem::path& path, const LoadOptions& options) {
  std::string name = path.string();
  try {
    std::error_code ec;
    auto size = std::filesystem::file_size(path, ec);
    if (ec) return unexpected(Error{name + std::string(": cannot open: ") + ec.message()});
    if (size > options.max_file_bytes) {
      return unexpected(Error{name + std::string(": ") + std::to_string(size) +
                              " bytes is more than the limit of " +
                              std::to_string(options.max_file_bytes)});
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return unexpected(Error{name + ": cannot open for reading"});
    std::string bytes(static_cast<std::size_t>(size), '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(size));
    if (static_cast<std::uint64_t>(in.gcount()) != size) {
      return unexpected(Error{name + ": read failed"});
    }
    return load_memory(std::move(bytes), std::move(name), options);
  } catch (const std::exception& e) {
    return unexpected(Error{name + std::string(": ") + e.what()});
  }
}

}  // namespace xanim::anim::xfile
