// SPDX-License-Identifier: MIT
#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/
#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include <embree3/rtcore_quaternion.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "render/cryptomatte.h"
#include "render/internal/scene_internal.h"
#include "render/skinning.h"

namespace xanim::render {
namespace {

glm::mat3 normal_matrix(const glm::mat4& m) {
  return glm::transpose(glm::inverse(glm::mat3(m)));
}

Box transform_box(const Box& b, const glm::mat4& m) {
  Box out;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 corner((i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y,
                           (i & 4) ? b.hi.z : b.lo.z);
    out.extend(glm::vec3(m * glm::vec4(corner, 1.0f)));
  }
  return out;
}

// After an Embree creation step: the device's error, named by `context`, or `failure` when the
// device reported nothing but a handle came back null (`created` false).
Expected<void> check_created(Device& device, std::string_view context, bool created,
                             const char* failure) {
  Expected<void> err = device.take_error(context);
  if (!err.has_value()) return err;
  if (!created) return unexpected(failure);
  return ok();
}

// How far interpolated matrices may stray from quaternion motion's arcs, as a fraction of the
// distance from the mesh's pivot (commit): a rotation of up to about 1.6 degrees per step.
constexpr float kChordTolerance = 1e-4f;

// How far a time step may stray from the matrices interpolated between the steps kept around it
// (coarsest_stride), as a fraction of the mesh's size at that step (the distance from its pivot
// to the farthest corner of its bounds): the chord rule's tolerance.
constexpr float kStepTolerance = kChordTolerance;

// The farthest any point of `box` is moved apart by `a` and `b` (affine: the farthest is a
// corner), and the farthest a corner of `box` lies from `pivot` under `a`.
struct CornerDistances {
  float apart = 0.0f;
  float size = 0.0f;
};
CornerDistances corner_distances(const glm::mat4& a, const glm::mat4& b, const Box& box,
                                 const glm::vec3& pivot) {
  CornerDistances d;
  const glm::vec3 pivot_world(a * glm::vec4(pivot, 1.0f));
  for (int i = 0; i < 8; ++i) {
    const glm::vec4 corner((i & 1) ? box.hi.x : box.lo.x, (i & 2) ? box.hi.y : box.lo.y,
                           (i & 4) ? box.hi.z : box.lo.z, 1.0f);
    const glm::vec3 at_a(a * corner);
    d.apart = std::max(d.apart, glm::length(at_a - glm::vec3(b * corner)));
    d.size = std::max(d.size, glm::length(at_a - pivot_world));
  }
  return d;
}

// Why drop time steps: Embree traces a motion of more than one time segment far more slowly than
// one of a single segment (bench/README.md §7: the pipeline bench's 3 steps at 0.73-0.78x the
// static speed, its first and last alone at 0.85-0.89x), and most rigid motion within a shutter is
// near-linear. The coarsest stride s (a divisor of the N - 1 segments) such that interpolating the
// matrices of steps 0, s, 2s, ... puts every step within kStepTolerance of the mesh's size of where
// it is given; 1 keeps every step. The kept steps are again evenly spaced over the shutter, as
// Embree requires.
unsigned coarsest_stride(std::span<const glm::mat4> steps, const Box& box, const glm::vec3& pivot) {
  const auto segments = static_cast<unsigned>(steps.size() - 1);
  if (box.empty()) return 1;
  for (unsigned stride = segments; stride > 1; --stride) {
    if (segments % stride != 0) continue;
    bool near = true;
    for (unsigned k = 1; k < segments && near; ++k) {
      const unsigned a = k / stride * stride;
      if (a == k) continue;
      const float f = static_cast<float>(k - a) / static_cast<float>(stride);
      const glm::mat4 interpolated = steps[a] + (steps[a + stride] - steps[a]) * f;
      const CornerDistances d = corner_distances(steps[k], interpolated, box, pivot);
      near = d.apart <= kStepTolerance * d.size;
    }
    if (near) return stride;
  }
  return 1;
}

// The matrices of a motion, all equal: the instance stands still through the frame.
bool all_equal(std::span<const glm::mat4> steps) {
  return std::all_of(steps.begin(), steps.end(), [&](const glm::mat4& m) { return m == steps[0]; });
}

// `world_from_object` as Embree's quaternion decomposition T * R * S (rtcore_quaternion.h) about
// the object-space point `pivot`: T the pivot's world position, R a rotation, S upper triangular
// (scale and shear) with the shift that takes the pivot to the origin. Embree interpolates T, S
// and the shift linearly and R by slerp, so the pivot moves in straight lines between steps and
// the mesh turns about it: a mesh spinning about its centre keeps every point on its arc.
// `previous` (null for step 0) is the preceding step's rotation: q and -q are the same rotation,
// and the one nearer the previous step makes slerp take the short way round. The linear part is
// split by Gram-Schmidt (a QR decomposition, R = Q); a mirroring matrix gets a rotation and a
// negative scale_z. Precondition: validate_affine accepted the matrix (so the columns are
// independent).
RTCQuaternionDecomposition decompose(const glm::mat4& world_from_object, const glm::vec3& pivot,
                                     const glm::quat* previous, InstanceRecord::MotionKey& key) {
  glm::quat& rotation = key.rotation;
  const glm::mat3 l(world_from_object);
  const float u00 = glm::length(l[0]);
  const glm::vec3 q0 = l[0] / u00;
  const float u01 = glm::dot(q0, l[1]);
  glm::vec3 v1 = l[1] - u01 * q0;
  const float u11 = glm::length(v1);
  const glm::vec3 q1 = v1 / u11;
  const float u02 = glm::dot(q0, l[2]);
  const float u12 = glm::dot(q1, l[2]);
  const glm::vec3 v2 = l[2] - u02 * q0 - u12 * q1;
  float u22 = glm::length(v2);
  glm::vec3 q2 = v2 / u22;
  if (glm::dot(glm::cross(q0, q1), q2) < 0.0f) {
    q2 = -q2;
    u22 = -u22;
  }
  rotation = glm::normalize(glm::quat_cast(glm::mat3(q0, q1, q2)));
  if (previous != nullptr && glm::dot(*previous, rotation) < 0.0f) rotation = -rotation;
  // S * pivot must be the origin: shift = -U * pivot.
  const glm::vec3 shift(-(u00 * pivot.x + u01 * pivot.y + u02 * pivot.z),
                        -(u11 * pivot.y + u12 * pivot.z), -(u22 * pivot.z));
  const glm::vec3 t = glm::vec3(world_from_object * glm::vec4(pivot, 1.0f));
  // glm is column-major: [column][row].
  key.scale_shear =
      glm::mat3(glm::vec3(u00, 0.0f, 0.0f), glm::vec3(u01, u11, 0.0f), glm::vec3(u02, u12, u22));
  RTCQuaternionDecomposition qd;
  rtcInitQuaternionDecomposition(&qd);
  rtcQuaternionDecompositionSetScale(&qd, u00, u11, u22);
  rtcQuaternionDecompositionSetSkew(&qd, u01, u02, u12);
  rtcQuaternionDecompositionSetShift(&qd, shift.x, shift.y, shift.z);
  rtcQuaternionDecompositionSetQuaternion(&qd, rotation.w, rotation.x, rotation.y, rotation.z);
  rtcQuaternionDecompositionSetTranslation(&qd, t.x, t.y, t.z);
  return qd;
}

// A fixed instance's vertices: the mesh's, placed in world space, into Embree's packed xyz
// vertex buffer.
void place_vertices(const MeshRecord& mesh, const glm::mat4& world_from_object, float* vertices) {
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3 p = glm::vec3(world_from_object * glm::vec4(mesh.positions[i], 1.0f));
    vertices[3 * i] = p.x;
    vertices[3 * i + 1] = p.y;
    vertices[3 * i + 2] = p.z;
  }
}

// A new triangle geometry with the mesh's triangles and vertices: in object space, or placed by
// `world_from_object` when given (a fixed instance). Returns null on Embree failure (the device
// callback has the reason).
RTCGeometry new_triangle_geometry(RTCDevice device, const MeshRecord& mesh,
                                  const glm::mat4* world_from_object = nullptr) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (geom == nullptr) return nullptr;
  // Embree-owned buffers come padded for its 16-byte vertex loads.
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.positions.size()));
  auto* indices = static_cast<uint32_t*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(uint32_t), mesh.triangles.size()));
  if (vertices == nullptr || indices == nullptr) {
    rtcReleaseGeometry(geom);
    return nullptr;
  }
  std::memcpy(indices, mesh.triangles.data(), mesh.triangles.size() * sizeof(glm::uvec3));
  if (world_from_object != nullptr) {
    place_vertices(mesh, *world_from_object, vertices);
  } else {
    std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
  }
  if (mesh.may_be_transparent) {
    // Only see-through meshes pay for a filter call per candidate shadow/AO hit; camera rays
    // handle transparency themselves (no intersect filter). The record outlives the geometry:
    // both belong to the same SceneData.
    rtcSetGeometryUserData(geom, const_cast<MeshRecord*>(&mesh));
    rtcSetGeometryOccludedFilterFunction(geom, transparent_occlusion_filter);
  }
  return geom;
}

