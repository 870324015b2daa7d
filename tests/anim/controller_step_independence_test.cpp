// SPDX-License-Identifier: MIT
// SEMANTICS 4.2: results do not depend on how time is cut into AdvanceTime steps. Random sets,
// tracks and event schedules are played in one step, in fixed small steps and in random steps;
// global time, track state, poses and callbacks must agree.
#include "anim/controller.h"
#include "anim/keyframed_set.h"

#include "tests/anim/anim_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace xanim::anim {
namespace {

using testing::Recorder;

constexpr int kOutputs = 3;
constexpr std::size_t kTracks = 3;
constexpr double kDuration = 50.0;

struct Scenario {
  std::vector<std::shared_ptr<KeyframedAnimationSet>> sets;
  std::vector<int> payloads = std::vector<int>(64);
  struct Track {
    std::size_t set;
    TrackDesc desc;
  };
  std::vector<Track> tracks;
  struct Ev {
    EventType type;
    std::size_t track;
    double value, start, duration;
    Transition transition;
    bool enable;
  };
  std::vector<Ev> events;
  double blend = 0.5;
};

Scenario make_scenario(std::mt19937& rng) {
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  Scenario sc;
  const int set_count = 2 + pick(2);
  int payload = 0;
  for (int s = 0; s < set_count; ++s) {
    const double tps = pick(2) ? 1.0 : 30.0;
    const Playback pb = static_cast<Playback>(pick(3));
    std::vector<CallbackKey> callbacks;
    const int n_callbacks = pick(4);
    const double period_ticks = uni(2.0, 12.0) * tps;
    for (int i = 0; i < n_callbacks; ++i) {
      callbacks.push_back({uni(0.0, period_ticks), &sc.payloads[payload++]});
    }
    auto set =
        *KeyframedAnimationSet::create("set" + std::to_string(s), tps, pb, kOutputs, callbacks);
    for (int o = 0; o < kOutputs; ++o) {
      if (pick(4) == 0) continue;  // not every set animates every output
      std::vector<VectorKey> sk, tk;
      std::vector<QuaternionKey> rk;
      const int n = 1 + pick(5);
      for (int k = 0; k < n; ++k) {
        const double t = k == n - 1 ? period_ticks : uni(0.0, period_ticks);
        sk.push_back({t, Vec3(uni(0.5, 2), uni(0.5, 2), uni(0.5, 2))});
        tk.push_back({t, Vec3(uni(-10, 10), uni(-10, 10), uni(-10, 10))});
        rk.push_back({t, glm::normalize(Quat(uni(-1, 1), uni(-1, 1), uni(-1, 1), uni(-1, 1)))});
      }
      EXPECT_EQ(set->register_animation_srt_keys("out" + std::to_string(o), sk, rk, tk),
                D3dxStatus::ok);
    }
    sc.sets.push_back(set);
  }
  for (std::size_t t = 0; t < kTracks; ++t) {
    Scenario::Track tr;
    tr.set = static_cast<std::size_t>(pick(set_count));
    tr.desc.enable = pick(4) != 0;
    tr.desc.weight = uni(0.1, 1.5);
    tr.desc.speed = uni(-1.0, 2.5);
    tr.desc.position_s = uni(-5.0, 5.0);
    tr.desc.priority = pick(2) ? Priority::high : Priority::low;
    sc.tracks.push_back(tr);
  }
  sc.blend = uni(0.0, 1.0);
  const int n_events = 4 + pick(12);
  for (int i = 0; i < n_events; ++i) {
    Scenario::Ev e;
    e.type = static_cast<EventType>(pick(5));
    e.track = static_cast<std::size_t>(pick(kTracks));
    e.start = uni(0.0, kDuration);
    e.duration = pick(5) == 0 ? 0.0 : uni(0.0, 8.0);
    e.transition = pick(2) ? Transition::linear : Transition::ease_in_ease_out;
    e.enable = pick(2) != 0;
    switch (e.type) {
      case EventType::track_speed:
        e.value = uni(-2.0, 3.0);
        break;
      case EventType::track_weight:
        e.value = uni(0.0, 1.5);
        break;
      case EventType::track_position:
        e.value = uni(-10.0, 30.0);
        break;
      case EventType::priority_blend:
        e.value = uni(0.0, 1.0);
        break;
      case EventType::track_enable:
        e.value = 0.0;
        break;
    }
    sc.events.push_back(e);
  }
  return sc;
}

struct Run {
  std::unique_ptr<AnimationController> controller;
  std::vector<Srt> outputs = std::vector<Srt>(kOutputs);
  Recorder callbacks;

