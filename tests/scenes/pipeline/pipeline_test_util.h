// SPDX-License-Identifier: MIT
// Helpers for the render-pipeline and CLI tests: .X files written as literal text from a small
// description (so fixtures are made by the tests themselves), EXR read-back, temp folders.
#pragma once

#include "tests/support/corpus.h"
#include "tests/support/files.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace xanim::test {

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

std::string to_text(const XFile& file);
void write_text(const std::filesystem::path& path, const std::string& text);
inline void write(const std::filesystem::path& path, const XFile& file) {
  write_text(path, to_text(file));
}

// Geometry (positions in object space; normals outward).
XMesh uv_sphere(double radius, int rings, int segments);
XMesh quad(double half_size);  // in z = 0, facing -Z (the default camera); uvs 0..1
XMesh box(glm::dvec3 lo, glm::dvec3 hi);
XMesh l_shape();  // an asymmetric prism, different from its mirror image

glm::dmat4 translate(glm::dvec3 t);
glm::dmat4 scale(glm::dvec3 s);

// --- EXR read-back -------------------------------------------------------------------------------

struct ExrImage {
  int width = 0, height = 0;
  std::vector<std::array<float, 4>> rgba;
  std::vector<float> z;      // empty unless the file has Z
  std::vector<uint32_t> id;  // empty unless the file has id
  std::vector<std::string> channels;
  std::map<std::string, std::string> attributes;  // string/int/double ones, as text
  bool has_world_to_camera = false;
  bool has_world_to_ndc = false;
};

// Reads an EXR (fails the calling test with a message if it cannot).
std::optional<ExrImage> read_exr(const std::filesystem::path& path, std::string* error = nullptr);

double coverage(const ExrImage& image);  // sum of alpha
glm::dvec2 alpha_centroid(const ExrImage& image);

// Temp folders, whole-file reads and the shared .X corpus are tests/support's.
using test_support::corpus_file;
using test_support::read_bytes;
using test_support::TempDir;

}  // namespace xanim::test
