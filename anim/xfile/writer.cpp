// SPDX-License-Identifier: MIT
#define XANIM_XFILE_INTERNAL  // anim/xfile/internal/ is private to anim/xfile/
#include "anim/xfile/writer.h"

#include "anim/xfile/file_checks.h"
#include "anim/xfile/internal/text_form.h"
#include "anim/xfile/templates.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <new>
#include <system_error>

#include <glm/gtc/type_ptr.hpp>

namespace xanim::anim::xfile {

namespace {

// Declarations written into every file, in dependency order.
constexpr std::string_view kDeclared[] = {"Vector",
                                          "Coords2d",
                                          "Matrix4x4",
                                          "ColorRGBA",
                                          "ColorRGB",
                                          "IndexedColor",
                                          "TextureFilename",
                                          "Material",
                                          "MeshFace",
                                          "MeshTextureCoords",
                                          "MeshMaterialList",
                                          "MeshNormals",
                                          "MeshVertexColors",
                                          "Mesh",
                                          "FrameTransformMatrix",
                                          "Frame",
                                          "FloatKeys",
                                          "TimedFloatKeys",
                                          "AnimationKey",
                                          "AnimationOptions",
                                          "Animation",
                                          "AnimationSet",
                                          "AnimTicksPerSecond",
                                          "XSkinMeshHeader",
                                          "VertexDuplicationIndices",
                                          "SkinWeights",
                                          "FVFData",
                                          "EffectParamFloats",
                                          "EffectParamString",
                                          "EffectParamDWord",
                                          "EffectInstance"};

using internal::append_quoted;
using internal::float_exact;
using internal::format_float;
using internal::writable_name;

std::string_view declaration_of(std::string_view name) {
  return internal::standard_declaration(name);
}

bool is_declared_by_writer(std::string_view name) {
  for (std::string_view n : kDeclared) {
    if (iequals(n, name)) return true;
  }
  return false;
}

class Writer {
 public:
  Writer(const Model& model, const WriteOptions& options) : m_(model), options_(options) {}

  Expected<std::string> run() {
    // One float size for the whole file (the header's 0032/0064 is all a reader has): 32 when every
    // value survives a round trip through float, so files from 32-bit sources stay 32-bit, else 64
    // so that nothing is rounded.
    float32_ = all_float_exact();
    out_ += float32_ ? "xof 0303txt 0032\n" : "xof 0303txt 0064\n";
    out_ += "// Written by xanim.\n\n";
    // The templates used are declared in the file itself: a reader that checks data objects against
    // the templates the file declares (the format lets a file carry its own) then needs none built
    // in; a reader with the standard ones built in skips the declarations.
    for (std::string_view n : kDeclared) {
      out_ += declaration_of(n);
      out_ += '\n';
    }
    // The declarations of the objects carried over (a file's own templates such as
    // BumpMapFilename, and standard ones the list above lacks), dependencies first.
    for (const CarriedTemplate& t : m_.carried_templates) {
      if (is_declared_by_writer(t.name)) continue;
      out_ += t.declaration;
      out_ += '\n';
    }
    for (const CarriedObject& c : m_.top_level_carried) {
      write_carried(c, "");
      out_ += '\n';
    }
    choose_top_level_materials();
    for (std::size_t i : top_materials_) {
      if (!write_material(m_.materials[i], 0)) return fail();
    }
    const FrameHierarchy& h = m_.hierarchy;
    for (std::size_t r : h.roots()) {
      // The loader's synthetic frame for meshes outside any Frame is not the file's: it is never
      // written, its meshes go back to the top level below, and reading the written file makes the
      // same frame again.
      if (r == m_.top_level_frame) continue;
      if (!write_frame(r, 0)) return fail();
    }
    if (m_.top_level_frame != kNoFrame && m_.top_level_frame < h.size()) {
      for (MeshHandle mh : h.meshes(m_.top_level_frame)) {
        if (!write_mesh(mh, 0)) return fail();
      }
    }
    double last_tps = -1;
    for (const auto& set : m_.animation_sets) {
      if (!set) continue;
      // Written only where the rate changes: the loader gives each set the nearest
      // AnimTicksPerSecond before it (loader_animation.cpp), so the sets read back with the rates
      // they have.
      if (set->ticks_per_second() != last_tps) {
        if (!whole_u32(set->ticks_per_second()) || set->ticks_per_second() <= 0) {
          error_ = std::string("set '") + std::string(set->name()) + "': ticks per second " +
                   num(set->ticks_per_second()) +
                   " is not a whole number of ticks (.X stores a DWORD)";
          return fail();
        }
        out_ += std::string("AnimTicksPerSecond {\n ") + uint(set->ticks_per_second()) + ";\n}\n\n";
        last_tps = set->ticks_per_second();
      }
      if (!write_set(*set, set_index(set.get()))) return fail();
    }
    lacks();
    return std::move(out_);
  }

