// SPDX-License-Identifier: MIT
#include "scenes/pipeline/model_scene.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <system_error>
#include <unordered_map>
#include <unordered_set>

#include "anim/xfile/file_checks.h"
#include "render/skinning.h"

namespace xanim::scenes::pipeline {
namespace {

using anim::xfile::Model;

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::vec3 clamp_colour(const anim::Vec3& c) {
  // render/ accepts values above 1 (over-bright materials exist in real files) but no negative
  // or non-finite ones.
  glm::vec3 out(c);
  for (int i = 0; i < 3; ++i) out[i] = std::isfinite(out[i]) ? std::max(out[i], 0.0f) : 0.0f;
  return out;
}

std::string mesh_label(const Model& model, std::size_t index) {
  const std::string& name = model.meshes[index].name;
  return "mesh " + (name.empty() ? std::string("(unnamed)") : "'" + name + "'") + " (#" +
         std::to_string(index) + ")";
}

// The texture a material shows (anim::xfile::material_texture) as the loader found it on disk
// (Model::textures, file_checks.h), or "": none named, or not found, which the loader reported.
std::string resolve_texture(const Model& model, const anim::xfile::Material& material) {
  const std::string name = anim::xfile::material_texture(material);
  return name.empty() ? std::string() : anim::xfile::found_texture(model, name).string();
}

render::Material convert_material(const Model& model, const anim::xfile::Material& m,
                                  const ConvertOptions& options) {
  render::Material out;
  const glm::vec3 rgb = clamp_colour(anim::Vec3(m.face_color));
  const double a = std::isfinite(m.face_color.a) ? std::clamp(m.face_color.a, 0.0, 1.0) : 1.0;
  out.diffuse = glm::vec4(rgb, static_cast<float>(a));
  out.specular = clamp_colour(m.specular);
  out.power = std::isfinite(m.power) ? static_cast<float>(std::max(m.power, 0.0)) : 0.0f;
  out.emissive = clamp_colour(m.emissive);
  out.alpha_blend = options.alpha_blend;
  out.diffuse_texture = resolve_texture(model, m);
  return out;
}

glm::vec3 flat_normal(const std::vector<glm::vec3>& p, const glm::uvec3& t) {
  const glm::vec3 n = glm::cross(p[t.y] - p[t.x], p[t.z] - p[t.x]);
  const float len = glm::length(n);
  return len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0.0f, 1.0f, 0.0f);
}

Expected<ConvertedMesh> convert_mesh(const Model& model, std::size_t index,
                                     const std::vector<render::Material>& model_materials,
                                     std::vector<std::string>* warnings) {
  const anim::xfile::Mesh& mesh = model.meshes[index];
  const std::string where = model.source_name + ": " + mesh_label(model, index);
  ConvertedMesh out;
  out.model_mesh = index;
  out.label = mesh_label(model, index);
  out.frame = mesh.frame;
  render::MeshData& data = out.data;

  const bool has_normals = !mesh.normals.empty();
  const anim::xfile::TexcoordSet* uv_set = nullptr;
  for (const anim::xfile::TexcoordSet& set : mesh.texcoord_sets) {
    if (set.dimension >= 2 && set.values.size() >= mesh.positions.size() * set.dimension) {
      uv_set = &set;
      break;
    }
  }

  // Vertex colours are per position (MeshVertexColors indexes positions), like the uvs, so every
  // render vertex split from a position carries that position's colour. A mesh whose colours are
  // all opaque white passes none: it renders exactly as without the list.
  std::vector<glm::vec4> colours;
  if (mesh.vertex_colors.size() == mesh.positions.size()) {
    bool all_white = true;
    colours.reserve(mesh.vertex_colors.size());
    for (const anim::xfile::Vec4& c : mesh.vertex_colors) {
      glm::vec4 colour(c);
      for (int k = 0; k < 4; ++k) {
        float clamped = std::isfinite(colour[k]) ? std::max(colour[k], 0.0f) : 1.0f;
        if (k == 3) clamped = std::min(clamped, 1.0f);
        colour[k] = clamped;
      }
      all_white &= colour == glm::vec4(1.0f);
      colours.push_back(colour);
    }
    if (all_white) colours.clear();
  }

  // A render vertex per distinct (position, normal) pair, numbered in first-use order so the
  // conversion is deterministic.
  std::unordered_map<std::uint64_t, std::uint32_t> vertex_of;
  std::vector<std::uint32_t> position_of;  // render vertex -> model position
  const std::uint64_t normal_slots = mesh.normals.size() + 1;
  auto vertex = [&](std::uint32_t corner) {
    const std::uint32_t p = mesh.faces.indices[corner];
    const std::uint64_t n = has_normals ? mesh.normal_faces.indices[corner] : 0;
    const std::uint64_t key = static_cast<std::uint64_t>(p) * normal_slots + n;
    auto [it, inserted] =
        vertex_of.try_emplace(key, static_cast<std::uint32_t>(position_of.size()));
    if (inserted) {
      position_of.push_back(p);
      data.positions.push_back(glm::vec3(mesh.positions[p]));
      if (has_normals) data.normals.push_back(glm::vec3(mesh.normals[n]));
      if (uv_set) {
        const double* uv = &uv_set->values[static_cast<std::size_t>(p) * uv_set->dimension];
        data.uvs.emplace_back(static_cast<float>(uv[0]), static_cast<float>(uv[1]));
      }
      if (!colours.empty()) data.colors.push_back(colours[p]);
    }
    return it->second;
  };

  const bool has_material_list = !mesh.materials.empty();
  bool bad_face_material = false;
  for (const anim::xfile::Triangle& t : mesh.triangles) {
    data.triangles.emplace_back(vertex(t.corners[0]), vertex(t.corners[1]), vertex(t.corners[2]));
    if (has_material_list) {
      std::uint32_t m = t.face < mesh.face_materials.size() ? mesh.face_materials[t.face] : 0;
      if (m >= mesh.materials.size()) {
        bad_face_material = true;
        m = 0;
      }
      data.triangle_materials.push_back(m);
    }
  }
  if (bad_face_material && warnings) {
    warnings->push_back(where + ": a face material index is out of range; material 0 used");
  }
  if (has_material_list) {
    for (std::size_t m : mesh.materials) data.materials.push_back(model_materials.at(m));
  } else {
    data.materials.push_back(render::Material{});
  }

  // render/ rejects zero and non-finite normals, which real exports contain on degenerate faces:
  // each becomes the flat normal of the first triangle using it. The loader reported them, by the
  // same test (anim::xfile::is_unusable_normal).
  if (has_normals) {
    std::vector<bool> fixed(data.normals.size(), false);
    for (const glm::uvec3& t : data.triangles) {
      for (int c = 0; c < 3; ++c) {
        glm::vec3& n = data.normals[t[c]];
        if (!fixed[t[c]] && anim::xfile::is_unusable_normal(n)) {
          n = flat_normal(data.positions, t);
          fixed[t[c]] = true;
        }
      }
    }
  }

  for (const glm::vec3& p : data.positions) out.object_box.extend(p);

  if (!mesh.skin.empty()) {
    render::Skin skin;
    bool singular = false;
    std::vector<std::vector<render::SkinInfluence>> by_position(mesh.positions.size());
    for (std::size_t b = 0; b < mesh.skin.size(); ++b) {
      const anim::xfile::SkinWeights& w = mesh.skin[b];
      const glm::mat4 bone_from_mesh = to_render(w.bone_from_mesh);
      if (!is_renderable_affine(bone_from_mesh)) singular = true;
      skin.bone_from_mesh.push_back(bone_from_mesh);
      out.bone_frames.push_back(w.bone_frame);
      out.mesh_from_bone.push_back(singular ? glm::mat4(1.0f) : glm::inverse(bone_from_mesh));
      for (std::size_t i = 0; i < w.vertices.size() && i < w.weights.size(); ++i) {
        float weight = static_cast<float>(w.weights[i]);
        if (!std::isfinite(weight) || weight < 0.0f) weight = 0.0f;  // the loader reported it
        by_position[w.vertices[i]].push_back({static_cast<std::uint32_t>(b), weight});
      }
    }
    if (singular) {
      if (warnings) {
        warnings->push_back(where + ": a skin offset matrix is singular; rendered unskinned");
      }
      out.bone_frames.clear();
      out.mesh_from_bone.clear();
    } else {
      skin.influence_begin.push_back(0);
      for (std::uint32_t p : position_of) {
        for (const render::SkinInfluence& inf : by_position[p]) skin.influences.push_back(inf);
        skin.influence_begin.push_back(static_cast<std::uint32_t>(skin.influences.size()));
      }
      data.skin = std::move(skin);
    }
  }

  if (Expected<void> s = render::validate_mesh(data); !s.has_value()) {
    return unexpected(where + ": " + s.error().message);
  }
  return out;
}

glm::vec3 transform(const glm::mat4& m, const glm::vec3& p) {
  return glm::vec3(m * glm::vec4(p, 1.0f));
}

}  // namespace

