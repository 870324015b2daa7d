// SPDX-License-Identifier: MIT
#include "anim/xfile/info.h"

#include "anim/names.h"
#include "anim/xfile/animation_files.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace xanim::anim::xfile {

namespace {

// A value outside the enum reads as loop, the default.
std::string_view playback_name(Playback p) {
  return name_of(kPlaybackNames, p, "loop");
}

}  // namespace

InfoReport make_info(const Model& model) {
  InfoReport r;
  r.file = model.source_name;
  r.format = model.format;
  for (std::size_t f = 0; f < model.hierarchy.size(); ++f) {
    if (f == model.top_level_frame) continue;
    ++r.frames;
    if (model.hierarchy.name(f).empty()) {
      ++r.unnamed_frames;
    } else {
      ++r.named_frames;
    }
  }
  r.meshes = model.meshes.size();
  for (const Mesh& m : model.meshes) {
    if (m.outside_frames) ++r.meshes_outside_frames;
    if (!m.skin.empty()) ++r.skinned_meshes;
    r.skin_weights += m.skin.size();
    r.vertices += m.positions.size();
    r.faces += m.faces.size();
    r.triangles += m.triangles.size();
  }
  r.materials = model.materials.size();
  for (const Material& m : model.materials) {
    r.texture_references += m.texture_filenames.size();
    if (m.effect) {
      for (const EffectParam& p : m.effect->params) {
        if (is_texture_param(p)) ++r.texture_references;
      }
    }
  }
  for (std::size_t s = 0; s < model.animation_sets.size(); ++s) {
    const KeyframedAnimationSet& set = *model.animation_sets[s];
    SetInfo si;
    si.name = std::string(set.name());
    si.ticks_per_second = set.ticks_per_second();
    si.period_s = set.period_s();
    si.period_ticks = set.period_ticks();
    si.animations = set.animation_count();
    for (std::size_t a = 0; a < set.animation_count(); ++a) {
      si.keys.scale += set.scale_key_count(a);
      si.keys.rotation += set.rotation_key_count(a);
      si.keys.translation += set.translation_key_count(a);
    }
    si.playback = std::string(playback_name(set.playback()));
    if (s < model.animation_set_sources.size()) {
      const AnimationSetSource& src = model.animation_set_sources[s];
      si.ticks_per_second_defaulted = src.ticks_per_second_defaulted;
      si.ticks_per_second_overridden = src.ticks_per_second_overridden;
      si.matrix_keys = src.matrix_keys;
      for (int k = 0; k < 32; ++k) {
        if (src.key_types & (1u << k)) si.key_types.push_back(k);
      }
      si.options = src.options;
      si.missing_targets = src.missing_targets;
      si.file = src.file;
      si.period_set_by = src.period_set_by;
      si.sorted_keys = src.sorted_keys;
    }
    r.sets.push_back(std::move(si));
  }
  r.warnings = model.warnings;
  r.animation_files = model.animation_files;
  for (const AnimationFileSummary& a : model.animation_files) {
    r.animation_file_summaries.push_back(summary_line(a, model.source_name));
  }
  r.textures_looked_up = model.textures.done;
  for (const auto& [name, file] : model.textures.found) {
    r.textures.push_back({name, file.string()});
  }
  for (std::size_t f = 0; f < model.hierarchy.size(); ++f) {
    FrameInfo fi;
    fi.name = std::string(model.hierarchy.name(f));
    // The hierarchy's storage order is the report's order, so its indices carry over as they are.
    if (model.hierarchy.parent(f) != kNoFrame) fi.parent = model.hierarchy.parent(f);
    fi.meshes = model.hierarchy.meshes(f).size();
    fi.synthetic = f == model.top_level_frame;
    r.frame_tree.push_back(std::move(fi));
  }
  for (const Mesh& m : model.meshes) {
    MeshInfo mi;
    mi.name = m.name;
    if (m.frame != kNoFrame) mi.frame = m.frame;
    mi.outside_frames = m.outside_frames;
    mi.vertices = m.positions.size();
    mi.faces = m.faces.size();
    mi.triangles = m.triangles.size();
    mi.skin_weights = m.skin.size();
    r.mesh_list.push_back(std::move(mi));
  }
  std::vector<Mat4> world_from_local(model.hierarchy.size());
  if (model.hierarchy.compute_world_from_local(world_from_local)) {
    for (const Mesh& m : model.meshes) {
      if (m.frame >= world_from_local.size()) continue;
      const Mat4& world_from_mesh = world_from_local[m.frame];
      // Skinned vertices as the renderer poses them in the file's pose: Σ weight ·
      // world_from_bone · bone_from_mesh · p (a bone with no frame keeps its bind pose relative
      // to the mesh's frame, so its term is world_from_mesh · p); unweighted ones ride the
      // mesh's frame.
      std::vector<Vec3> skinned(m.positions.size(), Vec3(0.0));
      std::vector<double> weight(m.positions.size(), 0.0);
      for (const SkinWeights& sw : m.skin) {
        const Mat4 world_from_vertex = sw.bone_frame < world_from_local.size()
                                           ? world_from_local[sw.bone_frame] * sw.bone_from_mesh
                                           : world_from_mesh;
        for (std::size_t i = 0; i < sw.vertices.size() && i < sw.weights.size(); ++i) {
          const std::uint32_t v = sw.vertices[i];
          if (v >= m.positions.size()) continue;
          skinned[v] += sw.weights[i] * Vec3(world_from_vertex * glm::dvec4(m.positions[v], 1.0));
          weight[v] += sw.weights[i];
        }
      }
      for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const Vec3 w =
            weight[v] != 0.0 ? skinned[v] : Vec3(world_from_mesh * glm::dvec4(m.positions[v], 1.0));
        r.bound_min = r.bound_min ? glm::min(*r.bound_min, w) : w;
        r.bound_max = r.bound_max ? glm::max(*r.bound_max, w) : w;
      }
    }
  }
  return r;
}

