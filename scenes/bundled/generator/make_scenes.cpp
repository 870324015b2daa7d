// SPDX-License-Identifier: MIT
//
// Writes the bundled scenes' models with the project's X writer:
//   xanim_make_scenes SCENES_DIR [NAME...]
// writes SCENES_DIR/<name>/<name>.x for every bundled model (or the named ones), and the
// animation files beside it (clips/wave.x, clips/reach.x), creating the folders. Run from the
// repository root as `xanim_make_scenes scenes/bundled` after changing scene_models.cpp; the
// committed files must match (tests/scenes/bundled/bundled_scenes_test.cpp).
#include "anim/xfile/writer.h"
#include "scenes/bundled/generator/scene_models.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

int main(int argc, char** argv) {
  namespace gen = xanim::scenes::bundled::generator;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENES_DIR [NAME...]\n(writes SCENES_DIR/<name>/<name>.x)\n",
                 argv[0]);
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  std::vector<std::string> names(argv + 2, argv + argc);
  if (names.empty()) names = gen::bundled_model_names();
  for (const std::string& name : names) {
    auto model = gen::make_model(name);
    if (!model) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), model.error().message.c_str());
      return 1;
    }
    const std::filesystem::path folder = dir / name;
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) {
      std::fprintf(stderr, "%s: %s\n", folder.string().c_str(), ec.message().c_str());
      return 1;
    }
    const std::filesystem::path file = folder / (name + ".x");
    auto written = xanim::anim::xfile::save_text_file(*model, file);
    if (!written) {
      std::fprintf(stderr, "%s\n", written.error().message.c_str());
      return 1;
    }
    std::printf("wrote %s (%zu bytes)\n", file.string().c_str(), *written);
    auto clips = gen::make_animation_files(name);
    if (!clips) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), clips.error().message.c_str());
      return 1;
    }
    for (const gen::AnimationFileText& clip : *clips) {
      const std::filesystem::path path = folder / clip.file;
      std::ofstream out(path, std::ios::binary);
      out << clip.text;
      out.close();
      if (!out) {
        std::fprintf(stderr, "%s: cannot write\n", path.string().c_str());
        return 1;
      }
      std::printf("wrote %s (%zu bytes)\n", path.string().c_str(), clip.text.size());
    }
  }
  return 0;
}