// Linear blend skinning of time step `step` of one instance (render/skinning.h) into Embree's
// vertex buffer of that step, which holds packed xyz floats: the layout of glm::vec3. Its normals
// go to the step's part of posed_normals (sized by the caller), its positions extend
// posed_bounds.
void pose_skinned_instance(InstanceRecord& inst, unsigned step, float* vertices) {
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
  const MeshRecord& mesh = *inst.mesh;
  const size_t count = mesh.positions.size();
  const size_t bones = mesh.skin->bone_from_mesh.size();
  const std::span<glm::vec3> posed(reinterpret_cast<glm::vec3*>(vertices), count);
  const std::span<const glm::mat4> world_from_bone(
      inst.world_from_bone.data() + (inst.bone_steps > 1 ? step * bones : 0), bones);
  const glm::mat4& world_from_object = inst.world_from_object_steps.empty()
                                           ? inst.world_from_object
                                           : inst.world_from_object_steps[step];
  const std::span<glm::vec3> normals =
      mesh.normals.empty() ? std::span<glm::vec3>()
                           : std::span<glm::vec3>(inst.posed_normals.data() + step * count, count);
  skin_vertices(*mesh.skin, world_from_bone, world_from_object, mesh.positions, mesh.normals, posed,
                normals);
  for (const glm::vec3& p : posed) inst.posed_bounds.extend(p);
}

}  // namespace

