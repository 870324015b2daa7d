// SPDX-License-Identifier: MIT
// scenes/playback/overlays.h: the overlay lists --overlay and "render.overlay" take.
#include "scenes/playback/overlays.h"

#include <gtest/gtest.h>

namespace xanim::scenes::playback {
namespace {

TEST(Overlays, RefusesWordsThatAreNoOverlay) {
  for (const char* bad : {"", "bones", "skeleton,", ",wireframe", "Skeleton", "skeleton xray",
                          "skeleton,none", "none,"}) {
    auto parsed = parse_overlays(bad);
    ASSERT_FALSE(parsed) << bad;
    EXPECT_EQ(parsed.error().kind, ErrorKind::usage);
    EXPECT_NE(parsed.error().message.find("is not an overlay: expected skeleton, skeleton-xray, "
                                          "wireframe or none"),
              std::string::npos)
        << parsed.error().message;
  }
  EXPECT_NE(parse_overlays("skeleton,none").error().message.find("(none only alone)"),
            std::string::npos);
}

TEST(Overlays, ListsReadAndWriteBack) {
  struct Row {
    const char* list;
    Overlays overlays;
    const char* text;
  };
  const Row rows[] = {
      {"none", {}, "none"},
      {"skeleton", {true, false, false}, "skeleton"},
      {"skeleton-xray", {false, true, false}, "skeleton-xray"},
      {"wireframe", {false, false, true}, "wireframe"},
      {"wireframe,skeleton", {true, false, true}, "skeleton,wireframe"},
      {"skeleton,skeleton-xray", {true, true, false}, "skeleton-xray"},  // x-ray wins
      {"wireframe,wireframe", {false, false, true}, "wireframe"},
  };
  for (const Row& r : rows) {
    auto parsed = parse_overlays(r.list);
    ASSERT_TRUE(parsed) << r.list;
    EXPECT_EQ(*parsed, r.overlays) << r.list;
    EXPECT_EQ(overlays_text(*parsed), r.text) << r.list;
    EXPECT_EQ(parse_overlays(overlays_text(*parsed))->any(), parsed->any());
  }
  // A flag given twice adds; "none" clears what came before.
  Overlays o;
  ASSERT_TRUE(add_overlays("skeleton", o));
  ASSERT_TRUE(add_overlays("wireframe", o));
  EXPECT_EQ(overlays_text(o), "skeleton,wireframe");
  ASSERT_TRUE(add_overlays("none", o));
  EXPECT_FALSE(o.any());
}

}  // namespace
}  // namespace xanim::scenes::playback
