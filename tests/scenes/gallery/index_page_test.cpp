// SPDX-License-Identifier: MIT
// The gallery's page as markup (scenes/gallery/index_page.h); the page in a browser is tested by
// tests/app/gallery_command_test.cpp.
#include "scenes/gallery/index_page.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace xanim::scenes::gallery {
namespace {

FileEntry rendered(const std::string& name) {
  FileEntry e;
  e.name = name;
  e.id = "id";
  e.source = name;
  e.outcome = Outcome::warnings;
  e.triangles = 12;
  e.bones = 1;
  e.warnings = {"texture '<b>.dds' not found"};
  SetEntry s;
  s.label = "Walk & <Run>";
  s.set = s.label;
  s.frames = 31;
  s.fps = 30;
  s.duration_s = 31.0 / 30;
  s.movie = "files/id/0/movie.mp4";
  s.poster = "files/id/0/poster.png";
  s.contact_sheet = "files/id/0/sheet.png";
  e.sets = {s};
  return e;
}

TEST(IndexHtml, EveryNameAndMessageIsText) {
  FileEntry bad;
  bad.name = "in/<img src=x onerror=alert(1)>.x";
  bad.source = bad.name;
  bad.id = "bad";
  bad.outcome = Outcome::failed;
  bad.failure = Failure{"input", "in/<script>.x:3:1: expected \"{\""};
  const std::string html = index_html({rendered("a\"b.x"), bad}, {});
  EXPECT_EQ(html.find("<img src=x"), std::string::npos);
  EXPECT_EQ(html.find("<script>.x"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  EXPECT_NE(html.find("in/&lt;img src=x onerror=alert(1)&gt;.x"), std::string::npos);
  EXPECT_NE(html.find("input: in/&lt;script&gt;.x:3:1: expected &quot;{&quot;"), std::string::npos);
  EXPECT_NE(html.find("data-name=\"a&quot;b.x walk &amp; &lt;run&gt;\""), std::string::npos);
  EXPECT_NE(html.find("Walk &amp; &lt;Run&gt; · 31 frames · 1.03333 s at 30 fps"),
            std::string::npos);
}

TEST(IndexHtml, OneCardPerSetAndOneForAFileWithNoSetToShow) {
  FileEntry two = rendered("two.x");
  two.sets.push_back(two.sets.front());
  two.sets.back().label = "Run";
  FileEntry skipped;
  skipped.name = "still.x";
  skipped.outcome = Outcome::skipped;
  skipped.failure = Failure{"no_set", "no set of that name (--sets)"};
  const std::string html = index_html({two, skipped}, {});
  std::size_t cards = 0;
  for (std::size_t at = html.find("<article"); at != std::string::npos;
       at = html.find("<article", at + 1)) {
    ++cards;
  }
  EXPECT_EQ(cards, 3u);
  EXPECT_NE(html.find("data-outcome=\"skipped\""), std::string::npos);
  EXPECT_NE(html.find("data-outcome=\"warnings\""), std::string::npos);
  EXPECT_NE(html.find("data-movie=\"files/id/0/movie.mp4\""), std::string::npos);
}

TEST(GallerySummary, CountsOutcomesAndWhatThisRunDid) {
  FileEntry ok = rendered("a.x");
  ok.outcome = Outcome::ok;
  ok.reused = true;
  FileEntry failed;
  failed.outcome = Outcome::failed;
  const GallerySummary s = summarize({ok, rendered("b.x"), failed});
  EXPECT_EQ(s.files, 3u);
  EXPECT_EQ(s.ok, 1u);
  EXPECT_EQ(s.warnings, 1u);
  EXPECT_EQ(s.failed, 1u);
  EXPECT_EQ(s.movies, 2u);
  EXPECT_EQ(s.reused, 1u);
  EXPECT_EQ(s.rendered, 2u);
  EXPECT_EQ(summary_text(s),
            "3 files: 1 ok, 1 with warnings, 1 failed; 2 movies (2 files processed, 1 up to date)");
}

TEST(FileEntryJson, RoundTrips) {
  FileEntry e = rendered("a.x");
  e.failure = Failure{"render", "Walk: render: frame 3: boom"};
  e.sets[0].failure = e.failure;
  e.hash = "0123456789abcdef";
  e.key = "{}";
  auto back = entry_from_json(entry_json(e));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(entry_json(*back), entry_json(e));
  EXPECT_FALSE(entry_from_json(nlohmann::ordered_json{{"name", 1}}));
}

}  // namespace
}  // namespace xanim::scenes::gallery