 private:
  Unexpected fail() { return unexpected(Error{std::string("cannot write .X: ") + error_}); }

  static bool whole_u32(double v) { return v >= 0 && v <= 4294967295.0 && v == std::floor(v); }
  static std::string uint(double v) { return std::to_string(static_cast<std::uint64_t>(v)); }

  // Fixed notation with the fewest digits that read back exactly, always with a decimal point.
  // Other readers decide the form: D3DX's text reader takes a float only as [-]digits[.digits]
  // (no exponent, no '+': Wine's d3dxof, which follows it, rejects anything else), and Assimp
  // reads "1,0" as the decimal-comma number 1.0, so an integral value in a list ("1,0,0,")
  // shifts every field after it: it must be "1.0,0.0,0.0,". (Assimp reads 15 decimals, so a
  // magnitude below 1e-15 comes out as 0 there; ours reads every digit.)
  // internal/text_form.h says why this form: the one the other readers take.
  std::string num(double v) const { return format_float(v, float32_); }

  bool name_ok(std::string_view name, const std::string& what) {
    const bool ok = writable_name(name);
    if (!ok)
      error_ = what + std::string(" name '") + std::string(name) +
               "' cannot be written in a text .X file";
    return ok;
  }

  bool quoted(std::string_view s, const std::string& what, std::string& out) {
    if (!append_quoted(out, s)) {
      error_ = what + std::string(" '") + std::string(s) +
               "' contains '\"', which .X strings cannot hold";
      return false;
    }
    return true;
  }

  // A texture path as the written file must name it (writer.h, WriteOptions::out_dir): relative
  // to the file's folder, '/' separated, so that it finds the file the model found.
  std::string texture_path(const std::string& name) const {
    if (!options_.out_dir || !m_.textures.done || name.empty()) return name;
    std::filesystem::path target = found_texture(m_, name);
    if (target.empty()) {
      if (is_absolute_texture_name(name)) return name;  // not ours to move
      std::string portable = name;
      std::replace(portable.begin(), portable.end(), '\\', '/');
      target = m_.textures.model_dir / portable;
    }
    std::error_code ec;
    const std::filesystem::path from = std::filesystem::absolute(*options_.out_dir, ec);
    const std::filesystem::path to = std::filesystem::absolute(target, ec);
    if (ec) return name;
    const std::filesystem::path rel =
        to.lexically_normal().lexically_relative(from.lexically_normal());
    return rel.empty() ? to.lexically_normal().generic_string() : rel.generic_string();
  }

  void write_carried(const CarriedObject& c, const std::string& p) {
    if (!c.texture.empty()) {
      std::string line = p + c.type + (c.name.empty() ? "" : " " + c.name) + " { ";
      if (append_quoted(line, texture_path(c.texture))) {
        out_ += line + "; }\n";
        return;
      }
    }
    std::size_t begin = 0;
    while (begin <= c.text.size()) {
      std::size_t end = c.text.find('\n', begin);
      if (end == std::string::npos) end = c.text.size();
      out_ += p;
      out_.append(c.text, begin, end - begin);
      out_ += '\n';
      begin = end + 1;
    }
  }

  std::size_t set_index(const KeyframedAnimationSet* set) const {
    for (std::size_t i = 0; i < m_.animation_sets.size(); ++i) {
      if (m_.animation_sets[i].get() == set) return i;
    }
    return m_.animation_sets.size();
  }

  void lack(std::string what) {
    if (options_.warnings) {
      options_.warnings->push_back(
          {WarningKind::not_written, options_.out_name + ": not written: " + std::move(what)});
    }
  }