Expected<std::string> info_to_json(const InfoReport& r, int indent) {
  try {
    using nlohmann::ordered_json;
    ordered_json j;
    j["schema"] = "xanim-info/1";
    j["file"] = r.file;
    ordered_json f;
    f["version"] =
        std::to_string(r.format.major_version) + "." + std::to_string(r.format.minor_version);
    f["encoding"] = r.format.encoding == Encoding::text ? "text" : "binary";
    f["compressed"] = r.format.compression == Compression::mszip;
    f["name"] = std::string(format_name(r.format));
    f["float_bits"] = r.format.float_bits;
    f["file_bytes"] = r.format.file_bytes;
    f["body_bytes"] = r.format.body_bytes;
    f["mszip_chunks"] = r.format.mszip_chunks;
    j["format"] = f;
    j["frames"] = {{"total", r.frames}, {"named", r.named_frames}, {"unnamed", r.unnamed_frames}};
    j["meshes"] = {{"total", r.meshes},           {"outside_frames", r.meshes_outside_frames},
                   {"skinned", r.skinned_meshes}, {"skin_weights", r.skin_weights},
                   {"vertices", r.vertices},      {"faces", r.faces},
                   {"triangles", r.triangles}};
    j["materials"] = r.materials;
    j["texture_references"] = r.texture_references;
    ordered_json sets = ordered_json::array();
    for (const SetInfo& s : r.sets) {
      ordered_json o;
      o["name"] = s.name;
      o["ticks_per_second"] = s.ticks_per_second;
      o["ticks_per_second_defaulted"] = s.ticks_per_second_defaulted;
      o["ticks_per_second_overridden"] = s.ticks_per_second_overridden;
      o["period_s"] = s.period_s;
      o["period_ticks"] = s.period_ticks;
      o["animations"] = s.animations;
      o["keys"] = {{"scale", s.keys.scale},
                   {"rotation", s.keys.rotation},
                   {"translation", s.keys.translation},
                   {"from_matrix_keys", s.matrix_keys}};
      o["key_types"] = s.key_types;
      o["playback"] = s.playback;
      ordered_json opts = ordered_json::array();
      for (const AnimationOptionsSeen& a : s.options) {
        opts.push_back({{"animation", a.animation},
                        {"open_closed", a.open_closed},
                        {"position_quality", a.position_quality}});
      }
      o["animation_options"] = opts;
      o["missing_targets"] = s.missing_targets;
      o["file"] = s.file.empty() ? ordered_json(nullptr) : ordered_json(s.file);
      // Appended after the first release's keys (INFO-JSON.md).
      if (s.period_set_by) {
        const PeriodSetBy& by = *s.period_set_by;
        std::vector<int> types;
        for (int k = 0; k < 32; ++k) {
          if (by.key_types & (1u << k)) types.push_back(k);
        }
        o["period_set_by"] = {{"animation", by.animation},
                              {"key_types", types},
                              {"last_key_ticks", by.last_key_ticks},
                              {"next_longest_ticks", by.next_longest_ticks},
                              {"constant", by.constant}};
      } else {
        o["period_set_by"] = nullptr;
      }
      ordered_json sorted = ordered_json::array();
      for (const SortedKeys& k : s.sorted_keys) {
        sorted.push_back({{"animation", k.animation},
                          {"key_type", k.key_type},
                          {"keys", k.keys},
                          {"out_of_order", k.out_of_order}});
      }
      o["sorted_keys"] = std::move(sorted);
      sets.push_back(std::move(o));
    }
    j["animation_sets"] = std::move(sets);
    ordered_json warnings = ordered_json::array();
    for (const Warning& w : r.warnings) {
      warnings.push_back({{"kind", std::string(to_string(w.kind))}, {"message", w.message}});
    }
    j["warnings"] = std::move(warnings);
    // Appended after every earlier key: the schema only ever grows at the end.
    ordered_json tree = ordered_json::array();
    for (const FrameInfo& frame : r.frame_tree) {
      ordered_json o;
      o["name"] = frame.name;
      o["parent"] = frame.parent ? ordered_json(*frame.parent) : ordered_json(nullptr);
      o["meshes"] = frame.meshes;
      o["synthetic"] = frame.synthetic;
      tree.push_back(std::move(o));
    }
    j["frame_tree"] = std::move(tree);
    ordered_json meshes = ordered_json::array();
    for (const MeshInfo& m : r.mesh_list) {
      ordered_json o;
      o["name"] = m.name;
      o["frame"] = m.frame ? ordered_json(*m.frame) : ordered_json(nullptr);
      o["outside_frames"] = m.outside_frames;
      o["vertices"] = m.vertices;
      o["faces"] = m.faces;
      o["triangles"] = m.triangles;
      o["skin_weights"] = m.skin_weights;
      meshes.push_back(std::move(o));
    }
    j["mesh_list"] = std::move(meshes);
    if (r.bound_min && r.bound_max) {
      const Vec3 lo = *r.bound_min, hi = *r.bound_max;
      j["bound"] = {{"min", {lo.x, lo.y, lo.z}},
                    {"max", {hi.x, hi.y, hi.z}},
                    {"extent", {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}}};
    } else {
      j["bound"] = nullptr;
    }
    ordered_json files = ordered_json::array();
    for (std::size_t i = 0; i < r.animation_files.size(); ++i) {
      const AnimationFileSummary& a = r.animation_files[i];
      files.push_back(
          {{"file", a.file},
           {"sets", a.sets},
           {"animations", a.animations},
           {"bound", a.bound},
           {"keys", a.keys},
           {"unbound_keys", a.unbound_keys},
           {"unbound", a.unbound},
           {"summary", i < r.animation_file_summaries.size() ? r.animation_file_summaries[i]
                                                             : std::string()}});
    }
    j["animation_files"] = std::move(files);
    ordered_json textures = ordered_json::array();
    for (const TextureInfo& t : r.textures) {
      textures.push_back({{"name", t.name},
                          {"file", t.file.empty() ? ordered_json(nullptr) : ordered_json(t.file)}});
    }
    j["textures_looked_up"] = r.textures_looked_up;
    j["textures"] = std::move(textures);
    // Names come from files and may hold any bytes: replace invalid UTF-8 instead of throwing.
    return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const std::exception& e) {
    return unexpected(Error{std::string("info JSON could not be written: ") + e.what()});
  }
}

}  // namespace xanim::anim::xfile
