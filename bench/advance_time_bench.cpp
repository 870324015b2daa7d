// SPDX-License-Identifier: MIT
// AdvanceTime for 64 outputs and 2 enabled tracks, 100 keys per channel: our controller against
// the chapter's GetSRT / AdvanceTime (a literal port, bench/chapter_get_srt.cpp) driving the same
// outputs. Two layouts: "shared", both tracks' sets animate all 64 outputs (so every output is a
// two-track blend: SEMANTICS 3.3's shortest-arc slerp), and "disjoint", each track's set animates
// its own 32 outputs (no blending). Prints ns per output per track for both and their ratios
// (target: ours ≥ 30× faster).
#include "anim/controller.h"
#include "anim/keyframed_set.h"
#include "bench/chapter_get_srt.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace xanim;

constexpr int kOutputs = 64;
constexpr int kTracks = 2;
constexpr int kKeys = 100;
constexpr double kTicksPerSecond = 30.0;
constexpr double kStep = 1.0 / 60.0;

struct SetData {
  std::vector<std::vector<anim::VectorKey>> scale, translation;
  std::vector<std::vector<anim::QuaternionKey>> rotation;
};

SetData make_data(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SetData d;
  d.scale.resize(kOutputs);
  d.translation.resize(kOutputs);
  d.rotation.resize(kOutputs);
  for (int o = 0; o < kOutputs; ++o) {
    for (int k = 0; k < kKeys; ++k) {
      const double t = 3.0 * k;  // 100 keys over 297 ticks ≈ 9.9 s
      d.scale[o].push_back({t, anim::Vec3(1.0 + 0.1 * u(rng), 1.0 + 0.1 * u(rng), 1.0)});
      d.translation[o].push_back({t, anim::Vec3(u(rng), u(rng), u(rng))});
      d.rotation[o].push_back(
          {t, glm::normalize(anim::Quat(1.0 + u(rng), u(rng), u(rng), u(rng)))});
    }
  }
  return d;
}

std::string output_name(int o) {
  return "bone" + std::to_string(o);
}

// Which outputs track t's set animates: all of them (shared) or its own half (disjoint).
bool animates(bool shared, int track, int output) {
  return shared || output / (kOutputs / kTracks) == track;
}

void bm_xanim_advance_time(benchmark::State& state) {
  const bool shared = state.range(0) != 0;
  auto controller = std::move(*anim::AnimationController::create({kOutputs, kTracks, kTracks, 30}));
  std::vector<anim::Mat4> matrices(kOutputs, anim::Mat4(1.0));
  for (int o = 0; o < kOutputs; ++o) {
    controller->register_output(output_name(o), {&matrices[o]});
  }
  for (int t = 0; t < kTracks; ++t) {
    const SetData d = make_data(100 + t);
    auto set = std::move(*anim::KeyframedAnimationSet::create(
        "set" + std::to_string(t), kTicksPerSecond, anim::Playback::loop, kOutputs));
    for (int o = 0; o < kOutputs; ++o) {
      if (!animates(shared, t, o)) continue;
      set->register_animation_srt_keys(output_name(o), d.scale[o], d.rotation[o], d.translation[o]);
    }
    controller->register_animation_set(set);
    controller->set_track_animation_set(t, set);
    controller->set_track_enable(t, true);
    controller->set_track_weight(t, t == 0 ? 0.7 : 0.3);
  }
  for (auto _ : state) {
    controller->advance_time(kStep);
    benchmark::DoNotOptimize(matrices.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(bm_xanim_advance_time)->Arg(1)->Arg(0);

void bm_chapter_advance_time(benchmark::State& state) {
  const bool shared = state.range(0) != 0;
  std::vector<bench::ChapterKeyframedSet> sets(kTracks);
  for (int t = 0; t < kTracks; ++t) {
    const SetData d = make_data(100 + t);
    auto& s = sets[t];
    s.ticks_per_second = kTicksPerSecond;
    s.period_s = 3.0 * (kKeys - 1) / kTicksPerSecond;
    for (int o = 0; o < kOutputs; ++o) {
      if (!animates(shared, t, o)) continue;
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
  std::vector<bench::ChapterTrack> tracks(kTracks);
  for (int t = 0; t < kTracks; ++t) tracks[t].set = &sets[t];
  std::vector<bench::D3dxMatrix> outputs(kOutputs);
  for (auto _ : state) {
    bench::chapter_advance_time(kStep, tracks, outputs);
    benchmark::DoNotOptimize(outputs.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(bm_chapter_advance_time)->Arg(1)->Arg(0);

// Collects each benchmark's time per iteration while printing the usual console output.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ns_per_iteration;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        ns_per_iteration[r.benchmark_name()] =
            r.GetAdjustedRealTime() * (r.time_unit == benchmark::kNanosecond ? 1.0 : 1.0);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nAdvanceTime, %d outputs, %d enabled tracks, %d keys per channel:\n", kOutputs,
              kTracks, kKeys);
  for (const char* layout : {"1", "0"}) {
    const auto ours = reporter.ns_per_iteration.find(std::string("BM_XanimAdvanceTime/") + layout);
    const auto chapter =
        reporter.ns_per_iteration.find(std::string("BM_ChapterAdvanceTime/") + layout);
    if (ours == reporter.ns_per_iteration.end() || chapter == reporter.ns_per_iteration.end()) {
      continue;
    }
    // Shared: every output gets both tracks; disjoint: each output one track.
    const bool shared = layout[0] == '1';
    const double per = shared ? kOutputs * kTracks : kOutputs;
    std::printf(
        "  %-9s xanim %7.1f ns, chapter port %7.1f ns per output per track: %5.1fx "
        "faster (target >= 30x)\n",
        shared ? "shared" : "disjoint", ours->second / per, chapter->second / per,
        chapter->second / ours->second);
  }
  benchmark::Shutdown();
  return 0;
}
