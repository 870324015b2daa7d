// SPDX-License-Identifier: MIT
#include "scenes/bundled/generator/mesh_builder.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace xanim::scenes::bundled::generator {

namespace {

double dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

}  // namespace

CosSin cos_sin_eighth_pi(int k) {
  // The first quadrant from square roots; the others by symmetry.
  const double r2 = std::sqrt(2.0);
  const double quadrant[5] = {1.0, std::sqrt(2.0 + r2) / 2.0, std::sqrt(0.5),
                              std::sqrt(2.0 - r2) / 2.0, 0.0};
  const int m = ((k % 16) + 16) % 16;
  const int q = m / 4;  // quadrant
  const int r = m % 4;
  const double c = quadrant[r];
  const double s = quadrant[4 - r];
  switch (q) {
    case 0:
      return {c, s};
    case 1:
      return {-s, c};
    case 2:
      return {-c, -s};
    default:
      return {s, -c};
  }
}

anim::QuaternionKey turn_key(double ticks, int eighths, Vec3 axis) {
  // A turn of k · 45° has the half angle k · 22.5°.
  const CosSin h = cos_sin_eighth_pi(eighths);
  const Quat returned(h.c, axis.x * h.s, axis.y * h.s, axis.z * h.s);
  return {ticks, Quat(returned.w, -returned.x, -returned.y, -returned.z)};
}

std::uint32_t MeshBuilder::slot(std::size_t material) {
  for (std::size_t i = 0; i < mesh_.materials.size(); ++i) {
    if (mesh_.materials[i] == material) return static_cast<std::uint32_t>(i);
  }
  mesh_.materials.push_back(material);
  return static_cast<std::uint32_t>(mesh_.materials.size() - 1);
}

void MeshBuilder::add_smooth(std::span<const Vec3> corners, std::span<const Vec3> normals,
                             std::size_t material) {
  Vec3 outward{0.0, 0.0, 0.0};
  for (const Vec3& n : normals) outward += n;
  const bool reverse = dot(cross(corners[1] - corners[0], corners[2] - corners[0]), outward) < 0;
  const std::size_t n = corners.size();
  for (std::size_t i = 0; i < n; ++i) {
    // Reversing keeps corner 0 first, so a fan from it stays the same triangles.
    const std::size_t k = reverse ? (n - i) % n : i;
    mesh_.faces.indices.push_back(static_cast<std::uint32_t>(mesh_.positions.size()));
    mesh_.positions.push_back(corners[k]);
    mesh_.normal_faces.indices.push_back(static_cast<std::uint32_t>(mesh_.normals.size()));
    mesh_.normals.push_back(normals[k]);
  }
  mesh_.faces.offsets.push_back(static_cast<std::uint32_t>(mesh_.faces.indices.size()));
  mesh_.normal_faces.offsets.push_back(
      static_cast<std::uint32_t>(mesh_.normal_faces.indices.size()));
  mesh_.face_materials.push_back(slot(material));
}

void MeshBuilder::add_flat(std::span<const Vec3> corners, Vec3 outward, std::size_t material) {
  std::vector<Vec3> normals(corners.size(), outward);
  add_smooth(corners, normals, material);
}

void MeshBuilder::add_box(Vec3 lo, Vec3 hi, std::size_t material) {
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (const double sign : {1.0, -1.0}) {
      Vec3 normal{0.0, 0.0, 0.0};
      normal[axis] = sign;
      std::array<Vec3, 4> c;
      const double cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
      for (int k = 0; k < 4; ++k) {
        c[k][axis] = sign > 0 ? hi[axis] : lo[axis];
        c[k][u] = cu[k] ? hi[u] : lo[u];
        c[k][v] = cv[k] ? hi[v] : lo[v];
      }
      add_flat(c, normal, material);
    }
  }
}

void MeshBuilder::add_cylinder_y(Vec3 base, double radius, double height, std::size_t material) {
  constexpr int kSides = 16;
  std::vector<Vec3> bottom, top;
  for (int k = 0; k < kSides; ++k) {
    const CosSin a = cos_sin_eighth_pi(k);
    bottom.push_back(base + Vec3(radius * a.c, 0.0, radius * a.s));
    top.push_back(base + Vec3(radius * a.c, height, radius * a.s));
  }
  for (int k = 0; k < kSides; ++k) {
    const int j = (k + 1) % kSides;
    const CosSin a = cos_sin_eighth_pi(k), b = cos_sin_eighth_pi(j);
    const Vec3 na(a.c, 0.0, a.s), nb(b.c, 0.0, b.s);
    const Vec3 quad[4] = {bottom[k], bottom[j], top[j], top[k]};
    const Vec3 normals[4] = {na, nb, nb, na};
    add_smooth(quad, normals, material);
  }
  add_flat(top, {0.0, 1.0, 0.0}, material);
  add_flat(bottom, {0.0, -1.0, 0.0}, material);
}