RTCScene Scene::embree_scene() const {
  return data_->committed ? data_->top : nullptr;
}

Sphere Box::bounding_sphere() const {
  if (empty()) return Sphere{glm::vec3(0.0f), 1.0f};
  return Sphere{(lo + hi) * 0.5f, glm::length(hi - lo) * 0.5f};
}

SceneData::~SceneData() {
  for (InstanceRecord& inst : instances) {
    if (inst.rtc_instance) rtcReleaseGeometry(inst.rtc_instance);
    if (inst.skin_geometry) rtcReleaseGeometry(inst.skin_geometry);
    if (inst.skin_scene) rtcReleaseScene(inst.skin_scene);
    if (inst.fixed_geometry) rtcReleaseGeometry(inst.fixed_geometry);
  }
  if (fixed_instance) rtcReleaseGeometry(fixed_instance);
  if (fixed) rtcReleaseScene(fixed);
  for (auto& mesh : meshes) {
    if (mesh->rtc_scene) rtcReleaseScene(mesh->rtc_scene);
  }
  if (top) rtcReleaseScene(top);
}

Scene::Scene(std::unique_ptr<SceneData> data) : data_(std::move(data)) {}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::~Scene() = default;

Expected<Scene> Scene::create(std::shared_ptr<Device> device) {
  if (!device) return unexpected("scene: device is null");
  auto data = std::make_unique<SceneData>();
  data->device = std::move(device);
  data->top = rtcNewScene(data->device->handle());
  Expected<void> s = data->device->take_error("scene: creating the top-level scene");
  if (!s.has_value()) return unexpected(s.error());
  if (data->top == nullptr) return unexpected("scene: cannot create the top-level scene");
  // The top level holds one instance per mesh occurrence and is rebuilt from scratch each
  // frame; a non-dynamic MEDIUM build of a few hundred boxes costs microseconds.
  rtcSetSceneBuildQuality(data->top, RTC_BUILD_QUALITY_MEDIUM);
  return Scene(std::move(data));
}

Expected<MeshId> Scene::add_mesh(const MeshData& mesh, std::vector<std::string>* warnings) {
  Expected<void> valid = validate_mesh(mesh);
  if (!valid.has_value())
    return unexpected(valid.error().with_context("mesh " + std::to_string(data_->meshes.size())));
  auto record = std::make_unique<MeshRecord>();
  record->positions = mesh.positions;
  record->normals = mesh.normals;
  record->uvs = mesh.uvs;
  record->colors = mesh.colors;
  record->triangles = mesh.triangles;
  record->triangle_materials = mesh.triangle_materials;
  if (record->triangle_materials.empty())
    record->triangle_materials.assign(mesh.triangles.size(), 0);
  record->skin = mesh.skin;
  // Bounds in object space, once: an instance's world bounds are this box transformed at commit,
  // cheap enough for every instance every frame.
  for (const glm::vec3& p : mesh.positions) record->object_bounds.extend(p);
  const bool has_uvs = !mesh.uvs.empty();
  for (size_t i = 0; i < mesh.materials.size(); ++i) {
    ShadeMaterial sm;
    sm.material = mesh.materials[i];
    const std::string& path = sm.material.diffuse_texture;
    if (!path.empty()) {
      auto cached = data_->textures.find(path);
      if (cached != data_->textures.end()) {
        sm.texture = cached->second;
      } else {
        Expected<Texture> tex = Texture::load(path);
        if (tex.has_value()) {
          sm.texture = std::make_shared<const Texture>(std::move(tex).value());
        } else if (warnings) {
          warnings->push_back("mesh " + std::to_string(data_->meshes.size()) + " material " +
                              std::to_string(i) + ": " + tex.error().message +
                              "; using the diffuse colour");
        }
        // A failed load is cached too (as null) so it is reported once per scene, not per
        // material that names it.
        data_->textures.emplace(path, sm.texture);
      }
      if (sm.texture && !has_uvs && warnings) {
        warnings->push_back("mesh " + std::to_string(data_->meshes.size()) + " material " +
                            std::to_string(i) + ": texture \"" + path +
                            "\" but the mesh has no uvs; texel (0,0) colours it");
      }
    }
    // Alpha is opacity only where the material blends (render/mesh.h), and then vertex-colour
    // alpha multiplies in too.
    if (sm.material.alpha_blend) {
      record->may_be_transparent |= sm.material.diffuse.a < 1.0f ||
                                    (sm.texture && sm.texture->has_transparency()) ||
                                    std::any_of(mesh.colors.begin(), mesh.colors.end(),
                                                [](const glm::vec4& c) { return c.a < 1.0f; });
    }
    record->materials.push_back(std::move(sm));
  }
  data_->meshes.push_back(std::move(record));
  return static_cast<MeshId>(data_->meshes.size() - 1);
}

