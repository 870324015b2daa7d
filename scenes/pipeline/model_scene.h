// SPDX-License-Identifier: MIT
//
// Model → render conversion: a loaded .X Model becomes render/ meshes, materials and skins
// (ConvertModel, once), which become an Embree scene of one instance per mesh (ModelScene,
// once), posed every frame from the hierarchy's world matrices (ModelScene::Pose).
//
// Spaces: the .X file's world is D3D's left-handed space with +Y up, which is render/'s world,
// so no axis is flipped anywhere. Matrices are GLM column-vector matrices named
// `<to>_from_<from>`; the hierarchy's are double, render/'s float.
//
// What the conversion decides:
// - Geometry: each mesh's fan triangles (Model::Mesh::triangles); a render vertex per distinct
//   (position, normal) pair of the triangles' corners, since .X normals are per corner and
//   render/ normals per vertex. Texture coordinates come from the first set with at least two
//   components (per position, as in the file). Zero or non-finite normals are replaced by the
//   flat normal of the first triangle using the vertex (anim::xfile::is_unusable_normal, the
//   loader's own test: the loader reports them, so that `xanim info` says what `render` does).
// - Materials: Material::face_color → diffuse RGB and opacity (clamped to [0, 1]), specular,
//   power, emissive (negative values clamped to 0). The diffuse texture is the first
//   TextureFilename, else the first effect texture parameter (anim::xfile::material_texture),
//   as the loader found it on disk (Model::textures: the model's folder, then the
//   LoadOptions::texture_paths folders; anim/xfile/file_checks.h). A texture not found — the
//   loader's WarningKind::texture warning — leaves the colour alone; so does a model whose
//   textures were never looked up. A mesh without a material list uses render/'s default
//   material (grey 0.8).
// - Alpha is opacity only with ConvertOptions::alpha_blend (render::Material::alpha_blend):
//   Direct3D 9 draws with alpha blending off unless the application turns it on, so by default
//   material, texture and vertex-colour alpha change nothing, as in a D3D9 application with
//   default render states. When every material the model's triangles use has alpha 0, the
//   loader says so (anim/xfile/file_checks.h: WarningKind::transparent, one list with `info`).
// - Vertex colours (MeshVertexColors, per position; unlisted ones white) become render/'s
//   per-vertex colours, which multiply the material's diffuse colour and opacity (render/mesh.h);
//   every render vertex split from a position gets that position's colour. Non-finite values
//   become 1, negative ones 0, alpha above 1 is 1 (the loader reports them). A list that is all
//   opaque white is dropped.
// - Skin: one render bone per SkinWeights, weights used as given (non-finite or negative
//   weights become 0; the loader reports them). A bone whose frame does not exist keeps its bind
//   pose relative to the mesh's frame (world_from_bone = world_from_mesh_frame ·
//   inverse(bone_from_mesh); the loader reports the bone). A skinned mesh with a singular offset
//   matrix is rendered rigidly (reported here: the test is render/'s).
// - Meshes with no triangle are skipped (the loader reports them); the instance id (the id AOV)
//   is the index of the frame the mesh hangs from.
// - What concerns the file itself is the loader's to report (Model::warnings, the one list
//   `xanim info`, `render` and the page show); the warnings here are the renderer's own.
// - Cryptomatte names (the CryptoObject layer, ConvertedMesh::cryptomatte_name): the full path
//   of the frame the mesh hangs from, names from the root down joined by '/' ("Body/Arm/Hand";
//   render::frame_paths); meshes of the same frame share a matte. A mesh whose frame path names
//   nothing ("" or only '/': a mesh written outside any frame, which hangs from the unnamed
//   top-level frame, or one inside unnamed frames only) is named after itself: its own name,
//   else "mesh<N>" with N its index in Model::meshes (from 0: meshes inside frames first, then
//   those outside; the "#N" of the messages); a name some other mesh already has (a frame path,
//   or an earlier such mesh's name) gets "_2", "_3", ... until it is unique. So such a mesh
//   always has a matte of its own, and the names depend only on the file: the same in every
//   frame and every render.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "anim/math.h"
#include "anim/xfile/model.h"
#include "base/expected.h"
#include "render/cryptomatte.h"
#include "render/device.h"
#include "render/mesh.h"
#include "render/scene.h"

