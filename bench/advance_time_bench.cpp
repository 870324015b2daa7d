// SPDX-License-Identifier: MIT
// AdvanceTime for 64 outputs and 2 enabled tracks: our controller against the chapter's GetSRT /
// AdvanceTime (a literal port, bench/chapter_get_srt.cpp, which copies every key and scans them
// linearly on every lookup) driving the same outputs.
//
// Every benchmark takes two arguments: the layout and the number of keys per channel (100 or
// 1000). "shared": both tracks' sets animate all 64 outputs, so every output is a two-track blend
// (SEMANTICS 3.3's shortest-arc slerp); "disjoint": each track's set animates its own 32 outputs
// (no blending). Two ways of moving in time:
//   advance_time  playback: every iteration advances by one 1/60 s frame, the timed frames
//                 centred on the middle of the clip (centred_start_s says why);
//   random_time   random access: every iteration puts each track at an unrelated time (a fixed
//                 pseudo-random sequence over the set's period), so no cached key position helps.
// At the end, one line per case: CPU ns per output per track for both and their ratio, with the
// target where there is one, both at 1000 keys (ours ≥ 30× faster in playback; ≥ 10× faster
// than the port's linear re-seek at random times).
#include "anim/controller.h"
#include "anim/keyframed_set.h"
#include "bench/chapter_get_srt.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

using namespace xanim;

constexpr int kOutputs = 64;
constexpr int kTracks = 2;
constexpr double kTicksPerSecond = 30.0;
constexpr double kTicksBetweenKeys = 3.0;
constexpr double kStep = 1.0 / 60.0;
constexpr std::size_t kRandomTimes = 4096;  // a power of two: the sequence index wraps with a mask
constexpr unsigned kRandomSeed = 2024;
const std::vector<int> kKeyCounts = {100, 1000};

// A benchmark's arguments: state.range(0) is the layout (1 shared, 0 disjoint), range(1) the
// number of keys per channel.
struct Case {
  bool shared;
  int keys;
};
Case case_of(const benchmark::State& state) {
  return {state.range(0) != 0, static_cast<int>(state.range(1))};
}
void all_cases(benchmark::internal::Benchmark* b) {
  b->ArgNames({"shared", "keys"});
  for (const int keys : kKeyCounts) {
    b->Args({1, keys});
    b->Args({0, keys});
  }
}

// 100 keys span 297 ticks ≈ 9.9 s; 1000 keys, 2997 ticks ≈ 99.9 s.
double period_s(int keys) {
  return kTicksBetweenKeys * (keys - 1) / kTicksPerSecond;
}

struct SetData {
  std::vector<std::vector<anim::VectorKey>> scale, translation;
  std::vector<std::vector<anim::QuaternionKey>> rotation;
};

SetData make_data(unsigned seed, int keys) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SetData d;
  d.scale.resize(kOutputs);
  d.translation.resize(kOutputs);
  d.rotation.resize(kOutputs);
  for (int o = 0; o < kOutputs; ++o) {
    for (int k = 0; k < keys; ++k) {
      const double t = kTicksBetweenKeys * k;
      d.scale[o].push_back({t, anim::Vec3(1.0 + 0.1 * u(rng), 1.0 + 0.1 * u(rng), 1.0)});
      d.translation[o].push_back({t, anim::Vec3(u(rng), u(rng), u(rng))});
      d.rotation[o].push_back(
          {t, glm::normalize(anim::Quat(1.0 + u(rng), u(rng), u(rng), u(rng)))});
    }
  }
  return d;
}

// Where playback starts: the frames a run times are centred on the middle of the clip. The port's
// cost grows linearly with the position (its scan starts at the first key), so a window centred
// on the middle costs the loop's average whatever its length (modulo the period, what lies past
// one end pairs with what lies before the other). Started at 0, a short run at 1000 keys (a 5994
// frame loop) would time only the cheap start of the clip. Ours costs the same everywhere.
double centred_start_s(const benchmark::State& state, int keys) {
  const double period = period_s(keys);
  const double start =
      std::fmod(0.5 * period - 0.5 * kStep * static_cast<double>(state.max_iterations), period);
  return start < 0.0 ? start + period : start;
}

// Track positions uniform in [0, period), from mt19937's raw output (fully specified by the
// standard, unlike the distributions) so every platform replays the same sequence.
std::vector<double> random_times(double period) {
  std::mt19937 rng(kRandomSeed);
  std::vector<double> times(kRandomTimes);
  for (double& t : times) t = period * (static_cast<double>(rng()) / 4294967296.0);
  return times;
}

std::string output_name(int o) {
  return "bone" + std::to_string(o);
}

// Which outputs track t's set animates: all of them (shared) or its own half (disjoint).
bool animates(bool shared, int track, int output) {
  return shared || output / (kOutputs / kTracks) == track;
}

