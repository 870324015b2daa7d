// SPDX-License-Identifier: MIT
//
// The range editor of the behaviour page (issue 27; scenes/page/split_editor.h, assets/split.js)
// in headless Chromium, end to end through the `xanim` binary:
//
//   xanim page take.x --split  →  drive the page: mark two ranges (i / o keys), name them, loop
//   one, adjust one by key time and by exact time, read the command and the downloaded
//   ranges.json  →  run the command  →  Assimp reads the split file, `xanim info` shows the two
//   sets with those periods, `--ranges ranges.json` writes the same bytes, and a render of each
//   set's first and last frame equals the page's frames at the marked in and out, pixel for pixel.
//
// The take: one set "Take" at 4800 ticks/s, 9600 ticks (2 s) long, keys off the frames; the page
// plays it at 30 fps, 160 ticks a frame, frames 0-59:
//
//   frame   0        14 15                          44 45            59
//   ticks   0      2240 2400                      7040 7200         9440 | 9600 = period
//           [ Walk: in 0, out 14 ][ Jump: in 15, out 44 ][ (rest)       ]
//           end = out + 1 frame:  Walk [0, 2400) = 0.5 s, Jump [2400, 7200) = 1 s
//
// Renders carry the frame number in their noise (render/sampling.h), so the set's frames are
// rendered at the page's frame numbers: Walk from --start 0 (frames 0 and 14), Jump from
// --start 0.5 (frame 15 at 1 s, its period: time 0 again; frame 44 at its local 29/30 s).
#include "tests/support/cli_run.h"
#include "tests/support/devtools.h"
#include "tests/support/files.h"
#include "tests/support/xfile_text.h"

#include <OpenImageIO/imageio.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <assimp/Importer.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <thread>

namespace xanim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test_support::CliRun;

const fs::path kSource = XANIM_SOURCE_DIR;
// Fixed camera and no ground: the automatic camera and the ground follow the bound over the
// played frames, which differ between the take and its pieces.
const std::vector<std::string> kLook = {"--size",        "48x27",    "--spp",       "1",
                                        "--camera-from", "0,1.5,-6", "--camera-to", "0,0,0",
                                        "--ground",      "none",     "-q"};

CliRun xanim(std::vector<std::string> args, bool look = false) {
  if (look) args.insert(args.end(), kLook.begin(), kLook.end());
  return test_support::run_program(XANIM_BINARY, args);
}

// `command` as a shell runs it in `dir`, with the xanim under test first on PATH.
CliRun shell(const std::string& command, const fs::path& dir) {
  const char* path = std::getenv("PATH");
  return test_support::run_program(
      "/bin/sh", {"-c", "cd '" + dir.string() + "' && " + command},
      {{"PATH", fs::path(XANIM_BINARY).parent_path().string() + ":" + (path ? path : "/usr/bin")}});
}

test_support::XFile take() {
  test_support::XFile f = test_support::box_under_root({0.6, 0.4, 0.3});
  test_support::XAnimationSet set{"Take", 4800.0, {}};
  test_support::XAnimation a{"Box", {}, {}, {}};
  a.translation = {
      {0, {-1, 0, 0}}, {2000, {0.2, 0.5, 0}}, {5000, {1, -0.3, 0.5}}, {9600, {-1, 0, 0}}};
  a.rotation = {{0, {1, 0, 0, 0}},
                {3000, {std::cos(0.6), 0, std::sin(0.6), 0}},
                {7000, {std::cos(1.2), std::sin(0.3), std::sin(1.1), 0}},
                {9600, {1, 0, 0, 0}}};
  set.animations.push_back(a);
  f.sets.push_back(set);
  return f;
}

// 8-bit pixels of a PNG (OIIO), empty when unreadable.
std::vector<unsigned char> pixels(const fs::path& png) {
  auto in = OIIO::ImageInput::open(png.string());
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<unsigned char> out(static_cast<std::size_t>(spec.width) * spec.height *
                                 spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, out.data())) return {};
  return out;
}

class SplitEditorBrowserTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    work = new fs::path(fs::temp_directory_path() /
                        ("xanim_split_browser_" + std::to_string(getpid())));
    fs::remove_all(*work);
    fs::create_directories(*work / "downloads");
    test_support::write(*work / "take.x", take());
    page_run = new CliRun(xanim(
        {"page", (*work / "take.x").string(), "-o", (*work / "page").string(), "--split"}, true));
    auto browser = test_support::Chromium::launch(*work / "profile");
    if (browser) {
      chromium = new test_support::Chromium(std::move(*browser));
    } else {
      launch_error = new std::string(to_string(browser.error()));
    }
  }
  static void TearDownTestSuite() {
    delete chromium;
    chromium = nullptr;
    delete page_run;
    delete launch_error;
    launch_error = nullptr;
    std::error_code ec;
    if (std::getenv("XANIM_PAGE_KEEP") == nullptr) fs::remove_all(*work, ec);
    delete work;
  }
  void SetUp() override {
    ASSERT_EQ(launch_error, nullptr) << *launch_error;
    ASSERT_EQ(page_run->code, 0) << page_run->err;
  }

  static test_support::BrowserPage open() {
    auto page = test_support::BrowserPage::open(*chromium, 1400, 1000);
    EXPECT_TRUE(page) << (page ? "" : to_string(page.error()));
    auto nav = page->navigate("file://" + (*work / "page" / "index.html").string(),
                              "document.body.dataset.ready === '1' && "
                              "document.getElementById('split-card').dataset.ready === '1'");
    EXPECT_TRUE(nav) << (nav ? "" : to_string(nav.error()));
    return std::move(*page);
  }

  static json eval(test_support::BrowserPage& page, const std::string& js) {
    auto v = page.eval(js);
    EXPECT_TRUE(v) << js << ": " << (v ? "" : to_string(v.error()));
    return v ? *v : json();
  }

  static void seek(test_support::BrowserPage& page, long frame) {
    eval(page, "location.hash = '#frame=" + std::to_string(frame) + "'");
    auto seen = page.wait_for("document.body.dataset.frame === '" + std::to_string(frame) + "'");
    ASSERT_TRUE(seen) << to_string(seen.error());
  }

  static void press(test_support::BrowserPage& page, char c) {
    const std::string k(1, c);
    const bool letter = c >= 'a' && c <= 'z';
    auto done = page.key(
        k, letter ? "Key" + std::string(1, static_cast<char>(c - 32)) : (c == ' ' ? "Space" : ""),
        letter ? c - 32 : (c == ' ' ? 32 : 0));
    ASSERT_TRUE(done) << to_string(done.error());
  }

  // A real click in the middle of the element `selector`.
  static void click(test_support::BrowserPage& page, const std::string& selector) {
    const json r = eval(page, "(() => { const e = document.querySelector(\"" + selector +
                                  "\"); e.scrollIntoView({block: 'center'}); const b = "
                                  "e.getBoundingClientRect(); return [b.x + b.width / 2, b.y + "
                                  "b.height / 2]; })()");
    ASSERT_TRUE(r.is_array()) << selector;
    auto done = page.click(r[0].get<double>(), r[1].get<double>());
    ASSERT_TRUE(done) << to_string(done.error());
  }

  // Types `text` into the range's name field, replacing what it holds, then leaves it (Tab).
  static void name_range(test_support::BrowserPage& page, int range, const std::string& text) {
    eval(page, "(() => { const e = document.querySelector('[data-split-name=\"" +
                   std::to_string(range) + "\"]'); e.focus(); e.select(); })()");
    for (const char c : text) press(page, c);
    auto tab = page.key("Tab", "Tab", 9);
    ASSERT_TRUE(tab) << to_string(tab.error());
    eval(page, "document.activeElement && document.activeElement.blur()");
  }

  static json state(test_support::BrowserPage& page) { return eval(page, "xanimSplit.state()"); }

  static inline fs::path* work = nullptr;
  static inline CliRun* page_run = nullptr;
  static inline test_support::Chromium* chromium = nullptr;
  static inline std::string* launch_error = nullptr;
};