  // What the file cannot hold (WriteOptions::warnings).
  void lacks() {
    for (const Model::NotKept& n : m_.not_kept) lack(n.message);
    for (const auto& set : m_.animation_sets) {
      if (!set) continue;
      const std::string label = set->name().empty() ? std::string("the unnamed set")
                                                    : "set '" + std::string(set->name()) + "'";
      if (set->playback() != Playback::loop) {
        lack(label + "'s playback type (.X sets always load as loop)");
      }
      if (set->callback_key_count() > 0) {
        lack(label + "'s " + std::to_string(set->callback_key_count()) +
             " callback keys (.X has no place for them)");
      }
    }
  }

  bool all_float_exact() const {
    auto vec_ok = [](const auto& v) {
      for (int i = 0; i < v.length(); ++i) {
        if (!float_exact(v[i])) return false;
      }
      return true;
    };
    auto mat_ok = [](const Mat4& mm) {
      const double* p = glm::value_ptr(mm);
      for (int i = 0; i < 16; ++i) {
        if (!float_exact(p[i])) return false;
      }
      return true;
    };
    for (std::size_t i = 0; i < m_.hierarchy.size(); ++i) {
      if (!mat_ok(m_.hierarchy.parent_from_local(i))) return false;
    }
    // Objects carried over verbatim spell their values as they read them (CarriedObject::float64).
    const auto carried_ok = [](const std::vector<CarriedObject>& objects) {
      return std::none_of(objects.begin(), objects.end(),
                          [](const CarriedObject& c) { return c.float64; });
    };
    for (const Mesh& mesh : m_.meshes) {
      if (!carried_ok(mesh.carried)) return false;
      for (const Vec3& p : mesh.positions) {
        if (!vec_ok(p)) return false;
      }
      for (const Vec3& n : mesh.normals) {
        if (!vec_ok(n)) return false;
      }
      for (const TexcoordSet& t : mesh.texcoord_sets) {
        for (double d : t.values) {
          if (!float_exact(d)) return false;
        }
      }
      for (const Vec4& c : mesh.vertex_colors) {
        if (!vec_ok(c)) return false;
      }
      for (const SkinWeights& w : mesh.skin) {
        for (double d : w.weights) {
          if (!float_exact(d)) return false;
        }
        if (!mat_ok(w.bone_from_mesh)) return false;
      }
    }
    for (const Material& mat : m_.materials) {
      if (!carried_ok(mat.carried)) return false;
      if (!vec_ok(mat.face_color) || !float_exact(mat.power) || !vec_ok(mat.specular) ||
          !vec_ok(mat.emissive)) {
        return false;
      }
      if (mat.effect) {
        for (const EffectParam& p : mat.effect->params) {
          for (double d : p.floats) {
            if (!float_exact(d)) return false;
          }
        }
      }
    }
    for (const auto& set : m_.animation_sets) {
      if (!set) continue;
      for (std::size_t a = 0; a < set->animation_count(); ++a) {
        for (const VectorKey& k : set->scale_keys(a)) {
          if (!vec_ok(k.value)) return false;
        }
        for (const VectorKey& k : set->translation_keys(a)) {
          if (!vec_ok(k.value)) return false;
        }
        for (const QuaternionKey& k : set->rotation_keys(a)) {
          if (!float_exact(k.value.w) || !float_exact(k.value.x) || !float_exact(k.value.y) ||
              !float_exact(k.value.z)) {
            return false;
          }
        }
      }
    }
    if (!carried_ok(m_.top_level_carried)) return false;
    for (const auto& objects : m_.frame_carried) {
      if (!carried_ok(objects)) return false;
    }
    return true;
  }

  void choose_top_level_materials() {
    std::map<std::string, std::size_t> count;
    for (const Material& mat : m_.materials) ++count[mat.name];
    for (std::size_t i = 0; i < m_.materials.size(); ++i) {
      const Material& mat = m_.materials[i];
      // Only a material with a name of its own can be written once at the top level and referenced
      // by name from every mesh that uses it; an unnamed or shared name is written inline in each
      // mesh instead, since a `{ Name }` reference to it would resolve to whichever came first
      // (xfile-format.md §10: the wrong-index bugs of name lookups).
      bool writable = !mat.name.empty() && count[mat.name] == 1;
      if (writable) {
        std::string saved = error_;
        writable = name_ok(mat.name, "material");
        error_ = saved;
      }
      top_level_.push_back(writable);
      if (writable) top_materials_.push_back(i);
    }
  }

  static std::string pad(std::size_t indent) { return std::string(indent, ' '); }

