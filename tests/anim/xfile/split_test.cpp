// SPDX-License-Identifier: MIT
// Splitting one animation set into named sets by time range (`xanim split`).
#include "anim/xfile/split.h"

#include "anim/xfile/loader.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

namespace xanim::anim::xfile {
namespace {

using test::corpus_dir;
using test::fixture;

double quat_distance(const Quat& a, const Quat& b) {
  // Sign-insensitive: q and -q are the same rotation.
  return std::min(glm::length(glm::dvec4(a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z)),
                  glm::length(glm::dvec4(a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z)));
}

// The chapter Lab 10.2 property: new.sample(t) == source.sample(start + t) for t in [0, length].
void expect_splits_match(const KeyframedAnimationSet& source,
                         const std::vector<std::shared_ptr<KeyframedAnimationSet>>& sets,
                         const std::vector<double>& starts_ticks) {
  ASSERT_EQ(sets.size(), starts_ticks.size());
  for (std::size_t s = 0; s < sets.size(); ++s) {
    const KeyframedAnimationSet& n = *sets[s];
    ASSERT_EQ(n.animation_count(), source.animation_count());
    const double start_s = starts_ticks[s] / source.ticks_per_second();
    const double length_s = n.period_s();
    for (int step = 0; step <= 16; ++step) {
      double t = length_s * step / 16.0;
      for (std::size_t a = 0; a < n.animation_count(); ++a) {
        Srt got, want;
        ASSERT_EQ(n.sample_srt(t, a, &got), D3dxStatus::ok);
        ASSERT_EQ(source.sample_srt(start_s + t, a, &want), D3dxStatus::ok);
        EXPECT_NEAR(glm::length(got.scale - want.scale), 0.0, 1e-9)
            << "set " << s << " anim " << a << " t " << t;
        EXPECT_NEAR(glm::length(got.translation - want.translation), 0.0, 1e-9)
            << "set " << s << " anim " << a << " t " << t;
        // File quaternions are float-rounded and not exactly unit; slerp between non-unit keys
        // is not exactly re-parametrisable, which costs up to ~3e-7 on real exports.
        EXPECT_NEAR(quat_distance(got.rotation, want.rotation), 0.0, 1e-6)
            << "set " << s << " anim " << a << " t " << t;
      }
    }
  }
}

std::shared_ptr<KeyframedAnimationSet> make_source() {
  auto set = *KeyframedAnimationSet::create("All", 10, Playback::loop, 2);
  std::vector<VectorKey> s{{0, Vec3(1)}, {10, Vec3(2)}, {30, Vec3(0.5)}};
  std::vector<QuaternionKey> r{{0, Quat(1, 0, 0, 0)},
                               {20, Quat(std::cos(0.5), std::sin(0.5), 0, 0)},
                               {40, Quat(std::cos(1.5), 0, std::sin(1.5), 0)}};
  std::vector<VectorKey> t{{5, Vec3(0)}, {25, Vec3(1, 2, 3)}, {25, Vec3(4, 5, 6)}, {40, Vec3(0)}};
  set->register_animation_srt_keys("A", s, r, t);
  set->register_animation_srt_keys("B", {}, r, {});
  return set;
}

TEST(SplitTest, InvalidRangesAreErrors) {
  auto src = make_source();
  auto err = [&](std::vector<SplitRange> ranges) {
    auto r = split_animation_set(*src, ranges);
    return r ? std::string("(split)") : r.error().message;
  };
  EXPECT_NE(err({}).find("no ranges"), std::string::npos);
  EXPECT_NE(err({{"", 0, 1}}).find("has no name"), std::string::npos);
  EXPECT_NE(err({{"a", 0, 1}, {"a", 1, 2}}).find("used twice"), std::string::npos);
  EXPECT_NE(err({{"a", 2, 1}}).find("is not within"), std::string::npos);
  EXPECT_NE(err({{"a", -1, 1}}).find("is not within"), std::string::npos);
  EXPECT_NE(err({{"a", 0, 5}}).find("is not within [0, 4] s"), std::string::npos);
  EXPECT_NE(err({{"a", 0, NAN}}).find("is not within"), std::string::npos);
  Model m;
  auto r = split_model_set(m, 0, std::vector<SplitRange>{{"a", 0, 1}});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("out of range"), std::string::npos);
}

TEST(SplitTest, RangesSampleLikeTheSourceShiftedByTheirStart) {
  auto src = make_source();
  std::vector<SplitRange> ranges{
      {"first", 0.0, 1.25}, {"mid", 0.7, 2.5}, {"end", 2.5, 4.0}, {"pose", 1.0, 1.0}};
  auto sets = split_animation_set(*src, ranges);
  ASSERT_TRUE(sets) << sets.error().message;
  ASSERT_EQ(sets->size(), 4u);
  EXPECT_EQ((*sets)[0]->name(), "first");
  EXPECT_DOUBLE_EQ((*sets)[1]->period_s(), 1.8);
  EXPECT_EQ((*sets)[3]->period_s(), 0.0);
  EXPECT_EQ((*sets)[0]->ticks_per_second(), 10.0);
  EXPECT_EQ((*sets)[0]->playback(), Playback::loop);
  // Exact keys at both ends; keys strictly inside kept, re-based.
  auto a = (*sets)[1]->scale_keys(0);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].time_ticks, 0.0);
  EXPECT_NEAR(a[1].time_ticks, 3.0, 1e-12);  // source key 10 − start 7
  EXPECT_NEAR(a[2].time_ticks, 18.0, 1e-12);
  // A channel empty in the source stays empty.
  EXPECT_EQ((*sets)[0]->scale_key_count(1), 0u);
  expect_splits_match(*src, *sets, {0, 7, 25, 10});
}