namespace {

// Why merge the fixed meshes: rays through instances trace 25-35 % slower than through one flat BVH
// (render-anchors §2c), a price worth paying only for what moves. Meshes that never move are placed
// in world space once, in one HIGH-quality BVH, reached through a single identity instance.
// The fixed group's BVH and its one top-level instance, made with the first fixed instance.
Expected<void> make_fixed_group(SceneData& d) {
  if (d.fixed != nullptr) return ok();
  RTCDevice device = d.device->handle();
  RTCScene fixed = rtcNewScene(device);
  RTCGeometry inst = fixed ? rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE) : nullptr;
  if (inst != nullptr) {
    // Built once per shot and traced by every ray: spend the build on spatial splits.
    rtcSetSceneBuildQuality(fixed, RTC_BUILD_QUALITY_HIGH);
    rtcSetGeometryInstancedScene(inst, fixed);
    const glm::mat4 identity(1.0f);
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, glm::value_ptr(identity));
    rtcAttachGeometryByID(d.top, inst, kFixedGroupId);
  }
  Expected<void> err =
      check_created(*d.device, "instance: creating the fixed meshes' BVH", inst != nullptr,
                    "instance: cannot create the fixed meshes' BVH");
  if (!err.has_value()) {
    if (inst) rtcReleaseGeometry(inst);
    if (fixed) rtcReleaseScene(fixed);
    return err;
  }
  d.fixed = fixed;
  d.fixed_instance = inst;
  return ok();
}

}  // namespace

Expected<InstanceId> Scene::add_instance(MeshId mesh_id, const glm::mat4& world_from_object,
                                         uint32_t id, Placement placement) {
  if (mesh_id >= data_->meshes.size()) {
    return unexpected("instance: unknown mesh " + std::to_string(mesh_id) + " (" +
                      std::to_string(data_->meshes.size()) + " meshes)");
  }
  if (id == kNoInstanceId) return unexpected("instance: id 0xffffffff is reserved");
  Expected<void> s = validate_affine(world_from_object, "instance world_from_object");
  if (!s.has_value()) return unexpected(s.error());
  MeshRecord& mesh = *data_->meshes[mesh_id];
  RTCDevice device = data_->device->handle();
  const auto index = static_cast<uint32_t>(data_->instances.size());
  InstanceRecord rec;
  rec.mesh = &mesh;
  rec.user_id = id;
  rec.world_from_object = world_from_object;
  rec.world_from_object_normals = normal_matrix(world_from_object);
  if (placement == Placement::fixed) {
    if (Expected<void> group = make_fixed_group(*data_); !group.has_value())
      return unexpected(group.error());
    RTCGeometry geom = new_triangle_geometry(device, mesh, &world_from_object);
    if (geom != nullptr) {
      rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
      rtcCommitGeometry(geom);
      // Attached under the instance's own index, so a hit's geomID in the fixed group names the
      // InstanceRecord directly (instance_index).
      rtcAttachGeometryByID(data_->fixed, geom, index);
    }
    Expected<void> err = check_created(*data_->device, "instance: placing a fixed mesh",
                                       geom != nullptr, "instance: cannot place a fixed mesh");
    if (!err.has_value()) {
      if (geom) rtcReleaseGeometry(geom);
      return unexpected(err.error());
    }
    rec.fixed = true;
    rec.fixed_geometry = geom;  // kept to re-place its vertices
    rec.transform_dirty = false;
    data_->fixed_dirty = true;
    data_->instances.push_back(std::move(rec));
    data_->committed = false;
    return index;
  }
  if (mesh.rtc_scene == nullptr) {
    RTCScene proto = rtcNewScene(device);
    RTCGeometry geom = proto ? new_triangle_geometry(device, mesh) : nullptr;
    if (geom != nullptr) {
      // Rigid prototypes are built once and traced for the whole sequence: spend the build
      // time on spatial splits.
      rtcSetSceneBuildQuality(proto, RTC_BUILD_QUALITY_HIGH);
      rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
      rtcCommitGeometry(geom);
      rtcAttachGeometry(proto, geom);
      rtcReleaseGeometry(geom);
    }
    Expected<void> err =
        check_created(*data_->device, "instance: creating the mesh prototype", geom != nullptr,
                      "instance: cannot create the mesh prototype");
    if (!err.has_value()) {
      if (proto) rtcReleaseScene(proto);
      return unexpected(err.error());
    }
    mesh.rtc_scene = proto;
  }
  // A rigid mesh moves by its instance transform alone, so a frame's update is a transform and a
  // commit per instance, not a rebuild (render-anchors §2c, row ii: 0.05 ms against 20-230 ms).
  RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
  if (inst != nullptr) {
    rtcSetGeometryInstancedScene(inst, mesh.rtc_scene);
    rtcAttachGeometryByID(data_->top, inst, top_level_id(index));
  }
  Expected<void> err = check_created(*data_->device, "instance: creating the instance",
                                     inst != nullptr, "instance: cannot create the instance");
  if (!err.has_value()) {
    if (inst) rtcReleaseGeometry(inst);
    return unexpected(err.error());
  }
  rec.rtc_instance = inst;
  data_->instances.push_back(std::move(rec));
  data_->committed = false;
  return index;
}

