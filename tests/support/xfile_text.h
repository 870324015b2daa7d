// SPDX-License-Identifier: MIT
// .X files written as literal text from a small description, so that the tests make their own
// models (the pipeline and CLI tests): frames, meshes with normals, uvs, colours, materials and
// skin weights, animation sets; and the geometry they are built from.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace xanim::test_support {

// --- .X text ------------------------------------------------------------------------------------

struct XMaterial {
  glm::dvec4 rgba{0.8, 0.8, 0.8, 1.0};
  double power = 0.0;
  glm::dvec3 specular{0.0};
  glm::dvec3 emissive{0.0};
  std::string texture;  // TextureFilename, "" for none
};

struct XSkinWeights {
  std::string bone;
  std::vector<uint32_t> vertices;
  std::vector<double> weights;
  glm::dmat4 bone_from_mesh{1.0};
};

struct XMesh {
  std::string name;
  std::vector<glm::dvec3> positions;
  std::vector<std::vector<uint32_t>> faces;
  std::vector<glm::dvec3> normals;   // per vertex (MeshNormals with the faces' indices), or empty
  std::vector<glm::dvec2> uvs;       // per vertex, or empty
  std::vector<glm::dvec4> colors;    // per vertex (MeshVertexColors, RGBA), or empty
  std::vector<XMaterial> materials;  // empty: no MeshMaterialList
  std::vector<uint32_t> face_materials;  // empty: material 0 for all
  std::vector<XSkinWeights> skin;
};

struct XFrame {
  std::string name;
  glm::dmat4 parent_from_local{1.0};  // GLM column-vector convention
  std::vector<XMesh> meshes;
  std::vector<XFrame> children;
};

struct XVectorKey {
  double ticks;
  glm::dvec3 value;
};
struct XRotationKey {
  double ticks;
  glm::dvec4 wxyz;  // as the file stores it
};

struct XAnimation {
  std::string frame;
  std::vector<XVectorKey> scale, translation;
  std::vector<XRotationKey> rotation;
};

struct XAnimationSet {
  std::string name;
  double ticks_per_second = 30.0;
  std::vector<XAnimation> animations;
};

struct XFile {
  std::vector<XFrame> frames;
  std::vector<XAnimationSet> sets;
  std::vector<XMesh> meshes;  // at the top level, outside any Frame (written before the frames)
};

// The file as "xof 0303txt 0032" text: top-level meshes, then frames, then for each set its
// AnimTicksPerSecond and AnimationSet; numbers with 17 significant digits, so they read back
// exactly.
std::string to_text(const XFile& file);
// to_text(file) written to `path` (write_text of files.h: a failed write fails the test).
void write(const std::filesystem::path& path, const XFile& file);

// Geometry (positions in object space; normals outward).
// A UV sphere (uv_sphere.h) of quads with per-vertex normals, named "Sphere".
XMesh uv_sphere(double radius, int rings, int segments);
XMesh quad(double half_size);  // in z = 0, facing -Z (the default camera); uvs 0..1
XMesh box(glm::dvec3 lo, glm::dvec3 hi);
XMesh l_shape();  // an asymmetric prism, different from its mirror image

// The tests' usual model: a frame "Box" holding box(-half, half), under a frame "Root" (both
// identity), no sets.
XFile box_under_root(glm::dvec3 half = {0.5, 0.5, 0.5});
// box_under_root(half) with one set per entry of `sets` (name, ticks), at 30 ticks/s: each moves
// Box along +X from x = -1 at tick 0 to x = +1 at its tick count (two translation keys).
XFile sliding_box(const std::vector<std::pair<std::string, double>>& sets = {{"Slide", 30.0}},
                  glm::dvec3 half = {0.5, 0.5, 0.5});

glm::dmat4 translate(glm::dvec3 t);
glm::dmat4 scale(glm::dvec3 s);

}  // namespace xanim::test_support
