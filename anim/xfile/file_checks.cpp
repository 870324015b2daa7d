// SPDX-License-Identifier: MIT
#include "anim/xfile/file_checks.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <system_error>
#include <utility>

namespace xanim::anim::xfile {

namespace fs = std::filesystem;

std::string material_texture(const Material& material) {
  if (!material.texture_filenames.empty()) return material.texture_filenames.front();
  if (material.effect) {
    for (const EffectParam& p : material.effect->params) {
      if (is_texture_param(p) && !p.string.empty()) return p.string;
    }
  }
  return "";
}

std::vector<std::string> material_texture_names(const Material& material) {
  std::vector<std::string> names;
  for (const std::string& t : material.texture_filenames) {
    if (!t.empty()) names.push_back(t);
  }
  if (material.effect) {
    for (const EffectParam& p : material.effect->params) {
      if (is_texture_param(p) && !p.string.empty()) names.push_back(p.string);
    }
  }
  return names;
}

bool is_absolute_texture_name(std::string_view name) {
  if (name.starts_with("/") || name.starts_with("\\")) return true;
  return name.size() >= 2 && std::isalpha(static_cast<unsigned char>(name[0])) && name[1] == ':';
}

std::vector<fs::path> texture_candidates(std::string_view name, const fs::path& model_dir,
                                         std::span<const fs::path> extra_dirs) {
  std::string portable(name);
  std::replace(portable.begin(), portable.end(), '\\', '/');
  const fs::path given(portable);
  std::vector<fs::path> candidates;
  if (given.is_absolute()) candidates.push_back(given);
  std::vector<fs::path> folders{model_dir};
  folders.insert(folders.end(), extra_dirs.begin(), extra_dirs.end());
  // A Windows absolute name ("C:/art/wood.png") is no path here; only its file name can be found.
  const bool foreign_absolute = !given.is_absolute() && is_absolute_texture_name(name);
  for (const fs::path& folder : folders) {
    if (!given.is_absolute() && !foreign_absolute) candidates.push_back(folder / given);
    if (given.has_parent_path()) candidates.push_back(folder / given.filename());
  }
  return candidates;
}

namespace {

std::string material_label(const Material& m, std::size_t index) {
  return "material " + (m.name.empty() ? std::string("(unnamed)") : "'" + m.name + "'") + " (#" +
         std::to_string(index) + ")";
}

}  // namespace

void look_up_textures(Model& model, const fs::path& model_dir,
                      std::span<const fs::path> extra_dirs) {
  TextureLookup& lookup = model.textures;
  lookup.done = true;
  lookup.model_dir = model_dir;
  lookup.extra_dirs.assign(extra_dirs.begin(), extra_dirs.end());
  lookup.found.clear();
  std::error_code ec;
  for (const Material& m : model.materials) {
    std::vector<std::string> names = material_texture_names(m);
    for (const CarriedObject& c : m.carried) {
      if (!c.texture.empty()) names.push_back(c.texture);
    }
    for (const std::string& name : names) {
      if (lookup.found.contains(name)) continue;
      fs::path found;
      for (const fs::path& c : texture_candidates(name, model_dir, extra_dirs)) {
        if (fs::is_regular_file(c, ec)) {
          found = c;
          break;
        }
      }
      lookup.found.emplace(name, found);
    }
  }
  // One warning per texture name, naming every material that shows it: a model's forty
  // materials sharing one missing atlas are one problem.
  std::vector<std::pair<std::string, std::vector<std::size_t>>> missing;
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    const std::string shown = material_texture(model.materials[i]);
    if (shown.empty() || !lookup.found.at(shown).empty()) continue;
    auto it = std::find_if(missing.begin(), missing.end(),
                           [&](const auto& entry) { return entry.first == shown; });
    if (it == missing.end()) it = missing.insert(missing.end(), {shown, {}});
    it->second.push_back(i);
  }
  for (const auto& [shown, materials] : missing) {
    std::string looked;
    for (const fs::path& c : texture_candidates(shown, model_dir, extra_dirs)) {
      looked += (looked.empty() ? "" : ", ") + c.string();
    }
    std::string users;
    for (std::size_t k = 0; k < materials.size() && k < 4; ++k) {
      users += (k ? ", " : "") + material_label(model.materials[materials[k]], materials[k]);
    }
    if (materials.size() > 4) users += " and " + std::to_string(materials.size() - 4) + " more";
    model.warnings.push_back(
        {WarningKind::texture,
         model.source_name + ": texture '" + shown + "' not found (looked for " + looked +
             "); " + users + (materials.size() == 1 ? " renders" : " render") +
             " with the diffuse colour alone (add the texture's folder with --texture-path)"});
  }
}

void check_transparent_materials(Model& model) {
  bool any_face = false;
  for (const Mesh& mesh : model.meshes) {
    if (mesh.positions.empty()) continue;
    for (const Triangle& t : mesh.triangles) {
      any_face = true;
      // Each link of the chain face → mesh material → model material may be missing, and then
      // the face shows the renderer's opaque default.
      if (t.face >= mesh.face_materials.size()) return;
      const std::uint32_t local = mesh.face_materials[t.face];
      if (local >= mesh.materials.size() || mesh.materials[local] >= model.materials.size()) {
        return;
      }
      const double alpha = model.materials[mesh.materials[local]].face_color.a;
      if (!std::isfinite(alpha) || alpha > 0.0) return;
    }
  }
  if (!any_face) return;
  model.warnings.push_back(
      {WarningKind::transparent,
       model.source_name +
           ": every material its faces use has diffuse alpha 0 (fully transparent): drawn "
           "opaque, as Direct3D 9 draws with alpha blending off (its default); with alpha "
           "blending on (--alpha-blend, or a scene file's \"render\": {\"alpha_blend\": true}) "
           "nothing of the model is seen"});
}

fs::path found_texture(const Model& model, const std::string& name) {
  auto it = model.textures.found.find(name);
  return it == model.textures.found.end() ? fs::path() : it->second;
}

bool is_unusable_normal(const glm::vec3& normal) {
  return !std::isfinite(normal.x) || !std::isfinite(normal.y) || !std::isfinite(normal.z) ||
         glm::length(normal) == 0.0f;
}

}  // namespace xanim::anim::xfile