namespace xanim::scenes::pipeline {

// One model mesh ready for the renderer.
struct ConvertedMesh {
  std::size_t model_mesh = 0;  // index into Model::meshes
  std::string label;           // "mesh 'Name' (#3)" for messages
  std::size_t frame = 0;       // hierarchy frame the mesh hangs from
  // The name of its matte in the CryptoObject layer (see above); "" leaves it out of the mattes
  // (convert_model never does).
  std::string cryptomatte_name;
  render::MeshData data;  // data.skin is set for skinned meshes
  // Skinned meshes: per render bone, the hierarchy frame whose world matrix is world_from_bone,
  // or anim::kNoFrame for a bone that names no frame (see above), and the bone's bind pose
  // (inverse of bone_from_mesh) used for such bones.
  std::vector<std::size_t> bone_frames;
  std::vector<glm::mat4> mesh_from_bone;
  render::Box object_box;  // bounds of data.positions in object space
};

struct ConvertedModel {
  std::vector<ConvertedMesh> meshes;
  std::size_t frame_count = 0;  // the hierarchy's size (for Pose's input)
  // Per hierarchy frame, its full path (the Cryptomatte name of the meshes it owns, when it
  // names something).
  std::vector<std::string> frame_paths;
  // Per hierarchy frame: true when no animation of any set on the model's controller names it
  // or one of its ancestors, so its world matrix is the same at every time. ModelScene places
  // the rigid meshes of such frames with render::Placement::fixed (one merged BVH, no
  // instancing cost); the others are instanced. Empty: every frame may move.
  std::vector<bool> fixed_frames;
};

struct ConvertOptions {
  // Direct3D 9's D3DRS_ALPHABLENDENABLE for every material of the model (the CLI's
  // --alpha-blend): false, D3D9's default, draws them opaque whatever their alpha; true makes
  // diffuse, texture and vertex-colour alpha opacity (render::Material::alpha_blend). Textures
  // arrive resolved (Model::textures, looked up by the loader with the CLI's --texture-path
  // folders).
  bool alpha_blend = false;
};

// Converts every mesh of `model`. The renderer's own warnings (a singular skin offset matrix, a
// face material index out of range in a model built by hand) are appended to `*warnings` (when
// non-null), each naming the model and the mesh. Errors: a mesh render/ rejects after conversion
// (the message names the mesh and the element).
Expected<ConvertedModel> convert_model(const anim::xfile::Model& model,
                                       const ConvertOptions& options,
                                       std::vector<std::string>* warnings = nullptr);

// Per skinned mesh bone: world_from_bone from the frames' world matrices (see above). `frame`
// is the mesh's frame; `world_from_bone` is resized to bone_frames.size().
void world_from_bones(std::size_t frame, std::span<const std::size_t> bone_frames,
                      std::span<const glm::mat4> mesh_from_bone,
                      std::span<const anim::Mat4> world_from_local,
                      std::vector<glm::mat4>& world_from_bone);

// A skinned mesh's vertices in world space for this pose, through the renderer's own skinning
// (exactly what is rendered). Contract: `mesh.data.skin` is set. `world_from_bone` and `posed`
// are scratch the caller reuses across calls; the result views `posed`.
std::span<const glm::vec3> skinned_world_positions(const ConvertedMesh& mesh,
                                                   std::span<const anim::Mat4> world_from_local,
                                                   std::vector<glm::mat4>& world_from_bone,
                                                   std::vector<glm::vec3>& posed);

// World bounds of the posed model without Embree (the camera's framing pass): the transformed
// object box of rigid meshes (conservative), the exactly skinned vertices of skinned meshes.
// `world_from_local` holds one matrix per hierarchy frame. Meshes whose matrix is singular are
// invisible (see ModelScene::Pose) and not counted. Empty when nothing is visible.
render::Box posed_bounds(const ConvertedModel& model, std::span<const anim::Mat4> world_from_local);

// The Embree scene of a converted model: every mesh built once as its own prototype, placed as
// one instance, except the rigid meshes of fixed frames (ConvertedModel::fixed_frames), which
// go into one merged world-space BVH at the first Pose; Pose moves instances and re-skins
// skinned meshes, then commits (which rebuilds only the top level, and refits skinned meshes).
class ModelScene {
 public:
  // Adds every mesh of `model` to a new scene (what the scene needs is copied: `model` may be
  // freed afterwards). Texture load failures are warnings (appended to `*warnings`). Errors
  // name the mesh. Every BVH is built here (the scene is committed once: skinned meshes in the
  // bind pose, rigid ones at identity placements, except that fixed meshes are placed by
  // `world_from_local` when it holds a matrix per hierarchy frame, e.g. any pose of the model:
  // theirs is the same in every pose). Pose then only updates; a fixed mesh created at identity
  // moves at the first Pose, which rebuilds the merged BVH once.
  static Expected<ModelScene> create(std::shared_ptr<render::Device> device,
                                     const ConvertedModel& model,
                                     std::vector<std::string>* warnings = nullptr,
                                     std::span<const anim::Mat4> world_from_local = {});

