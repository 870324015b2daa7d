// SPDX-License-Identifier: MIT
//
// Replays inputs through the fuzz target without libFuzzer, so the regression inputs are checked
// by the ordinary g++ build (and under XANIM_SANITIZE by ASan/UBSan) even where clang is absent.
//
// Usage: xanim_xfile_fuzz_replay [--must-load] <file or directory>...
// Directories are read (not recursively, files starting with '.' skipped) in sorted order. Exits
// 1 when no input was found, so a missing or emptied regression folder fails instead of passing
// vacuously; a contract violation traps inside the target (the test fails with the message it
// printed and the file named before it). --must-load also fails for an input that does not load
// (for seeds: a seed the loader rejects only exercises the first error path).
#include "anim/xfile/loader.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> inputs;
  bool must_load = false;
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--must-load") {
      must_load = true;
      continue;
    }
    fs::path p(argv[i]);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> in_dir;
      for (const auto& e : fs::directory_iterator(p, ec)) {
        if (e.is_regular_file() && !e.path().filename().string().starts_with(".")) {
          in_dir.push_back(e.path());
        }
      }
      std::sort(in_dir.begin(), in_dir.end());
      inputs.insert(inputs.end(), in_dir.begin(), in_dir.end());
    } else if (fs::is_regular_file(p, ec)) {
      inputs.push_back(p);
    } else {
      std::fprintf(stderr, "replay: %s is neither a file nor a directory\n", argv[i]);
      return 1;
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "replay: no inputs found\n");
    return 1;
  }
  for (const fs::path& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "replay: cannot read %s\n", p.c_str());
      return 1;
    }
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::printf("replay: %s (%zu bytes)\n", p.c_str(), bytes.size());
    std::fflush(stdout);
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    if (must_load) {
      auto loaded = xanim::anim::xfile::load_memory(bytes, p.string());
      if (!loaded) {
        std::fprintf(stderr, "replay: %s does not load: %s\n", p.c_str(),
                     loaded.error().message.c_str());
        return 1;
      }
    }
  }
  std::printf("replay: %zu input(s) passed\n", inputs.size());
  return 0;
}