bool is_renderable_affine(const glm::mat4& m) {
  return render::validate_affine(m, "m").has_value();
}

namespace {

// A frame moves when an animation of some set on the controller is bound to it (FramePose binds
// an animation to the first frame of its name, as find() does) or to an ancestor. The timeline
// only chooses among the controller's sets, so this holds for any timeline.
std::vector<bool> fixed_frames(const Model& model) {
  const std::size_t n = model.hierarchy.size();
  std::vector<bool> animated(n, false);
  if (model.controller) {
    const anim::AnimationController& controller = *model.controller;
    for (std::size_t s = 0; s < controller.animation_set_count(); ++s) {
      const std::shared_ptr<anim::AnimationSet> set = controller.animation_set(s);
      if (!set) continue;
      for (std::size_t a = 0; a < set->animation_count(); ++a) {
        std::string_view name;
        if (set->animation_name(a, &name) != anim::D3dxStatus::ok) continue;
        const std::size_t frame = model.hierarchy.find(name);
        if (frame < n) animated[frame] = true;
      }
    }
  }
  std::vector<bool> fixed(n, false);
  for (std::size_t f = 0; f < n; ++f) {  // parents first
    const std::size_t parent = model.hierarchy.parent(f);
    fixed[f] = !animated[f] && (parent == anim::kNoFrame || fixed[parent]);
  }
  return fixed;
}

// model_scene.h: a mesh's matte is its frame's path when that names something, else the mesh's
// own name or "mesh<N>", made unique. Frame paths are taken first, so a mesh outside named
// frames never joins the matte of a frame that happens to share its name.
void name_mattes(const Model& model, ConvertedModel& out) {
  auto names_something = [](const std::string& path) {
    return path.find_first_not_of('/') != std::string::npos;
  };
  std::unordered_set<std::string> taken;
  for (ConvertedMesh& mesh : out.meshes) {
    const std::string& path = out.frame_paths[mesh.frame];
    if (names_something(path)) taken.insert(mesh.cryptomatte_name = path);
  }
  for (ConvertedMesh& mesh : out.meshes) {
    if (names_something(out.frame_paths[mesh.frame])) continue;
    const std::string& own = model.meshes[mesh.model_mesh].name;
    const std::string base = own.empty() ? "mesh" + std::to_string(mesh.model_mesh) : own;
    std::string name = base;
    for (int k = 2; taken.contains(name); ++k) name = base + "_" + std::to_string(k);
    taken.insert(mesh.cryptomatte_name = name);
  }
}

}  // namespace

