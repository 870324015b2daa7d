// SPDX-License-Identifier: MIT
// Compressed animation sets (anim/compressed_set.h): invalid inputs and damaged buffers first,
// then what a user relies on — the bound holds at every grid time on generated clips, lossiness
// 0 gives the keyframed poses back, callbacks and periods carry over, a controller plays the
// compressed set as it plays the original, and sampling is pure and allocation-free.
#include "anim/compressed_set.h"

#include "anim/compression_error.h"
#include "anim/controller.h"
#include "anim_test_util.h"
#include "tests/support/allocation_count.h"
#include "tests/support/random_clip.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace xanim::anim {
namespace {

using test_support::random_clip;
using test_support::RandomClip;
using test_support::RandomClipOptions;
using testing::fails_with_invalid_call;

// 1 tick per second. "bone": translation keys at 0, 2, 4, 6, 8 on a straight line (so the
// middle three are redundant), rotation keys at 0 and 8:
//   T: 0 ── 2 ── 4 ── 6 ── 8      R: 0 ─────────────── 8
std::shared_ptr<KeyframedAnimationSet> line_set(std::vector<CallbackKey> callbacks = {},
                                                Playback playback = Playback::loop) {
  auto set = KeyframedAnimationSet::create("walk", 1.0, playback, 2, callbacks);
  EXPECT_TRUE(set);
  std::vector<VectorKey> t;
  for (int k = 0; k <= 4; ++k) t.push_back({2.0 * k, Vec3(0.5 * k, 0.0, 1.0)});
  const QuaternionKey r[2] = {{0.0, Quat(1, 0, 0, 0)},
                              {8.0, glm::conjugate(testing::axis_angle(Vec3(0, 1, 0), 0.5))}};
  EXPECT_EQ((*set)->register_animation_srt_keys("bone", {}, r, t), D3dxStatus::ok);
  return *set;
}

std::vector<std::byte> compressed(const KeyframedAnimationSet& set, CompressTarget target,
                                  const FrameHierarchy* h = nullptr,
                                  CompressFlags flags = CompressFlags::standard) {
  auto buffer = compress(set, flags, target, h);
  EXPECT_TRUE(buffer) << (buffer ? "" : buffer.error().message);
  return buffer ? *buffer : std::vector<std::byte>{};
}

Expected<std::shared_ptr<CompressedAnimationSet>> decode(std::span<const std::byte> buffer) {
  return create_compressed_set("walk", 1.0, Playback::loop, buffer);
}

// Rewrites the size and CRC fields after an edit, so that the edit reaches the parser.
void reseal(std::vector<std::byte>& b) {
  auto put = [&](std::size_t at, std::uint32_t v) {
    for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFF);
  };
  put(8, static_cast<std::uint32_t>(b.size()));
  put(12, 0);
  // CRC-32 as zlib computes it (format doc): recomputed here independently of the reader.
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::byte x : b) {
    c ^= static_cast<std::uint8_t>(x);
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
  }
  put(12, c ^ 0xFFFFFFFFU);
}

// --- Invalid inputs ---------------------------------------------------------------------------

TEST(Compress, RefusesLossinessOutsideZeroToOneABadBoundShellOrFlag) {
  auto set = line_set();
  for (double l : {-0.1, 1.5, std::nan("")}) {
    EXPECT_TRUE(fails_with_invalid_call(
        compress(*set, CompressFlags::standard, CompressTarget::lossiness(l))))
        << l;
  }
  for (double e : {-1.0, double(INFINITY), std::nan("")}) {
    EXPECT_TRUE(
        fails_with_invalid_call(compress(*set, CompressFlags::standard, CompressTarget::error(e))))
        << e;
  }
  EXPECT_TRUE(fails_with_invalid_call(
      compress(*set, CompressFlags::standard, CompressTarget::error(0.1, -1.0))));
  EXPECT_TRUE(fails_with_invalid_call(
      compress(*set, static_cast<CompressFlags>(7), CompressTarget::lossiness(0.5))));
}

TEST(CreateCompressedSet, RefusesBadTicksPlaybackAndCallbackTimes) {
  const auto buffer = compressed(*line_set(), CompressTarget::lossiness(0.5));
  EXPECT_TRUE(fails_with_invalid_call(create_compressed_set("w", 0.0, Playback::loop, buffer)));
  EXPECT_TRUE(
      fails_with_invalid_call(create_compressed_set("w", std::nan(""), Playback::loop, buffer)));
  EXPECT_TRUE(
      fails_with_invalid_call(create_compressed_set("w", 1.0, static_cast<Playback>(9), buffer)));
  const CallbackKey bad[1] = {{-1.0, nullptr}};
  EXPECT_TRUE(
      fails_with_invalid_call(create_compressed_set("w", 1.0, Playback::loop, buffer, bad)));
}

