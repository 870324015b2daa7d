// SPDX-License-Identifier: MIT
#include "tests/support/xfile_text.h"

#include <sstream>

#include "tests/support/files.h"
#include "tests/support/uv_sphere.h"

namespace xanim::test_support {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void write_matrix(std::ostringstream& out, const glm::dmat4& m) {
  // GLM's column-major storage is the .X (D3D row-vector, row-major) element order.
  out << "FrameTransformMatrix {\n";
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      out << num(m[c][r]) << ((c == 3 && r == 3) ? ";;\n" : ",");
    }
  }
  out << "}\n";
}

template <typename T, typename F>
void list(std::ostringstream& out, const std::vector<T>& items, F&& one) {
  out << items.size() << ";\n";
  for (std::size_t i = 0; i < items.size(); ++i) {
    one(items[i]);
    out << (i + 1 == items.size() ? ";\n" : ",\n");
  }
}

void write_faces(std::ostringstream& out, const std::vector<std::vector<uint32_t>>& faces) {
  list(out, faces, [&](const std::vector<uint32_t>& f) {
    out << f.size() << ";";
    for (std::size_t i = 0; i < f.size(); ++i) out << f[i] << (i + 1 == f.size() ? ";" : ",");
  });
}

void write_mesh(std::ostringstream& out, const XMesh& m) {
  out << "Mesh " << m.name << " {\n";
  list(out, m.positions,
       [&](const glm::dvec3& p) { out << num(p.x) << ";" << num(p.y) << ";" << num(p.z) << ";"; });
  write_faces(out, m.faces);
  if (!m.normals.empty()) {
    out << "MeshNormals {\n";
    list(out, m.normals, [&](const glm::dvec3& n) {
      out << num(n.x) << ";" << num(n.y) << ";" << num(n.z) << ";";
    });
    write_faces(out, m.faces);
    out << "}\n";
  }
  if (!m.uvs.empty()) {
    out << "MeshTextureCoords {\n";
    list(out, m.uvs, [&](const glm::dvec2& uv) { out << num(uv.x) << ";" << num(uv.y) << ";"; });
    out << "}\n";
  }
  if (!m.colors.empty()) {
    // IndexedColor: the position index, then RGBA.
    out << "MeshVertexColors {\n" << m.colors.size() << ";\n";
    for (std::size_t i = 0; i < m.colors.size(); ++i) {
      const glm::dvec4& c = m.colors[i];
      out << i << ";" << num(c.r) << ";" << num(c.g) << ";" << num(c.b) << ";" << num(c.a)
          << (i + 1 == m.colors.size() ? ";;;\n" : ";;,\n");
    }
    out << "}\n";
  }
  if (!m.materials.empty()) {
    out << "MeshMaterialList {\n" << m.materials.size() << ";\n" << m.faces.size() << ";\n";
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      out << (m.face_materials.empty() ? 0u : m.face_materials[f])
          << (f + 1 == m.faces.size() ? ";\n" : ",");
    }
    for (const XMaterial& mat : m.materials) {
      out << "Material {\n"
          << num(mat.rgba.r) << ";" << num(mat.rgba.g) << ";" << num(mat.rgba.b) << ";"
          << num(mat.rgba.a) << ";;\n"
          << num(mat.power) << ";\n"
          << num(mat.specular.r) << ";" << num(mat.specular.g) << ";" << num(mat.specular.b)
          << ";;\n"
          << num(mat.emissive.r) << ";" << num(mat.emissive.g) << ";" << num(mat.emissive.b)
          << ";;\n";
      if (!mat.texture.empty()) out << "TextureFilename { \"" << mat.texture << "\"; }\n";
      out << "}\n";
    }
    out << "}\n";
  }
  if (!m.skin.empty()) {
    out << "XSkinMeshHeader { 4; 12; " << m.skin.size() << "; }\n";
    for (const XSkinWeights& w : m.skin) {
      out << "SkinWeights {\n\"" << w.bone << "\";\n" << w.vertices.size() << ";\n";
      for (std::size_t i = 0; i < w.vertices.size(); ++i) {
        out << w.vertices[i] << (i + 1 == w.vertices.size() ? ";\n" : ",");
      }
      for (std::size_t i = 0; i < w.weights.size(); ++i) {
        out << num(w.weights[i]) << (i + 1 == w.weights.size() ? ";\n" : ",");
      }
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
          out << num(w.bone_from_mesh[c][r]) << ((c == 3 && r == 3) ? ";;\n" : ",");
        }
      }
      out << "}\n";
    }
  }
  out << "}\n";
}

void write_frame(std::ostringstream& out, const XFrame& f) {
  out << "Frame " << f.name << " {\n";
  write_matrix(out, f.parent_from_local);
  for (const XMesh& m : f.meshes) write_mesh(out, m);
  for (const XFrame& c : f.children) write_frame(out, c);
  out << "}\n";
}

