// SPDX-License-Identifier: MIT
//
// The page writer (scenes/page/page_writer.h): every invalid input first, then the folder it
// writes and the data the page reads. The page's behaviour in a browser is page_browser_test.
#include "scenes/page/page_writer.h"

#include "base/version.h"
#include "scenes/file/scene_file.h"
#include "scenes/file/scene_setup.h"
#include "scenes/file/timeline.h"
#include "scenes/page/page_assets.h"
#include "tests/support/files.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

namespace xanim::scenes::page {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test_support::read_bytes;
using test_support::TempDir;
using test_support::write_text;

// The first 33 bytes of a PNG (PNG 5.2 signature, 11.2.2 IHDR) of `w` x `h`: all the writer
// reads of an image (it copies the rest untouched).
std::string png_head(std::uint32_t w, std::uint32_t h) {
  std::string s("\x89PNG\r\n\x1a\n", 8);
  s += std::string("\0\0\0\x0dIHDR", 8);
  for (const std::uint32_t v : {w, h}) {
    for (int shift = 24; shift >= 0; shift -= 8)
      s.push_back(static_cast<char>((v >> shift) & 0xFF));
  }
  s += std::string("\x08\x06\0\0\0", 5);
  s += std::string("\0\0\0\0", 4);  // CRC (not checked by the writer)
  return s;
}

// The JSON object of data.js ("window.xanimPage = {...};").
json parse_data_js(const std::string& text) {
  const std::string head = "window.xanimPage = ";
  const std::size_t at = text.find(head);
  if (at == std::string::npos) return json();
  const std::size_t end = text.rfind("};");
  return json::parse(text.substr(at + head.size(), end + 1 - (at + head.size())));
}

// Three frames at 2 fps, two tracks; an event keyed at 0.25 s over 0.5 s (linear) and a
// callback "step" fired in frame 1; outputs "Bone" and "Tip".
//   frame   0      1      2
//   time    0      0.5    1
//   track0  w 1    w 1    w 0.5   (enable on)
//   track1  empty
file::Timeline small_timeline(bool with_outputs) {
  file::Timeline tl;
  tl.fps = 2;
  for (int k = 0; k < 3; ++k) {
    file::FrameRecord f;
    f.frame = k;
    f.time_s = k * 0.5;
    f.global_time_s = k * 0.5;
    file::TrackState t0;
    t0.track = 0;
    t0.set = "Walk";
    t0.enable = true;
    t0.weight = k == 2 ? 0.5 : 1.0;
    t0.position_s = k * 0.5;
    t0.periodic_position_s = k * 0.5;
    file::TrackState t1;
    t1.track = 1;
    f.tracks = {t0, t1};
    if (k == 1) f.callbacks.push_back({0, "Walk", std::string("step"), 0.3, 0.3});
    file::EventRecord e;
    e.handle = 7;
    e.desc.type = anim::EventType::track_weight;
    e.desc.start_s = 0.25;
    e.desc.duration_s = 0.5;
    e.desc.value = 0.5;
    e.desc.transition = anim::Transition::ease_in_ease_out;
    e.desc.state = k == 0 ? anim::EventState::pending : anim::EventState::running;
    f.events = {e};
    if (with_outputs) {
      file::OutputSrt bone;
      bone.name = "Bone";
      bone.srt.translation = {static_cast<float>(k), 0.1f, 0};
      file::OutputSrt tip;
      tip.name = "Tip";
      f.outputs = {bone, tip};
    }
    tl.frames.push_back(std::move(f));
  }
  return tl;
}

class PageWriterTest : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(dir_ / "in"); }
  fs::path png(const std::string& name, std::uint32_t w = 16, std::uint32_t h = 9) {
    const fs::path p = dir_ / "in" / name;
    write_text(p, png_head(w, h));
    return p;
  }
  TempDir tmp_;
  const fs::path dir_ = tmp_.path();
};

