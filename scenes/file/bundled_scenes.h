// SPDX-License-Identifier: MIT
// The bundled scenes by name, so that `xanim render spaceport` works wherever xanim is installed:
// a plain name is the bundled scenes/<name>/scene.json when no file of that name exists.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace xanim::scenes::file {

// The folder holding the bundled scenes (<name>/scene.json and their models): relative to the
// running program, ../share/xanim/scenes (the installed layout: `cmake --install`, the Debian
// package's /usr/share/xanim/scenes); for a program inside the build folder, the source tree's
// scenes/bundled. nullopt when neither exists.
std::optional<std::filesystem::path> bundled_scenes_dir();

// The names of the scenes there (folders with a scene.json), sorted; empty without the folder.
std::vector<std::string> bundled_scene_names();

// What a verb's model or scene argument names: `argument` itself when a file or folder of that
// name exists or it is not a plain name (it has a '/' or a '.'); else the bundled scene's
// scene.json of that name when there is one; else `argument` (whose load then reports it
// missing).
std::string resolve_bundled_scene(const std::string& argument);

}  // namespace xanim::scenes::file