  bool write_material(const Material& mat, std::size_t indent) {
    std::string p = pad(indent);
    out_ += p + "Material";
    if (!mat.name.empty()) {
      if (!name_ok(mat.name, "material")) return false;
      out_ += std::string(" ") + mat.name;
    }
    out_ += " {\n";
    out_ += p + std::string(" ") + num(mat.face_color.r) + std::string(";") +
            num(mat.face_color.g) + ";" + num(mat.face_color.b) + std::string(";") +
            num(mat.face_color.a) + ";;\n";
    out_ += p + std::string(" ") + num(mat.power) + ";\n";
    out_ += p + std::string(" ") + num(mat.specular.x) + std::string(";") + num(mat.specular.y) +
            ";" + num(mat.specular.z) + ";;\n";
    out_ += p + std::string(" ") + num(mat.emissive.x) + std::string(";") + num(mat.emissive.y) +
            ";" + num(mat.emissive.z) + ";;\n";
    for (const std::string& t : mat.texture_filenames) {
      out_ += p + " TextureFilename { ";
      if (!quoted(texture_path(t), "texture filename", out_)) return false;
      out_ += "; }\n";
    }
    if (mat.effect) {
      out_ += p + std::string(" EffectInstance {\n") + p + "  ";
      if (!quoted(mat.effect->filename, "effect filename", out_)) return false;
      out_ += ";\n";
      for (const EffectParam& ep : mat.effect->params) {
        switch (ep.kind) {
          case EffectParam::Kind::floats:
            out_ += p + "  EffectParamFloats { ";
            if (!quoted(ep.name, "effect parameter", out_)) return false;
            out_ += std::string("; ") + std::to_string(ep.floats.size()) + ";";
            for (std::size_t i = 0; i < ep.floats.size(); ++i) {
              out_ += i ? "," : " ";
              out_ += num(ep.floats[i]);
            }
            out_ += "; }\n";
            break;
          case EffectParam::Kind::dword:
            out_ += p + "  EffectParamDWord { ";
            if (!quoted(ep.name, "effect parameter", out_)) return false;
            out_ += std::string("; ") + std::to_string(ep.dword) + "; }\n";
            break;
          case EffectParam::Kind::string:
            out_ += p + "  EffectParamString { ";
            if (!quoted(ep.name, "effect parameter", out_)) return false;
            out_ += "; ";
            if (!quoted(is_texture_param(ep) ? texture_path(ep.string) : ep.string,
                        "effect parameter value", out_))
              return false;
            out_ += "; }\n";
            break;
        }
      }
      out_ += p + " }\n";
    }
    for (const CarriedObject& c : mat.carried) write_carried(c, p + " ");
    out_ += p + "}\n";
    return true;
  }

  void write_matrix(const Mat4& mm, const std::string& p) {
    const double* v = glm::value_ptr(mm);  // GLM storage order = D3DX file order (math.h)
    for (int r = 0; r < 4; ++r) {
      out_ += p;
      for (int c = 0; c < 4; ++c) {
        out_ += num(v[r * 4 + c]);
        out_ += (r == 3 && c == 3) ? ";;" : ",";
      }
      out_ += '\n';
    }
  }

  bool write_frame(std::size_t f, std::size_t depth) {
    if (depth > 4096) {
      error_ = "the frame hierarchy is more than 4096 levels deep";
      return false;
    }
    const FrameHierarchy& h = m_.hierarchy;
    std::string p = pad(depth);
    out_ += p + "Frame";
    if (!h.name(f).empty()) {
      if (!name_ok(h.name(f), "frame")) return false;
      out_ += std::string(" ") + std::string(h.name(f));
    }
    out_ += std::string(" {\n") + p + " FrameTransformMatrix {\n";
    write_matrix(h.parent_from_local(f), p + "  ");
    out_ += p + " }\n";
    if (f < m_.frame_carried.size()) {
      for (const CarriedObject& c : m_.frame_carried[f]) write_carried(c, p + " ");
    }
    for (MeshHandle mh : h.meshes(f)) {
      if (!write_mesh(mh, depth + 1)) return false;
    }
    for (std::size_t c = h.first_child(f); c != kNoFrame; c = h.next_sibling(c)) {
      if (!write_frame(c, depth + 1)) return false;
    }
    out_ += p + "}\n";
    return true;
  }

