// SPDX-License-Identifier: MIT
//
// What the loader checks about a model beyond the format, once, so that every consumer — the
// renderer, `xanim info` (text and JSON), the behaviour page and the writer — reports and uses the
// same findings (Model::warnings, Model::textures):
// - Textures: every texture name of every material is looked up on disk. A relative name
//   resolves against the model's folder, then against each extra folder in order (the CLI's
//   `--texture-path`); in each folder the path as written is tried, then, when it has a folder
//   part, the bare file name (exporters keep the artist's folders while the texture ships beside
//   the model or in one textures folder). An absolute name is tried as it is first. Backslashes
//   are folder separators (.X files written on Windows). The first regular file found is the
//   texture; none found is a WarningKind::texture warning naming every place looked in.
// - Normals: a normal a face corner uses that is zero or not finite has no direction to shade
//   with (is_unusable_normal); the loader reports each mesh that has some (WarningKind::normals),
//   and renderers replace them (scenes/pipeline/model_scene.h: the flat face normal).
// - Transparency: when every material the model's faces use has diffuse alpha 0 (the DirectX
//   SDK's airplane 2.x and Dwarf.x), Direct3D 9 with its default render states draws the model
//   opaque, and an application that turns alpha blending on shows nothing of it
//   (check_transparent_materials, WarningKind::transparent).
#pragma once

#include "anim/xfile/model.h"

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace xanim::anim::xfile {

// The texture a material shows: its first TextureFilename, else the value of its first effect
// texture parameter (is_texture_param) that is not empty; "" when it names none.
std::string material_texture(const Material& material);

// Every texture name `material` holds, in order: its TextureFilename values, then its effect
// texture parameters' values (empty ones left out).
std::vector<std::string> material_texture_names(const Material& material);

// The places `name` is looked for, in order (see above).
std::vector<std::filesystem::path> texture_candidates(
    std::string_view name, const std::filesystem::path& model_dir,
    std::span<const std::filesystem::path> extra_dirs);

// True when `name` is absolute on some system: "/…", "\\…" or a drive letter ("C:…").
bool is_absolute_texture_name(std::string_view name);

// Looks up every texture name of model.materials (material_texture_names, and the paths of
// carried "…Filename" objects such as BumpMapFilename, which the writer rewrites too) and fills
// model.textures; appends one WarningKind::texture warning per shown texture (material_texture)
// found nowhere, naming the model, every place looked in and the materials that show it.
void look_up_textures(Model& model, const std::filesystem::path& model_dir,
                      std::span<const std::filesystem::path> extra_dirs);

// The file found for `name` (Model::textures), or an empty path: not found, or never looked up.
std::filesystem::path found_texture(const Model& model, const std::string& name);

// Appends one WarningKind::transparent warning, naming the model and saying what a renderer
// shows (opaque with alpha blending off, D3D9's default; nothing with it on), when the model has
// faces and every one of them uses a material whose diffuse alpha is 0 or less. A face without a
// material list, or whose material index is out of range, uses an opaque default: no warning.
// A non-finite alpha reads as 1 (as the renderer's conversion does).
void check_transparent_materials(Model& model);

// A normal with no direction, as a 32-bit renderer reads it: a component not finite, or length 0
// once converted to float. The one test the loader's warning and the renderer's replacement share.
bool is_unusable_normal(const glm::vec3& normal);

}  // namespace xanim::anim::xfile
