// SPDX-License-Identifier: MIT
//
// scenes/check/report in a real browser (issue 29): Debian's chromium, headless, driven through
// the DevTools protocol (tests/support/devtools.h). The reports are made the way `xanim
// check` makes them — check_frame and updated_frame on EXRs written here (320x40, so the
// thumbnails are shrunk), then write_report — and shown in a 1280x800 window:
//
//   - the page never scrolls sideways, failing rows included (their pictures shrink to fit);
//   - every picture loads (thumbnails of passes and of new references, and the failing rows'
//     four), hovering flips Reference and Result, and the console stays clean;
//   - passes are thumbnails, several to a row; failures and warnings are full rows, worst first;
//   - every text from outside (case names, paths, notes, warnings, the command) is text: with
//     hostile strings everywhere, no element, attribute or script appears that the report did
//     not write, and each string reads back exactly (invalid UTF-8 as U+FFFD).
//
// XANIM_CHECK_SCREENS=DIR keeps full-page screenshots of the reports in DIR (for review).
#include "scenes/check/report.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "base/json_text.h"
#include "render/image_io.h"
#include "scenes/check/frame_check.h"
#include "tests/support/devtools.h"
#include "tests/support/files.h"

namespace xanim::scenes::check {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using xanim::test_support::TempDir;

constexpr int kWidth = 320, kHeight = 40;  // wider than a thumbnail, few pixels

// A disc on a transparent background, its centre moving with `frame`; `bump` adds to one pixel.
void write_frame(const fs::path& path, long frame, float bump = 0.0f) {
  render::Framebuffer fb;
  fb.width = kWidth;
  fb.height = kHeight;
  fb.rgba.assign(static_cast<std::size_t>(kWidth) * kHeight, glm::vec4(0.0f));
  const glm::vec2 centre(20.0f + 8.0f * static_cast<float>(frame), 20.0f);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (glm::length(glm::vec2(x, y) - centre) < 15.0f) {
        fb.rgba[static_cast<std::size_t>(y) * kWidth + x] = glm::vec4(0.8f, 0.3f, 0.1f, 1.0f);
      }
    }
  }
  fb.rgba[static_cast<std::size_t>(10) * kWidth + 10] += glm::vec4(bump, 0.0f, 0.0f, 0.0f);
  fs::create_directories(path.parent_path());
  auto written = render::write_exr(path.string(), fb);
  ASSERT_TRUE(written) << written.error().message;
}

std::string frame_name(const fs::path& dir, long frame) {
  char name[32];
  std::snprintf(name, sizeof name, "shot.%04ld.exr", frame);
  return (dir / name).string();
}

// What the page shows, read in the browser.
const char* const kLayout = R"JS((() => {
  const root = document.documentElement;
  const imgs = [...document.images];
  const thumbs = [...document.querySelectorAll('#passing figure')];
  const tops = new Set(thumbs.map((f) => Math.round(f.getBoundingClientRect().top)));
  const firstRow = thumbs.filter((f) => Math.round(f.getBoundingClientRect().top) ===
                                        Math.round(thumbs[0].getBoundingClientRect().top)).length;
  return {
    scroll_width: root.scrollWidth, client_width: root.clientWidth,
    widest: Math.max(...[...document.body.querySelectorAll('*')].map(
        (e) => e.getBoundingClientRect().right)),
    images: imgs.length,
    broken: imgs.filter((i) => !i.complete || i.naturalWidth === 0).map((i) => i.getAttribute('src')),
    thumbs: thumbs.length, thumb_rows: tops.size, first_row: firstRow,
    thumb_width: thumbs.length ? thumbs[0].querySelector('img').naturalWidth : 0,
    failing_rows: [...document.querySelectorAll('#failing tr')].slice(1).map(
        (tr) => tr.querySelector('.label').textContent),
    summary: document.getElementById('summary').textContent,
  };
})())JS";