  // An output no enabled track animates keeps whatever it held (SEMANTICS 3.4), which depends on
  // history; a NaN sentinel before every advance makes the comparison about the last pose only.
  // Each advance also checks that the mix posed into a span of the caller's
  // (AnimationController::pose_outputs) is, bit for bit, what the registered pointers received.
  D3dxStatus advance(double dt) {
    for (Srt& s : outputs) s.translation.x = std::numeric_limits<double>::quiet_NaN();
    const D3dxStatus status = controller->advance_time(dt, &callbacks);
    std::vector<Srt> posed = outputs;
    EXPECT_EQ(controller->pose_outputs(std::span<Srt>(posed)), D3dxStatus::ok);
    for (int o = 0; o < kOutputs; ++o) {
      const Srt& a = posed[o];
      const Srt& b = outputs[o];
      const bool same =
          std::isnan(b.translation.x)
              ? std::isnan(a.translation.x)
              : a.scale == b.scale && a.rotation == b.rotation && a.translation == b.translation;
      EXPECT_TRUE(same) << "output " << o << " at " << controller->time_s();
      if (!same) return D3dxStatus::invalid_call;  // stop the run at the first difference
    }
    return status;
  }
};

std::unique_ptr<Run> start(const Scenario& sc) {
  auto run = std::make_unique<Run>();
  run->controller = *AnimationController::create({kOutputs, 8, kTracks, 64});
  AnimationController& c = *run->controller;
  for (int o = 0; o < kOutputs; ++o) {
    Srt& s = run->outputs[o];
    EXPECT_EQ(c.register_output("out" + std::to_string(o),
                                {nullptr, &s.scale, &s.rotation, &s.translation}),
              D3dxStatus::ok);
  }
  for (const auto& set : sc.sets) EXPECT_EQ(c.register_animation_set(set), D3dxStatus::ok);
  for (std::size_t t = 0; t < kTracks; ++t) {
    EXPECT_EQ(c.set_track_animation_set(t, sc.sets[sc.tracks[t].set]), D3dxStatus::ok);
    EXPECT_EQ(c.set_track_desc(t, sc.tracks[t].desc), D3dxStatus::ok);
  }
  EXPECT_EQ(c.set_priority_blend(sc.blend), D3dxStatus::ok);
  for (const auto& e : sc.events) {
    EventHandle h = kNullEvent;
    switch (e.type) {
      case EventType::track_speed:
        h = c.key_track_speed(e.track, e.value, e.start, e.duration, e.transition);
        break;
      case EventType::track_weight:
        h = c.key_track_weight(e.track, e.value, e.start, e.duration, e.transition);
        break;
      case EventType::track_position:
        h = c.key_track_position(e.track, e.value, e.start);
        break;
      case EventType::track_enable:
        h = c.key_track_enable(e.track, e.enable, e.start);
        break;
      case EventType::priority_blend:
        h = c.key_priority_blend(e.value, e.start, e.duration, e.transition);
        break;
    }
    EXPECT_NE(h, kNullEvent);
  }
  return run;
}

bool close(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}

void expect_same(const Run& a, const Run& b, const char* label) {
  SCOPED_TRACE(label);
  const AnimationController& ca = *a.controller;
  const AnimationController& cb = *b.controller;
  EXPECT_TRUE(close(ca.time_s(), cb.time_s()));
  EXPECT_TRUE(close(ca.priority_blend(), cb.priority_blend()));
  for (std::size_t t = 0; t < kTracks; ++t) {
    TrackDesc da, db;
    ASSERT_EQ(ca.get_track_desc(t, &da), D3dxStatus::ok);
    ASSERT_EQ(cb.get_track_desc(t, &db), D3dxStatus::ok);
    EXPECT_TRUE(close(da.position_s, db.position_s)) << da.position_s << " vs " << db.position_s;
    EXPECT_TRUE(close(da.weight, db.weight)) << t;
    EXPECT_TRUE(close(da.speed, db.speed)) << t;
    EXPECT_EQ(da.enable, db.enable) << t;
  }
  for (int o = 0; o < kOutputs; ++o) {
    const Srt& sa = a.outputs[o];
    const Srt& sb = b.outputs[o];
    ASSERT_EQ(std::isnan(sa.translation.x), std::isnan(sb.translation.x)) << o;
    if (std::isnan(sa.translation.x)) continue;
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(close(sa.scale[i], sb.scale[i])) << o;
      EXPECT_TRUE(close(sa.translation[i], sb.translation[i])) << o;
    }
    EXPECT_TRUE(testing::rotation_near(sa.rotation, sb.rotation, 1e-9)) << o;
  }
  const auto& ea = a.callbacks.events;
  const auto& eb = b.callbacks.events;
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t i = 0; i < ea.size(); ++i) {
    EXPECT_EQ(ea[i].track, eb[i].track) << i;
    EXPECT_EQ(ea[i].payload, eb[i].payload) << i;
    EXPECT_TRUE(close(ea[i].global_time_s, eb[i].global_time_s))
        << i << ": " << ea[i].global_time_s << " vs " << eb[i].global_time_s;
    EXPECT_TRUE(close(ea[i].position_s, eb[i].position_s)) << i;
  }
}

TEST(ControllerStepIndependence, OneStepFixedStepsAndRandomStepsAgree) {
  for (unsigned seed = 1; seed <= 25; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    const Scenario sc = make_scenario(rng);

    auto one = start(sc);
    ASSERT_EQ(one->advance(kDuration), D3dxStatus::ok);

    auto fixed = start(sc);
    const int steps = 5000;
    for (int i = 0; i < steps; ++i) {
      // Land exactly on kDuration at the end, as a frame loop computing t_k − t_{k−1} does.
      const double t0 = kDuration * i / steps, t1 = kDuration * (i + 1) / steps;
      ASSERT_EQ(fixed->advance(t1 - t0), D3dxStatus::ok);
    }
    // Summed steps drift from kDuration by rounding; close the gap so every run ends at the same
    // global time.
    const double gap = kDuration - fixed->controller->time_s();
    ASSERT_EQ(fixed->advance(std::max(gap, 0.0)), D3dxStatus::ok);

    auto random = start(sc);
    std::uniform_real_distribution<double> step(0.0, 1.5);
    while (random->controller->time_s() < kDuration) {
      const double dt = std::min(step(rng), kDuration - random->controller->time_s());
      ASSERT_EQ(random->advance(std::max(dt, 0.0)), D3dxStatus::ok);
      if (dt <= 0.0) break;
    }

    expect_same(*one, *fixed, "one vs fixed");
    expect_same(*one, *random, "one vs random");
    if (::testing::Test::HasFailure()) return;
  }
}

}  // namespace
}  // namespace xanim::anim