// The page's JS validator gives the C++ validator's problems on the shared cases, exactly.
TEST_F(SplitEditorBrowserTest, JsRulesMatchTheSharedCases) {
  auto page = open();
  std::ifstream in(kSource / "tests/anim/xfile/split_cases.json");
  const json all = json::parse(in);
  ASSERT_GE(all["cases"].size(), 7u);
  for (const json& c : all["cases"]) {
    SCOPED_TRACE(c["case"].get<std::string>());
    const json got =
        eval(page, "xanimSplit.check(" + c["ranges"].dump() + ", " + c["rules"].dump() + ")");
    ASSERT_EQ(got.size(), c["problems"].size()) << got.dump(1);
    for (std::size_t i = 0; i < got.size(); ++i) {
      const json& want = c["problems"][i];
      EXPECT_EQ(got[i]["kind"], want["kind"]);
      EXPECT_EQ(got[i]["range"], want["range"]);
      EXPECT_EQ(got[i]["other"], want["other"]);
      EXPECT_EQ(got[i]["message"], want["message"]);
      EXPECT_EQ(got[i]["fix"], want.value("fix", std::string()));
    }
  }
  // %g as C's printf writes it (the seconds of the messages).
  EXPECT_EQ(
      eval(page, "[2.08333e-05, 1234567, 0.5, 1/3, -0.0333333, 100000].map(xanimSplit.formatG)"),
      json({"2.08333e-05", "1.23457e+06", "0.5", "0.333333", "-0.0333333", "100000"}));
  const auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

TEST_F(SplitEditorBrowserTest, MarkTwoRangesAndTheCommandCutsExactlyThoseLoops) {
  auto page = open();
  const fs::path model = *work / "take.x";
  // Mark Walk by keyboard: in at frame 0, out at 14; name it "walk cycle" (fixed on the way out).
  seek(page, 0);
  press(page, 'i');
  seek(page, 14);
  press(page, 'o');
  name_range(page, 0, "walk cycle");
  // Jump: a new range (n), in at 15, out at 44.
  press(page, 'n');
  seek(page, 15);
  press(page, 'i');
  seek(page, 44);
  press(page, 'o');
  name_range(page, 1, "Jump");
  json s = state(page);
  ASSERT_EQ(s["ranges"].size(), 2u) << s.dump(1);
  EXPECT_EQ(s["ranges"][0]["out_name"], "walk_cycle");
  EXPECT_EQ(s["ranges"][0]["start_ticks"], 0);
  EXPECT_EQ(s["ranges"][0]["end_ticks"], 2400);  // out frame 14 + one frame (160 ticks)
  EXPECT_EQ(s["ranges"][1]["start_ticks"], 2400);
  EXPECT_EQ(s["ranges"][1]["end_ticks"], 7200);
  EXPECT_EQ(s["ranges"][0]["frames"].size(), 15u);
  EXPECT_EQ(s["ranges"][1]["frames"].front(), 15);
  EXPECT_EQ(s["ranges"][1]["frames"].back(), 44);
  EXPECT_EQ(s["problems"]["blocking"], json::array()) << s.dump(1);
  // Bands on the timeline, one per range (the page holds one cycle).
  EXPECT_EQ(eval(page, "document.querySelectorAll('#plot rect[data-split-band]').length"), 2);

  // Loop Walk (its button, a real click): the page shows frames 0-14 and starts again.
  eval(page,
       "window.seenFrames = []; xanimPageView.onSeek(() => "
       "seenFrames.push(xanimPageView.frame()))");
  click(page, "[data-split-loop='0']");
  ASSERT_TRUE(
      page.wait_for("document.body.dataset.splitLoop === 'walk_cycle' && "
                    "seenFrames.includes(14) && seenFrames.lastIndexOf(0) > "
                    "seenFrames.indexOf(14)",
                    10));
  press(page, ' ');  // space stops the loop (and does not start the page's playback)
  const json seen = eval(page, "seenFrames");
  for (const json& f : seen) EXPECT_TRUE(f.get<long>() >= 0 && f.get<long>() <= 14) << f;
  EXPECT_EQ(eval(page, "document.body.dataset.splitLoop === undefined"), true);

  // Snap to the set's key times: Jump's in one key earlier is key 2000, inside Walk: refused,
  // with the shared rule's reason, and no command.
  eval(page,
       "(() => { const e = document.getElementById('split-snap'); e.value = 'keys'; "
       "e.dispatchEvent(new Event('change')); })()");
  click(page, "tr[data-range='1'] button[aria-label='start one key earlier']");
  s = state(page);
  EXPECT_EQ(s["ranges"][1]["start_ticks"], 2000);
  ASSERT_EQ(s["problems"]["blocking"].size(), 1u) << s.dump(1);
  EXPECT_EQ(s["problems"]["blocking"][0],
            "range 1 'walk_cycle' and range 2 'Jump' overlap: 2000-2400 ticks "
            "(0.416667-0.5 s) is in both");
  EXPECT_EQ(s["command"], "# fix the problems above first");
  EXPECT_EQ(eval(page, "document.getElementById('split-download').hasAttribute('href')"), false);
  // Back by exact time, snapped to frames: 0.51 s is nearest frame 15's 2400 ticks.
  eval(page,
       "(() => { const e = document.getElementById('split-snap'); e.value = 'frames'; "
       "e.dispatchEvent(new Event('change')); })()");
  eval(page,
       "(() => { const e = document.querySelector(\"tr[data-range='1'] "
       "input[data-split-point='in']\"); e.value = '0.51'; "
       "e.dispatchEvent(new Event('change')); })()");
  // A third range past the period, reordered up, then deleted.
  press(page, 'n');
  seek(page, 50);
  press(page, 'i');
  eval(page,
       "(() => { const e = document.querySelector(\"tr[data-range='2'] "
       "input[data-split-point='out']\"); e.value = '2.5'; "
       "e.dispatchEvent(new Event('change')); })()");
  s = state(page);
  ASSERT_EQ(s["ranges"].size(), 3u);
  EXPECT_EQ(s["ranges"][2]["end_ticks"], 9600);  // snapped to the last frame boundary
  click(page, "button[aria-label='move range 3 up']");
  EXPECT_EQ(state(page)["ranges"][1]["name"], "Clip3");
  name_range(page, 1, "Jump");
  s = state(page);
  EXPECT_NE(s["problems"]["blocking"].dump().find("range 3 'Jump': range 2 has that name too"),
            std::string::npos)
      << s.dump(1);
  click(page, "[data-split-delete='1']");
  s = state(page);
  ASSERT_EQ(s["ranges"].size(), 2u);
  EXPECT_EQ(s["problems"]["blocking"], json::array()) << s.dump(1);

  // The command, exact.
  const std::string end_s = json(7200.0 / 4800).dump();
  const std::string out = (*work / "take_split.x").string();
  const std::string want = "xanim split " + model.string() +
                           " --range walk_cycle=0:0.5 --range Jump=0.5:" + end_s + " -o " + out;
  EXPECT_EQ(s["command"], want);
  EXPECT_EQ(s["ranges_command"],
            "xanim split " + model.string() + " --ranges ranges.json -o " + out);
  click(page, "#split-copy");
  // The download, through the browser's own download of the link.
  auto allowed =
      chromium->call("Browser.setDownloadBehavior",
                     {{"behavior", "allow"}, {"downloadPath", (*work / "downloads").string()}});
  ASSERT_TRUE(allowed) << to_string(allowed.error());
  click(page, "#split-download");
  const fs::path downloaded = *work / "downloads" / "ranges.json";
  for (int i = 0; i < 100 && !fs::exists(downloaded); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(fs::exists(downloaded));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const std::string text = test_support::read_bytes(downloaded);
  EXPECT_EQ(text, s["json"].get<std::string>());
  const json ranges = json::parse(text);
  EXPECT_EQ(ranges["schema"], "xanim-split/1");
  EXPECT_EQ(ranges["set"], "Take");
  EXPECT_EQ(ranges["ticks_per_second"], 4800);
  EXPECT_EQ(ranges["period_ticks"], 9600);
  ASSERT_EQ(ranges["ranges"].size(), 2u);
  EXPECT_EQ(ranges["ranges"][0], json({{"name", "walk_cycle"},
                                       {"start_ticks", 0},
                                       {"end_ticks", 2400},
                                       {"start_s", 0},
                                       {"end_s", 0.5},
                                       {"first_frame", 0},
                                       {"last_frame", 14}}));
  EXPECT_EQ(ranges["ranges"][1]["first_frame"], 15);
  EXPECT_EQ(ranges["ranges"][1]["last_frame"], 44);
  const auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();

  // Run the command as the page wrote it; then the --ranges one on the download: same bytes.
  CliRun run = shell(s["command"].get<std::string>(), *work);
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string split_bytes = test_support::read_bytes(out);
  fs::remove(out);
  run = shell(s["ranges_command"].get<std::string>(), *work / "downloads");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(test_support::read_bytes(out), split_bytes);

  // Assimp reads it: two animations of those lengths.
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(out, 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumAnimations, 2u);
  EXPECT_EQ(std::string(scene->mAnimations[0]->mName.C_Str()), "walk_cycle");
  EXPECT_EQ(std::string(scene->mAnimations[1]->mName.C_Str()), "Jump");
  EXPECT_EQ(scene->mAnimations[0]->mDuration, 2400);
  EXPECT_EQ(scene->mAnimations[1]->mDuration, 4800);
  // xanim info: the two sets with those periods.
  CliRun info = xanim({"info", out, "--json"});
  ASSERT_EQ(info.code, 0) << info.err;
  const json sets = json::parse(info.out)["animation_sets"];
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0]["name"], "walk_cycle");
  EXPECT_EQ(sets[0]["period_ticks"], 2400);
  EXPECT_EQ(sets[0]["period_s"], 0.5);
  EXPECT_EQ(sets[1]["name"], "Jump");
  EXPECT_EQ(sets[1]["period_ticks"], 4800);
  EXPECT_EQ(sets[1]["period_s"], 1.0);

  // Each set's first and last frame, rendered at the page's frame numbers (see the top), is the
  // page's frame at the marked in and out, pixel for pixel.
  struct Piece {
    std::string set, start;
    long first, last;
  };
  for (const Piece& p : {Piece{"walk_cycle", "0", 0, 14}, Piece{"Jump", "0.5", 15, 44}}) {
    SCOPED_TRACE(p.set);
    const fs::path pattern = *work / ("render_" + p.set) / "f.####.exr";
    CliRun r = xanim({"render", out, "--set", p.set, "--start", p.start, "--frames",
                      std::to_string(p.first) + "," + std::to_string(p.last), "--png", "--out",
                      pattern.string()},
                     true);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const long k : {p.first, p.last}) {
      char name[32];
      std::snprintf(name, sizeof name, "%04ld", k);
      const auto rendered = pixels(pattern.parent_path() / ("f." + std::string(name) + ".png"));
      const auto shown = pixels(*work / "page" / "frames" / ("take." + std::string(name) + ".png"));
      ASSERT_FALSE(rendered.empty());
      EXPECT_EQ(rendered, shown) << "frame " << k;
    }
    // And the set's loop starts again: the frame one period after its first is at time 0.
    const long n = p.last - p.first + 1;
    CliRun wrap =
        xanim({"timeline", out, "--set", p.set, "--frames", "0-" + std::to_string(n), "--json"});
    ASSERT_EQ(wrap.code, 0) << wrap.err;
    const json frames = json::parse(wrap.out)["frames"];
    ASSERT_EQ(frames.size(), static_cast<std::size_t>(n + 1));
    EXPECT_GT(frames[n - 1]["tracks"][0]["periodic_position"].get<double>(), 0);
    EXPECT_EQ(frames[n]["tracks"][0]["periodic_position"], 0);
  }
}

}  // namespace
}  // namespace xanim