  void write_polygons(const PolygonList& faces, const std::string& p) {
    out_ += p + std::to_string(faces.size()) + ";\n";
    for (std::size_t f = 0; f < faces.size(); ++f) {
      auto face = faces.face(f);
      out_ += p + std::to_string(face.size()) + ";";
      for (std::size_t k = 0; k < face.size(); ++k) {
        out_ += k ? "," : "";
        out_ += std::to_string(face[k]);
      }
      out_ += f + 1 == faces.size() ? ";;\n" : ";,\n";
    }
    if (faces.size() == 0) out_ += p + ";\n";
  }

  void write_vectors(const std::vector<Vec3>& vs, const std::string& p) {
    out_ += p + std::to_string(vs.size()) + ";\n";
    for (std::size_t i = 0; i < vs.size(); ++i) {
      out_ += p + num(vs[i].x) + std::string(";") + num(vs[i].y) + std::string(";") + num(vs[i].z) +
              (i + 1 == vs.size() ? ";;\n" : ";,\n");
    }
    if (vs.empty()) out_ += p + ";\n";
  }

  bool write_mesh(MeshHandle handle, std::size_t depth) {
    if (handle >= m_.meshes.size()) {
      error_ = std::string("mesh handle ") + std::to_string(handle) + " is not a mesh of the model";
      return false;
    }
    const Mesh& mesh = m_.meshes[handle];
    std::string p = pad(depth);
    std::string q = p + " ";
    std::string what = std::string("mesh '") + mesh.name + "'";
    out_ += p + "Mesh";
    if (!mesh.name.empty()) {
      if (!name_ok(mesh.name, "mesh")) return false;
      out_ += std::string(" ") + mesh.name;
    }
    out_ += " {\n";
    write_vectors(mesh.positions, q);
    write_polygons(mesh.faces, q);
    const std::size_t nv = mesh.positions.size();

    if (!mesh.normals.empty()) {
      out_ += q + "MeshNormals {\n";
      write_vectors(mesh.normals, q + " ");
      write_polygons(mesh.normal_faces, q + " ");
      out_ += q + "}\n";
    }
    std::size_t leading = 0;
    while (leading < mesh.texcoord_sets.size() && mesh.texcoord_sets[leading].dimension == 2 &&
           mesh.texcoord_sets[leading].values.size() == 2 * nv) {
      const TexcoordSet& t = mesh.texcoord_sets[leading];
      out_ += q + std::string("MeshTextureCoords {\n") + q + std::string(" ") + std::to_string(nv) +
              ";\n";
      for (std::size_t i = 0; i < nv; ++i) {
        out_ += q + std::string(" ") + num(t.values[2 * i]) + std::string(";") +
                num(t.values[2 * i + 1]) + (i + 1 == nv ? ";;\n" : ";,\n");
      }
      if (nv == 0) out_ += q + " ;\n";
      out_ += q + "}\n";
      ++leading;
    }
    if (leading < mesh.texcoord_sets.size()) {
      std::size_t extra = mesh.texcoord_sets.size() - leading;
      if (extra > 8) {
        error_ = what + " has more than 8 texture coordinate sets after the 2-component ones";
        return false;
      }
      // D3DFVF_TEXCOUNT and D3DFVF_TEXCOORDSIZEn (code 0 → 2, 1 → 3, 2 → 4, 3 → 1 values).
      std::uint32_t fvf = static_cast<std::uint32_t>(extra) << 8;
      std::size_t stride = 0;
      for (std::size_t s = 0; s < extra; ++s) {
        const TexcoordSet& t = mesh.texcoord_sets[leading + s];
        if (t.dimension < 1 || t.dimension > 4 || t.values.size() != t.dimension * nv) {
          error_ = what + " has a texture coordinate set of dimension " +
                   std::to_string(t.dimension) + " that does not match its vertices";
          return false;
        }
        static constexpr std::uint32_t kCode[] = {0, 3, 0, 1, 2};
        fvf |= kCode[t.dimension] << (16 + 2 * s);
        stride += t.dimension;
      }
      out_ += q + std::string("FVFData {\n") + q + std::string(" ") + std::to_string(fvf) +
              std::string(";\n") + q + " " + std::to_string(stride * nv) + std::string(";\n") + q +
              " ";
      bool first = true;
      for (std::size_t i = 0; i < nv; ++i) {
        for (std::size_t s = 0; s < extra; ++s) {
          const TexcoordSet& t = mesh.texcoord_sets[leading + s];
          for (std::uint32_t k = 0; k < t.dimension; ++k) {
            out_ += first ? "" : ",";
            first = false;
            out_ += std::to_string(
                std::bit_cast<std::uint32_t>(static_cast<float>(t.values[i * t.dimension + k])));
          }
        }
      }
      out_ += std::string(";\n") + q + "}\n";
    }
    if (!mesh.vertex_colors.empty()) {
      out_ += q + std::string("MeshVertexColors {\n") + q + std::string(" ") +
              std::to_string(mesh.vertex_colors.size()) + ";\n";
      for (std::size_t i = 0; i < mesh.vertex_colors.size(); ++i) {
        const Vec4& c = mesh.vertex_colors[i];
        out_ += q + std::string(" ") + std::to_string(i) + std::string(";") + num(c.r) +
                std::string(";") + num(c.g) + std::string(";") + num(c.b) + std::string(";") +
                num(c.a) + (i + 1 == mesh.vertex_colors.size() ? ";;;\n" : ";;,\n");
      }
      out_ += q + "}\n";
    }
    if (!mesh.materials.empty() || !mesh.face_materials.empty()) {
      out_ += q + std::string("MeshMaterialList {\n") + q + std::string(" ") +
              std::to_string(mesh.materials.size()) + std::string(";\n") + q + std::string(" ") +
              std::to_string(mesh.face_materials.size()) + std::string(";\n") + q + " ";
      for (std::size_t i = 0; i < mesh.face_materials.size(); ++i) {
        out_ += i ? "," : "";
        out_ += std::to_string(mesh.face_materials[i]);
      }
      out_ += ";\n";
      for (std::size_t mi : mesh.materials) {
        if (mi >= m_.materials.size()) {
          error_ = what + std::string(" uses material ") + std::to_string(mi) +
                   ", which the model lacks";
          return false;
        }
        if (top_level_[mi]) {
          out_ += q + std::string(" { ") + m_.materials[mi].name + " }\n";
        } else if (!write_material(m_.materials[mi], depth + 2)) {
          return false;
        }
      }
      out_ += q + "}\n";
    }
    if (mesh.skin_header) {
      out_ += q + std::string("XSkinMeshHeader {\n") + q + " " +
              std::to_string(mesh.skin_header->max_weights_per_vertex) + std::string(";\n") + q +
              " " + std::to_string(mesh.skin_header->max_weights_per_face) + std::string(";\n") +
              q + " " + std::to_string(mesh.skin_header->bones) + std::string(";\n") + q + "}\n";
    }
    for (const SkinWeights& w : mesh.skin) {
      if (w.weights.size() != w.vertices.size()) {
        error_ = what + std::string(": SkinWeights '") + w.bone_name + "' has " +
                 std::to_string(w.vertices.size()) + " vertices and " +
                 std::to_string(w.weights.size()) + " weights";
        return false;
      }
      out_ += q + std::string("SkinWeights {\n") + q + " ";
      if (!quoted(w.bone_name, "bone name", out_)) return false;
      out_ += std::string(";\n") + q + std::string(" ") + std::to_string(w.vertices.size()) + ";\n";
      // A bone without weights: its two arrays are empty, and an empty array is written as
      // nothing at all. A lone ";" for each (as written before) reads back here, but Assimp
      // then reads the ';' where the matrix's first float should be.
      if (!w.vertices.empty()) {
        out_ += q + " ";
        for (std::size_t i = 0; i < w.vertices.size(); ++i) {
          out_ += i ? "," : "";
          out_ += std::to_string(w.vertices[i]);
        }
        out_ += std::string(";\n") + q + " ";
        for (std::size_t i = 0; i < w.weights.size(); ++i) {
          out_ += i ? "," : "";
          out_ += num(w.weights[i]);
        }
        out_ += ";\n";
      }
      write_matrix(w.bone_from_mesh, q + " ");
      out_ += q + "}\n";
    }
    if (!mesh.duplication_indices.empty()) {
      out_ += q + std::string("VertexDuplicationIndices {\n") + q + " " +
              std::to_string(mesh.duplication_indices.size()) + std::string(";\n") + q + " " +
              std::to_string(mesh.original_vertex_count) + std::string(";\n") + q + " ";
      for (std::size_t i = 0; i < mesh.duplication_indices.size(); ++i) {
        out_ += i ? "," : "";
        out_ += std::to_string(mesh.duplication_indices[i]);
      }
      out_ += std::string(";\n") + q + "}\n";
    }
    for (const CarriedObject& c : mesh.carried) write_carried(c, q);
    out_ += p + "}\n";
    return true;
  }