  // The CryptoObject layer: every instance's name (ConvertedMesh::cryptomatte_name) with its
  // id, which the scene's instances carry (render::Scene::set_cryptomatte_id). What the EXR
  // writer needs for the Cryptomatte channels and manifest (render::ExrOptions::cryptomatte).
  const std::shared_ptr<const render::CryptomatteLayer>& cryptomatte_layer() const {
    return cryptomatte_;
  }

  // Places every instance for one pose and commits. `world_from_local` holds one matrix per
  // hierarchy frame (FrameHierarchy::compute_world_from_local). A rigid mesh whose matrix is
  // singular (an animated zero scale) is hidden for this pose; a non-finite matrix is an error
  // naming the frame. A skinned mesh whose own frame matrix is singular keeps the last valid
  // one for its unweighted vertices.
  Expected<void> pose(std::span<const anim::Mat4> world_from_local);

  // Motion blur: places every instance for `steps` poses over the shutter interval and commits.
  // `world_from_local` holds steps × (hierarchy size) matrices, step-major (step i's pose at
  // i · size); steps in [1, kMaxMotionSteps]; 1 is pose(). A rigid mesh gets one transform per
  // step (render::Scene::set_motion_transforms: it blurs along the interpolated motion), a
  // skinned mesh one bone palette per step (one posed vertex buffer each); a mesh whose
  // matrices are the same at every step, and every mesh of a fixed frame, keeps one, so what
  // stands still costs nothing. A step whose matrix cannot be rendered (an animated zero scale)
  // takes the nearest renderable step's; a rigid mesh with no renderable step is hidden. A
  // non-finite matrix is an error naming the frame and the step. After set-up, never allocates.
  Expected<void> pose_steps(std::span<const anim::Mat4> world_from_local, std::size_t steps);

  const render::Scene& scene() const { return scene_; }
  render::Scene& scene() { return scene_; }

 private:
  struct Placed {
    std::size_t frame = 0;
    std::vector<std::size_t> bone_frames;  // empty for rigid meshes
    std::vector<glm::mat4> mesh_from_bone;
    render::InstanceId instance = 0;
    bool skinned = false;
    bool fixed = false;
    bool visible = true;
  };
  explicit ModelScene(render::Scene scene) : scene_(std::move(scene)) {}

  render::Scene scene_;
  std::shared_ptr<const render::CryptomatteLayer> cryptomatte_;
  std::vector<Placed> placed_;
  std::vector<glm::mat4> bones_;  // scratch
  // pose_steps' scratch: per step, a mesh's matrix and whether it is renderable.
  std::vector<glm::mat4> step_matrices_;
  std::vector<glm::mat4> scratch_bones_;  // one step's palette
  std::vector<std::uint8_t> step_renderable_;
  std::size_t frame_count_ = 0;
};

// The float matrix render/ takes for a double hierarchy matrix. The bottom row is set to exactly
// 0 0 0 1: world matrices are affine in D3D, and files round it (e.g. 1e-8 instead of 0).
inline glm::mat4 to_render(const anim::Mat4& m) {
  glm::mat4 out(m);
  out[0][3] = out[1][3] = out[2][3] = 0.0f;
  out[3][3] = 1.0f;
  return out;
}

// True when `m` is finite, affine and invertible enough for render/ (ValidateAffine).
bool is_renderable_affine(const glm::mat4& m);

}  // namespace xanim::scenes::pipeline