Expected<InstanceId> Scene::add_skinned_instance(MeshId mesh_id, uint32_t id) {
  if (mesh_id >= data_->meshes.size()) {
    return unexpected("skinned instance: unknown mesh " + std::to_string(mesh_id) + " (" +
                      std::to_string(data_->meshes.size()) + " meshes)");
  }
  if (id == kNoInstanceId) return unexpected("skinned instance: id 0xffffffff is reserved");
  const MeshRecord& mesh = *data_->meshes[mesh_id];
  if (!mesh.skin.has_value()) {
    return unexpected("skinned instance: mesh " + std::to_string(mesh_id) + " has no skin data");
  }
  RTCDevice device = data_->device->handle();
  RTCScene scene = rtcNewScene(device);
  RTCGeometry geom = scene ? new_triangle_geometry(device, mesh) : nullptr;
  RTCGeometry inst = nullptr;
  if (geom != nullptr) {
    // A refit only happens for scene LOW + DYNAMIC with REFIT geometry; any other
    // combination silently rebuilds the BVH on every commit.
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_DYNAMIC);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_LOW);
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_REFIT);
    rtcAttachGeometry(scene, geom);
    // Skinned vertices are posed in world space, yet still sit behind an (identity) instance: every
    // hit then carries its instance in instID[0], the one level Debian's Embree allows
    // (RTC_MAX_INSTANCE_LEVEL_COUNT = 1, render-anchors §4), and the shading finds its record the
    // same way for every kind.
    inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    if (inst) {
      rtcSetGeometryInstancedScene(inst, scene);
      rtcAttachGeometryByID(data_->top, inst,
                            top_level_id(static_cast<uint32_t>(data_->instances.size())));
    }
  }
  Expected<void> err = check_created(*data_->device, "skinned instance: creating the dynamic mesh",
                                     geom != nullptr && inst != nullptr,
                                     "skinned instance: cannot create the dynamic mesh");
  if (!err.has_value()) {
    if (inst) rtcReleaseGeometry(inst);
    if (geom) rtcReleaseGeometry(geom);
    if (scene) rtcReleaseScene(scene);
    return unexpected(err.error());
  }
  InstanceRecord rec;
  rec.mesh = &mesh;
  rec.user_id = id;
  rec.skinned = true;
  rec.rtc_instance = inst;
  rec.skin_scene = scene;
  rec.skin_geometry = geom;
  rec.world_from_bone.reserve(mesh.skin->bone_from_mesh.size());
  for (const glm::mat4& bone_from_mesh : mesh.skin->bone_from_mesh) {
    // Until the first set_bone_matrices, each bone sits at its bind pose (the inverse of its offset
    // matrix), so an unposed skinned mesh renders at its mesh-space positions.
    rec.world_from_bone.push_back(glm::inverse(bone_from_mesh));
  }
  data_->instances.push_back(std::move(rec));
  data_->committed = false;
  return static_cast<InstanceId>(data_->instances.size() - 1);
}

Expected<void> Scene::set_transform(InstanceId instance, const glm::mat4& world_from_object) {
  return set_motion_transforms(instance, std::span<const glm::mat4>(&world_from_object, 1));
}

