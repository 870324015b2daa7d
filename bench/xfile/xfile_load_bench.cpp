// SPDX-License-Identifier: MIT
//
// Loading .X files with xanim and with Assimp in one process, from the same bytes in memory.
//
// Fairness:
// - Each file is read from disk once, before any timing; both loaders then parse those bytes.
// - xanim: load_memory(copy of the bytes) — the copy into the std::string it takes by value is
//   timed (it only makes xanim look slower). Assimp: Importer::ReadFileFromMemory(bytes, flags 0,
//   hint "x") — no aiProcess_* post-processing step at all. One Importer is reused, as an
//   application would, so registering Assimp's importers is not timed.
// - A timed repetition is a whole load and the release of its result (Model destroyed;
//   Importer::FreeScene), so neither side hides work in a destructor.
// - Repetitions alternate xanim, Assimp, xanim, … after one untimed warm-up of each, so both see
//   the same machine load; the median of each side's repetitions is reported (the minimum too).
//
// Usage: xanim_xfile_bench [corpus dir] [min seconds per file and loader]
// The corpus dir defaults to XANIM_XFILE_BENCH_CORPUS (the shared corpus beside the repository).
// Missing Assimp (at configure time) or missing files: a message and exit 0, since the bench is
// optional equipment, not a test.
#include "anim/xfile/loader.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#if XANIM_BENCH_HAVE_ASSIMP
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#endif

namespace {

using Clock = std::chrono::steady_clock;

struct Stats {
  double median_s = 0;
  double min_s = 0;
  std::size_t reps = 0;
};

Stats summarize(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  Stats s;
  s.reps = t.size();
  s.min_s = t.front();
  s.median_s = t.size() % 2 ? t[t.size() / 2] : 0.5 * (t[t.size() / 2 - 1] + t[t.size() / 2]);
  return s;
}

double mb_per_s(std::size_t bytes, double seconds) {
  return static_cast<double>(bytes) / 1e6 / seconds;
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) {
#if !XANIM_BENCH_HAVE_ASSIMP
  (void)argc;
  (void)argv;
  std::printf(
      "xanim_xfile_bench: Assimp was not found when this build was configured (Debian: "
      "libassimp-dev); nothing to compare against. Skipped.\n");
  return 0;
#else
  namespace fs = std::filesystem;
  const fs::path corpus = argc > 1 ? fs::path(argv[1]) : fs::path(XANIM_XFILE_BENCH_CORPUS);
  const double min_seconds = argc > 2 ? std::atof(argv[2]) : 2.0;
  const char* files[] = {"dxsdk/tiny.x", "assimp/Testwuson.X", "dxsdk/Dwarf.x"};

  std::vector<std::string> missing;
  for (const char* f : files) {
    if (!fs::is_regular_file(corpus / f)) missing.push_back((corpus / f).string());
  }
  if (!missing.empty()) {
    std::printf("xanim_xfile_bench: the shared .X files are missing (%s", missing[0].c_str());
    if (missing.size() > 1) std::printf(" and %zu more", missing.size() - 1);
    std::printf("); pass the corpus folder as the first argument. Skipped.\n");
    return 0;
  }

  Assimp::Importer importer;
  std::printf("%-20s %9s | %11s %11s | %11s %11s | %7s %7s\n", "file", "bytes", "xanim MB/s",
              "best", "Assimp MB/s", "best", "ratio", "best");
  bool below_median = false, below_best = false;
  for (const char* f : files) {
    const std::string bytes = read_file(corpus / f);

    auto run_xanim = [&]() -> bool {
      auto m = xanim::anim::xfile::load_memory(bytes, f);
      return static_cast<bool>(m);
    };
    auto run_assimp = [&]() -> bool {
      const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, "x");
      bool ok = scene != nullptr;
      importer.FreeScene();
      return ok;
    };
    // Warm-up, which also checks that both loaders accept the file (a failing load is no speed).
    {
      auto m = xanim::anim::xfile::load_memory(bytes, f);
      if (!m) {
        std::printf("%s: xanim failed: %s\n", f, m.error().message.c_str());
        return 1;
      }
      const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, "x");
      if (!scene) {
        std::printf("%s: Assimp failed: %s\n", f, importer.GetErrorString());
        return 1;
      }
      std::size_t assimp_vertices = 0, xanim_vertices = 0;
      for (unsigned i = 0; i < scene->mNumMeshes; ++i)
        assimp_vertices += scene->mMeshes[i]->mNumVertices;
      for (const auto& mesh : m->meshes) xanim_vertices += mesh.positions.size();
      std::printf("  %s: xanim %zu meshes, %zu positions; Assimp %u meshes, %zu vertices\n", f,
                  m->meshes.size(), xanim_vertices, scene->mNumMeshes, assimp_vertices);
      importer.FreeScene();
    }

    std::vector<double> tx, ta;
    double spent_x = 0, spent_a = 0;
    while (tx.size() < 5 || spent_x < min_seconds || spent_a < min_seconds) {
      auto t0 = Clock::now();
      bool okx = run_xanim();
      auto t1 = Clock::now();
      bool oka = run_assimp();
      auto t2 = Clock::now();
      if (!okx || !oka) {
        std::printf("%s: a load failed during timing\n", f);
        return 1;
      }
      double dx = std::chrono::duration<double>(t1 - t0).count();
      double da = std::chrono::duration<double>(t2 - t1).count();
      tx.push_back(dx);
      ta.push_back(da);
      spent_x += dx;
      spent_a += da;
    }
    Stats sx = summarize(tx), sa = summarize(ta);
    double ratio = sa.median_s / sx.median_s;
    double ratio_best = sa.min_s / sx.min_s;
    below_median = below_median || ratio < 2.0;
    below_best = below_best || ratio_best < 2.0;
    std::printf("%-20s %9zu | %11.1f %11.1f | %11.1f %11.1f | %6.2fx %6.2fx  (%zu reps each)\n", f,
                bytes.size(), mb_per_s(bytes.size(), sx.median_s), mb_per_s(bytes.size(), sx.min_s),
                mb_per_s(bytes.size(), sa.median_s), mb_per_s(bytes.size(), sa.min_s), ratio,
                ratio_best, sx.reps);
  }
  // Both statistics are printed because the machine may be shared: the median shows typical
  // time under the current load, the best repetition the cost with the least interference.
  std::printf(
      "MB/s = file bytes / load time: median of the repetitions, and the best one. ratio = "
      "Assimp time / xanim time (median; best). Target ratio >= 2 on every file: median %s, "
      "best %s\n",
      below_median ? "MISSED" : "met", below_best ? "MISSED" : "met");
  return 0;
#endif
}