  template <class Key, class Value>
  bool write_keys(int type, std::span<const Key> keys, Value value, const std::string& what) {
    if (keys.empty()) return true;
    out_ += std::string("  AnimationKey {\n   ") + std::to_string(type) + ";\n   " +
            std::to_string(keys.size()) + ";\n";
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (!whole_u32(keys[i].time_ticks)) {
        error_ = what + std::string(": key time ") + num(keys[i].time_ticks) +
                 " is not a whole number of ticks in [0, 2^32) (.X stores a DWORD)";
        return false;
      }
      out_ += std::string("   ") + uint(keys[i].time_ticks) + std::string(";") + value(keys[i]) +
              (i + 1 == keys.size() ? ";;;\n" : ";;,\n");
    }
    out_ += "  }\n";
    return true;
  }

  bool write_set(const KeyframedAnimationSet& set, std::size_t index) {
    const AnimationSetSource* source =
        index < m_.animation_set_sources.size() ? &m_.animation_set_sources[index] : nullptr;
    out_ += "AnimationSet";
    if (!set.name().empty()) {
      if (!name_ok(set.name(), "animation set")) return false;
      out_ += std::string(" ") + std::string(set.name());
    }
    out_ += " {\n";
    for (std::size_t a = 0; a < set.animation_count(); ++a) {
      std::string_view name;
      set.animation_name(a, &name);
      std::string what = std::string("animation '") + std::string(name) + "' of set '" +
                         std::string(set.name()) + "'";
      out_ += " Animation {\n";
      if (!name.empty()) {
        if (!name_ok(name, "animation target")) return false;
        out_ += std::string("  { ") + std::string(name) + " }\n";
      }
      // AnimationOptions as read (the loader records them, SEMANTICS 1.7: never applied).
      for (const AnimationOptionsSeen& o : source ? source->options : kNoOptions) {
        if (o.animation != name) continue;
        out_ += "  AnimationOptions {\n   " + std::to_string(o.open_closed) + ";\n   " +
                std::to_string(o.position_quality) + ";\n  }\n";
      }
      auto vec = [this](const VectorKey& k) {
        return std::string("3;") + num(k.value.x) + std::string(",") + num(k.value.y) +
               std::string(",") + num(k.value.z);
      };
      auto quat = [this](const QuaternionKey& k) {
        return std::string("4;") + num(k.value.w) + std::string(",") + num(k.value.x) +
               std::string(",") + num(k.value.y) + "," + num(k.value.z);
      };
      if (!write_keys(1, set.scale_keys(a), vec, what)) return false;
      if (!write_keys(0, set.rotation_keys(a), quat, what)) return false;
      if (!write_keys(2, set.translation_keys(a), vec, what)) return false;
      out_ += " }\n";
    }
    out_ += "}\n\n";
    return true;
  }