Expected<void> Scene::set_motion_transforms(InstanceId instance,
                                            std::span<const glm::mat4> world_from_object_steps) {
  if (instance >= data_->instances.size()) {
    return unexpected("set transform: unknown instance " + std::to_string(instance));
  }
  const size_t steps = world_from_object_steps.size();
  if (steps < 1 || steps > static_cast<size_t>(kMaxMotionSteps)) {
    return unexpected("set transform: instance " + std::to_string(instance) + " got " +
                      std::to_string(steps) + " time steps, outside [1, " +
                      std::to_string(kMaxMotionSteps) + "]");
  }
  // The instance's number is spelled out only for an error: this runs for every instance every
  // frame, and must not allocate.
  for (size_t k = 0; k < steps; ++k) {
    Expected<void> s = validate_affine(world_from_object_steps[k], "world_from_object");
    if (!s.has_value()) {
      return unexpected("instance " + std::to_string(instance) +
                        (steps > 1 ? " time step " + std::to_string(k) + " " : " ") +
                        s.error().message);
    }
  }
  InstanceRecord& inst = data_->instances[instance];
  // A motion whose steps are all one matrix is no motion: traced as a static instance, it costs
  // nothing more and renders the static image exactly.
  const bool moves = steps > 1 && !all_equal(world_from_object_steps);
  const glm::mat4& world_from_object = world_from_object_steps[0];
  if (inst.fixed && moves) {
    return unexpected("set transform: instance " + std::to_string(instance) +
                      " is fixed (Placement::fixed) and cannot move within a frame; add it as "
                      "Placement::moving");
  }
  if (inst.skinned) {
    inst.world_from_object = world_from_object;
    if (moves) {
      inst.world_from_object_steps.assign(world_from_object_steps.begin(),
                                          world_from_object_steps.end());
    } else {
      inst.world_from_object_steps.clear();
    }
    inst.pose_dirty = true;
    data_->committed = false;
    return ok();
  }
  // Callers pose every instance every frame; one that stays put must cost nothing (above all a
  // fixed one, whose move rebuilds the merged BVH).
  if (!moves) {
    if (inst.world_from_object_steps.empty() && world_from_object == inst.world_from_object) {
      return ok();
    }
    inst.world_from_object_steps.clear();
  } else {
    if (std::equal(world_from_object_steps.begin(), world_from_object_steps.end(),
                   inst.world_from_object_steps.begin(), inst.world_from_object_steps.end())) {
      return ok();
    }
    inst.world_from_object_steps.assign(world_from_object_steps.begin(),
                                        world_from_object_steps.end());
  }
  inst.world_from_object = world_from_object;
  inst.world_from_object_normals = normal_matrix(world_from_object);
  if (inst.fixed) {
    auto* vertices = static_cast<float*>(
        rtcGetGeometryBufferData(inst.fixed_geometry, RTC_BUFFER_TYPE_VERTEX, 0));
    if (vertices == nullptr) return unexpected("set transform: fixed vertex buffer missing");
    place_vertices(*inst.mesh, world_from_object, vertices);
    rtcUpdateGeometryBuffer(inst.fixed_geometry, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(inst.fixed_geometry);
    data_->fixed_dirty = true;
  } else {
    inst.transform_dirty = true;
  }
  data_->committed = false;
  return data_->device->take_error("set transform");
}

Expected<void> Scene::set_bone_matrices(InstanceId instance,
                                        std::span<const glm::mat4> world_from_bone) {
  if (instance < data_->instances.size() && data_->instances[instance].skinned) {
    const size_t bones = data_->instances[instance].mesh->skin->bone_from_mesh.size();
    if (world_from_bone.size() != bones) {
      return unexpected("set bones: instance " + std::to_string(instance) + " has " +
                        std::to_string(bones) + " bones, got " +
                        std::to_string(world_from_bone.size()) + " matrices");
    }
  }
  return set_motion_bone_matrices(instance, world_from_bone);
}

Expected<void> Scene::set_motion_bone_matrices(InstanceId instance,
                                               std::span<const glm::mat4> world_from_bone) {
  if (instance >= data_->instances.size()) {
    return unexpected("set bones: unknown instance " + std::to_string(instance));
  }
  InstanceRecord& inst = data_->instances[instance];
  if (!inst.skinned) {
    return unexpected("set bones: instance " + std::to_string(instance) + " is not skinned");
  }
  const size_t bones = inst.mesh->skin->bone_from_mesh.size();
  // A mesh whose skin names no bone poses nothing from these matrices: its one (empty) step.
  const size_t steps = bones == 0 ? 1 : world_from_bone.size() / bones;
  if (bones > 0 && (world_from_bone.size() % bones != 0 || steps < 1 ||
                    steps > static_cast<size_t>(kMaxMotionSteps))) {
    return unexpected("set bones: instance " + std::to_string(instance) + " has " +
                      std::to_string(bones) + " bones, got " +
                      std::to_string(world_from_bone.size()) +
                      " matrices, not a whole number of time steps in [1, " +
                      std::to_string(kMaxMotionSteps) + "]");
  }
  for (size_t b = 0; b < world_from_bone.size(); ++b) {
    // Spelled out only for an error: this runs for every skinned instance every frame.
    const auto where = [&] {
      return steps > 1
                 ? "time step " + std::to_string(b / bones) + " bone " + std::to_string(b % bones)
                 : "bone " + std::to_string(b);
    };
    // Singular bone matrices are legal (a bone scaled to zero collapses its vertices), so only
    // finiteness and affinity are checked.
    for (int c = 0; c < 4; ++c) {
      const glm::vec4& col = world_from_bone[b][c];
      if (!std::isfinite(col.x) || !std::isfinite(col.y) || !std::isfinite(col.z) ||
          !std::isfinite(col.w)) {
        return unexpected("set bones: " + where() + " matrix has a non-finite element");
      }
    }
    const glm::mat4& m = world_from_bone[b];
    if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f) {
      return unexpected("set bones: " + where() + " matrix is not affine");
    }
  }
  // Steps that all pose the same are one step: the mesh stands still through the frame.
  bool moves = false;
  for (size_t k = 1; k < steps && !moves; ++k) {
    moves = !std::equal(world_from_bone.begin(), world_from_bone.begin() + bones,
                        world_from_bone.begin() + k * bones);
  }
  const size_t kept = moves ? steps : 1;
  inst.world_from_bone.assign(world_from_bone.begin(), world_from_bone.begin() + kept * bones);
  inst.bone_steps = static_cast<unsigned>(kept);
  inst.pose_dirty = true;
  data_->committed = false;
  return ok();
}