TEST(CreateCompressedSet, RefusesWhatIsNotABufferOfThisVersion) {
  std::vector<std::byte> empty;
  auto r = decode(empty);
  ASSERT_TRUE(fails_with_invalid_call(r));
  EXPECT_NE(r.error().message.find("\"walk\""), std::string::npos) << r.error().message;
  std::vector<std::byte> text(40, std::byte{'x'});
  r = decode(text);
  ASSERT_TRUE(fails_with_invalid_call(r));
  EXPECT_NE(r.error().message.find("XACS"), std::string::npos) << r.error().message;
  // A buffer of version 2, otherwise intact.
  auto v2 = compressed(*line_set(), CompressTarget::lossiness(0.5));
  v2[4] = std::byte{2};
  reseal(v2);
  r = decode(v2);
  ASSERT_TRUE(fails_with_invalid_call(r));
  EXPECT_NE(r.error().message.find("version 2"), std::string::npos) << r.error().message;
}

TEST(CreateCompressedSet, EveryTruncationIsAnError) {
  const auto buffer = compressed(*line_set(), CompressTarget::lossiness(0.5));
  ASSERT_GT(buffer.size(), 16u);
  for (std::size_t n = 0; n < buffer.size(); ++n) {
    EXPECT_TRUE(fails_with_invalid_call(decode(std::span(buffer).first(n)))) << n << " bytes";
  }
  // And an extra byte.
  auto longer = buffer;
  longer.push_back(std::byte{0});
  EXPECT_TRUE(fails_with_invalid_call(decode(longer)));
}

TEST(CreateCompressedSet, EveryFlippedBitIsAnError) {
  const auto buffer = compressed(*line_set(), CompressTarget::lossiness(0.5));
  for (std::size_t bit = 0; bit < buffer.size() * 8; ++bit) {
    auto damaged = buffer;
    damaged[bit / 8] ^= static_cast<std::byte>(1U << (bit % 8));
    EXPECT_TRUE(fails_with_invalid_call(decode(damaged))) << "bit " << bit;
  }
}

TEST(CreateCompressedSet, ResealedDamageIsAnErrorOrASetThatSamplesFinitely) {
  // With the CRC rewritten the parser sees the damage itself: it must refuse it, or give a set
  // whose every sample is finite (a flipped value bit is a different, valid buffer).
  const RandomClip clip = random_clip({.seed = 7, .frames = 4, .max_keys = 6});
  const auto buffer = compressed(*clip.set, CompressTarget::lossiness(0.3), &clip.hierarchy);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 400; ++trial) {
    auto damaged = buffer;
    const std::size_t at = 16 + rng() % (damaged.size() - 16);
    damaged[at] ^= static_cast<std::byte>(1U << (rng() % 8));
    if (trial % 3 == 0) damaged.resize(16 + rng() % (damaged.size() - 16));
    reseal(damaged);
    auto set = decode(damaged);
    if (!set) {
      EXPECT_TRUE(fails_with_invalid_call(set));
      continue;
    }
    for (std::size_t a = 0; a < (*set)->animation_count(); ++a) {
      for (double t : {0.0, 0.01, 0.1, 1.0}) {
        Srt srt;
        ASSERT_EQ((*set)->sample_srt(t, a, &srt), D3dxStatus::ok);
        EXPECT_TRUE(std::isfinite(srt.rotation.w + srt.scale.x + srt.translation.z));
      }
    }
  }
}

// --- The bound --------------------------------------------------------------------------------

double measured_max(const KeyframedAnimationSet& original, const AnimationSet& candidate,
                    const FrameHierarchy* h, double shell) {
  ErrorMeasureOptions o;
  o.shell_distance = shell;
  o.hierarchy = h;
  o.keep_series = false;
  auto r = measure_error(original, candidate, o);
  EXPECT_TRUE(r);
  return r ? r->max : INFINITY;
}