  static inline const std::vector<AnimationOptionsSeen> kNoOptions{};
  const Model& m_;
  const WriteOptions& options_;
  std::string out_;
  std::string error_;
  bool float32_ = true;
  std::vector<bool> top_level_;
  std::vector<std::size_t> top_materials_;
};

}  // namespace

Expected<std::string> write_text(const Model& model, const WriteOptions& options) {
  try {
    Writer w(model, options);
    return w.run();
  } catch (const std::bad_alloc&) {
    return unexpected(Error{"cannot write .X: out of memory"});
  }
}

Expected<std::string> write_text(const Model& model) {
  return write_text(model, WriteOptions{});
}

Expected<std::size_t> save_text_file(const Model& model, const std::filesystem::path& path,
                                     std::vector<Warning>* warnings) {
  WriteOptions options;
  options.out_dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  options.warnings = warnings;
  options.out_name = path.string();
  auto text = write_text(model, options);
  if (!text) return unexpected(text.error());
  try {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) return unexpected(Error{path.string() + ": cannot open for writing"});
    out.write(text->data(), static_cast<std::streamsize>(text->size()));
    out.close();
    if (!out) return unexpected(Error{path.string() + ": write failed"});
  } catch (const std::exception& e) {
    return unexpected(Error{path.string() + std::string(": ") + e.what()});
  }
  return text->size();
}

}  // namespace xanim::anim::xfile
