// SPDX-License-Identifier: MIT
// GetSRT of a compressed set against the keyframed set at the same key density (issue 28's
// target: within 1.5×). The keyframed set is the compressed set's own to_keyframed(): the same
// kept keys, as doubles, so both sample the same number of keys per channel and only the
// decoding differs. Clips: random 64-frame clips (tests/support/random_clip.h), compressed at
// the reference precision H/18000 (quantized channels) and at lossiness 0 (32-bit floats, every
// key kept).
//
// Two ways of moving in time, as advance_time_bench: `random` (every iteration an unrelated
// time: binary searches) and `playback` (1/60 s steps with hints: the controller's path). At the
// end, one line per case: CPU ns per output for both and their ratio.
#include "anim/compressed_set.h"
#include "anim/compression_error.h"
#include "tests/support/random_clip.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

using namespace xanim;
using namespace xanim::anim;

constexpr std::size_t kRandomTimes = 4096;

struct Sets {
  std::shared_ptr<AnimationSet> compressed;
  std::shared_ptr<AnimationSet> keyframed;
  std::size_t kept_keys = 0;
};

// 0: H/18000, 1: lossless.
const Sets& sets(int target) {
  static std::map<int, Sets> cache;
  auto it = cache.find(target);
  if (it != cache.end()) return it->second;
  test_support::RandomClipOptions o;
  o.seed = 2024;
  o.frames = 64;
  o.max_keys = 200;
  o.ticks_per_second = 30.0;
  o.key_step_ticks = 3.0;
  const test_support::RandomClip clip = test_support::random_clip(o);
  const double h = model_size(*clip.set, &clip.hierarchy);
  auto c = compress_set(
      *clip.set, CompressFlags::standard,
      target == 0 ? CompressTarget::error(default_precision(h)) : CompressTarget::lossiness(0.0),
      &clip.hierarchy);
  if (!c) {
    std::fprintf(stderr, "compress: %s\n", c.error().message.c_str());
    std::abort();
  }
  Sets s;
  s.compressed = *c;
  s.keyframed = *(*c)->to_keyframed();
  for (std::size_t a = 0; a < (*c)->animation_count(); ++a) {
    s.kept_keys +=
        (*c)->rotation_key_count(a) + (*c)->translation_key_count(a) + (*c)->scale_key_count(a);
  }
  return cache.emplace(target, std::move(s)).first->second;
}

void run(benchmark::State& state, bool compressed, bool playback) {
  const Sets& s = sets(static_cast<int>(state.range(0)));
  const AnimationSet& set = compressed ? *s.compressed : *s.keyframed;
  const std::size_t n = set.animation_count();
  std::vector<double> times(kRandomTimes);
  std::mt19937 rng(7);
  for (double& t : times) t = std::uniform_real_distribution<double>(0.0, set.period_s())(rng);
  std::vector<SampleHint> hints(n);
  double t = 0.0;
  std::size_t i = 0;
  for (auto _ : state) {
    if (playback) {
      t += 1.0 / 60.0;
      if (t > set.period_s()) t -= set.period_s();
    } else {
      t = times[i++ & (kRandomTimes - 1)];
    }
    for (std::size_t a = 0; a < n; ++a) {
      Srt out;
      if (playback) {
        set.sample_srt_hinted(t, a, &out, &hints[a]);
      } else {
        set.sample_srt(t, a, &out);
      }
      benchmark::DoNotOptimize(out);
    }
  }
  state.counters["outputs"] = static_cast<double>(n);
  state.counters["kept_keys"] = static_cast<double>(s.kept_keys);
}

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_ColorTabular : OO_Tabular) {}
  std::map<std::string, double> cpu_ns;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        cpu_ns[r.benchmark_name()] =
            r.GetAdjustedCPUTime() * 1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  const char* modes[] = {"random", "playback"};
  for (int p = 0; p < 2; ++p) {
    for (int c = 0; c < 2; ++c) {
      const std::string name = std::string(c ? "compressed" : "keyframed") + "/" + modes[p];
      benchmark::RegisterBenchmark(name.c_str(),
                                   [c, p](benchmark::State& st) { run(st, c != 0, p != 0); })
          ->ArgName("lossless")
          ->Arg(0)
          ->Arg(1);
    }
  }
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf(
      "\nGetSRT, CPU ns per output, compressed against keyframed at the same "
      "keys (target: ratio <= 1.5):\n");
  for (int lossless = 0; lossless < 2; ++lossless) {
    const Sets& s = sets(lossless);
    for (const char* mode : modes) {
      const std::string suffix = std::string("/") + mode + "/lossless:" + std::to_string(lossless);
      const auto a = reporter.cpu_ns.find("compressed" + suffix);
      const auto b = reporter.cpu_ns.find("keyframed" + suffix);
      if (a == reporter.cpu_ns.end() || b == reporter.cpu_ns.end()) continue;
      const double n = static_cast<double>(s.compressed->animation_count());
      const double ratio = a->second / b->second;
      std::printf(
          "  %-8s %-9s (%zu kept keys): compressed %.1f ns, keyframed %.1f ns, ratio %.2f "
          "(%s)\n",
          lossless ? "lossless" : "H/18000", mode, s.kept_keys, a->second / n, b->second / n, ratio,
          ratio <= 1.5 ? "met" : "NOT met");
    }
  }
  benchmark::Shutdown();
  return 0;
}