Expected<void> Scene::set_cryptomatte_id(InstanceId instance, uint32_t id_bits) {
  if (instance >= data_->instances.size()) {
    return unexpected("cryptomatte id: unknown instance " + std::to_string(instance));
  }
  const uint32_t exponent = (id_bits >> 23) & 0xffu;
  // Cryptomatte ids travel as float bit patterns (Cryptomatte 1.2.0's uint32_to_float32 never makes
  // these): under the tiles' flush-to-zero a denormal id would equal 0, the "no object" value
  // (cryptomatte.h), and compositors reading floats do not keep infinities and NaNs apart.
  if (id_bits != 0 && (exponent == 0 || exponent == 0xff)) {
    return unexpected("cryptomatte id: " + cryptomatte_hex(id_bits) +
                      " is a zero, denormal, infinite or NaN float, never a Cryptomatte id");
  }
  // Only the renderer's shading reads it: the Embree scene is unchanged, so no commit.
  data_->instances[instance].cryptomatte_id_bits = id_bits;
  return ok();
}

Expected<void> Scene::set_visible(InstanceId instance, bool visible) {
  if (instance >= data_->instances.size()) {
    return unexpected("set visible: unknown instance " + std::to_string(instance));
  }
  InstanceRecord& inst = data_->instances[instance];
  if (inst.visible != visible) {
    inst.visible = visible;
    RTCGeometry geom = inst.fixed ? inst.fixed_geometry : inst.rtc_instance;
    if (visible) {
      rtcEnableGeometry(geom);
    } else {
      // Disabled rather than detached: the instance keeps its slot and index, so showing it again
      // is one flag and instance ids stay stable.
      rtcDisableGeometry(geom);
    }
    if (inst.fixed) data_->fixed_dirty = true;
    data_->committed = false;
  }
  return data_->device->take_error("set visible");
}

