// SPDX-License-Identifier: MIT
#include "render/mesh.h"

#include <cmath>
#include <string>

namespace xanim::render {
namespace {

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const glm::vec4& v) {
  return finite(glm::vec3(v)) && std::isfinite(v.w);
}
bool non_negative(const glm::vec3& v) {
  return v.x >= 0.0f && v.y >= 0.0f && v.z >= 0.0f;
}

std::string str(const glm::vec3& v) {
  // Appending (rather than "(" + std::to_string(...)) sidesteps a g++ 12 -Wrestrict false
  // positive on operator+(const char*, string&&).
  std::string s("(");
  s += std::to_string(v.x);
  s += ", ";
  s += std::to_string(v.y);
  s += ", ";
  s += std::to_string(v.z);
  s += ")";
  return s;
}

Expected<void> validate_material(const Material& m, size_t index) {
  const std::string where = "material " + std::to_string(index);
  if (!finite(m.diffuse) || !non_negative(glm::vec3(m.diffuse))) {
    return unexpected(where + ": diffuse must be finite and >= 0");
  }
  // Colours need only be finite and >= 0; alpha is an opacity, a probability in the shadow and
  // camera-ray tests, so it must lie in [0, 1].
  if (!(m.diffuse.a >= 0.0f && m.diffuse.a <= 1.0f)) {
    return unexpected(where + ": diffuse alpha " + std::to_string(m.diffuse.a) + " outside [0, 1]");
  }
  if (!finite(m.specular) || !non_negative(m.specular)) {
    return unexpected(where + ": specular must be finite and >= 0");
  }
  // Power 0 is allowed and means no highlight (the .X convention, xfile-format.md §7); a negative
  // power would make the Blinn-Phong factor grow away from the highlight.
  if (!std::isfinite(m.power) || m.power < 0.0f) {
    return unexpected(where + ": specular power must be finite and >= 0");
  }
  if (!finite(m.emissive) || !non_negative(m.emissive)) {
    return unexpected(where + ": emissive must be finite and >= 0");
  }
  return ok();
}

Expected<void> validate_skin(const Skin& skin, size_t vertex_count) {
  if (skin.bone_from_mesh.empty()) return unexpected("skin: no bones");
  for (size_t b = 0; b < skin.bone_from_mesh.size(); ++b) {
    Expected<void> s = validate_affine(skin.bone_from_mesh[b],
                                       "skin: bone " + std::to_string(b) + " bone_from_mesh");
    if (!s.has_value()) return unexpected(s.error());
  }
  if (skin.influence_begin.size() != vertex_count + 1) {
    return unexpected("skin: influence_begin has " + std::to_string(skin.influence_begin.size()) +
                      " entries, expected " + std::to_string(vertex_count + 1) +
                      " (vertex count + 1)");
  }
  if (skin.influence_begin.front() != 0) {
    return unexpected("skin: influence_begin[0] must be 0");
  }
  // The offsets are checked end to end and for monotony so that skinning can walk each vertex's
  // influences without a bounds check in its loop.
  if (skin.influence_begin.back() != skin.influences.size()) {
    return unexpected("skin: influence_begin ends at " +
                      std::to_string(skin.influence_begin.back()) + " but there are " +
                      std::to_string(skin.influences.size()) + " influences");
  }
  for (size_t v = 0; v < vertex_count; ++v) {
    if (skin.influence_begin[v + 1] < skin.influence_begin[v]) {
      return unexpected("skin: influence_begin decreases at vertex " + std::to_string(v));
    }
  }
  for (size_t i = 0; i < skin.influences.size(); ++i) {
    const SkinInfluence& inf = skin.influences[i];
    if (inf.bone >= skin.bone_from_mesh.size()) {
      return unexpected("skin: influence " + std::to_string(i) + " bone " +
                        std::to_string(inf.bone) + " out of range (" +
                        std::to_string(skin.bone_from_mesh.size()) + " bones)");
    }
    // A weight of 0 is allowed (SkinWeights with zero weights exist, assimp#275); weights are used
    // as given, not normalised (skinning.h).
    if (!std::isfinite(inf.weight) || inf.weight < 0.0f) {
      return unexpected("skin: influence " + std::to_string(i) + " weight " +
                        std::to_string(inf.weight) + " must be finite and >= 0");
    }
  }
  return ok();
}

}  // namespace