// Everything the page holds, to compare with what the report wrote.
const char* const kContent = R"JS((() => {
  const all = [...document.querySelectorAll('*')];
  return {
    pwned: window.pwned === undefined ? null : String(window.pwned),
    scripts: document.scripts.length,
    tags: [...new Set(all.map((e) => e.localName))].sort(),
    handlers: all.flatMap((e) => [...e.attributes].filter((a) => a.name.startsWith('on'))
                                                  .map((a) => e.localName + '[' + a.name + ']')),
    title: document.title,
    h1: document.querySelector('h1').textContent,
    command: document.querySelector('#summary code').textContent,
    notes: [...document.querySelectorAll('#notes li')].map((e) => e.textContent),
    warnings: [...document.querySelectorAll('#warnings li')].map((e) => e.textContent),
    legend: document.querySelector('p.legend').textContent,
    cases: [...document.querySelectorAll('#failing td:first-child b')].map((e) => e.textContent),
    row_notes: [...document.querySelectorAll('#failing .notes')].map((e) => e.textContent),
    srcs: [...document.images].map((i) => i.getAttribute('src')),
    broken: [...document.images].filter((i) => !i.complete || i.naturalWidth === 0).length,
  };
})())JS";

class ReportBrowserTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    profile = new TempDir;
    auto launched = test_support::Chromium::launch(profile->path() / "profile");
    if (launched) {
      browser = new test_support::Chromium(std::move(*launched));
    } else {
      launch_error = new std::string(to_string(launched.error()));
    }
  }
  static void TearDownTestSuite() {
    delete browser;
    browser = nullptr;
    delete launch_error;
    launch_error = nullptr;
    delete profile;
    profile = nullptr;
  }
  void SetUp() override {
    ASSERT_EQ(launch_error, nullptr) << *launch_error;
    ASSERT_NE(browser, nullptr);
  }

  // The report at `html` in a fresh 1280x800 tab, loaded with every image.
  static test_support::BrowserPage show(const fs::path& html) {
    auto page = test_support::BrowserPage::open(*browser, 1280, 800);
    EXPECT_TRUE(page) << (page ? "" : to_string(page.error()));
    auto shown =
        page->navigate("file://" + html.string(), "[...document.images].every((i) => i.complete)");
    EXPECT_TRUE(shown) << (shown ? "" : to_string(shown.error()));
    if (const char* keep = std::getenv("XANIM_CHECK_SCREENS")) {
      if (auto png = page->screenshot(true)) {
        std::ofstream(fs::path(keep) / (html.parent_path().filename().string() + ".png"),
                      std::ios::binary)
            << *png;
      }
    }
    return std::move(*page);
  }

  static inline TempDir* profile = nullptr;
  static inline test_support::Chromium* browser = nullptr;
  static inline std::string* launch_error = nullptr;
};