TEST_F(PageWriterTest, RejectsAMissingOrEmptyTimeline) {
  PageInput input;
  auto r = write_page(input, dir_ / "page");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("timeline"), std::string::npos);
  file::Timeline empty;
  input.timeline = &empty;
  EXPECT_FALSE(write_page(input, dir_ / "page"));
  EXPECT_FALSE(fs::exists(dir_ / "page" / "index.html"));
}

TEST_F(PageWriterTest, RejectsAnImageOfAFrameTheTimelineLacks) {
  const file::Timeline tl = small_timeline(false);
  PageInput input;
  input.timeline = &tl;
  input.images = {{3, png("f3.png")}};
  auto r = write_page(input, dir_ / "page");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("frame 3"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("frames 0-2"), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().where.file, (dir_ / "in" / "f3.png").string());
  EXPECT_FALSE(fs::exists(dir_ / "page"));  // checked before anything is written
}

TEST_F(PageWriterTest, RejectsASecondImageOfOneFrame) {
  const file::Timeline tl = small_timeline(false);
  PageInput input;
  input.timeline = &tl;
  input.images = {{1, png("a.png")}, {1, png("b.png")}};
  auto r = write_page(input, dir_ / "page");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("second image of frame 1"), std::string::npos);
  EXPECT_EQ(r.error().where.file, (dir_ / "in" / "b.png").string());
}

TEST_F(PageWriterTest, RejectsMissingTruncatedAndNonPngImages) {
  const file::Timeline tl = small_timeline(false);
  PageInput input;
  input.timeline = &tl;
  input.images = {{0, dir_ / "in" / "missing.png"}};
  auto r = write_page(input, dir_ / "page");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().where.file, (dir_ / "in" / "missing.png").string());

  write_text(dir_ / "in" / "short.png", png_head(4, 4).substr(0, 20));
  input.images = {{0, dir_ / "in" / "short.png"}};
  r = write_page(input, dir_ / "page");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "not a PNG file");

  write_text(dir_ / "in" / "frame.exr", std::string("\x76\x2f\x31\x01", 4) + std::string(40, 0));
  input.images = {{0, dir_ / "in" / "frame.exr"}};
  r = write_page(input, dir_ / "page");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "not a PNG file");

  input.images = {{0, png("zero.png", 0, 9)}};
  r = write_page(input, dir_ / "page");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "PNG with an impossible size");
  EXPECT_FALSE(fs::exists(dir_ / "page"));
}

TEST_F(PageWriterTest, RejectsAMissingMovie) {
  const file::Timeline tl = small_timeline(false);
  PageInput input;
  input.timeline = &tl;
  input.movie = dir_ / "in" / "preview.mp4";
  auto r = write_page(input, dir_ / "page");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "no such movie file");
  EXPECT_EQ(r.error().where.file, input.movie->string());
}

TEST_F(PageWriterTest, RejectsOutputsTheTimelineDoesNotHold) {
  const file::Timeline without = small_timeline(false);
  PageInput input;
  input.timeline = &without;
  input.outputs = {"Bone"};
  auto r = write_page(input, dir_ / "page");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("recorded without outputs"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "page"));

  const file::Timeline with = small_timeline(true);
  input.timeline = &with;
  input.outputs = {"Bone", "Tail"};
  r = write_page(input, dir_ / "page");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("Tail"), std::string::npos);
  EXPECT_NE(r.error().message.find("(the timeline has: Bone, Tip)"), std::string::npos)
      << r.error().message;
  EXPECT_FALSE(fs::exists(dir_ / "page"));  // checked before anything is written
}

TEST_F(PageWriterTest, RejectsAFolderThatIsAFile) {
  const file::Timeline tl = small_timeline(false);
  PageInput input;
  input.timeline = &tl;
  write_text(dir_ / "page", "not a folder");
  auto r = write_page(input, dir_ / "page");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().where.file, (dir_ / "page").string());
  EXPECT_NE(r.error().message.find("cannot create the page's folder"), std::string::npos);
}