Expected<void> Scene::commit() {
  SceneData& d = *data_;
  std::vector<MeshRecord*> to_build;
  for (auto& mesh : d.meshes) {
    if (mesh->rtc_scene != nullptr && !mesh->built) to_build.push_back(mesh.get());
  }
  // Prototype commits are independent, and Embree allows committing different scenes from
  // concurrent TBB tasks; small meshes build far better side by side than one after another.
  tbb::parallel_for(size_t{0}, to_build.size(),
                    [&](size_t i) { rtcCommitScene(to_build[i]->rtc_scene); });
  Expected<void> err = d.device->take_error("commit: building mesh prototypes");
  if (!err.has_value()) return unexpected(err.error());
  for (MeshRecord* mesh : to_build) mesh->built = true;

  if (d.fixed_dirty) {
    rtcCommitScene(d.fixed);
    // An instance is re-committed after the scene it instances changed.
    rtcCommitGeometry(d.fixed_instance);
    err = d.device->take_error("commit: building the fixed meshes' BVH");
    if (!err.has_value()) return unexpected(err.error());
    d.fixed_dirty = false;
  }

  // A skinned instance's transforms and bone matrices must agree on the number of time steps
  // (either may have one): checked before anything changes, so that a failed commit leaves every
  // instance as it was.
  for (size_t i = 0; i < d.instances.size(); ++i) {
    const InstanceRecord& inst = d.instances[i];
    const size_t transform_steps = inst.world_from_object_steps.size();
    if (inst.skinned && inst.pose_dirty && transform_steps > 1 && inst.bone_steps > 1 &&
        transform_steps != inst.bone_steps) {
      return unexpected("commit: skinned instance " + std::to_string(i) + " has " +
                        std::to_string(transform_steps) + " time steps of transforms but " +
                        std::to_string(inst.bone_steps) + " of bone matrices");
    }
  }
  for (InstanceRecord& inst : d.instances) {
    if (inst.skinned && inst.pose_dirty) {
      const MeshRecord& mesh = *inst.mesh;
      const unsigned steps =
          std::max(static_cast<unsigned>(std::max<size_t>(inst.world_from_object_steps.size(), 1)),
                   inst.bone_steps);
      // Deformation blur: one vertex buffer per time step (slot = step), which Embree interpolates
      // linearly. A motion-blurred mesh is rebuilt at each commit (Embree refits only meshes of
      // one step), a cost paid only while it moves within the frame.
      if (steps != inst.embree_steps) {
        rtcSetGeometryTimeStepCount(inst.skin_geometry, steps);
        for (unsigned k = 1; k < steps; ++k) {
          if (rtcSetNewGeometryBuffer(inst.skin_geometry, RTC_BUFFER_TYPE_VERTEX, k,
                                      RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                      mesh.positions.size()) == nullptr) {
            Expected<void> made = d.device->take_error("commit: skinned motion vertex buffers");
            if (!made.has_value()) return unexpected(made.error());
            return unexpected("commit: cannot make a skinned mesh's motion vertex buffers");
          }
        }
        inst.embree_steps = steps;
      }
      if (!mesh.normals.empty()) inst.posed_normals.resize(steps * mesh.positions.size());
      inst.posed_bounds = Box();
      for (unsigned k = 0; k < steps; ++k) {
        auto* vertices = static_cast<float*>(
            rtcGetGeometryBufferData(inst.skin_geometry, RTC_BUFFER_TYPE_VERTEX, k));
        if (vertices == nullptr) return unexpected("commit: skinned vertex buffer missing");
        pose_skinned_instance(inst, k, vertices);
        rtcUpdateGeometryBuffer(inst.skin_geometry, RTC_BUFFER_TYPE_VERTEX, k);
      }
      inst.steps = steps;
      rtcCommitGeometry(inst.skin_geometry);
      rtcCommitScene(inst.skin_scene);
      // The instance must be re-committed after the scene it instances changed.
      inst.transform_dirty = true;
    }
    if (inst.transform_dirty) {
      if (inst.skinned || inst.world_from_object_steps.empty()) {
        const glm::mat4 identity(1.0f);
        const glm::mat4& xfm = inst.skinned ? identity : inst.world_from_object;
        if (!inst.skinned && inst.embree_steps != 1) {
          rtcSetGeometryTimeStepCount(inst.rtc_instance, 1);
          inst.embree_steps = 1;
        }
        // glm's column-major storage is exactly Embree's FLOAT4X4_COLUMN_MAJOR layout.
        rtcSetGeometryTransform(inst.rtc_instance, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR,
                                glm::value_ptr(xfm));
        if (!inst.skinned) inst.steps = 1;
      } else {
        // Quaternion motion (render/scene.h): a spinning mesh blurs along arcs, where interpolated
        // matrices would shrink it towards the chords.
        const std::span<const glm::mat4> given = inst.world_from_object_steps;
        const Box& box = inst.mesh->object_bounds;
        const glm::vec3 pivot = box.empty() ? glm::vec3(0.0f) : (box.lo + box.hi) * 0.5f;
        // Between two steps that turn the mesh by theta, interpolated matrices pull a point at
        // distance r from the pivot in towards the chord by at most r (1 - cos(theta / 2)), and
        // cos(theta / 2) is |q_k . q_k+1|. Where that is below kChordTolerance of the mesh's size
        // at every step, the matrices themselves are interpolated: the same image to that
        // tolerance, and the top-level motion BVH builds without Embree's bounds of slerped
        // motion (measured: 0.5 ms against 14-21 ms a frame for the pipeline bench's 64 meshes).
        // Interpolated matrices may then also skip the steps they pass close by (coarsest_stride);
        // quaternion motion keeps every step, whose rotations its slerps need.
        unsigned stride = coarsest_stride(given, box, pivot);
        bool arcs_matter = false;
        unsigned steps = 0;
        for (;;) {
          steps = static_cast<unsigned>((given.size() - 1) / stride + 1);
          inst.motion_keys.resize(steps);
          inst.motion_decompositions.resize(steps);
          arcs_matter = false;
          for (unsigned k = 0; k < steps; ++k) {
            inst.motion_decompositions[k] =
                decompose(given[k * stride], pivot,
                          k > 0 ? &inst.motion_keys[k - 1].rotation : nullptr, inst.motion_keys[k]);
            inst.motion_keys[k].linear = glm::mat3(given[k * stride]);
            arcs_matter |=
                k > 0 && std::fabs(glm::dot(inst.motion_keys[k - 1].rotation,
                                            inst.motion_keys[k].rotation)) < 1.0f - kChordTolerance;
          }
          if (!arcs_matter || stride == 1) break;
          stride = 1;
        }
        if (steps != inst.embree_steps) {
          rtcSetGeometryTimeStepCount(inst.rtc_instance, steps);
          inst.embree_steps = steps;
        }
        for (unsigned k = 0; k < steps; ++k) {
          if (arcs_matter) {
            rtcSetGeometryTransformQuaternion(inst.rtc_instance, k, &inst.motion_decompositions[k]);
          } else {
            rtcSetGeometryTransform(inst.rtc_instance, k, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR,
                                    glm::value_ptr(given[k * stride]));
          }
        }
        inst.slerps = arcs_matter;
        inst.steps = steps;
      }
      rtcCommitGeometry(inst.rtc_instance);
    }
    inst.pose_dirty = false;
    inst.transform_dirty = false;
  }
  // One check for the whole loop: a context string per instance per frame would allocate on
  // the per-frame path, and Embree's message names what failed.
  err = d.device->take_error("commit: updating instances");
  if (!err.has_value()) return unexpected(err.error());
  rtcCommitScene(d.top);
  err = d.device->take_error("commit: top-level scene");
  if (!err.has_value()) return unexpected(err.error());

  d.world_bounds = Box();
  d.has_motion = false;
  for (const InstanceRecord& inst : d.instances) {
    // Hidden instances take no part in the bounds, which set the ray offset and the default AO
    // distance (renderer.cpp): hiding a far-away object must not change how the rest is lit.
    if (!inst.visible) continue;
    d.has_motion |= inst.steps > 1;
    if (inst.skinned) {
      d.world_bounds.extend(inst.posed_bounds);
    } else if (inst.world_from_object_steps.empty()) {
      d.world_bounds.extend(transform_box(inst.mesh->object_bounds, inst.world_from_object));
    } else {
      for (const glm::mat4& m : inst.world_from_object_steps) {
        d.world_bounds.extend(transform_box(inst.mesh->object_bounds, m));
      }
    }
  }
  d.committed = true;
  return ok();
}

bool Scene::committed() const {
  return data_->committed;
}
bool Scene::has_motion() const {
  return data_->has_motion;
}
Box Scene::world_bounds() const {
  return data_->world_bounds;
}
size_t Scene::mesh_count() const {
  return data_->meshes.size();
}
size_t Scene::instance_count() const {
  return data_->instances.size();
}

}  // namespace xanim::render