Expected<ConvertedModel> convert_model(const Model& model, const ConvertOptions& options,
                                       std::vector<std::string>* warnings) {
  ConvertedModel out;
  out.frame_count = model.hierarchy.size();
  {
    const std::size_t n = model.hierarchy.size();
    std::vector<std::size_t> parents(n);
    std::vector<std::string_view> names(n);
    for (std::size_t f = 0; f < n; ++f) {
      // anim::kNoFrame and render::kNoParent are both SIZE_MAX (render/ cannot see anim/).
      static_assert(anim::kNoFrame == render::kNoParent);
      parents[f] = model.hierarchy.parent(f);
      names[f] = model.hierarchy.name(f);
    }
    auto paths = render::frame_paths(parents, names);
    if (!paths.has_value()) return unexpected(model.source_name + ": " + paths.error().message);
    out.frame_paths = std::move(paths).value();
  }
  out.fixed_frames = fixed_frames(model);
  std::vector<render::Material> materials;
  materials.reserve(model.materials.size());
  for (std::size_t m = 0; m < model.materials.size(); ++m) {
    materials.push_back(convert_material(model, model.materials[m], options));
  }
  for (std::size_t i = 0; i < model.meshes.size(); ++i) {
    const anim::xfile::Mesh& mesh = model.meshes[i];
    if (mesh.triangles.empty() || mesh.positions.empty()) continue;  // the loader reported it
    if (mesh.frame >= model.hierarchy.size()) {
      return unexpected(model.source_name + ": " + mesh_label(model, i) + " hangs from no frame");
    }
    Expected<ConvertedMesh> converted = convert_mesh(model, i, materials, warnings);
    if (!converted.has_value()) return unexpected(converted.error());
    out.meshes.push_back(std::move(converted).value());
  }
  name_mattes(model, out);
  return out;
}