TEST(SplitTest, SplitModelReplacesTheSetAndSaves) {
  auto m = load_file(fixture("animated.x"));
  ASSERT_TRUE(m) << m.error().message;
  auto source = m->animation_sets[0];
  std::vector<SplitRange> ranges{{"Wind", 0.0, 0.5}, {"Swing", 0.5, 2.0}};
  auto path = std::filesystem::temp_directory_path() / "xanim_split_test.x";
  auto bytes = split_and_save(*m, 0, ranges, path);
  ASSERT_TRUE(bytes) << bytes.error().message;
  ASSERT_EQ(m->animation_sets.size(), 3u);  // Wind, Swing, Empty
  EXPECT_EQ(m->animation_sets[0]->name(), "Wind");
  EXPECT_EQ(m->animation_sets[2]->name(), "Empty");
  EXPECT_NE(m->controller, nullptr);
  expect_splits_match(*source, {m->animation_sets[0], m->animation_sets[1]}, {0, 10});
  auto back = load_file(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->animation_sets.size(), 3u);
  EXPECT_EQ(back->animation_sets[1]->name(), "Swing");
  EXPECT_DOUBLE_EQ(back->animation_sets[1]->period_s(), 1.5);
  expect_splits_match(*source, {back->animation_sets[0], back->animation_sets[1]}, {0, 10});
  // keep_source leaves the source in place.
  auto again = load_file(fixture("animated.x"));
  ASSERT_TRUE(again);
  auto added = split_model_set(*again, 0, ranges, true);
  ASSERT_TRUE(added);
  EXPECT_EQ(*added, 2u);
  ASSERT_EQ(again->animation_sets.size(), 4u);
  EXPECT_EQ(again->animation_sets[0]->name(), "Clip");
  EXPECT_EQ(again->animation_sets[1]->name(), "Wind");
}

TEST(SplitTest, SnappingKeepsKeyTimesWhole) {
  auto src = make_source();
  SplitOptions snap;
  snap.snap_to_ticks = true;
  auto sets = split_animation_set(*src, std::vector<SplitRange>{{"s", 0.73, 2.18}}, snap);
  ASSERT_TRUE(sets);
  for (const auto& k : (*sets)[0]->rotation_keys(0)) {
    EXPECT_EQ(k.time_ticks, std::floor(k.time_ticks));
  }
  expect_splits_match(*src, *sets, {7});
}

TEST(SplitTest, CorpusSetsSplitIntoPieces) {
  XANIM_REQUIRE_CORPUS();
  for (const char* file : {"assimp/BCN_Epileptic.X", "dxsdk/tiny.x"}) {
    SCOPED_TRACE(file);
    auto m = load_file(corpus_dir() / file);
    ASSERT_TRUE(m) << m.error().message;
    const KeyframedAnimationSet& src = *m->animation_sets[0];
    double p = src.period_s();
    std::vector<SplitRange> ranges{{"a", 0, p / 3}, {"b", p / 3, p * 0.8}, {"c", p * 0.8, p}};
    auto sets = split_animation_set(src, ranges);
    ASSERT_TRUE(sets) << sets.error().message;
    double tps = src.ticks_per_second();
    expect_splits_match(src, *sets, {0, p / 3 * tps, p * 0.8 * tps});
  }
}

// --- the rules of a set of ranges (issue 27) -----------------------------------------------------