// 20 frames: frame 5 moved (FAILED), frame 17 one pixel off within the fail limits (WARNING),
// frame 12 without a reference (NO REFERENCE), the controller state's header differing; the
// rest pass. Then the same frames written as references by an update.
TEST_F(ReportBrowserTest, FitsA1280PixelWindowWithThumbnailsOfThePasses) {
  TempDir dir;
  const fs::path fresh = dir.path() / "frames", refs = dir.path() / "refs";
  FrameCheckSettings settings;
  settings.case_name = "shot";
  settings.report_dir = dir.path() / "report";
  std::vector<ReportRow> rows;
  ReportRow state;
  state.case_name = "shot (timeline.json)";
  state.frame = -1;
  state.outcome = Outcome::state;
  state.notes = {"fps: 30 here, 25 in the reference"};
  rows.push_back(state);
  for (long k = 0; k < 20; ++k) {
    write_frame(frame_name(fresh, k), k);
    if (k != 12) write_frame(frame_name(refs, k), k == 5 ? k + 3 : k, k == 17 ? 0.005f : 0.0f);
    FrameCheck c =
        check_frame({k, k / 30.0, frame_name(fresh, k), frame_name(refs, k)}, settings, {});
    rows.push_back(c.row);
  }
  ReportText text;
  text.title = "xanim check: shot";
  // A long command without spaces must wrap, not widen the page.
  text.update_command = "xanim check " + std::string(300, 'a') + ".x --refs refs --update";
  text.compared = "Channels R,G,B,A against refs.";
  text.notes = {"a note that is long: " + std::string(400, 'n')};
  ASSERT_EQ(write_report((settings.report_dir / "report.html").string(), rows, 1.5, text), "");

  test_support::BrowserPage page = show(settings.report_dir / "report.html");
  auto layout = page.eval(kLayout);
  ASSERT_TRUE(layout) << to_string(layout.error());
  const json& l = *layout;
  EXPECT_LE(l["scroll_width"], l["client_width"]) << l.dump(1);
  EXPECT_LE(l["widest"].get<double>(), 1280.0) << l.dump(1);
  EXPECT_TRUE(l["broken"].empty()) << l.dump(1);
  EXPECT_EQ(l["thumbs"], 17) << l.dump(1);
  EXPECT_EQ(l["thumb_width"], kThumbnailWidth);  // 320 wide, shrunk by 2
  EXPECT_GE(l["first_row"], 6) << l.dump(1);     // compact: several to a row
  EXPECT_LE(l["thumb_rows"], 3) << l.dump(1);
  // Failing and warning frames, worst first, each with its four pictures.
  EXPECT_EQ(l["failing_rows"], json({"FAILED", "STATE", "NO REFERENCE", "WARNING"})) << l.dump(1);
  // FAILED and WARNING: three pictures and the two flickering; NO REFERENCE: the result only.
  EXPECT_EQ(l["images"], 17 + 5 + 5 + 1) << l.dump(1);
  EXPECT_TRUE(l["summary"].get<std::string>().starts_with("20 frames, 3 failing")) << l.dump(1);

  // Hovering over the reference shows the result, and back.
  auto flip = page.eval(R"JS((() => {
    const img = document.querySelector('#failing tr.fail img[data-flip]');
    const own = img.getAttribute('src');
    img.dispatchEvent(new MouseEvent('mouseenter'));
    const flipped = img.getAttribute('src');
    img.dispatchEvent(new MouseEvent('mouseleave'));
    return [own, flipped, img.getAttribute('src')];
  })())JS");
  ASSERT_TRUE(flip) << to_string(flip.error());
  EXPECT_EQ((*flip)[0], "png/shot.0005.ref.png");
  EXPECT_EQ((*flip)[1], "png/shot.0005.new.png");
  EXPECT_EQ((*flip)[2], "png/shot.0005.ref.png");
  const std::vector<std::string> problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();

  // An update's report: every frame a thumbnail of its new reference.
  std::vector<ReportRow> updated;
  settings.report_dir = dir.path() / "update";
  for (long k = 0; k < 20; ++k) {
    updated.push_back(
        updated_frame({k, k / 30.0, frame_name(fresh, k), frame_name(fresh, k)}, settings));
  }
  text.updated_refs = "refs";
  ASSERT_EQ(write_report((settings.report_dir / "report.html").string(), updated, 1.0, text), "");
  test_support::BrowserPage review = show(settings.report_dir / "report.html");
  layout = review.eval(kLayout);
  ASSERT_TRUE(layout) << to_string(layout.error());
  EXPECT_LE((*layout)["scroll_width"], (*layout)["client_width"]);
  EXPECT_TRUE((*layout)["broken"].empty()) << layout->dump(1);
  EXPECT_EQ((*layout)["thumbs"], 20);
  EXPECT_TRUE((*layout)["failing_rows"].empty());
  EXPECT_TRUE((*layout)["summary"].get<std::string>().starts_with(
      "20 frames, 0 failing, 20 references written"))
      << layout->dump(1);
  EXPECT_TRUE(review.take_problems().empty());
}