TEST(Compress, HoldsTheBoundOnGeneratedClipsWithAndWithoutAHierarchy) {
  // Seeded clips: random trees of 3 to 9 frames, 2 to 16 keys per channel at random gaps,
  // tick rates 24 and 4800; bounds from the reference precision to lossiness 0.8.
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    RandomClipOptions o;
    o.seed = seed;
    o.frames = 3 + static_cast<int>(seed % 8);
    o.max_keys = 4 + static_cast<int>(seed * 2);
    o.ticks_per_second = seed % 2 == 0 ? 24.0 : 4800.0;
    o.key_step_ticks = seed % 2 == 0 ? 1.0 : 160.0;
    o.bone_length = 0.5 * seed;
    const RandomClip clip = random_clip(o);
    for (const FrameHierarchy* h : {&clip.hierarchy, static_cast<const FrameHierarchy*>(nullptr)}) {
      const double size = model_size(*clip.set, h);
      for (const CompressTarget& target :
           {CompressTarget::error(default_precision(size)), CompressTarget::lossiness(0.25),
            CompressTarget::lossiness(0.8)}) {
        auto set = compress_set(*clip.set, CompressFlags::standard, target, h);
        ASSERT_TRUE(set) << set.error().message;
        auto resolved = resolve_target(*clip.set, h, target);
        ASSERT_TRUE(resolved);
        EXPECT_LE(measured_max(*clip.set, **set, h, resolved->shell_distance), resolved->bound)
            << "seed " << seed << (h != nullptr ? " with" : " without") << " hierarchy, bound "
            << resolved->bound;
      }
    }
  }
}

TEST(Compress, StrongHoldsTheSameBoundInNoMoreBytes) {
  const RandomClip clip = random_clip({.seed = 11, .frames = 5, .max_keys = 10});
  const CompressTarget target = CompressTarget::lossiness(0.3);
  const auto standard = compressed(*clip.set, target, &clip.hierarchy, CompressFlags::standard);
  const auto strong = compressed(*clip.set, target, &clip.hierarchy, CompressFlags::strong);
  EXPECT_LE(strong.size(), standard.size());
  auto set = create_compressed_set("s", clip.set->ticks_per_second(), Playback::loop, strong);
  ASSERT_TRUE(set);
  auto resolved = resolve_target(*clip.set, &clip.hierarchy, target);
  EXPECT_LE(measured_max(*clip.set, **set, &clip.hierarchy, resolved->shell_distance),
            resolved->bound);
}

TEST(Compress, KeepsOnlyTheKeysTheBoundNeeds) {
  // T is a straight line at constant speed: its first and last keys suffice; R has two keys.
  auto set = compress_set(*line_set(), CompressFlags::standard, CompressTarget::error(1e-3));
  ASSERT_TRUE(set) << set.error().message;
  EXPECT_EQ((*set)->translation_key_count(0), 2u);
  EXPECT_EQ((*set)->rotation_key_count(0), 2u);
  EXPECT_EQ((*set)->scale_key_count(0), 0u);  // no scale keys: the identity
  EXPECT_LT((*set)->compressed_data().size(), raw_key_bytes(*line_set()));
}

TEST(Compress, LossinessZeroGivesTheKeyframedPosesBack) {
  // Float keys are stored as floats: every sample, at keys and between, is the keyframed one.
  const RandomClip clip = random_clip({.seed = 5, .frames = 6, .max_keys = 12});
  auto set = compress_set(*clip.set, CompressFlags::standard, CompressTarget::lossiness(0.0),
                          &clip.hierarchy);
  ASSERT_TRUE(set) << set.error().message;
  ASSERT_EQ((*set)->animation_count(), clip.set->animation_count());
  const double period = clip.set->period_s();
  EXPECT_EQ((*set)->period_s(), period);
  for (std::size_t a = 0; a < clip.set->animation_count(); ++a) {
    for (int i = 0; i <= 200; ++i) {
      const double t = period * i / 200.0;
      Srt want;
      Srt got;
      ASSERT_EQ(clip.set->sample_srt(t, a, &want), D3dxStatus::ok);
      ASSERT_EQ((*set)->sample_srt(t, a, &got), D3dxStatus::ok);
      EXPECT_EQ(got.scale, want.scale) << a << " at " << t;
      EXPECT_EQ(got.translation, want.translation) << a << " at " << t;
      EXPECT_TRUE(testing::rotation_near(got.rotation, want.rotation, 1e-15)) << a << " at " << t;
    }
  }
}

