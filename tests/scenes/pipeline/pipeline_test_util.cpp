// SPDX-License-Identifier: MIT
#include "pipeline_test_util.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>

namespace xanim::test {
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

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

XMesh uv_sphere(double radius, int rings, int segments) {
  XMesh m;
  m.name = "Sphere";
  for (int r = 0; r <= rings; ++r) {
    const double theta = std::numbers::pi * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2 * std::numbers::pi * s / segments;
      const glm::dvec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                         std::sin(theta) * std::sin(phi));
      m.positions.push_back(radius * n);
      m.normals.push_back(n);
    }
  }
  const uint32_t row = segments + 1;
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = r * row + s, b = a + 1, c = a + row, d = c + 1;
      m.faces.push_back({a, b, d, c});
    }
  }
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

std::optional<ExrImage> read_exr(const std::filesystem::path& path, std::string* error) {
  try {
    Imf::InputFile file(path.string().c_str());
    const Imf::Header& h = file.header();
    const Imath::Box2i dw = h.dataWindow();
    ExrImage img;
    img.width = dw.max.x - dw.min.x + 1;
    img.height = dw.max.y - dw.min.y + 1;
    const std::size_t n = static_cast<std::size_t>(img.width) * img.height;
    for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
      img.channels.push_back(it.name());
    }
    for (auto it = h.begin(); it != h.end(); ++it) {
      const std::string name = it.name();
      if (auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) {
        img.attributes[name] = s->value();
      } else if (auto* i = dynamic_cast<const Imf::IntAttribute*>(&it.attribute())) {
        img.attributes[name] = std::to_string(i->value());
      } else if (auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&it.attribute())) {
        std::ostringstream text;
        text.precision(17);
        text << d->value();
        img.attributes[name] = text.str();
      }
      if (name == "worldToCamera") img.has_world_to_camera = true;
      if (name == "worldToNDC") img.has_world_to_ndc = true;
    }
    std::vector<float> planes[4];
    Imf::FrameBuffer fb;
    const char* names[4] = {"R", "G", "B", "A"};
    const std::size_t xs = sizeof(float), ys = sizeof(float) * img.width;
    auto base = [&](void* data, std::size_t elem) {
      return static_cast<char*>(data) - (dw.min.x * elem) - (dw.min.y * img.width * elem);
    };
    for (int c = 0; c < 4; ++c) {
      planes[c].assign(n, 0.0f);
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, base(planes[c].data(), xs), xs, ys));
    }
    const bool has_z = h.channels().findChannel("Z") != nullptr;
    const bool has_id = h.channels().findChannel("id") != nullptr;
    if (has_z) {
      img.z.assign(n, 0.0f);
      fb.insert("Z", Imf::Slice(Imf::FLOAT, base(img.z.data(), xs), xs, ys));
    }
    if (has_id) {
      img.id.assign(n, 0);
      fb.insert("id", Imf::Slice(Imf::UINT, base(img.id.data(), 4), 4, 4 * img.width));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    img.rgba.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 4; ++c) img.rgba[i][c] = planes[c][i];
    }
    return img;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return std::nullopt;
  }
}

double coverage(const ExrImage& image) {
  double sum = 0;
  for (const auto& p : image.rgba) sum += p[3];
  return sum;
}

glm::dvec2 alpha_centroid(const ExrImage& image) {
  double sx = 0, sy = 0, sa = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const double a = image.rgba[static_cast<std::size_t>(y) * image.width + x][3];
      sx += a * (x + 0.5);
      sy += a * (y + 0.5);
      sa += a;
    }
  }
  return sa > 0 ? glm::dvec2(sx / sa, sy / sa) : glm::dvec2(-1);
}

}  // namespace xanim::test