void write_vector_keys(std::ostringstream& out, int type, const std::vector<XVectorKey>& keys) {
  if (keys.empty()) return;
  out << "AnimationKey {\n" << type << ";\n";
  list(out, keys, [&](const XVectorKey& k) {
    out << num(k.ticks) << ";3;" << num(k.value.x) << "," << num(k.value.y) << "," << num(k.value.z)
        << ";;";
  });
  out << "}\n";
}

}  // namespace

std::string to_text(const XFile& file) {
  std::ostringstream out;
  out << "xof 0303txt 0032\n";
  for (const XMesh& m : file.meshes) write_mesh(out, m);
  for (const XFrame& f : file.frames) write_frame(out, f);
  for (const XAnimationSet& set : file.sets) {
    out << "AnimTicksPerSecond { " << num(set.ticks_per_second) << "; }\n";
    out << "AnimationSet " << set.name << " {\n";
    for (const XAnimation& a : set.animations) {
      out << "Animation {\n{ " << a.frame << " }\n";
      write_vector_keys(out, 1, a.scale);
      if (!a.rotation.empty()) {
        out << "AnimationKey {\n0;\n";
        list(out, a.rotation, [&](const XRotationKey& k) {
          out << num(k.ticks) << ";4;" << num(k.wxyz[0]) << "," << num(k.wxyz[1]) << ","
              << num(k.wxyz[2]) << "," << num(k.wxyz[3]) << ";;";
        });
        out << "}\n";
      }
      write_vector_keys(out, 2, a.translation);
      out << "}\n";
    }
    out << "}\n";
  }
  return out.str();
}

void write(const std::filesystem::path& path, const XFile& file) {
  write_text(path, to_text(file));
}

XMesh uv_sphere(double radius, int rings, int segments) {
  XMesh m;
  m.name = "Sphere";
  uv_sphere_lattice<double>(
      rings, segments,
      [&](const SphereVertex<double>& v) {
        m.positions.push_back(radius * v.normal);
        m.normals.push_back(v.normal);
      },
      [&](uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
        m.faces.push_back({a, b, d, c});
      });
  return m;
}

XMesh quad(double h) {
  XMesh m;
  m.name = "Quad";
  m.positions = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
  m.normals.assign(4, glm::dvec3(0, 0, -1));
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.faces = {{0, 1, 2, 3}};
  return m;
}

XMesh box(glm::dvec3 lo, glm::dvec3 hi) {
  XMesh m;
  m.name = "Box";
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      glm::dvec3 n(0.0);
      n[axis] = sign;
      const uint32_t base = static_cast<uint32_t>(m.positions.size());
      const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
      for (int c = 0; c < 4; ++c) {
        glm::dvec3 p;
        p[axis] = sign > 0 ? hi[axis] : lo[axis];
        p[u] = cu[c] ? hi[u] : lo[u];
        p[v] = cv[c] ? hi[v] : lo[v];
        m.positions.push_back(p);
        m.normals.push_back(n);
      }
      m.faces.push_back({base, base + 1, base + 2, base + 3});
    }
  }
  return m;
}

XMesh l_shape() {
  // An L in the XY plane (a long foot along +X, a post up +Y at the left), extruded in Z.
  XMesh m = box({0, 0, -0.2}, {1.5, 0.4, 0.2});
  const XMesh post = box({0, 0.4, -0.2}, {0.4, 1.2, 0.2});
  const uint32_t base = static_cast<uint32_t>(m.positions.size());
  m.positions.insert(m.positions.end(), post.positions.begin(), post.positions.end());
  m.normals.insert(m.normals.end(), post.normals.begin(), post.normals.end());
  for (auto f : post.faces) {
    for (uint32_t& i : f) i += base;
    m.faces.push_back(f);
  }
  m.name = std::string("Ell");  // (a one-letter literal trips a g++ 12 -Wrestrict false positive)
  return m;
}

XFile box_under_root(glm::dvec3 half) {
  XFile f;
  XFrame root{"Root", glm::dmat4(1.0), {}, {}};
  root.children.push_back({"Box", glm::dmat4(1.0), {box(-half, half)}, {}});
  f.frames.push_back(root);
  return f;
}

XFile sliding_box(const std::vector<std::pair<std::string, double>>& sets, glm::dvec3 half) {
  XFile f = box_under_root(half);
  for (const auto& [name, ticks] : sets) {
    XAnimationSet set{name, 30.0, {}};
    set.animations.push_back({"Box", {}, {{0, {-1, 0, 0}}, {ticks, {1, 0, 0}}}, {}});
    f.sets.push_back(set);
  }
  return f;
}

glm::dmat4 translate(glm::dvec3 t) {
  glm::dmat4 m(1.0);
  m[3] = glm::dvec4(t, 1.0);
  return m;
}

glm::dmat4 scale(glm::dvec3 s) {
  glm::dmat4 m(1.0);
  m[0][0] = s.x;
  m[1][1] = s.y;
  m[2][2] = s.z;
  return m;
}

}  // namespace xanim::test_support