TEST_F(PageWriterTest, WritesTheFolderWithTheRepositorysAssets) {
  const file::Timeline tl = small_timeline(false);
  PageInput input;
  input.title = "walk <v2> & run";
  input.source = "walk.x";
  input.timeline = &tl;
  input.images = {{0, png("f0.png", 32, 18)}, {2, png("f2.png", 32, 18)}};
  auto r = write_page(input, dir_ / "out" / "page");  // parents are created
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(r->index_html, dir_ / "out" / "page" / "index.html");
  EXPECT_EQ(r->frames, 3u);
  EXPECT_EQ(r->images, 2u);
  const fs::path page = dir_ / "out" / "page";
  // The embedded assets are the repository's files, byte for byte.
  const fs::path assets = fs::path(XANIM_SOURCE_DIR) / "scenes/page/assets";
  ASSERT_EQ(page_assets().size(), 5u);  // index.html, page.css, page.js, split.css, split.js
  for (const PageAsset& a : page_assets()) {
    EXPECT_EQ(std::string(a.bytes), read_bytes(assets / a.name)) << a.name;
  }
  EXPECT_EQ(read_bytes(page / "page.js"), read_bytes(assets / "page.js"));
  EXPECT_EQ(read_bytes(page / "page.css"), read_bytes(assets / "page.css"));
  const std::string html = read_bytes(page / "index.html");
  EXPECT_NE(html.find("<title>walk &lt;v2&gt; &amp; run · xanim behaviour page</title>"),
            std::string::npos);
  EXPECT_EQ(html.find("{{title}}"), std::string::npos);
  // Which xanim wrote it, as --version says.
  EXPECT_NE(
      html.find("<meta name=\"generator\" content=\"xanim " + xanim::version_string() + "\">"),
      std::string::npos);
  EXPECT_NE(html.find("Written by <code>xanim " + xanim::version_string() + "</code>"),
            std::string::npos);
  EXPECT_EQ(html.find("{{version}}"), std::string::npos);
  // No network: the page refers to nothing but its own files.
  EXPECT_EQ(html.find("http"), std::string::npos);
  EXPECT_EQ(read_bytes(page / "page.js").find("fetch("), std::string::npos);
  EXPECT_NE(html.find("<script src=\"data.js\"></script>"), std::string::npos);
  EXPECT_EQ(read_bytes(page / "frames" / "0000.png"), png_head(32, 18));
  EXPECT_EQ(read_bytes(page / "frames" / "0002.png"), png_head(32, 18));
  // No temporaries are left behind.
  for (const auto& e : fs::recursive_directory_iterator(page)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  const json data = parse_data_js(read_bytes(page / "data.js"));
  ASSERT_TRUE(data.is_object());
  EXPECT_EQ(data["schema"], "xanim-page/1");
  EXPECT_EQ(data["title"], "walk <v2> & run");
  EXPECT_EQ(data["images"], json::parse(R"([
      {"frame": 0, "src": "frames/0000.png", "width": 32, "height": 18},
      {"frame": 2, "src": "frames/0002.png", "width": 32, "height": 18}])"));
  EXPECT_TRUE(data["movie"].is_null());
  EXPECT_TRUE(data["info"].is_null());
  EXPECT_TRUE(data["reset_time_at"].is_null());
}

// The page shows what `xanim timeline --json` prints: data.js holds that text verbatim.
TEST_F(PageWriterTest, DataHoldsTheTimelineJsonVerbatimAndTheTransitions) {
  const file::Timeline tl = small_timeline(false);
  PageInput input;
  input.timeline = &tl;
  input.reset_time_at_s = 0.75;
  ASSERT_TRUE(write_page(input, dir_ / "page"));
  const std::string text = read_bytes(dir_ / "page" / "data.js");
  EXPECT_NE(text.find(file::timeline_json(tl, false)), std::string::npos);
  const json data = parse_data_js(text);
  EXPECT_EQ(data["timeline"], json::parse(file::timeline_json(tl, false)));
  EXPECT_EQ(data["reset_time_at"], 0.75);
  // The one thing the timeline JSON leaves out of an event.
  EXPECT_EQ(data["events"], json::parse(R"([{"handle": 7, "transition": "ease_in_ease_out"}])"));
  EXPECT_EQ(data["outputs"], json::array());
}

TEST_F(PageWriterTest, OutputCurvesHoldEveryFramesSrt) {
  const file::Timeline tl = small_timeline(true);
  PageInput input;
  input.timeline = &tl;
  input.outputs = {"Bone"};
  ASSERT_TRUE(write_page(input, dir_ / "page"));
  const json data = parse_data_js(read_bytes(dir_ / "page" / "data.js"));
  ASSERT_EQ(data["outputs"].size(), 1u);
  const json& bone = data["outputs"][0];
  EXPECT_EQ(bone["name"], "Bone");
  ASSERT_EQ(bone["translation"].size(), 3u);
  // Floats widen to doubles exactly: 0.1f is 0.100000001490116…
  EXPECT_EQ(bone["translation"][2], json({2, static_cast<double>(0.1f), 0}));
  EXPECT_EQ(bone["rotation"][1], json({0, 0, 0, 1}));
  EXPECT_EQ(bone["scale"][0], json({1, 1, 1}));
  // Same digits as `timeline --json --outputs`.
  const json with = json::parse(file::timeline_json(tl, true));
  EXPECT_EQ(bone["translation"][1], with["frames"][1]["outputs"]["Bone"]["translation"]);
}

TEST_F(PageWriterTest, ImagesAlreadyInTheFolderAreReferredToNotCopied) {
  const file::Timeline tl = small_timeline(false);
  fs::create_directories(dir_ / "page" / "render");
  write_text(dir_ / "page" / "render" / "shot #1.png", png_head(8, 8));
  PageInput input;
  input.timeline = &tl;
  input.images = {{1, dir_ / "page" / "render" / "shot #1.png"}};
  ASSERT_TRUE(write_page(input, dir_ / "page"));
  EXPECT_FALSE(fs::exists(dir_ / "page" / "frames"));
  const json data = parse_data_js(read_bytes(dir_ / "page" / "data.js"));
  // A '#' or space in a file name must not end the URL.
  EXPECT_EQ(data["images"][0]["src"], "render/shot%20%231.png");
}

TEST_F(PageWriterTest, CopiesTheMovie) {
  const file::Timeline tl = small_timeline(false);
  write_text(dir_ / "in" / "Preview.MP4", "not really a movie");
  PageInput input;
  input.timeline = &tl;
  input.movie = dir_ / "in" / "Preview.MP4";
  ASSERT_TRUE(write_page(input, dir_ / "page"));
  EXPECT_EQ(read_bytes(dir_ / "page" / "movie.mp4"), "not really a movie");
  const json data = parse_data_js(read_bytes(dir_ / "page" / "data.js"));
  EXPECT_EQ(data["movie"], json::parse(R"({"src": "movie.mp4", "first_frame": 0})"));
}

TEST_F(PageWriterTest, NamesThatAreNotUtf8BecomeReplacementCharacters) {
  file::Timeline tl = small_timeline(false);
  tl.frames[0].tracks[0].set = std::string(
      "W\xff\xfe"
      "alk");
  PageInput input;
  input.timeline = &tl;
  input.title = "bad \xc3";
  ASSERT_TRUE(write_page(input, dir_ / "page"));
  const json data = parse_data_js(read_bytes(dir_ / "page" / "data.js"));  // throws if invalid
  EXPECT_EQ(data["timeline"]["frames"][0]["tracks"][0]["set"],
            "W\xEF\xBF\xBD\xEF\xBF\xBD"
            "alk");
  EXPECT_EQ(data["title"], "bad \xEF\xBF\xBD");
}

// Issue 29: every string from a file is data, never markup. In data.js no '<', '>', '&' or
// U+2028/2029 appears raw (a name cannot end a <script> or open a comment, even were the data
// inlined); every string reads back exactly. index.html's title is HTML-escaped.
TEST_F(PageWriterTest, HostileNamesAreEscapedForScriptsAndMarkup) {
  const std::string script = "</script><script>window.pwned=1</script>";
  const std::string img = "<img src=x onerror=\"window.pwned=2\">";
  const std::string comment = "<!-- a & b 'q' \"dq\" \xE2\x80\xA8 \xE2\x80\xA9 -->";
  file::Timeline tl = small_timeline(true);
  for (file::FrameRecord& f : tl.frames) {
    f.tracks[0].set = script;
    for (file::CallbackRecord& c : f.callbacks) {
      c.set = script;
      c.label = img;
    }
    f.outputs[0].name = comment;
  }
  anim::xfile::InfoReport info;
  info.file = "models/" + img + ".x";
  anim::xfile::FrameInfo frame;
  frame.name = script;
  info.frame_tree.push_back(frame);
  info.warnings.push_back({anim::xfile::WarningKind::ignored_object, comment + " " + script});
  PageInput input;
  input.title = script;
  input.source = "scenes/" + img + "/scene.json";
  input.model = "scenes/" + img + "/" + comment + ".x";
  input.timeline = &tl;
  input.info = &info;
  input.outputs = {comment};
  ASSERT_TRUE(write_page(input, dir_ / "page"));
  const std::string text = read_bytes(dir_ / "page" / "data.js");
  const std::string body = text.substr(text.find("window.xanimPage = "));
  for (const std::string raw : {"<", ">", "&", "\xE2\x80\xA8", "\xE2\x80\xA9"}) {
    EXPECT_EQ(body.find(raw), std::string::npos) << "raw '" << raw << "' in data.js";
  }
  EXPECT_NE(body.find("\\u003c/script\\u003e"), std::string::npos);
  EXPECT_NE(body.find("\\u2028"), std::string::npos);
  const json data = parse_data_js(text);
  ASSERT_TRUE(data.is_object());
  EXPECT_EQ(data["title"], script);
  EXPECT_EQ(data["source"], input.source);
  EXPECT_EQ(data["model"], input.model);
  const json& frame1 = data["timeline"]["frames"][1];
  EXPECT_EQ(frame1["tracks"][0]["set"], script);
  EXPECT_EQ(frame1["callbacks"][0]["label"], img);
  EXPECT_EQ(data["outputs"][0]["name"], comment);
  EXPECT_EQ(data["info"]["file"], info.file);
  EXPECT_EQ(data["info"]["frame_tree"][0]["name"], script);
  EXPECT_EQ(data["info"]["warnings"][0]["message"], info.warnings[0].message);
  // The same value as `timeline --json` prints (which escapes only what JSON needs).
  EXPECT_EQ(data["timeline"], json::parse(file::timeline_json(tl, false)));
  const std::string html = read_bytes(dir_ / "page" / "index.html");
  EXPECT_EQ(html.find(script), std::string::npos);
  EXPECT_NE(html.find("<h1 id=\"title\">&lt;/script&gt;&lt;script&gt;window.pwned=1&lt;/script&gt;"
                      "</h1>"),
            std::string::npos);
}

TEST_F(PageWriterTest, TitleDefaultsToTheScenesFolder) {
  const file::Timeline tl = small_timeline(false);
  PageInput input;
  input.timeline = &tl;
  input.source = "scenes/bundled/sequencer/scene.json";
  ASSERT_TRUE(write_page(input, dir_ / "a"));
  EXPECT_EQ(parse_data_js(read_bytes(dir_ / "a" / "data.js"))["title"], "sequencer");
  input.source = "models/walker.x";
  ASSERT_TRUE(write_page(input, dir_ / "b"));
  EXPECT_EQ(parse_data_js(read_bytes(dir_ / "b" / "data.js"))["title"], "walker");
}

TEST_F(PageWriterTest, PageInputForASceneAndForABareModel) {
  auto spec =
      file::load_scene_file(fs::path(XANIM_SOURCE_DIR) / "scenes/bundled/sequencer/scene.json");
  ASSERT_TRUE(spec) << spec.error().message;
  auto scene = file::prepare_scene(*spec);
  ASSERT_TRUE(scene) << scene.error().message;
  const file::Timeline tl = small_timeline(false);
  const PageInput input = page_input_for(*scene, tl, nullptr);
  EXPECT_EQ(input.reset_time_at_s, std::optional<double>(200.0));  // chapter 10.9's reset
  EXPECT_EQ(input.info, nullptr);
  const fs::path model = fs::path(XANIM_SOURCE_DIR) / "scenes/bundled/sequencer/sequencer.x";
  auto bare = file::prepare_model(model);
  ASSERT_TRUE(bare) << bare.error().message;
  const PageInput model_input = page_input_for(*bare, tl, nullptr);
  EXPECT_EQ(model_input.source, model.string());
  EXPECT_EQ(model_input.model, "");
  EXPECT_EQ(model_input.reset_time_at_s, std::nullopt);
}

TEST_F(PageWriterTest, ReadPngSizeReadsTheHeader) {
  auto size = read_png_size(png("a.png", 640, 360));
  ASSERT_TRUE(size) << to_string(size.error());
  EXPECT_EQ(*size, std::make_pair(640, 360));
  EXPECT_FALSE(read_png_size(dir_ / "in" / "none.png"));
}

// A real scene end to end (no render): the bundled callbacks scene's timeline and info.
TEST_F(PageWriterTest, BundledSceneDataMatchesItsTimeline) {
  auto spec =
      file::load_scene_file(fs::path(XANIM_SOURCE_DIR) / "scenes/bundled/callbacks/scene.json");
  ASSERT_TRUE(spec) << spec.error().message;
  auto prepared = file::prepare_scene(*spec);
  ASSERT_TRUE(prepared) << prepared.error().message;
  auto tl = file::record_timeline(*prepared, false);
  ASSERT_TRUE(tl) << tl.error().message;
  const anim::xfile::InfoReport info = anim::xfile::make_info(prepared->model);
  PageInput input = page_input_for(*prepared, *tl, &info);
  EXPECT_EQ(input.source, spec->file.string());
  EXPECT_EQ(input.model, spec->model.string());
  EXPECT_EQ(input.timeline, &*tl);
  EXPECT_EQ(input.info, &info);
  EXPECT_EQ(input.reset_time_at_s, std::nullopt);  // the callbacks scene has no reset rule
  auto r = write_page(input, dir_ / "page");
  ASSERT_TRUE(r) << to_string(r.error());
  const json data = parse_data_js(read_bytes(dir_ / "page" / "data.js"));
  std::ifstream golden(fs::path(XANIM_SOURCE_DIR) /
                       "tests/scenes/bundled/expected/callbacks.timeline.json");
  json want = json::parse(golden);
  for (json& f : want["frames"]) f.erase("outputs");
  // The expected file names no version (bundled_scenes_test.cpp); the page's names this one.
  want["xanim"] = xanim::version_string();
  EXPECT_EQ(data["timeline"], want);
  EXPECT_EQ(data["info"]["schema"], "xanim-info/1");
  EXPECT_EQ(data["info"]["frame_tree"].size(), info.frame_tree.size());
  EXPECT_EQ(data["events"].size(), 2u);  // the speed ramp and the speed drop
}

}  // namespace
}  // namespace xanim::scenes::page
