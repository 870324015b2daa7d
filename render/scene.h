// SPDX-License-Identifier: MIT
// A renderable scene: meshes built once, placed per frame as instances.
//
// Model: every mesh added with AddMesh is a prototype. A rigid instance places a prototype in
// the world with a `world_from_object` matrix (GLM column-vector convention, p_world =
// world_from_object * p_object; any invertible affine matrix, including mirrors). A skinned
// instance owns a private copy of a skinned prototype's vertices, posed every frame by linear
// blend skinning from `world_from_bone` matrices.
//
// Per frame the caller changes transforms, bone matrices and visibility, then calls commit().
// Commit builds each rigid prototype the first time it is used (Embree HIGH quality, in
// parallel), refits skinned meshes whose pose changed (a dynamic scene with REFIT geometry,
// so the BVH topology from the first pose is kept), and rebuilds only the small top-level
// scene of instances. Rendering requires a committed scene.
//
// Embree's single level of instancing means the caller flattens any hierarchy: pass each
// instance's final world matrix, not a parent-relative one.
//
// Motion blur: an instance's pose during a frame may be given as N time steps (set_motion_*),
// evenly spaced over the frame's shutter interval: step 0 at ray time 0 (the shutter opens),
// step N - 1 at ray time 1 (it closes), step k at k / (N - 1). RenderSettings::shutter_open and
// shutter_close (render/renderer.h) pick the camera rays' times inside that span, and a render
// with one camera per step (render()'s span overload) blurs the camera too. N is per instance,
// in [1, kMaxMotionSteps] (base/limits.h); N = 1, the default and what set_transform and
// set_bone_matrices give, is an instance that stands still through the frame, traced exactly as
// without motion blur: a scene whose instances all have one step renders today's image, bit
// for bit, whatever the shutter.
//   - Rigid instances (Placement::moving) move with Embree's quaternion motion: each step's
//     matrix is split, about the centre of the mesh's bounds, into a translation of that centre,
//     a rotation (a quaternion) and a scale/shear (a negative determinant goes into the scale),
//     and each part is interpolated piecewise linearly between neighbouring steps, the rotation
//     by slerp. A mesh spinning about its centre therefore blurs along exact arcs, not chords;
//     the centre itself moves in straight segments between steps, so a mesh orbiting a distant
//     pivot follows the arc through its N step positions (more steps for fast orbits). An
//     instance that turns by less than about 1.6 degrees between every two steps is moved by
//     interpolated matrices instead, which stray from those arcs by at most 1e-4 of the
//     distance from the centre (and cost Embree far less to bound: render/scene.cpp). Such an
//     instance is also traced through fewer steps where the steps in between lie within 1e-4 of
//     the mesh's size (centre to farthest corner of its bounds) of the matrices interpolated
//     from the steps kept: every s-th step, s the largest divisor of N - 1 that allows it (three
//     steps on a near-straight path trace as their two ends), because Embree traces a motion of
//     one time segment far faster than one of several (bench/README.md §7).
//   - Skinned instances get one posed vertex buffer per step (Embree interpolates the vertices
//     linearly between steps; the shading normals are interpolated the same way).
//   - Fixed instances (Placement::fixed) never move within a frame: every step must be the same
//     matrix.
// Shading at a hit uses the instance's pose at that ray's time (normals from the interpolated
// transform), and shadow and AO rays take their camera ray's time.
//
// Thread safety: a Scene may be rendered from many threads at once (Render does that), but
// must not be modified or committed while a render is running. Move-only.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "base/expected.h"
#include "base/limits.h"
#include "render/camera.h"
#include "render/device.h"
#include "render/framebuffer.h"
#include "render/mesh.h"

namespace xanim::render {

using MeshId = uint32_t;
using InstanceId = uint32_t;

// An axis-aligned box; empty when lo > hi in any axis (the default).
struct Box {
  glm::vec3 lo{std::numeric_limits<float>::infinity()};
  glm::vec3 hi{-std::numeric_limits<float>::infinity()};

  bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void extend(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void extend(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  // The sphere through the box corners; the unit sphere at the origin for an empty box.
  Sphere bounding_sphere() const;
};

struct SceneData;  // internal, see render/internal/scene_internal.h

// How a rigid instance is traced: a hint about how often its transform changes, which decides
// the cost of tracing and of moving it, never the image (up to float rounding: a fixed mesh's
// vertices are placed in world space before tracing, a moving one's rays are taken to object
// space).
enum class Placement {
  // An Embree instance of the mesh's prototype BVH: moving it costs a top-level rebuild.
  moving,
  // Its triangles are placed in world space into one flat BVH shared by every fixed instance
  // of the scene (built with Embree's HIGH quality), which is traced without the instancing
  // cost (25-35 % of tracing time through per-mesh instances). A set_transform to a different
  // matrix, or a set_visible change, re-places it and rebuilds that whole BVH at the next
  // commit: correct, but slow if done every frame. For meshes that stay put over the shot.
  fixed,
};

class Scene {
 public:
  // `device` must be non-null; the scene keeps it alive.
  static Expected<Scene> create(std::shared_ptr<Device> device);

  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  ~Scene();

  // Validates `mesh` (see ValidateMesh) and stores a copy. Diffuse textures are loaded here,
  // once per distinct path for the whole scene; a texture that fails to load is not an error:
  // its message is appended to `*warnings` (when non-null) and the material's diffuse colour
  // is used alone.
  Expected<MeshId> add_mesh(const MeshData& mesh, std::vector<std::string>* warnings = nullptr);

  // Places mesh `mesh` rigidly. `id` is reported in the id AOV for this instance's pixels (any
  // value but kNoInstanceId, e.g. the index of the .X frame the mesh hangs from). `placement`
  // says how the instance is traced (Placement); it never changes what is seen. Errors for an
  // unknown mesh, a reserved id, or a matrix that ValidateAffine rejects.
  Expected<InstanceId> add_instance(MeshId mesh, const glm::mat4& world_from_object, uint32_t id,
                                    Placement placement = Placement::moving);

  // The Cryptomatte id of `instance`'s pixels (Framebuffer::cryptomatte): the bits a
  // CryptomatteLayer::add returned for its name (so the EXR's manifest can name it), or 0 to
  // leave the instance out of the mattes (the default). Errors for an unknown instance or bits
  // that are no Cryptomatte id (cryptomatte_id_bits never returns an exponent of 0 or 255).
  // Needs no commit.
  Expected<void> set_cryptomatte_id(InstanceId instance, uint32_t id_bits);

  // Creates a skinned occurrence of `mesh`, which must have skin data. Until SetBoneMatrices
  // is called it shows the bind pose (world_from_bone = inverse(bone_from_mesh)) placed by an
  // identity world_from_object.
  Expected<InstanceId> add_skinned_instance(MeshId mesh, uint32_t id);

  // Rigid instances: the new world_from_object (the same matrix again is no change at all).
  // Skinned instances: the matrix applied to vertices with no bone weight. Validated like
  // AddInstance. One time step: set_motion_transforms with this one matrix.
  Expected<void> set_transform(InstanceId instance, const glm::mat4& world_from_object);

  // Motion blur: `world_from_object` holds the instance's matrix at each of N time steps over
  // the shutter interval (see the top of this header), N = size() in [1, kMaxMotionSteps];
  // each is validated like add_instance's. The span is copied. The same matrices again are no
  // change at all; N = 1 is set_transform. Skinned instances: the matrix of vertices with no
  // bone weight per step; N must then be 1 or the bone matrices' step count (checked by
  // commit). Fixed instances: an error unless all N matrices are equal.
  Expected<void> set_motion_transforms(InstanceId instance,
                                       std::span<const glm::mat4> world_from_object);

  // Skinned instances only: one finite affine matrix per bone of the mesh (exactly
  // bone_from_mesh.size() of them), mapping bone space to world space (D3DX's "combined"
  // frame matrix). The span is copied. One time step: set_motion_bone_matrices with these.
  Expected<void> set_bone_matrices(InstanceId instance, std::span<const glm::mat4> world_from_bone);

  // Motion blur, skinned instances only: the bone matrices of N time steps, step-major (bone b
  // of step k at k * bones + b, bones = bone_from_mesh.size()), N = size() / bones in
  // [1, kMaxMotionSteps]; each matrix is checked like set_bone_matrices'. The span is copied.
  // The instance gets one posed vertex buffer per step at the next commit.
  Expected<void> set_motion_bone_matrices(InstanceId instance,
                                          std::span<const glm::mat4> world_from_bone);

  // Hidden instances are neither seen nor cast shadows. Instances start visible.
  Expected<void> set_visible(InstanceId instance, bool visible);

  // Makes all changes since the previous Commit visible to Render. Errors carry Embree's
  // message (e.g. out of memory), or name a skinned instance whose transforms and bone
  // matrices disagree on the number of time steps. After an error the scene stays uncommitted.
  Expected<void> commit();

  // True when nothing changed since the last successful Commit.
  bool committed() const;

  // World-space bounds of the visible instances at the last Commit, over all their time steps:
  // exact for skinned instances' steps, the transformed object box (conservative) for rigid
  // ones' (the interpolated poses between steps may reach slightly beyond it). Empty when
  // nothing is visible.
  Box world_bounds() const;

  // Whether some visible instance has more than one time step at the last Commit.
  bool has_motion() const;

  size_t mesh_count() const;
  size_t instance_count() const;

  // The top-level Embree scene of the last commit, for code that traces it directly (the
  // pipeline benchmark's bare-Embree baseline). Owned by the Scene; valid until the next
  // change, move or destruction; null while there are uncommitted changes. Never modify it.
  // Meshes that can be see-through carry an occlusion filter that only render() drives: a
  // direct rtcOccluded query sees them as opaque.
  RTCScene embree_scene() const;

  // For the renderer's internals; not part of the stable API.
  const SceneData& data() const { return *data_; }

 private:
  explicit Scene(std::unique_ptr<SceneData> data);
  std::unique_ptr<SceneData> data_;
};

}  // namespace xanim::render