Expected<void> validate_affine(const glm::mat4& m, std::string_view what) {
  for (int c = 0; c < 4; ++c) {
    if (!finite(m[c])) return unexpected(std::string(what) + ": matrix has a non-finite element");
  }
  // glm is column-major: m[c][3] is the bottom row.
  if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f) {
    return unexpected(std::string(what) + ": matrix is not affine (bottom row must be 0 0 0 1)");
  }
  const glm::mat3 linear(m);
  // Compare the determinant with the cube of the largest column length so the test is
  // independent of the caller's unit.
  float scale = 0.0f;
  for (int c = 0; c < 3; ++c) scale = std::fmax(scale, glm::length(linear[c]));
  const float det = glm::determinant(linear);
  // A singular matrix has no inverse transpose for the normals and flattens the mesh into a plane
  // or a line.
  if (!(scale > 0.0f) || !(std::fabs(det) > 1e-12f * scale * scale * scale)) {
    return unexpected(std::string(what) + ": matrix is singular (determinant " +
                      std::to_string(det) + ")");
  }
  return ok();
}

Expected<void> validate_mesh(const MeshData& mesh) {
  const size_t n = mesh.positions.size();
  if (n == 0) return unexpected("mesh has no vertices");
  if (mesh.triangles.empty()) return unexpected("mesh has no triangles");
  // Embree keeps indices and our shading code keeps vertex ids as 32-bit values.
  if (n > 0xffffffffull || mesh.triangles.size() > 0xffffffffull) {
    return unexpected("mesh is too large (more than 2^32 - 1 vertices or triangles)");
  }
  // Embree silently drops primitives with NaN, infinite or huge coordinates (rtcCommitScene,
  // render-anchors §4): a bad vertex would vanish from the image without a word, so it is an error
  // here, with its index.
  for (size_t i = 0; i < n; ++i) {
    if (!finite(mesh.positions[i])) {
      return unexpected("vertex " + std::to_string(i) + " position " + str(mesh.positions[i]) +
                        " is not finite");
    }
  }
  if (!mesh.normals.empty()) {
    if (mesh.normals.size() != n) {
      return unexpected("mesh has " + std::to_string(mesh.normals.size()) + " normals for " +
                        std::to_string(n) + " vertices");
    }
    for (size_t i = 0; i < n; ++i) {
      const glm::vec3& nv = mesh.normals[i];
      // A normal with no direction cannot be shaded with: the pipeline replaces a model's unusable
      // normals by face normals before they get here (scenes/pipeline/model_scene.cpp), so one that
      // arrives is a caller's bug.
      if (!finite(nv) || glm::dot(nv, nv) == 0.0f) {
        return unexpected("vertex " + std::to_string(i) + " normal " + str(nv) +
                          " is not finite and non-zero");
      }
    }
  }
  if (!mesh.uvs.empty()) {
    if (mesh.uvs.size() != n) {
      return unexpected("mesh has " + std::to_string(mesh.uvs.size()) + " uvs for " +
                        std::to_string(n) + " vertices");
    }
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(mesh.uvs[i].x) || !std::isfinite(mesh.uvs[i].y)) {
        return unexpected("vertex " + std::to_string(i) + " uv is not finite");
      }
    }
  }
  if (!mesh.colors.empty()) {
    if (mesh.colors.size() != n) {
      return unexpected("mesh has " + std::to_string(mesh.colors.size()) + " colours for " +
                        std::to_string(n) + " vertices");
    }
    for (size_t i = 0; i < n; ++i) {
      const glm::vec4& c = mesh.colors[i];
      if (!finite(c) || !non_negative(glm::vec3(c))) {
        return unexpected("vertex " + std::to_string(i) + " colour must be finite and >= 0");
      }
      if (!(c.a >= 0.0f && c.a <= 1.0f)) {
        return unexpected("vertex " + std::to_string(i) + " colour alpha " + std::to_string(c.a) +
                          " outside [0, 1]");
      }
    }
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.triangles[t][k] >= n) {
        return unexpected("triangle " + std::to_string(t) + ": index " +
                          std::to_string(mesh.triangles[t][k]) + " out of range (" +
                          std::to_string(n) + " vertices)");
      }
    }
  }
  if (mesh.materials.empty()) return unexpected("mesh has no materials");
  for (size_t i = 0; i < mesh.materials.size(); ++i) {
    Expected<void> s = validate_material(mesh.materials[i], i);
    if (!s.has_value()) return unexpected(s.error());
  }
  if (!mesh.triangle_materials.empty()) {
    if (mesh.triangle_materials.size() != mesh.triangles.size()) {
      return unexpected("mesh has " + std::to_string(mesh.triangle_materials.size()) +
                        " triangle materials for " + std::to_string(mesh.triangles.size()) +
                        " triangles");
    }
    for (size_t t = 0; t < mesh.triangle_materials.size(); ++t) {
      if (mesh.triangle_materials[t] >= mesh.materials.size()) {
        return unexpected("triangle " + std::to_string(t) + ": material " +
                          std::to_string(mesh.triangle_materials[t]) + " out of range (" +
                          std::to_string(mesh.materials.size()) + " materials)");
      }
    }
  }
  if (mesh.skin.has_value()) return validate_skin(*mesh.skin, n);
  return ok();
}

}  // namespace xanim::render