void world_from_bones(std::size_t frame, std::span<const std::size_t> bone_frames,
                      std::span<const glm::mat4> mesh_from_bone,
                      std::span<const anim::Mat4> world_from_local,
                      std::vector<glm::mat4>& world_from_bone) {
  world_from_bone.resize(bone_frames.size());
  for (std::size_t b = 0; b < bone_frames.size(); ++b) {
    world_from_bone[b] = bone_frames[b] == anim::kNoFrame
                             ? to_render(world_from_local[frame]) * mesh_from_bone[b]
                             : to_render(world_from_local[bone_frames[b]]);
  }
}

std::span<const glm::vec3> skinned_world_positions(const ConvertedMesh& mesh,
                                                   std::span<const anim::Mat4> world_from_local,
                                                   std::vector<glm::mat4>& world_from_bone,
                                                   std::vector<glm::vec3>& posed) {
  assert(mesh.data.skin);
  world_from_bones(mesh.frame, mesh.bone_frames, mesh.mesh_from_bone, world_from_local,
                   world_from_bone);
  posed.resize(mesh.data.positions.size());
  render::skin_vertices(*mesh.data.skin, world_from_bone, to_render(world_from_local[mesh.frame]),
                        mesh.data.positions, {}, posed, {});
  return posed;
}

render::Box posed_bounds(const ConvertedModel& model,
                         std::span<const anim::Mat4> world_from_local) {
  render::Box box;
  std::vector<glm::mat4> world_from_bone;
  std::vector<glm::vec3> posed;
  for (const ConvertedMesh& mesh : model.meshes) {
    const glm::mat4 world_from_object = to_render(world_from_local[mesh.frame]);
    if (!mesh.data.skin) {
      if (!is_renderable_affine(world_from_object)) continue;  // hidden, as Pose does
      for (int corner = 0; corner < 8; ++corner) {
        const glm::vec3 p(corner & 1 ? mesh.object_box.hi.x : mesh.object_box.lo.x,
                          corner & 2 ? mesh.object_box.hi.y : mesh.object_box.lo.y,
                          corner & 4 ? mesh.object_box.hi.z : mesh.object_box.lo.z);
        box.extend(transform(world_from_object, p));
      }
      continue;
    }
    // The renderer's own skinning, so the bound holds exactly the vertices that are rendered.
    for (const glm::vec3& p :
         skinned_world_positions(mesh, world_from_local, world_from_bone, posed)) {
      box.extend(p);
    }
  }
  return box;
}

