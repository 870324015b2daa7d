// SPDX-License-Identifier: MIT
#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/
#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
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

// Linear blend skinning of one instance (render/skinning.h) into Embree's vertex buffer, which
// holds packed xyz floats: the layout of glm::vec3.
void pose_skinned_instance(InstanceRecord& inst, float* vertices) {
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
  const MeshRecord& mesh = *inst.mesh;
  const size_t count = mesh.positions.size();
  if (!mesh.normals.empty()) inst.posed_normals.resize(count);
  const std::span<glm::vec3> posed(reinterpret_cast<glm::vec3*>(vertices), count);
  skin_vertices(*mesh.skin, inst.world_from_bone, inst.world_from_object, mesh.positions,
                mesh.normals, posed, inst.posed_normals);
  inst.posed_bounds = Box();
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
  if (instance >= data_->instances.size()) {
    return unexpected("set transform: unknown instance " + std::to_string(instance));
  }
  // The instance's number is spelled out only for an error: this runs for every instance every
  // frame, and must not allocate.
  Expected<void> s = validate_affine(world_from_object, "world_from_object");
  if (!s.has_value()) {
    return unexpected("instance " + std::to_string(instance) + " " + s.error().message);
  }
  InstanceRecord& inst = data_->instances[instance];
  if (inst.skinned) {
    inst.world_from_object = world_from_object;
    inst.pose_dirty = true;
    data_->committed = false;
    return ok();
  }
  // Callers pose every instance every frame; one that stays put must cost nothing (above all a
  // fixed one, whose move rebuilds the merged BVH).
  if (world_from_object == inst.world_from_object) return ok();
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
  if (instance >= data_->instances.size()) {
    return unexpected("set bones: unknown instance " + std::to_string(instance));
  }
  InstanceRecord& inst = data_->instances[instance];
  if (!inst.skinned) {
    return unexpected("set bones: instance " + std::to_string(instance) + " is not skinned");
  }
  const size_t bones = inst.mesh->skin->bone_from_mesh.size();
  if (world_from_bone.size() != bones) {
    return unexpected("set bones: instance " + std::to_string(instance) + " has " +
                      std::to_string(bones) + " bones, got " +
                      std::to_string(world_from_bone.size()) + " matrices");
  }
  for (size_t b = 0; b < bones; ++b) {
    // Singular bone matrices are legal (a bone scaled to zero collapses its vertices), so only
    // finiteness and affinity are checked.
    for (int c = 0; c < 4; ++c) {
      const glm::vec4& col = world_from_bone[b][c];
      if (!std::isfinite(col.x) || !std::isfinite(col.y) || !std::isfinite(col.z) ||
          !std::isfinite(col.w)) {
        return unexpected("set bones: bone " + std::to_string(b) +
                          " matrix has a non-finite element");
      }
    }
    const glm::mat4& m = world_from_bone[b];
    if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f) {
      return unexpected("set bones: bone " + std::to_string(b) + " matrix is not affine");
    }
  }
  inst.world_from_bone.assign(world_from_bone.begin(), world_from_bone.end());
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

  for (InstanceRecord& inst : d.instances) {
    if (inst.skinned && inst.pose_dirty) {
      auto* vertices = static_cast<float*>(
          rtcGetGeometryBufferData(inst.skin_geometry, RTC_BUFFER_TYPE_VERTEX, 0));
      if (vertices == nullptr) return unexpected("commit: skinned vertex buffer missing");
      pose_skinned_instance(inst, vertices);
      rtcUpdateGeometryBuffer(inst.skin_geometry, RTC_BUFFER_TYPE_VERTEX, 0);
      rtcCommitGeometry(inst.skin_geometry);
      rtcCommitScene(inst.skin_scene);
      // The instance must be re-committed after the scene it instances changed.
      inst.transform_dirty = true;
    }
    if (inst.transform_dirty) {
      const glm::mat4 identity(1.0f);
      const glm::mat4& xfm = inst.skinned ? identity : inst.world_from_object;
      // glm's column-major storage is exactly Embree's FLOAT4X4_COLUMN_MAJOR layout.
      rtcSetGeometryTransform(inst.rtc_instance, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR,
                              glm::value_ptr(xfm));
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
  for (const InstanceRecord& inst : d.instances) {
    // Hidden instances take no part in the bounds, which set the ray offset and the default AO
    // distance (renderer.cpp): hiding a far-away object must not change how the rest is lit.
    if (!inst.visible) continue;
    d.world_bounds.extend(inst.skinned
                              ? inst.posed_bounds
                              : transform_box(inst.mesh->object_bounds, inst.world_from_object));
  }
  d.committed = true;
  return ok();
}

bool Scene::committed() const {
  return data_->committed;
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