// Our controller with both tracks enabled and the outputs written as matrices.
struct OursRig {
  std::unique_ptr<anim::AnimationController> controller;
  std::vector<anim::Mat4> matrices;
};

std::unique_ptr<OursRig> make_ours(const Case& c) {
  auto rig = std::make_unique<OursRig>();
  rig->controller = std::move(*anim::AnimationController::create({kOutputs, kTracks, kTracks, 30}));
  rig->matrices.assign(kOutputs, anim::Mat4(1.0));
  for (int o = 0; o < kOutputs; ++o) {
    rig->controller->register_output(output_name(o), {&rig->matrices[o]});
  }
  for (int t = 0; t < kTracks; ++t) {
    const SetData d = make_data(100 + t, c.keys);
    auto set = std::move(*anim::KeyframedAnimationSet::create(
        "set" + std::to_string(t), kTicksPerSecond, anim::Playback::loop, kOutputs));
    for (int o = 0; o < kOutputs; ++o) {
      if (!animates(c.shared, t, o)) continue;
      set->register_animation_srt_keys(output_name(o), d.scale[o], d.rotation[o], d.translation[o]);
    }
    rig->controller->register_animation_set(set);
    rig->controller->set_track_animation_set(t, set);
    rig->controller->set_track_enable(t, true);
    rig->controller->set_track_weight(t, t == 0 ? 0.7 : 0.3);
  }
  return rig;
}

// The chapter's sets (float keys, as D3DX stores them), one track each.
struct ChapterRig {
  std::vector<bench::ChapterKeyframedSet> sets;
  std::vector<bench::ChapterTrack> tracks;
  std::vector<bench::D3dxMatrix> outputs;
};

std::unique_ptr<ChapterRig> make_chapter(const Case& c) {
  auto rig = std::make_unique<ChapterRig>();
  rig->sets.resize(kTracks);
  for (int t = 0; t < kTracks; ++t) {
    const SetData d = make_data(100 + t, c.keys);
    auto& s = rig->sets[t];
    s.ticks_per_second = kTicksPerSecond;
    s.period_s = period_s(c.keys);
    for (int o = 0; o < kOutputs; ++o) {
      if (!animates(c.shared, t, o)) continue;
      bench::ChapterKeyframedSet::Animation a;
      a.name = output_name(o);
      for (const auto& k : d.scale[o]) {
        a.scale.push_back(
            {float(k.time_ticks), {float(k.value.x), float(k.value.y), float(k.value.z)}});
      }
      for (const auto& k : d.translation[o]) {
        a.translation.push_back(
            {float(k.time_ticks), {float(k.value.x), float(k.value.y), float(k.value.z)}});
      }
      for (const auto& k : d.rotation[o]) {
        a.rotation.push_back(
            {float(k.time_ticks),
             {float(k.value.x), float(k.value.y), float(k.value.z), float(k.value.w)}});
      }
      s.animations.push_back(std::move(a));
    }
  }
  rig->tracks.resize(kTracks);
  for (int t = 0; t < kTracks; ++t) rig->tracks[t].set = &rig->sets[t];
  rig->outputs.resize(kOutputs);
  return rig;
}

void bm_xanim_advance_time(benchmark::State& state) {
  const Case c = case_of(state);
  const auto rig = make_ours(c);
  for (int t = 0; t < kTracks; ++t) {
    rig->controller->set_track_position(t, centred_start_s(state, c.keys));
  }
  for (auto _ : state) {
    rig->controller->advance_time(kStep);
    benchmark::DoNotOptimize(rig->matrices.data());
    benchmark::ClobberMemory();
  }
}

void bm_chapter_advance_time(benchmark::State& state) {
  const Case c = case_of(state);
  const auto rig = make_chapter(c);
  for (auto& track : rig->tracks) track.position = centred_start_s(state, c.keys);
  for (auto _ : state) {
    bench::chapter_advance_time(kStep, rig->tracks, rig->outputs);
    benchmark::DoNotOptimize(rig->outputs.data());
    benchmark::ClobberMemory();
  }
}

// Random access through the controller, as a D3DX user poses a scene at an arbitrary time:
// set_track_position on every track (a jump), then advance_time(0), which writes the blended
// pose of that instant to the registered outputs. This rather than calling the set's sample_srt
// (the pure function of (set, time) writing caller-owned memory) directly: it is the same call
// path as playback, including the two-track blend and the matrices, so the two cases compare.
// The controller still keeps its per-track lookup hints, but at unrelated times they miss and
// every channel falls back to the binary search.
void bm_xanim_random_time(benchmark::State& state) {
  const Case c = case_of(state);
  const auto rig = make_ours(c);
  const std::vector<double> times = random_times(period_s(c.keys));
  std::size_t next = 0;
  for (auto _ : state) {
    for (int t = 0; t < kTracks; ++t) {
      rig->controller->set_track_position(t, times[next++ & (kRandomTimes - 1)]);
    }
    rig->controller->advance_time(0.0);
    benchmark::DoNotOptimize(rig->matrices.data());
    benchmark::ClobberMemory();
  }
}

