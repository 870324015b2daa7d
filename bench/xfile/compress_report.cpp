// SPDX-License-Identifier: MIT
//
// What compression does to the corpus's animation sets (issue 28): per set, the raw key bytes
// (S/R/T keys × (4-byte time + 12/16/12-byte value)), the compressed bytes and ratio, and the
// max and 99th-percentile world error (virtual vertices at H/60, measured at four times the key
// rate), at the reference precision H/18000 and at lossiness 0.25, 0.4 and 0.8.
//
// Usage: xanim_compress_report [corpus dir] [--strong]
#include "anim/compressed_set.h"
#include "anim/compression_error.h"
#include "anim/xfile/loader.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace xanim;
using namespace xanim::anim;

int main(int argc, char** argv) {
  fs::path corpus = XANIM_XFILE_BENCH_CORPUS;
  CompressFlags flags = CompressFlags::standard;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--strong") == 0) {
      flags = CompressFlags::strong;
    } else {
      corpus = argv[i];
    }
  }
  const char* files[] = {"dxsdk/tiny.x", "assimp/Testwuson.X", "assimp/BCN_Epileptic.X",
                         "assimp/anim_test.x"};
  struct Target {
    const char* label;
    bool precision;
    double lossiness;
  };
  const Target targets[] = {{"H/18000", true, 0.0},
                            {"L=0.25", false, 0.25},
                            {"L=0.4", false, 0.4},
                            {"L=0.8", false, 0.8}};
  std::printf("%-28s %-8s %9s %9s %7s %11s %11s %11s %8s\n", "set", "target", "raw B", "ours B",
              "ratio", "bound/H", "max/H", "p99/H", "ms");
  std::size_t total_raw = 0;
  std::size_t total_ours = 0;
  for (const char* f : files) {
    const fs::path path = corpus / f;
    auto model = xfile::load_file(path);
    if (!model) {
      std::printf("%s: %s (skipped)\n", f, to_string(model.error()).c_str());
      continue;
    }
    for (const auto& set : model->animation_sets) {
      const double h = model_size(*set, &model->hierarchy);
      for (const Target& t : targets) {
        const CompressTarget target = t.precision ? CompressTarget::error(default_precision(h))
                                                  : CompressTarget::lossiness(t.lossiness);
        const auto start = std::chrono::steady_clock::now();
        auto compressed = compress_set(*set, flags, target, &model->hierarchy);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        const std::string label =
            std::string(fs::path(f).filename().string()) + " " + std::string(set->name());
        if (!compressed) {
          std::printf("%-28s %-8s error: %s\n", label.c_str(), t.label,
                      to_string(compressed.error()).c_str());
          continue;
        }
        auto resolved = resolve_target(*set, &model->hierarchy, target);
        ErrorMeasureOptions options;
        options.shell_distance = default_shell_distance(h);
        options.hierarchy = &model->hierarchy;
        options.keep_series = false;
        auto report = measure_error(*set, **compressed, options);
        const std::size_t raw = raw_key_bytes(*set);
        const std::size_t ours = (*compressed)->compressed_data().size();
        if (t.precision) {
          total_raw += raw;
          total_ours += ours;
        }
        std::printf("%-28s %-8s %9zu %9zu %6.1fx %11.3g %11.3g %11.3g %8.1f%s\n", label.c_str(),
                    t.label, raw, ours, ours > 0 ? double(raw) / double(ours) : 0.0,
                    resolved->bound / h, report ? report->max / h : -1.0,
                    report ? report->p99 / h : -1.0, ms,
                    report && report->max > resolved->bound ? "  BOUND EXCEEDED" : "");
      }
    }
  }
  std::printf("total at H/18000: raw %zu B, ours %zu B (%.1fx)\n", total_raw, total_ours,
              total_ours > 0 ? double(total_raw) / double(total_ours) : 0.0);
  return 0;
}