TEST(Compress, LossinessZeroOfDoubleKeysIsWithinFloatRounding) {
  auto set = KeyframedAnimationSet::create("d", 3.0, Playback::loop, 1);
  ASSERT_TRUE(set);
  const VectorKey t[2] = {{0.0, Vec3(0.1, 1.0 / 3.0, 2.0)}, {1.5, Vec3(std::sqrt(2.0), 0, 0)}};
  ASSERT_EQ((*set)->register_animation_srt_keys("a", {}, {}, t), D3dxStatus::ok);
  auto c = compress_set(**set, CompressFlags::standard, CompressTarget::lossiness(0.0));
  ASSERT_TRUE(c);
  for (double s : {0.0, 0.2, 0.5}) {
    Srt want;
    Srt got;
    (void)(*set)->sample_srt(s, 0, &want);
    (void)(*c)->sample_srt(s, 0, &got);
    EXPECT_TRUE(testing::vec_near(got.translation, want.translation, 2e-7)) << s;
  }
}

TEST(Compress, KeepsTheStepOfKeysAtOneTimeAndThePeriod) {
  // T steps from x = 0 to x = 1 at 5 (three keys at 5), then stays until 10; the last T key is at
  // 10 but only a constant is needed after the step: the period stays 10.
  auto set = KeyframedAnimationSet::create("step", 1.0, Playback::once, 1);
  ASSERT_TRUE(set);
  // The middle key at 5 is never sampled (SEMANTICS 1.4: the step goes from the first to the
  // last key at one time); the format keeps at most two keys per time.
  const VectorKey t[5] = {{0.0, Vec3(0.0)},
                          {5.0, Vec3(0.0)},
                          {5.0, Vec3(0.5, 0, 0)},
                          {5.0, Vec3(1, 0, 0)},
                          {10.0, Vec3(1, 0, 0)}};
  ASSERT_EQ((*set)->register_animation_srt_keys("a", {}, {}, t), D3dxStatus::ok);
  auto c = compress_set(**set, CompressFlags::strong, CompressTarget::error(1e-4, 0.01));
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ((*c)->period_s(), 10.0);
  for (double s : {0.0, 4.999, 5.0, 7.0, 10.0}) {
    Srt want;
    Srt got;
    (void)(*set)->sample_srt(s, 0, &want);
    (void)(*c)->sample_srt(s, 0, &got);
    EXPECT_TRUE(testing::vec_near(got.translation, want.translation, 1e-4)) << s;
  }
  EXPECT_LE((*c)->translation_key_count(0), 4u);
}

TEST(Compress, SetsWithoutAnimationsOrKeysCompress) {
  auto empty = KeyframedAnimationSet::create("empty", 30.0, Playback::loop, 2);
  ASSERT_TRUE(empty);
  auto c = compress_set(**empty, CompressFlags::standard, CompressTarget::lossiness(0.5));
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ((*c)->animation_count(), 0u);
  EXPECT_EQ((*c)->period_s(), 0.0);
  ASSERT_EQ((*empty)->register_animation_srt_keys("none", {}, {}, {}), D3dxStatus::ok);
  c = compress_set(**empty, CompressFlags::standard, CompressTarget::lossiness(0.5));
  ASSERT_TRUE(c) << c.error().message;
  Srt srt;
  ASSERT_EQ((*c)->sample_srt(0.0, 0, &srt), D3dxStatus::ok);
  EXPECT_EQ(srt.scale, Vec3(1.0));
  EXPECT_EQ(srt.translation, Vec3(0.0));
  EXPECT_EQ((*c)->sample_srt(0.0, 1, &srt), D3dxStatus::invalid_call);
  EXPECT_EQ((*c)->sample_srt(0.0, 0, nullptr), D3dxStatus::invalid_call);
}

// --- The set's interface ----------------------------------------------------------------------