void MeshBuilder::add_sphere(Vec3 centre, double radius, std::size_t material) {
  constexpr int kSides = 16;
  constexpr int kBands = 8;  // latitude steps of 22.5° from pole to pole
  auto unit = [](int lon, int lat) {
    // lat 0 = south pole, kBands = north pole.
    const CosSin phi = cos_sin_eighth_pi(lat - kBands / 2);
    const CosSin theta = cos_sin_eighth_pi(lon);
    return Vec3(phi.c * theta.c, phi.s, phi.c * theta.s);
  };
  for (int lat = 0; lat < kBands; ++lat) {
    for (int lon = 0; lon < kSides; ++lon) {
      const int lon2 = (lon + 1) % kSides;
      std::vector<Vec3> n;
      if (lat == 0) {
        n = {unit(lon, 0), unit(lon2, 1), unit(lon, 1)};
      } else if (lat == kBands - 1) {
        n = {unit(lon, lat), unit(lon2, lat), unit(lon, kBands)};
      } else {
        n = {unit(lon, lat), unit(lon2, lat), unit(lon2, lat + 1), unit(lon, lat + 1)};
      }
      std::vector<Vec3> p;
      for (const Vec3& d : n) p.push_back(centre + radius * d);
      add_smooth(p, n, material);
    }
  }
}

void MeshBuilder::add_octahedron(Vec3 centre, Vec3 half, std::size_t material, Vec3 front,
                                 std::size_t front_material) {
  for (const double sx : {1.0, -1.0}) {
    for (const double sy : {1.0, -1.0}) {
      for (const double sz : {1.0, -1.0}) {
        const Vec3 a = centre + Vec3(sx * half.x, 0.0, 0.0);
        const Vec3 b = centre + Vec3(0.0, sy * half.y, 0.0);
        const Vec3 c = centre + Vec3(0.0, 0.0, sz * half.z);
        // The face's normal: the plane x/hx + y/hy + z/hz = 1 in that octant.
        const Vec3 n = glm::normalize(Vec3(sx / half.x, sy / half.y, sz / half.z));
        const Vec3 tri[3] = {a, b, c};
        add_flat(tri, n, dot(n, front) > 0 ? front_material : material);
      }
    }
  }
}

anim::xfile::Mesh MeshBuilder::finish() && {
  return std::move(mesh_);
}

std::size_t ModelBuilder::material(std::string name, Vec3 rgb, double power, Vec3 specular,
                                   Vec3 emissive) {
  anim::xfile::Material m;
  m.name = std::move(name);
  m.face_color = anim::xfile::Vec4(rgb, 1.0);
  m.power = power;
  m.specular = specular;
  m.emissive = emissive;
  materials_.push_back(std::move(m));
  return materials_.size() - 1;
}

std::size_t ModelBuilder::frame(std::size_t parent, std::string name, Vec3 translation) {
  anim::Mat4 m(1.0);
  m[3] = glm::dvec4(translation, 1.0);
  return frames_.add_frame(parent, std::move(name), m);
}

void ModelBuilder::attach(std::size_t frame, anim::xfile::Mesh mesh) {
  meshes_.push_back({frame, std::move(mesh)});
}

anim::KeyframedAnimationSet& ModelBuilder::add_set(std::string name, double ticks_per_second,
                                                   std::size_t max_animations) {
  auto created = anim::KeyframedAnimationSet::create(name, ticks_per_second, anim::Playback::loop,
                                                     max_animations);
  if (!created) {
    // Only reachable with a bad rate or capacity in scene_models.cpp: a programming error.
    std::abort();
  }
  sets_.push_back(std::move(*created));
  return *sets_.back();
}

void ModelBuilder::animate(anim::KeyframedAnimationSet& set, std::string_view frame,
                           std::vector<anim::VectorKey> scale,
                           std::vector<anim::QuaternionKey> rotation,
                           std::vector<anim::VectorKey> translation) {
  if (set.register_animation_srt_keys(frame, scale, rotation, translation) !=
          anim::D3dxStatus::ok &&
      error_.empty()) {
    error_.append("set ").append(set.name()).append(": cannot register the animation of ");
    error_.append(frame);
  }
}

xanim::Expected<anim::xfile::Model> ModelBuilder::build() && {
  if (!error_.empty()) return xanim::unexpected(error_);
  anim::xfile::Model model;
  for (const PendingMesh& m : meshes_) {
    frames_.attach_mesh(m.frame, static_cast<anim::MeshHandle>(&m - meshes_.data()));
  }
  std::vector<std::size_t> to_frame;
  auto built = frames_.build(&to_frame);
  if (!built) return xanim::unexpected(std::string("the frame hierarchy could not be built"));
  model.hierarchy = std::move(*built);
  for (std::size_t f = 0; f < model.hierarchy.size(); ++f) {
    model.file_parent_from_local.push_back(model.hierarchy.parent_from_local(f));
  }
  for (PendingMesh& m : meshes_) {
    m.mesh.frame = to_frame[m.frame];
    model.meshes.push_back(std::move(m.mesh));
  }
  model.materials = std::move(materials_);
  for (auto& s : sets_) {
    model.animation_sets.push_back(s);
    model.animation_set_sources.emplace_back();
  }
  return model;
}

std::vector<anim::VectorKey> held_at(Vec3 t, double end_ticks) {
  return {{0.0, t}, {end_ticks, t}};
}

}  // namespace xanim::scenes::bundled::generator
