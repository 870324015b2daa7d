// SPDX-License-Identifier: MIT
// `xanim info`: what an .X file holds, as text and as the JSON of anim/xfile/INFO-JSON.md.
#include "anim/xfile/info.h"

#include "anim/xfile/loader.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace xanim::anim::xfile {
namespace {

using test::fixture;

TEST(InfoTest, JsonReplacesInvalidUtf8InsteadOfFailing) {
  InfoReport r;
  r.file = "bad\xff\xfename.x";
  auto j = info_to_json(r);
  ASSERT_TRUE(j) << j.error().message;
  auto parsed = nlohmann::json::parse(*j);
  EXPECT_EQ(parsed["schema"], "xanim-info/1");
}

TEST(InfoTest, MeshesFixtureCounts) {
  auto m = load_file(fixture("meshes.x"));
  ASSERT_TRUE(m) << m.error().message;
  InfoReport r = make_info(*m);
  EXPECT_EQ(r.format.encoding, Encoding::text);
  EXPECT_EQ(r.frames, 2u);  // the synthetic frame for the loose mesh is not a Frame object
  EXPECT_EQ(r.named_frames, 2u);
  EXPECT_EQ(r.unnamed_frames, 0u);
  EXPECT_EQ(r.meshes, 3u);
  EXPECT_EQ(r.meshes_outside_frames, 1u);
  EXPECT_EQ(r.skinned_meshes, 1u);
  EXPECT_EQ(r.skin_weights, 2u);
  EXPECT_EQ(r.materials, 2u);
  EXPECT_EQ(r.texture_references, 2u);  // TextureFileName + "Texture0@Name"
  EXPECT_EQ(r.faces, 4u);
  EXPECT_EQ(r.triangles, 5u);
  EXPECT_TRUE(r.sets.empty());
}

TEST(InfoTest, AnimatedFixtureSetsAndWarnings) {
  auto m = load_file(fixture("animated.x"));
  ASSERT_TRUE(m) << m.error().message;
  InfoReport r = make_info(*m);
  ASSERT_EQ(r.sets.size(), 2u);
  const SetInfo& clip = r.sets[0];
  EXPECT_EQ(clip.name, "Clip");
  EXPECT_EQ(clip.ticks_per_second, 20.0);
  EXPECT_FALSE(clip.ticks_per_second_defaulted);
  EXPECT_DOUBLE_EQ(clip.period_s, 2.0);
  EXPECT_EQ(clip.animations, 3u);
  EXPECT_EQ(clip.keys.scale, 3u + 1u);
  EXPECT_EQ(clip.keys.rotation, 3u + 3u);
  EXPECT_EQ(clip.keys.translation, 3u + 2u);
  EXPECT_EQ(clip.matrix_keys, 3u);
  EXPECT_EQ(clip.key_types, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(clip.playback, "loop");
  ASSERT_EQ(clip.options.size(), 1u);
  EXPECT_EQ(clip.missing_targets, (std::vector<std::string>{"Ghost"}));
  EXPECT_EQ(r.sets[1].period_s, 0.0);

  auto json = info_to_json(r);
  ASSERT_TRUE(json) << json.error().message;
  auto j = nlohmann::json::parse(*json);
  EXPECT_EQ(j["schema"], "xanim-info/1");
  EXPECT_EQ(j["format"]["name"], "txt");
  EXPECT_EQ(j["format"]["float_bits"], 32);
  EXPECT_EQ(j["frames"]["total"], 2);
  EXPECT_EQ(j["animation_sets"][0]["name"], "Clip");
  EXPECT_EQ(j["animation_sets"][0]["keys"]["from_matrix_keys"], 3);
  EXPECT_EQ(j["animation_sets"][0]["animation_options"][0]["open_closed"], 1);
  EXPECT_EQ(j["animation_sets"][0]["missing_targets"][0], "Ghost");
  bool missing_target = false, missing_channel = false;
  for (const auto& w : j["warnings"]) {
    missing_target = missing_target || w["kind"] == "missing_animation_target";
    missing_channel = missing_channel || w["kind"] == "missing_channel";
  }
  EXPECT_TRUE(missing_target);
  EXPECT_TRUE(missing_channel);
  // Stable: the same report gives the same text, and keys come in the documented order.
  EXPECT_EQ(*json, *info_to_json(make_info(*m)));
  EXPECT_LT(json->find("\"schema\""), json->find("\"format\""));
  EXPECT_LT(json->find("\"animation_sets\""), json->find("\"warnings\""));
  auto one_line = info_to_json(r, -1);
  ASSERT_TRUE(one_line);
  EXPECT_EQ(one_line->find('\n'), std::string::npos);
}

TEST(InfoTest, CorpusTinyReportsDefaultedTicksAndMatrixKeys) {
  XANIM_REQUIRE_CORPUS();
  auto m = load_file(test::corpus_dir() / "dxsdk/tiny.x");
  ASSERT_TRUE(m) << m.error().message;
  InfoReport r = make_info(*m);
  ASSERT_EQ(r.sets.size(), 1u);
  EXPECT_EQ(r.sets[0].name, "");
  EXPECT_TRUE(r.sets[0].ticks_per_second_defaulted);
  EXPECT_EQ(r.sets[0].key_types, (std::vector<int>{4}));
  EXPECT_NEAR(r.sets[0].period_s, 4960.0 / 4800.0, 1e-12);
  EXPECT_GT(r.sets[0].matrix_keys, 0u);
  EXPECT_EQ(r.sets[0].keys.scale, r.sets[0].matrix_keys);
}

}  // namespace
}  // namespace xanim::anim::xfile
