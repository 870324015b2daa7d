// SPDX-License-Identifier: MIT
#define XANIM_XFILE_INTERNAL  // anim/xfile/internal/ is private to anim/xfile/
#include "anim/xfile/internal/loader_builder.h"

namespace xanim::anim::xfile::internal {

void Builder::collect_materials(const DataObject& o) {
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

Material Builder::build_material(const DataObject& o) {
  Material m;
  m.name = o.name;
  Values v(o);
  // The template guarantees 11 numbers.
  // faceColor's alpha is kept as written: an alpha-0 material is the loader's transparent warning
  // (check_transparent_materials), not something to fix here.
  double r = v.next(), g = v.next(), b = v.next(), a = v.next();
  m.face_color = Vec4(r, g, b, a);
  m.power = v.next();
  m.specular = v.vec3();
  m.emissive = v.vec3();
  const std::string where = "material " + label(o);
  for (const DataObject& c : o.children) {
    if (c.is_reference) {
      not_kept(c.offset, "a data reference inside " + where);
      continue;
    }
    if (c.type_template == std_.texture_filename) {
      m.texture_filenames.push_back(c.strings.empty() ? std::string() : c.strings[0]);
    } else if (c.type_template == std_.effect_instance) {
      EffectInstance e;
      e.filename = c.strings.empty() ? std::string() : c.strings[0];
      for (const DataObject& p : c.children) {
        if (p.is_reference) {
          not_kept(p.offset, "a data reference in the EffectInstance of " + where);
          continue;
        }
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
          not_kept(p.offset, label(p) + " in the EffectInstance of " + where);
          continue;
        }
        e.params.push_back(std::move(param));
      }
      if (m.effect) not_kept(c.offset, "an EffectInstance of " + where + " before its last one");
      m.effect = std::move(e);
    } else {
      carry(c, m.carried, where);
    }
  }
  return m;
}

bool Builder::build_material_list(const DataObject& list, Mesh& mesh, std::uint32_t nf,
                                  const std::string& what) {
  Values v(list);
  std::uint32_t nmat = v.next_u32();
  std::uint32_t nidx = v.next_u32();
  std::vector<std::uint32_t> indices;
  indices.reserve(nidx);
  for (std::uint32_t i = 0; i < nidx; ++i) indices.push_back(v.next_u32());
  for (const DataObject& c : list.children) {
    if (c.is_reference) {
      // A `{ name }` / `{ <guid> }` reference may point at a Material anywhere in the file, before
      // or after the mesh; materials are collected in a first pass (collect_materials) for that
      // reason.
      std::size_t index = resolve_material(c);
      if (index == kNoFrame) {
        warn_at(WarningKind::material, c.offset,
                std::string("material reference '") +
                    (c.name.empty() ? to_string(*c.guid) : c.name) + std::string("' in ") + what +
                    " names no Material; a default material is used");
        // An unresolved reference still takes a slot, so the face indices after it keep pointing
        // at the materials they meant (assimp fixed wrong indices here twice: xfile-format.md §10).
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
  // Real files disagree with the face count both ways, and files made for D3DX give one index
  // for a one-material mesh (Assimp reads that the same way). So: one index covers every face, a
  // short list is padded with its last index, a long one is cut, each reported (loader.h).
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
    // After padding, an index past the list has no material to fall back to that the file meant, so
    // it is an error rather than a guess.
    if (indices[f] >= mesh.materials.size()) {
      return fail_at(list.offset, std::string("MeshMaterialList of ") + what +
                                      std::string(": face ") + std::to_string(f) +
                                      std::string(" uses material ") + std::to_string(indices[f]) +
                                      ", only " + std::to_string(mesh.materials.size()) +
                                      " are given");
    }
  }
  mesh.face_materials = std::move(indices);
  return true;
}

std::size_t Builder::resolve_material(const DataObject& ref) {
  if (!ref.name.empty()) {
    auto it = material_by_name_.find(ref.name);
    if (it != material_by_name_.end()) return it->second;
    // Case-insensitive only as a fallback, so that when two Materials differ only in case an exact
    // reference still gets its own.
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

}  // namespace xanim::anim::xfile::internal