Expected<ModelScene> ModelScene::create(std::shared_ptr<render::Device> device,
                                        const ConvertedModel& model,
                                        std::vector<std::string>* warnings,
                                        std::span<const anim::Mat4> world_from_local) {
  Expected<render::Scene> scene = render::Scene::create(std::move(device));
  if (!scene.has_value()) return unexpected(scene.error());
  ModelScene out(std::move(scene).value());
  auto layer = render::CryptomatteLayer::create(render::kCryptoObjectLayer);
  if (!layer.has_value()) return unexpected(layer.error());
  for (const ConvertedMesh& mesh : model.meshes) {
    std::vector<std::string> mesh_warnings;
    Expected<render::MeshId> id = out.scene_.add_mesh(mesh.data, &mesh_warnings);
    if (warnings) {
      for (std::string& w : mesh_warnings) warnings->push_back(mesh.label + ": " + w);
    }
    if (!id.has_value()) return unexpected(id.error().with_context(mesh.label));
    Placed placed;
    placed.frame = mesh.frame;
    placed.skinned = mesh.data.skin.has_value();
    const bool fixed =
        !placed.skinned && mesh.frame < model.fixed_frames.size() && model.fixed_frames[mesh.frame];
    placed.fixed = fixed;
    const std::uint32_t frame_id = static_cast<std::uint32_t>(mesh.frame);
    // A fixed mesh goes straight to its place when the caller knows it, so the merged BVH is
    // built once; one whose matrix cannot be rendered (a zero scale) waits, hidden, at identity.
    glm::mat4 world_from_object(1.0f);
    bool hidden = false;
    if (fixed && world_from_local.size() == model.frame_count) {
      const glm::mat4 placed_at = to_render(world_from_local[mesh.frame]);
      if (is_renderable_affine(placed_at)) {
        world_from_object = placed_at;
      } else {
        hidden = true;
      }
    }
    Expected<render::InstanceId> instance =
        placed.skinned
            ? out.scene_.add_skinned_instance(*id, frame_id)
            : out.scene_.add_instance(*id, world_from_object, frame_id,
                                      fixed ? render::Placement::fixed : render::Placement::moving);
    if (!instance.has_value()) return unexpected(instance.error().with_context(mesh.label));
    if (hidden) {
      if (Expected<void> s = out.scene_.set_visible(*instance, false); !s.has_value()) {
        return unexpected(s.error().with_context(mesh.label));
      }
      placed.visible = false;
    }
    if (!mesh.cryptomatte_name.empty()) {
      const uint32_t bits = layer->add(mesh.cryptomatte_name);
      if (Expected<void> s = out.scene_.set_cryptomatte_id(*instance, bits); !s.has_value()) {
        return unexpected(s.error().with_context(mesh.label));
      }
    }
    placed.instance = *instance;
    placed.bone_frames = mesh.bone_frames;
    placed.mesh_from_bone = mesh.mesh_from_bone;
    out.placed_.push_back(std::move(placed));
  }
  if (warnings) {
    // A MurmurHash3 collision merges two objects' mattes; rare (about one pair in 2^32) but
    // silent in a compositor, so it is said here.
    for (const render::CryptomatteCollision& c : layer->collisions()) {
      warnings->push_back("Cryptomatte: names \"" + c.first + "\" and \"" + c.second +
                          "\" hash to the same id " + render::cryptomatte_hex(c.id_bits) +
                          "; their mattes are one");
    }
  }
  out.cryptomatte_ = std::make_shared<const render::CryptomatteLayer>(std::move(layer).value());
  out.frame_count_ = model.frame_count;
  // Builds every prototype BVH now (in parallel, inside Embree), so the per-frame Pose only
  // moves instances, refits skins and rebuilds the top level.
  if (Expected<void> s = out.scene_.commit(); !s.has_value()) return unexpected(s.error());
  return out;
}

Expected<void> ModelScene::pose(std::span<const anim::Mat4> world_from_local) {
  for (Placed& p : placed_) {
    const glm::mat4 world_from_object = to_render(world_from_local[p.frame]);
    for (int c = 0; c < 4; ++c) {
      if (!finite(glm::vec3(world_from_object[c])) || !std::isfinite(world_from_object[c][3])) {
        return unexpected("frame " + std::to_string(p.frame) +
                          ": world matrix has a non-finite element");
      }
    }
    const bool renderable = is_renderable_affine(world_from_object);
    if (p.skinned) {
      if (renderable) {
        if (Expected<void> s = scene_.set_transform(p.instance, world_from_object); !s.has_value())
          return s;
      }
      world_from_bones(p.frame, p.bone_frames, p.mesh_from_bone, world_from_local, bones_);
      if (Expected<void> s = scene_.set_bone_matrices(p.instance, bones_); !s.has_value()) {
        return unexpected(s.error().with_context("frame " + std::to_string(p.frame)));
      }
      continue;
    }
    if (renderable) {
      if (Expected<void> s = scene_.set_transform(p.instance, world_from_object); !s.has_value())
        return unexpected(s.error());
    }
    // An animated zero scale collapses the mesh: it is not there, rather than an error.
    if (renderable != p.visible) {
      if (Expected<void> s = scene_.set_visible(p.instance, renderable); !s.has_value())
        return unexpected(s.error());
      p.visible = renderable;
    }
  }
  return scene_.commit();
}