TEST(CompressedSet, AnswersTheGettersOfID3DXCompressedAnimationSet) {
  int payloads[2];
  const std::vector<CallbackKey> callbacks = {{3.0, &payloads[0]}, {6.0, &payloads[1]}};
  const auto original = line_set(callbacks, Playback::pingpong);
  const auto buffer = compressed(*original, CompressTarget::lossiness(0.4));
  auto set = create_compressed_set("walk", 1.0, Playback::pingpong, buffer, callbacks);
  ASSERT_TRUE(set);
  const CompressedAnimationSet& s = **set;
  EXPECT_EQ(s.name(), "walk");
  EXPECT_EQ(s.playback(), Playback::pingpong);
  EXPECT_EQ(s.ticks_per_second(), 1.0);
  EXPECT_EQ(s.period_s(), 8.0);
  ASSERT_EQ(s.compressed_data().size(), buffer.size());
  EXPECT_EQ(std::memcmp(s.compressed_data().data(), buffer.data(), buffer.size()), 0);
  ASSERT_EQ(s.callback_key_count(), 2u);
  std::vector<CallbackKey> out(1);
  EXPECT_EQ(s.get_callback_keys(out), D3dxStatus::invalid_call);
  out.resize(2);
  ASSERT_EQ(s.get_callback_keys(out), D3dxStatus::ok);
  EXPECT_EQ(out[1].payload, &payloads[1]);
  std::size_t index = 9;
  EXPECT_EQ(s.animation_index("bone", &index), D3dxStatus::ok);
  EXPECT_EQ(index, 0u);
  EXPECT_EQ(s.animation_index("nope", &index), D3dxStatus::not_found);
  std::string_view name;
  EXPECT_EQ(s.animation_name(0, &name), D3dxStatus::ok);
  EXPECT_EQ(name, "bone");
  EXPECT_EQ(s.animation_name(1, &name), D3dxStatus::invalid_call);
  EXPECT_EQ(s.animation_name(0, nullptr), D3dxStatus::invalid_call);
}

TEST(CompressedSet, CallbacksAndPeriodicPositionsAreTheOriginals) {
  int payloads[3];
  const std::vector<CallbackKey> callbacks = {
      {0.0, &payloads[0]}, {3.0, &payloads[1]}, {8.0, &payloads[2]}};
  for (Playback playback : {Playback::loop, Playback::once, Playback::pingpong}) {
    const auto original = line_set(callbacks, playback);
    auto set = compress_set(*original, CompressFlags::standard, CompressTarget::lossiness(0.4));
    ASSERT_TRUE(set);
    for (double x : {-20.0, -3.0, 0.0, 1.5, 3.0, 8.0, 11.0, 16.0, 19.0, 100.0}) {
      EXPECT_EQ((*set)->periodic_position_s(x), original->periodic_position_s(x)) << x;
      EXPECT_EQ((*set)->reset_position_s(x), original->reset_position_s(x)) << x;
      for (CallbackSearch f :
           {CallbackSearch::none, CallbackSearch::excluding_initial_position,
            CallbackSearch::behind_initial_position,
            CallbackSearch::behind_initial_position | CallbackSearch::excluding_initial_position}) {
        double pa = -1;
        double pb = -1;
        void* qa = nullptr;
        void* qb = nullptr;
        EXPECT_EQ((*set)->next_callback(x, f, &pa, &qa), original->next_callback(x, f, &pb, &qb));
        EXPECT_EQ(pa, pb) << x;
        EXPECT_EQ(qa, qb) << x;
      }
      CallbackOccurrence oa;
      CallbackOccurrence ob;
      const auto from = CallbackCursor::before_all_at(x);
      EXPECT_EQ((*set)->next_callback_occurrence(from, Direction::forward, &oa),
                original->next_callback_occurrence(from, Direction::forward, &ob));
      EXPECT_EQ(oa.position_s, ob.position_s);
      EXPECT_EQ(oa.ordinal, ob.ordinal);
    }
  }
}

