// SPDX-License-Identifier: MIT
// Writes the compressed-buffer fuzzer's seeds: buffers of seeded random clips (one byte of mode,
// 0 = as is, then the buffer; tests/support/random_clip.h) at several bounds, with and without a
// hierarchy, lossless included, so every channel mode and rotation code is in the corpus.
//
// Usage: xanim_compressed_fuzz_seeds <output folder>
#include "anim/compressed_set.h"
#include "tests/support/random_clip.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: xanim_compressed_fuzz_seeds <output folder>\n");
    return 2;
  }
  namespace fs = std::filesystem;
  using namespace xanim::anim;
  const fs::path out(argv[1]);
  fs::create_directories(out);
  int written = 0;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    xanim::test_support::RandomClipOptions o;
    o.seed = seed;
    o.frames = 2 + static_cast<int>(seed);
    o.max_keys = 6;
    o.ticks_per_second = seed % 2 == 0 ? 30.0 : 4800.0;
    o.key_step_ticks = seed % 2 == 0 ? 1.0 : 160.0;
    const auto clip = xanim::test_support::random_clip(o);
    for (double lossiness : {0.0, 0.1, 0.8}) {
      for (bool with_hierarchy : {true, false}) {
        auto buffer =
            compress(*clip.set, CompressFlags::standard, CompressTarget::lossiness(lossiness),
                     with_hierarchy ? &clip.hierarchy : nullptr);
        if (!buffer) {
          std::fprintf(stderr, "seed %u: %s\n", seed, buffer.error().message.c_str());
          return 1;
        }
        const fs::path file = out / ("clip" + std::to_string(seed) + "-l" +
                                     std::to_string(static_cast<int>(lossiness * 10)) +
                                     (with_hierarchy ? "-h" : "") + ".bin");
        std::ofstream f(file, std::ios::binary);
        f.put('\0');
        f.write(reinterpret_cast<const char*>(buffer->data()),
                static_cast<std::streamsize>(buffer->size()));
        if (!f) {
          std::fprintf(stderr, "cannot write %s\n", file.c_str());
          return 1;
        }
        ++written;
      }
    }
  }
  std::printf("wrote %d seeds to %s\n", written, out.c_str());
  return 0;
}