// The port at the same times: chapter_get_srt scans from the first key on every call, so this is
// the linear re-seek from the start.
void bm_chapter_random_time(benchmark::State& state) {
  const Case c = case_of(state);
  const auto rig = make_chapter(c);
  const std::vector<double> times = random_times(period_s(c.keys));
  std::size_t next = 0;
  for (auto _ : state) {
    for (auto& track : rig->tracks) track.position = times[next++ & (kRandomTimes - 1)];
    bench::chapter_advance_time(0.0, rig->tracks, rig->outputs);
    benchmark::DoNotOptimize(rig->outputs.data());
    benchmark::ClobberMemory();
  }
}

// Registered by these names so that the summary looks results up by the same strings.
struct Pair {
  const char* ours;
  const char* port;
  const char* what;
  void (*run_ours)(benchmark::State&);
  void (*run_port)(benchmark::State&);
};
const Pair kPlayback = {"xanim_advance_time", "chapter_advance_time", "playback",
                        bm_xanim_advance_time, bm_chapter_advance_time};
const Pair kRandomAccess = {"xanim_random_time", "chapter_random_time", "random times",
                            bm_xanim_random_time, bm_chapter_random_time};

// The summary, shared and disjoint for each: the port's cost over ours and the target for it (0:
// none). The random-time target is set at 1000 keys, where the port's linear re-seek costs about
// what ozz-animation's sampling from a fresh context does (~2000 ns per track-sample); at 100 keys
// the re-seek is short and the line is for information.
struct SummaryLine {
  const Pair* pair;
  int keys;
  double target;
};
const SummaryLine kSummary[] = {
    // At 100 keys the port's scan is short; the 30x target is set at 1000 keys (issue 14), and
    // this line is for information (it measured 6.6-8.9x when the target was moved).
    {&kPlayback, 100, 0.0},
    {&kPlayback, 1000, 30.0},
    {&kRandomAccess, 100, 0.0},
    {&kRandomAccess, 1000, 10.0},
};

std::string run_name(const char* benchmark, bool shared, int keys) {
  return std::string(benchmark) + "/shared:" + (shared ? "1" : "0") +
         "/keys:" + std::to_string(keys);
}

// Collects each benchmark's CPU time per iteration, in ns, while printing the usual console
// output. CPU rather than wall time: the benchmarks are single-threaded, and on a shared machine
// wall time also counts the time the process waited for a core.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  // Colours only on a terminal (a reporter made here does not read --benchmark_color).
  RatioReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_ColorTabular : OO_Tabular) {}
  std::map<std::string, double> cpu_ns_per_iteration;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        cpu_ns_per_iteration[r.benchmark_name()] =
            r.GetAdjustedCPUTime() * 1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  for (const Pair* p : {&kPlayback, &kRandomAccess}) {
    benchmark::RegisterBenchmark(p->ours, p->run_ours)->Apply(all_cases);
    benchmark::RegisterBenchmark(p->port, p->run_port)->Apply(all_cases);
  }
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf(
      "\n%d outputs, %d enabled tracks; CPU ns per output per track, ours against the "
      "chapter port:\n",
      kOutputs, kTracks);
  for (const SummaryLine& line : kSummary) {
    const Pair& p = *line.pair;
    for (const bool shared : {true, false}) {
      const char* layout = shared ? "shared" : "disjoint";
      const auto ours = reporter.cpu_ns_per_iteration.find(run_name(p.ours, shared, line.keys));
      const auto port = reporter.cpu_ns_per_iteration.find(run_name(p.port, shared, line.keys));
      if (ours == reporter.cpu_ns_per_iteration.end() ||
          port == reporter.cpu_ns_per_iteration.end()) {
        std::printf("  %s, %d keys %s: not run (filtered out)\n", p.what, line.keys, layout);
        continue;
      }
      // Shared: every output gets both tracks; disjoint: each output one track.
      const double samples = shared ? kOutputs * kTracks : kOutputs;
      const double ratio = port->second / ours->second;
      std::printf("  %s, %d keys %s: ours %.1f ns, port %.1f ns, ratio %.1f", p.what, line.keys,
                  layout, ours->second / samples, port->second / samples, ratio);
      if (line.target > 0.0) {
        std::printf(" (target >= %.0f: %s)\n", line.target,
                    ratio >= line.target ? "met" : "NOT met");
      } else {
        std::printf(" (no target)\n");
      }
    }
  }
  benchmark::Shutdown();
  return 0;
}