// Every string from outside, hostile, in every place the report shows one.
TEST_F(ReportBrowserTest, StringsFromFilesAreTextNeverMarkup) {
  const std::vector<std::string> hostile = {
      "<script>window.pwned=1</script>",
      "</script><script>window.pwned=2</script>",
      "<img src=x onerror=\"window.pwned=3\">",
      "\"><svg onload=window.pwned=4>",
      "' onmouseover='window.pwned=5' x='",
      "&lt;b&gt; stays text & <b>bold</b> &amp;",
      "bad UTF-8 \xff\xfe\xc3 end",
      "</code></div><iframe src=\"javascript:window.parent.pwned=6\"></iframe>",
  };
  std::string all;
  for (const std::string& h : hostile) all += (all.empty() ? "" : " | ") + h;
  TempDir dir;
  const fs::path report = dir.path() / "report";
  // Pictures whose file names need escaping in an attribute: they must still load.
  const std::string odd = "png/it's \"odd\" & <x>.png";
  render::ChannelImage image;
  image.width = 16;
  image.height = 9;
  image.channels = {"R", "G", "B", "A"};
  image.values.assign(16 * 9 * 4, 0.5f);
  fs::create_directories(report / "png");
  ASSERT_TRUE(render::write_display_png((report / odd).string(), image));

  std::vector<ReportRow> rows;
  ReportRow failed;
  failed.case_name = hostile[1] + hostile[3];
  failed.frame = 3;
  failed.outcome = Outcome::failed;
  failed.ref_png = failed.new_png = failed.diff_png = odd;
  failed.compared = true;
  failed.max_channel = hostile[2];
  failed.thresholds = hostile[4];
  failed.notes = hostile;
  rows.push_back(failed);
  ReportRow passed;
  passed.case_name = hostile[0];
  passed.frame = 4;
  passed.thumb_png = odd;
  passed.notes = hostile;
  rows.push_back(passed);
  ReportText text;
  text.title = "xanim check: " + all;
  text.update_command = "xanim check '" + hostile[4] + "' --refs '" + hostile[7] + "' --update";
  text.compared = all;
  text.notes = hostile;
  text.warnings = hostile;
  ASSERT_EQ(write_report((report / "report.html").string(), rows, 0.5, text), "");

  test_support::BrowserPage page = show(report / "report.html");
  auto content = page.eval(kContent);
  ASSERT_TRUE(content) << to_string(content.error());
  const json& c = *content;
  EXPECT_TRUE(c["pwned"].is_null()) << c.dump(1);
  EXPECT_EQ(c["scripts"], 1);  // the report's own
  EXPECT_TRUE(c["handlers"].empty()) << c.dump(1);
  const json written_tags = json::parse(
      R"(["b","body","br","code","col","colgroup","details","div","figcaption","figure","h1",
          "h2","head","html","img","li","meta","p","script","small","span","style","summary",
          "table","tbody","td","th","title","tr","ul"])");
  for (const json& tag : c["tags"]) {
    EXPECT_NE(std::find(written_tags.begin(), written_tags.end(), tag), written_tags.end())
        << "an element the report did not write: " << tag;
  }
  // Each string reads back as itself (invalid UTF-8 decoded as the browser does).
  std::vector<std::string> readable;
  for (const std::string& h : hostile) readable.push_back(valid_utf8(h));
  EXPECT_EQ(c["title"], valid_utf8(text.title));
  EXPECT_EQ(c["h1"], valid_utf8(text.title));
  EXPECT_EQ(c["command"], valid_utf8(text.update_command));
  EXPECT_EQ(c["notes"], json(readable));
  EXPECT_EQ(c["warnings"], json(readable));
  EXPECT_TRUE(c["legend"].get<std::string>().starts_with(valid_utf8(all))) << c["legend"];
  EXPECT_EQ(c["cases"], json({valid_utf8(failed.case_name)}));
  std::string row_notes;
  for (const std::string& h : readable) row_notes += h + "\n";
  EXPECT_EQ(c["row_notes"], json({row_notes}));
  for (const json& src : c["srcs"]) EXPECT_EQ(src, odd);
  EXPECT_EQ(c["broken"], 0) << c.dump(1);
  const std::vector<std::string> problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

}  // namespace
}  // namespace xanim::scenes::check
