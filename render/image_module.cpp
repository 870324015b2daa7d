// SPDX-License-Identifier: MIT
// Loads the OpenImageIO module on first use (render/internal/image_module.h).
#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/
#include "render/internal/image_module.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace xanim::render::image_module {
namespace {

constexpr const char* kModuleName = "libxanim_oiio.so";

struct Loaded {
  const Functions* functions = nullptr;
  std::string error;
};

Loaded load() {
  std::vector<std::string> places;
  if (const char* env = std::getenv("XANIM_IMAGE_MODULE"); env != nullptr && *env != '\0') {
    places.emplace_back(env);
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // The installed layout (P/bin/xanim, P/lib/xanim/modules/libxanim_oiio.so), relative to the
    // program wherever P is: a package or a moved prefix needs no path of the machine it was
    // built on.
    places.push_back((exe.parent_path() / XANIM_IMAGE_MODULE_FROM_BIN / kModuleName).string());
    // The build tree's module, for the build tree's programs only (the CLI, tests, benchmarks):
    // an installed copy must never pick up a stale module from a build folder.
    const std::string build_dir = XANIM_BUILD_DIR;
    if (exe.string().rfind(build_dir + "/", 0) == 0) places.emplace_back(XANIM_IMAGE_MODULE_PATH);
    places.push_back((exe.parent_path() / kModuleName).string());
  }
  std::string tried;
  for (const std::string& place : places) {
    if (!tried.empty()) tried += "; ";
    tried += place;
    if (!std::filesystem::exists(place, ec)) {
      tried += " (no such file)";
      continue;
    }
    // RTLD_NOW: a module that cannot resolve a symbol fails here, not in the middle of a write.
    void* handle = dlopen(place.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      tried += std::string(" (") + (why ? why : "dlopen failed") + ")";
      continue;
    }
    auto* entry =
        reinterpret_cast<const Functions* (*)()>(dlsym(handle, "xanim_image_module_functions"));
    const Functions* table = entry ? entry() : nullptr;
    if (table == nullptr || table->abi_version != kAbiVersion) {
      tried += " (not this build's module: rebuild xanim)";
      dlclose(handle);
      continue;
    }
    // Never closed: the table and OpenImageIO stay loaded for the process.
    return Loaded{table, ""};
  }
  return Loaded{nullptr,
                "cannot load the OpenImageIO module that reads textures and images and writes "
                "PNGs and contact sheets; tried " +
                    tried};
}

}  // namespace

Expected<const Functions*> functions() {
  static const Loaded kLoaded = load();  // once per process; thread-safe initialisation
  if (kLoaded.functions == nullptr) return unexpected(kLoaded.error);
  return kLoaded.functions;
}

}  // namespace xanim::render::image_module