namespace {

// Whether every element of `m` is finite (ModelScene::pose's first check).
bool finite_matrix(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return false;
    }
  }
  return true;
}

// Each step not renderable takes the nearest renderable step's matrix (the earlier one on a
// tie); false when no step is renderable.
bool fill_unrenderable(std::span<glm::mat4> m, std::span<const std::uint8_t> renderable) {
  const std::size_t n = m.size();
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) any = any || renderable[i];
  if (!any) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (renderable[i]) continue;
    for (std::size_t d = 1; d < n; ++d) {
      if (i >= d && renderable[i - d]) {
        m[i] = m[i - d];
        break;
      }
      if (i + d < n && renderable[i + d]) {
        m[i] = m[i + d];
        break;
      }
    }
  }
  return true;
}

bool all_equal(std::span<const glm::mat4> m) {
  for (std::size_t i = 1; i < m.size(); ++i) {
    if (m[i] != m[0]) return false;
  }
  return true;
}

}  // namespace

Expected<void> ModelScene::pose_steps(std::span<const anim::Mat4> world_from_local,
                                      std::size_t steps) {
  assert(steps >= 1 && world_from_local.size() == steps * frame_count_);
  if (steps == 1) return pose(world_from_local);
  const std::size_t n = frame_count_;
  step_matrices_.resize(steps);
  step_renderable_.resize(steps);
  for (Placed& p : placed_) {
    for (std::size_t i = 0; i < steps; ++i) {
      step_matrices_[i] = to_render(world_from_local[i * n + p.frame]);
      if (!finite_matrix(step_matrices_[i])) {
        return unexpected("frame " + std::to_string(p.frame) + ", shutter step " +
                          std::to_string(i) + ": world matrix has a non-finite element");
      }
      step_renderable_[i] = is_renderable_affine(step_matrices_[i]) ? 1 : 0;
    }
    // A fixed frame is animated nowhere above it: its steps are all one matrix.
    const std::size_t used = p.fixed || all_equal(step_matrices_) ? 1 : steps;
    const bool renderable = fill_unrenderable(step_matrices_, step_renderable_);
    const std::span<const glm::mat4> transforms(step_matrices_.data(), used);
    if (p.skinned) {
      // Bones step-major (render/scene.h); a palette the same at every step is one step.
      bones_.resize(steps * p.bone_frames.size());
      std::vector<glm::mat4>& one = scratch_bones_;
      for (std::size_t i = 0; i < steps; ++i) {
        world_from_bones(p.frame, p.bone_frames, p.mesh_from_bone,
                         world_from_local.subspan(i * n, n), one);
        std::copy(one.begin(), one.end(),
                  bones_.begin() + static_cast<std::ptrdiff_t>(i * one.size()));
      }
      const std::size_t bones = p.bone_frames.size();
      bool still = true;
      for (std::size_t i = 1; i < steps && still; ++i) {
        still = std::equal(bones_.begin(), bones_.begin() + static_cast<std::ptrdiff_t>(bones),
                           bones_.begin() + static_cast<std::ptrdiff_t>(i * bones));
      }
      const std::size_t bone_steps = still && used == 1 ? 1 : steps;
      // Unweighted vertices: the frame's matrix per step, or one when it stands still (the last
      // valid one is kept when none is renderable, as pose() does).
      if (renderable) {
        if (Expected<void> s = scene_.set_motion_transforms(p.instance, transforms);
            !s.has_value()) {
          return s;
        }
      }
      if (Expected<void> s = scene_.set_motion_bone_matrices(
              p.instance, std::span<const glm::mat4>(bones_.data(), bone_steps * bones));
          !s.has_value()) {
        return unexpected(s.error().with_context("frame " + std::to_string(p.frame)));
      }
      continue;
    }
    if (renderable) {
      if (Expected<void> s = scene_.set_motion_transforms(p.instance, transforms); !s.has_value())
        return unexpected(s.error());
    }
    if (renderable != p.visible) {
      if (Expected<void> s = scene_.set_visible(p.instance, renderable); !s.has_value())
        return unexpected(s.error());
      p.visible = renderable;
    }
  }
  return scene_.commit();
}

}  // namespace xanim::scenes::pipeline
