// SPDX-License-Identifier: MIT
// Renderer-side mesh and material description, independent of any file format.
//
// Space and conventions: positions are in the mesh's object space, in the caller's length unit
// (any unit; the renderer is scale-independent). The world is D3D's left-handed space with +Y
// up. Triangles may be wound either way: shading is two-sided (see renderer.h), so winding has no
// visible effect. The caller triangulates polygons before handing them over.
//
// Ownership: MeshData is a plain value. Scene::AddMesh copies what it needs, so the caller may
// free or reuse a MeshData as soon as AddMesh returns.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "base/expected.h"

namespace xanim::render {

// A D3D9-style material. Colours are linear RGB; they are used as given (no gamma decoding).
struct Material {
  // Diffuse reflectance in [0,1] per channel; values above 1 are accepted (they make the
  // surface reflect more than it receives). `diffuse.a` in [0,1] is opacity when alpha_blend
  // is on: 1 is opaque, lower values let light through. The opacity of a surface point is then
  // diffuse.a x texture alpha x vertex-colour alpha; camera rays pass it stochastically, and
  // key-light shadow and ambient-occlusion rays are blocked with that probability (see
  // renderer.h).
  glm::vec4 diffuse{0.8f, 0.8f, 0.8f, 1.0f};
  // Direct3D 9's D3DRS_ALPHABLENDENABLE for this material's triangles. false, D3D9's default
  // render state: the surface is opaque whatever diffuse.a, the texture's alpha and the vertex
  // colours' alpha are (camera rays stop at it, it casts a full shadow and occludes fully), as
  // a D3D9 application draws it unless it turns blending on. true: alpha is opacity (above).
  bool alpha_blend = false;
  // Blinn-Phong specular colour (>= 0) and exponent (>= 0). Power 0 or a black specular colour
  // disables the highlight, as in D3D9 fixed-function lighting.
  glm::vec3 specular{0.0f};
  float power = 0.0f;
  // Emitted radiance (>= 0), added unlit and unshadowed.
  glm::vec3 emissive{0.0f};
  // Optional diffuse texture file (any format OpenImageIO reads). Relative paths are resolved
  // against the current directory. An empty string means no texture. A texture that cannot be
  // loaded is a warning, and `diffuse` is used alone.
  std::string diffuse_texture;
};

// One bone influence on a vertex.
struct SkinInfluence {
  uint32_t bone = 0;    // index into Skin::bone_from_mesh
  float weight = 0.0f;  // finite, >= 0
};

// Linear-blend-skinning data of a mesh.
//
// Influences are stored compressed: vertex v uses influences[influence_begin[v] ..
// influence_begin[v + 1]). So influence_begin has vertex_count + 1 entries, starts at 0, never
// decreases, and ends at influences.size(). The posed position is
//   sum_i weight_i * world_from_bone[bone_i] * bone_from_mesh[bone_i] * position
// with weights used as given (not renormalised, like D3DX). A vertex whose weights sum to 0
// follows the instance's world_from_object instead.
struct Skin {
  std::vector<uint32_t> influence_begin;
  std::vector<SkinInfluence> influences;
  // Per bone: the bind-pose inverse, mapping mesh (object) space to the bone's space. Affine
  // (last row 0 0 0 1), finite, invertible.
  std::vector<glm::mat4> bone_from_mesh;
};

// A triangle mesh with materials and optional skinning.
struct MeshData {
  // Required, non-empty, finite (NaN/Inf are rejected rather than silently dropped by Embree).
  std::vector<glm::vec3> positions;
  // Optional per-vertex normals in object space; empty, or one per position, finite and
  // non-zero. Need not be normalised. Without normals the flat triangle normal is used.
  std::vector<glm::vec3> normals;
  // Optional per-vertex texture coordinates; empty, or one per position, finite. D3D
  // convention: (0,0) is the top-left of the image, v grows downwards; coordinates wrap.
  std::vector<glm::vec2> uvs;
  // Optional per-vertex colours (linear RGBA, straight alpha); empty, or one per position.
  // RGB finite and >= 0 (above 1 brightens), alpha in [0, 1]. Interpolated barycentrically,
  // the colour multiplies the material's diffuse colour and opacity, as D3D9 fixed-function
  // lighting does with D3DMCS_COLOR1 as the diffuse material source: albedo = diffuse.rgb x
  // texture.rgb x colour.rgb, opacity = diffuse.a x texture.a x colour.a (1 unless the
  // material's alpha_blend is on). Specular and emissive are not affected. Empty means white
  // everywhere.
  std::vector<glm::vec4> colors;
  // Required, non-empty. Each entry holds three indices into positions. Degenerate triangles
  // (repeated or collinear vertices) are allowed and never hit.
  std::vector<glm::uvec3> triangles;
  // Optional per-triangle index into materials; empty means material 0 everywhere.
  std::vector<uint32_t> triangle_materials;
  // At least one material.
  std::vector<Material> materials;
  // Present for skinned meshes; see Skin.
  std::optional<Skin> skin;
};

// Checks every rule stated above and returns the first violation, naming the element
// ("triangle 3: index 9 out of range (4 vertices)"). Does not touch texture files.
Expected<void> validate_mesh(const MeshData& mesh);

// Checks that `m` is finite, affine (last row 0 0 0 1) and invertible (|det| > 1e-12 relative
// to its scale). `what` names the matrix in the message; a view, so that a valid matrix costs no
// allocation (scenes validate every instance's matrix every frame).
Expected<void> validate_affine(const glm::mat4& m, std::string_view what);

}  // namespace xanim::render