TEST(SplitRulesTest, XNamesAreWinesIdentifiers) {
  for (const char* good : {"Walk", "_", "walk_cycle-2", "A9"}) EXPECT_TRUE(is_x_name(good)) << good;
  for (const char* bad : {"", "1st", "-x", "walk cycle", "a.b", "caf\xc3\xa9", "a{b}"}) {
    EXPECT_FALSE(is_x_name(bad)) << bad;
  }
  EXPECT_EQ(x_name_fix(""), "");
  EXPECT_EQ(x_name_fix("walk cycle"), "walk_cycle");
  EXPECT_EQ(x_name_fix("1st"), "_1st");
  EXPECT_EQ(x_name_fix("caf\xc3\xa9!"), "caf__");   // one '_' per character, not per byte
  EXPECT_EQ(x_name_fix("\xe2\x82\xac\xff"), "__");  // a 3-byte sequence, then an invalid byte
  EXPECT_EQ(x_name_fix("\xc3"), "_");               // a sequence cut short is one bad byte
  for (const char* any : {"walk cycle", "1st", "-", "\xff\xfe", "ok"}) {
    EXPECT_TRUE(is_x_name(x_name_fix(any))) << any;
  }
}

// The cases the page's JS validator runs too (page_browser_test.cpp): kind, ranges, message and
// fix, exactly.
TEST(SplitRulesTest, SharedCasesGiveExactlyTheirProblems) {
  std::ifstream in(std::string(XANIM_XFILE_TEST_DIR) + "/split_cases.json");
  ASSERT_TRUE(in);
  const nlohmann::json all = nlohmann::json::parse(in);
  ASSERT_GE(all["cases"].size(), 7u);
  for (const nlohmann::json& c : all["cases"]) {
    SCOPED_TRACE(c["case"].get<std::string>());
    SplitRules rules;
    rules.ticks_per_second = c["rules"]["ticks_per_second"];
    rules.period_ticks = c["rules"]["period_ticks"];
    rules.kept_names = c["rules"]["kept_names"].get<std::vector<std::string>>();
    rules.allow_empty = c["rules"].value("allow_empty", false);
    std::vector<SplitTicks> ranges;
    for (const nlohmann::json& r : c["ranges"]) {
      ranges.push_back({r["name"], r["start_ticks"], r["end_ticks"]});
    }
    const std::vector<SplitProblem> got = check_split_ranges(ranges, rules);
    ASSERT_EQ(got.size(), c["problems"].size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      const nlohmann::json& want = c["problems"][i];
      EXPECT_EQ(to_string(got[i].kind), want["kind"].get<std::string>());
      EXPECT_EQ(got[i].range, want["range"].get<std::size_t>());
      EXPECT_EQ(got[i].other, want["other"].get<std::size_t>());
      EXPECT_EQ(got[i].message, want["message"].get<std::string>());
      EXPECT_EQ(got[i].fix, want.value("fix", std::string()));
    }
  }
}

// split_model_set applies the rules on the ticks it cuts, against the sets the file keeps.
TEST(SplitRulesTest, SplitModelSetRefusesWhatTheRulesRefuse) {
  auto m = load_file(fixture("animated.x"));  // sets Clip (at 20 ticks/s) and Empty
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->animation_sets[0]->name(), "Clip");
  auto refuse = [&](std::vector<SplitRange> ranges, bool keep) {
    auto r = split_model_set(*m, 0, ranges, keep);
    return r ? std::string("(split)") : r.error().message;
  };
  const std::string overlap = refuse({{"A", 0, 1}, {"B", 0.5, 2}}, false);
  EXPECT_NE(overlap.find("range 1 'A' and range 2 'B' overlap: 10-20 ticks (0.5-1 s) is in both"),
            std::string::npos)
      << overlap;
  EXPECT_NE(refuse({{"Empty", 0, 1}}, false).find("the file keeps a set of that name"),
            std::string::npos);
  EXPECT_NE(refuse({{"Clip", 0, 1}}, true).find("the file keeps a set of that name"),
            std::string::npos);
  EXPECT_NE(refuse({{"walk cycle", 0, 1}}, false).find("'walk_cycle' is one"), std::string::npos);
  // An empty range is a one-pose set there (`--range P=T:T`); the page and ranges.json refuse it.
  EXPECT_EQ(refuse({{"Pose", 1, 1}}, false), "(split)");
  m = load_file(fixture("animated.x"));
  ASSERT_TRUE(m);
  // Every problem, one per line.
  const std::string two = refuse({{"1a", 0, 1}, {"B", 0.5, 2}}, false);
  EXPECT_NE(two.find("'_1a' is one\nrange 1 '1a' and range 2 'B' overlap"), std::string::npos)
      << two;
  ASSERT_EQ(m->animation_sets.size(), 2u);  // unchanged
  // Seconds that round to the same ticks touch, not overlap; the source's own name is free
  // when it is not kept.
  EXPECT_EQ(refuse({{"Clip", 0, 1.01}, {"B", 0.99, 2}}, false), "(split)");
}

}  // namespace
}  // namespace xanim::anim::xfile