TEST(CompressedSet, AControllerPlaysItInPlaceOfTheOriginalWithinTheBound) {
  // As the SDK's MultiAnimation sample: play the keyframed set, then unregister it, register the
  // compressed set in its place and play the same steps again; world poses agree within the
  // bound at every step (vertices at ±s along each axis of every frame).
  const RandomClip clip = random_clip({.seed = 21, .frames = 7, .max_keys = 14});
  const CompressTarget target = CompressTarget::lossiness(0.25);
  auto compressed_set = compress_set(*clip.set, CompressFlags::standard, target, &clip.hierarchy);
  ASSERT_TRUE(compressed_set);
  auto resolved = resolve_target(*clip.set, &clip.hierarchy, target);
  ASSERT_TRUE(resolved);
  FrameHierarchy h = clip.hierarchy;
  auto controller = AnimationController::create({h.size(), 2, 1, 4});
  ASSERT_TRUE(controller);
  AnimationController& c = **controller;
  ASSERT_TRUE(h.register_named_outputs(c));
  ASSERT_EQ(c.register_animation_set(clip.set), D3dxStatus::ok);
  ASSERT_EQ(c.set_track_animation_set(0, clip.set), D3dxStatus::ok);
  ASSERT_EQ(c.set_track_enable(0, true), D3dxStatus::ok);
  const double step = clip.set->period_s() / 37.0;
  constexpr int kSteps = 80;
  auto play = [&]() {
    std::vector<std::vector<Mat4>> poses(kSteps, std::vector<Mat4>(h.size()));
    for (auto& pose : poses) {
      EXPECT_EQ(c.advance_time(step), D3dxStatus::ok);
      EXPECT_TRUE(h.compute_world_from_local(pose));
    }
    return poses;
  };
  const auto original = play();
  ASSERT_EQ(c.unregister_animation_set(clip.set.get()), D3dxStatus::ok);
  ASSERT_EQ(c.register_animation_set(*compressed_set), D3dxStatus::ok);
  ASSERT_EQ(c.set_track_animation_set(0, *compressed_set), D3dxStatus::ok);
  ASSERT_EQ(c.reset_time(), D3dxStatus::ok);
  ASSERT_EQ(c.set_track_position(0, 0.0), D3dxStatus::ok);
  const auto replayed = play();
  const double s = resolved->shell_distance;
  double worst = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    for (std::size_t f = 0; f < h.size(); ++f) {
      for (int k = 0; k < 3; ++k) {
        for (double sign : {-1.0, 1.0}) {
          glm::dvec4 p(0, 0, 0, 1);
          p[k] = sign * s;
          worst = std::max(
              worst, glm::length(glm::dvec3(original[i][f] * p) - glm::dvec3(replayed[i][f] * p)));
        }
      }
    }
  }
  EXPECT_LE(worst, resolved->bound * 1.0001);
  EXPECT_GT(worst, 0.0);  // it is lossy: the comparison is not of a set with itself
}

TEST(CompressedSet, SamplingIsPureHintedEqualsUnhintedAndAllocatesNothing) {
  const RandomClip clip = random_clip({.seed = 9, .frames = 6, .max_keys = 20});
  auto set = compress_set(*clip.set, CompressFlags::standard, CompressTarget::lossiness(0.1),
                          &clip.hierarchy);
  ASSERT_TRUE(set);
  const CompressedAnimationSet& s = **set;
  std::vector<SampleHint> hints(s.animation_count());
  std::vector<double> times;
  std::mt19937 rng(2);
  for (int i = 0; i < 300; ++i) {
    times.push_back(std::uniform_real_distribution<double>(-0.1, s.period_s() + 0.1)(rng));
  }
  const long before = test_support::allocations();
  bool equal = true;
  for (double t : times) {
    for (std::size_t a = 0; a < s.animation_count(); ++a) {
      Srt x;
      Srt y;
      Srt z;
      (void)s.sample_srt(t, a, &x);
      (void)s.sample_srt_hinted(t, a, &y, &hints[a]);
      (void)s.sample_srt(t, a, &z);
      equal = equal && x.scale == y.scale && x.rotation == y.rotation &&
              x.translation == y.translation && x.rotation == z.rotation &&
              x.translation == z.translation;
    }
  }
  EXPECT_EQ(test_support::allocations(), before);
  EXPECT_TRUE(equal);
}

TEST(CompressedSet, ToKeyframedSamplesAsTheCompressedSet) {
  const RandomClip clip = random_clip({.seed = 13, .frames = 5, .max_keys = 10});
  auto set = compress_set(*clip.set, CompressFlags::standard, CompressTarget::lossiness(0.5),
                          &clip.hierarchy);
  ASSERT_TRUE(set);
  auto keyframed = (*set)->to_keyframed();
  ASSERT_TRUE(keyframed);
  EXPECT_EQ((*keyframed)->period_s(), (*set)->period_s());
  EXPECT_EQ((*keyframed)->name(), (*set)->name());
  for (std::size_t a = 0; a < (*set)->animation_count(); ++a) {
    EXPECT_LE((*keyframed)->rotation_key_count(a), clip.set->rotation_key_count(a));
    for (int i = 0; i <= 50; ++i) {
      const double t = (*set)->period_s() * i / 50.0;
      Srt x;
      Srt y;
      (void)(*set)->sample_srt(t, a, &x);
      (void)(*keyframed)->sample_srt(t, a, &y);
      EXPECT_TRUE(testing::vec_near(x.translation, y.translation, 1e-12));
      EXPECT_TRUE(testing::vec_near(x.scale, y.scale, 1e-12));
      EXPECT_TRUE(testing::rotation_near(x.rotation, y.rotation, 1e-12));
    }
  }
}

}  // namespace
}  // namespace xanim::anim
