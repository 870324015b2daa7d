// SPDX-License-Identifier: MIT
#define XANIM_XFILE_INTERNAL  // anim/xfile/internal/ is private to anim/xfile/
#include "anim/xfile/internal/loader_builder.h"

#include "anim/xfile/file_checks.h"

namespace xanim::anim::xfile::internal {

bool Builder::read_polygons(Values& v, std::size_t count, std::uint32_t index_limit,
                            PolygonList& out, const std::string& what) {
  out.offsets.assign(1, 0);
  out.indices.clear();
  out.offsets.reserve(count + 1);
  for (std::size_t f = 0; f < count; ++f) {
    std::uint32_t n = v.next_u32();
    for (std::uint32_t k = 0; k < n; ++k) {
      std::uint32_t idx = v.next_u32();
      // Strictly below the limit: assimp accepts an index equal to the vertex count and drops it
      // later (xfile-format.md §10); here every index a face keeps can be dereferenced.
      if (idx >= index_limit) {
        return fail_at(v.offset_of_last(),
                       what + std::string(" face ") + std::to_string(f) + std::string(" corner ") +
                           std::to_string(k) + std::string(": index ") + std::to_string(idx) +
                           " is out of range (" + std::to_string(index_limit) + " available)");
      }
      out.indices.push_back(idx);
    }
    out.offsets.push_back(static_cast<std::uint32_t>(out.indices.size()));
  }
  return true;
}

bool Builder::build_mesh(const DataObject& o, std::size_t frame_builder_id, bool top_level) {
  Mesh mesh;
  mesh.name = o.name;
  // Remembered because the loader gives a top-level mesh a synthetic frame (run()), and info must
  // still say the file put it outside every Frame.
  mesh.outside_frames = top_level;
  const std::string what = std::string("mesh ") + label(o);
  Values v(o);
  std::uint32_t nv = v.next_u32();
  mesh.positions.reserve(nv);
  for (std::uint32_t i = 0; i < nv; ++i) mesh.positions.push_back(v.vec3());
  std::uint32_t nf = v.next_u32();
  if (!read_polygons(v, nf, nv, mesh.faces, what)) return false;
  // Polygons are kept as written (the writer, info and Assimp count them as the file has them)
  // and also fanned into triangles around their first corner, which the renderer takes.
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
      not_kept(c.offset, "a data reference inside " + what);
      continue;
    }
    const Template* t = c.type_template;
    if (t == std_.mesh_normals) {
      if (normals) {
        // Only the first MeshNormals is used: two sets of normal faces for one mesh have no rule
        // for which wins.
        warn_at(WarningKind::mesh, c.offset,
                std::string("a second MeshNormals in ") + what + " is ignored");
        not_kept(c.offset, "a second MeshNormals in " + what);
      } else {
        normals = &c;
      }
    } else if (t == std_.mesh_texcoords) {
      Values tv(c);
      std::uint32_t n = tv.next_u32();
      // Too few coordinates would leave vertices without one: an error. Too many is a common
      // exporter slip that loses nothing: a warning.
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
      // Colours are indexed by vertex, in any order, and need not cover every vertex
      // (xfile-format.md §7); a vertex not listed keeps white (1, 1, 1, 1).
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
        not_kept(c.offset, "a second MeshMaterialList in " + what);
      } else {
        materials = &c;
      }
    } else if (t == std_.skin_header) {
      read_skin_header(c, mesh);
    } else if (t == std_.skin_weights) {
      if (!read_skin_weights(c, mesh, nv, what)) return false;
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
      // VertexDuplicationIndices is informational (assimp and Irrlicht skip it): a mismatch cannot
      // break rendering, so it is a warning and the indices are kept as read.
      if (n != nv || bad) {
        warn_at(WarningKind::mesh, c.offset,
                std::string("VertexDuplicationIndices of ") + what +
                    " does not match the mesh's vertices (kept as written; informational)");
      }
    } else if (t == std_.decl_data) {
      decls.push_back(&c);
    } else if (t == std_.fvf_data) {
      fvfs.push_back(&c);
    } else {
      carry(c, mesh.carried, what);
    }
  }

  if (normals) {
    Values nvv(*normals);
    std::uint32_t nn = nvv.next_u32();
    mesh.normals.reserve(nn);
    for (std::uint32_t i = 0; i < nn; ++i) mesh.normals.push_back(nvv.vec3());
    std::uint32_t nfn = nvv.next_u32();
    // MeshNormals indexes its own normal list with its own faces, corner by corner against the
    // mesh's faces (a normal per face corner, as the format allows): only the same face and corner
    // counts make that pairing possible.
    if (nfn != nf) {
      return fail_at(normals->offset, std::string("MeshNormals of ") + what + std::string(" has ") +
                                          std::to_string(nfn) +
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
  // After MeshNormals, so a DeclData normal fills in only when the format's own MeshNormals is
  // absent; the material list last, since its face indices refer to the polygons read above.
  for (const DataObject* d : decls) read_decl_data(*d, mesh, nv, what);
  for (const DataObject* d : fvfs) read_fvf_data(*d, mesh, nv, what);
  if (materials && !build_material_list(*materials, mesh, nf, what)) return false;
  check_mesh(o, mesh, what);

  model_.meshes.push_back(std::move(mesh));
  mesh_builder_frame_.push_back(frame_builder_id);
  return true;
}

// What a renderer cannot use as written, said once here (file_checks.h) so that `xanim info`, the
// renderer and the page report the same: a mesh with nothing to draw, normals without a
// direction, vertex colours outside what D3D's fixed function takes.
void Builder::check_mesh(const DataObject& o, const Mesh& mesh, const std::string& what) {
  if (mesh.triangles.empty() || mesh.positions.empty()) {
    warn_at(WarningKind::mesh, o.offset,
            what + " has no triangles (" + std::to_string(mesh.faces.size()) + " faces, " +
                std::to_string(mesh.positions.size()) + " vertices): it renders nothing");
    return;
  }
  if (!mesh.normals.empty()) {
    // The normals the triangles' corners use, each counted once.
    std::vector<bool> used(mesh.normals.size(), false);
    std::size_t in_use = 0, unusable = 0;
    for (const Triangle& t : mesh.triangles) {
      for (std::uint32_t corner : t.corners) {
        const std::uint32_t n = mesh.normal_faces.indices[corner];
        if (used[n]) continue;
        used[n] = true;
        ++in_use;
        if (is_unusable_normal(glm::vec3(mesh.normals[n]))) ++unusable;
      }
    }
    if (unusable > 0) {
      warn_at(WarningKind::normals, o.offset,
              what + ": " + std::to_string(unusable) + " of the " + std::to_string(in_use) +
                  " normals its faces use are zero or not finite (no direction to shade with); "
                  "they are replaced by the face's own normal when rendered");
    }
  }
  std::size_t bad_colours = 0;
  for (const Vec4& c : mesh.vertex_colors) {
    bool bad = c.a > 1.0;
    for (int k = 0; k < 4; ++k) bad = bad || !std::isfinite(c[k]) || c[k] < 0.0;
    if (bad) ++bad_colours;
  }
  if (bad_colours > 0) {
    warn_at(WarningKind::mesh, o.offset,
            what + ": " + std::to_string(bad_colours) +
                " vertex colours are negative, not finite or have an alpha above 1; they are "
                "clamped when rendered (negative to 0, not finite to 1, alpha to at most 1)");
  }
}

// DeclData is a D3DVERTEXELEMENT9 list plus the raw vertex stream as DWORDs: elements are packed
// in order, so each one's offset is the sum of the sizes before it, and a stream whose length is
// not stride × vertices cannot be split into vertices at all (ignored, reported). Only what a
// renderer needs is taken: FLOAT3 normals (when there is no MeshNormals: MeshNormals is the
// format's own and wins) and FLOAT1–4 texture coordinates.
void Builder::read_decl_data(const DataObject& d, Mesh& mesh, std::uint32_t nv,
                             const std::string& what) {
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
    not_kept(d.offset, "the DeclData of " + what + " (it does not divide into its vertices)");
    return;
  }
  std::size_t base = o_numbers_base(d, ne);
  auto dword = [&](std::size_t vertex, std::uint32_t at) {
    // The stream's DWORDs hold IEEE floats bit for bit (they were parsed as integers).
    // Bit-cast, not converted: assimp's newer reader converts these DWORDs numerically and reads
    // garbage texture coordinates (xfile-format.md §7).
    return std::bit_cast<float>(
        static_cast<std::uint32_t>(d.numbers[base + vertex * (stride_bytes / 4) + at]));
  };
  // D3DDECLUSAGE names, for what is not kept.
  static constexpr const char* kUsageNames[] = {"position",
                                                "blend weight",
                                                "blend indices",
                                                "normal",
                                                "point size",
                                                "texture coordinate",
                                                "tangent",
                                                "binormal",
                                                "tessellation factor",
                                                "transformed position",
                                                "colour",
                                                "fog",
                                                "depth",
                                                "sample"};
  std::string dropped;
  for (const Element& e : elements) {
    const bool normal = e.usage == kUsageNormal && e.type == 2;
    const bool texcoord = e.usage == kUsageTexcoord && e.type <= 3;
    // A FLOAT3 normal beside MeshNormals repeats what MeshNormals says (MeshNormals wins).
    if (!normal && !texcoord) {
      dropped += (dropped.empty() ? "" : ", ") +
                 std::string(e.usage < std::size(kUsageNames) ? kUsageNames[e.usage] : "unknown") +
                 " " + std::to_string(e.usage_index);
    }
  }
  if (!dropped.empty()) {
    not_kept(d.offset, "the DeclData elements " + dropped + " of " + what +
                           " (only normals and texture coordinates are read)");
  }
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
std::size_t Builder::o_numbers_base(const DataObject&, std::uint32_t ne) {
  return 1 + 4 * std::size_t{ne} + 1;
}

// FVFData carries further texture coordinate sets after the leading 2D set of MeshTextureCoords:
// D3DFVF_TEXCOUNT (bits 8–11) says how many, D3DFVF_TEXCOORDSIZEn (two bits per set from bit 16)
// each one's width. Like DeclData, a stream that does not divide into vertices is ignored.
void Builder::read_fvf_data(const DataObject& d, Mesh& mesh, std::uint32_t nv,
                            const std::string& what) {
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
    not_kept(d.offset, "the FVFData of " + what + " (it holds no texture coordinates it can read)");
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

}  // namespace xanim::anim::xfile::internal
