// SPDX-License-Identifier: MIT
//
// The behaviour page in a real browser (issue 9): Debian's chromium, headless, driven through
// the DevTools protocol (tests/support/devtools.h). For the bundled sequencer and callbacks
// scenes the page is written from the scene's own timeline, info report and a few rendered
// frames (160x90, 1 spp), then, at the frames the scenes' READMEs name:
//
//   sequencer (chapter 10.9's schedule, 1 fps, reset_time_at 200 → frame 201 is reset):
//     track 1 enable   on ──20┐off 30┌on──70┐off 100┌on──160┐off 180┌on── 200|reset 220┐off …
//   callbacks (chapter 10.10, 4 fps at t_k = 0.125 + k/4): each cue fires in the first frame
//     after its time:  Explosion 10 → frame 40, Splash 20 → 80, DoorOpen 30 → 120, …,
//     Splash 40 + 10√3 ≈ 57.32 → 229, DoorOpen 62.5 → 250, …, DoorOpen 140 → 560
//
// the tests check that the state the page shows equals tests/scenes/bundled/expected/
// <name>.timeline.json (what `xanim timeline --json` prints, kept exact by the bundled-scene
// tests) for that frame, that the image shown is that frame's PNG (its pixels, over HTTP), that
// a click on the plot at time t seeks to the frame nearest t, that the keyboard steps, that
// playback runs at the timeline's fps, that a screenshot is not blank, and that the page logs
// no console error or exception — from file:// and once from a local static server.
//
// XANIM_PAGE_SCREENS=DIR keeps full-page screenshots of those frames in DIR (for review).
#include "anim/xfile/info.h"
#include "anim/xfile/loader.h"
#include "scenes/file/scene_file.h"
#include "scenes/file/scene_setup.h"
#include "scenes/file/timeline.h"
#include "scenes/page/page_writer.h"
#include "scenes/pipeline/model_scene.h"
#include "scenes/pipeline/render_job.h"
#include "scenes/pipeline/scene_render.h"
#include "tests/scenes/page/static_server.h"
#include "tests/support/devtools.h"
#include "tests/support/files.h"
#include "tests/support/xfile_bytes.h"
#include "tests/support/xfile_text.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <set>

namespace xanim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test_support::read_bytes;

const fs::path kSource = XANIM_SOURCE_DIR;

// 8-bit RGBA pixels of a PNG (OIIO), for comparing with what the browser draws.
struct Pixels {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;
};

Pixels read_png(const fs::path& p) {
  Pixels out;
  auto in = OIIO::ImageInput::open(p.string());
  if (!in) return out;
  const OIIO::ImageSpec& spec = in->spec();
  out.width = spec.width;
  out.height = spec.height;
  std::vector<unsigned char> raw(static_cast<std::size_t>(spec.width) * spec.height *
                                 spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, raw.data())) return {};
  out.rgba.resize(static_cast<std::size_t>(spec.width) * spec.height * 4, 255);
  for (std::size_t i = 0; i < static_cast<std::size_t>(spec.width) * spec.height; ++i) {
    for (int c = 0; c < std::min(4, spec.nchannels); ++c) {
      out.rgba[i * 4 + c] = raw[i * spec.nchannels + c];
    }
    if (spec.nchannels == 3) out.rgba[i * 4 + 3] = 255;
  }
  return out;
}

// What one scene's page was made from.
struct Built {
  fs::path page_dir;
  json expected;                      // tests/scenes/bundled/expected/<name>.timeline.json
  std::map<long, fs::path> rendered;  // frame -> the PNG the renderer wrote
  scenes::file::Timeline timeline;
};

// The page of a bundled scene, as `xanim page` will write it: the scene's timeline (with
// outputs), the model's info report, PNGs of `frames` only (rendered one job each, so the
// frames between are simulated, not rendered), and per-output curves of `outputs`.
Built build_page(const std::string& name, const std::vector<long>& frames,
                 const std::vector<std::string>& outputs, const fs::path& work) {
  Built b;
  const fs::path scene_file = kSource / "scenes/bundled" / name / "scene.json";
  auto spec = scenes::file::load_scene_file(scene_file);
  EXPECT_TRUE(spec) << spec.error().message;
  if (!spec) return b;
  auto prepared = scenes::file::prepare_scene(*spec);
  EXPECT_TRUE(prepared) << prepared.error().message;
  if (!prepared) return b;
  auto timeline = scenes::file::record_timeline(*prepared, true);
  EXPECT_TRUE(timeline) << timeline.error().message;
  if (!timeline) return b;
  b.timeline = std::move(*timeline);
  auto model = anim::xfile::load_file(spec->model);
  EXPECT_TRUE(model) << model.error().message;
  if (!model) return b;
  const anim::xfile::InfoReport info = anim::xfile::make_info(*model);

  std::vector<scenes::page::PageImage> images;
  for (const long k : frames) {
    auto render = scenes::pipeline::SceneRender::create(*spec);
    EXPECT_TRUE(render) << render.error().message;
    if (!render) return b;
    scenes::pipeline::RenderJob& job = (*render)->job();
    job.frames = scenes::playback::FrameRange{k, k};
    job.settings.width = 160;
    job.settings.height = 90;
    job.settings.spp = 1;
    job.output.png = true;
    job.output.pattern = (work / "render" / (name + ".####.exr")).string();
    auto done = scenes::pipeline::run_render_job(job);
    EXPECT_TRUE(done) << (done ? "" : done.error().message);
    if (!done) return b;
    auto pattern = scenes::playback::OutputPattern::parse(job.output.pattern);
    b.rendered[k] = pattern->png_path(k);
    images.push_back({k, pattern->png_path(k)});
  }

  scenes::page::PageInput input;
  input.source = "scenes/bundled/" + name + "/scene.json";
  input.model = "scenes/bundled/" + name + "/" + spec->model.filename().string();
  input.timeline = &b.timeline;
  input.reset_time_at_s = spec->reset_time_at_s;
  input.info = &info;
  input.images = images;
  input.outputs = outputs;
  b.page_dir = work / "page";
  auto written = scenes::page::write_page(input, b.page_dir);
  EXPECT_TRUE(written) << (written ? "" : to_string(written.error()));

  std::ifstream in(kSource / "tests/scenes/bundled/expected" / (name + ".timeline.json"));
  b.expected = json::parse(in);
  return b;
}

// The state panel as the page shows it: every [data-field] value with its text.
const char* const kReadState = R"JS((() => {
  const q = (root, sel) => [...root.querySelectorAll(sel)];
  const val = (e) => ({ value: JSON.parse(e.dataset.value), text: e.textContent,
                        title: e.getAttribute('title') });
  const fields = (root) => Object.fromEntries(q(root, '[data-field]').map((e) => [e.dataset.field, val(e)]));
  const img = document.getElementById('frame-image');
  return {
    frame: Number(document.body.dataset.frame),
    scrubber: Number(document.getElementById('scrubber').value),
    cursor: Number(document.getElementById('plot-cursor').dataset.frame),
    globals: fields(document.getElementById('state-globals')),
    tracks: q(document, '#tracks-table tbody tr').map(fields),
    callbacks: q(document, '#callbacks-now li').map(fields),
    callbacks_value: JSON.parse(document.querySelector('#callbacks-now [data-field=callbacks]').dataset.value),
    events: q(document, '#events-now tbody tr[data-event]').map(fields),
    image: { src: img.getAttribute('src'), hidden: img.hidden, complete: img.complete,
             width: img.naturalWidth, height: img.naturalHeight, frame: img.dataset.frame || null,
             // Laid out: the image fills the viewer; the movie and the placeholder take no room.
             fills: Math.abs(img.getBoundingClientRect().width -
                             document.getElementById('media').getBoundingClientRect().width) < 1,
             others_shown: ['movie', 'no-image'].filter((id) =>
                 getComputedStyle(document.getElementById(id)).display !== 'none') },
    badge: document.getElementById('frame-badge').textContent,
  };
})())JS";

// The leading number of a shown text ("57.375 s" -> 57.375), NaN when there is none.
double leading_number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end == text.c_str() ? std::nan("") : v;
}

// Significant digits of the leading number of `text` ("0.00125 s" -> 3, "57.3205" -> 6).
int significant_digits(const std::string& text) {
  int digits = 0;
  bool leading = true;
  for (const char c : text) {
    if (c == '-' || c == '.') continue;
    if (c < '0' || c > '9') break;
    if (c == '0' && leading) continue;
    leading = false;
    ++digits;
  }
  return digits;
}

// A number as the page shows it (issue 29): 6 significant digits at most, within half a unit of
// the 6th digit of the value; every digit (JavaScript's String(), which reads back exactly) in
// the title where the text dropped some, else in the text itself.
void expect_number_shown(const json& cell, double want, const std::string& what) {
  SCOPED_TRACE(what);
  const std::string text = cell["text"].get<std::string>();
  const double shown = leading_number(text);
  if (std::fabs(want) >= 1e6 && want == std::floor(want)) {
    EXPECT_EQ(shown, want) << text;  // integers in full
    return;
  }
  EXPECT_LE(significant_digits(text), 6) << text;
  EXPECT_LE(std::fabs(shown - want), 5e-6 * std::fabs(want) + 1e-300) << text;
  if (shown == want) {
    EXPECT_TRUE(cell["title"].is_null()) << "a title " << cell["title"] << " on " << text;
  } else {
    ASSERT_TRUE(cell["title"].is_string()) << "no title on " << text << " for " << want;
    EXPECT_EQ(leading_number(cell["title"].get<std::string>()), want) << cell["title"];
  }
}

// The page's state for `frame` against the timeline JSON's object for it, field by field, in
// value (data-value) and in the text shown (which must read back as the same double).
void expect_state_matches(const json& shown, const json& want) {
  const long frame = want["frame"].get<long>();
  SCOPED_TRACE("frame " + std::to_string(frame));
  EXPECT_EQ(shown["frame"], frame);
  EXPECT_EQ(shown["cursor"], frame);
  for (const char* key : {"frame", "time", "global_time", "priority_blend", "reset_before"}) {
    ASSERT_TRUE(shown["globals"].contains(key)) << key;
    EXPECT_EQ(shown["globals"][key]["value"], want[key]) << key;
    if (want[key].is_number()) {
      expect_number_shown(shown["globals"][key], want[key].get<double>(), key);
    }
  }
  ASSERT_EQ(shown["tracks"].size(), want["tracks"].size());
  for (std::size_t t = 0; t < want["tracks"].size(); ++t) {
    const json& w = want["tracks"][t];
    const json& s = shown["tracks"][t];
    for (const auto& [key, value] : w.items()) {
      ASSERT_TRUE(s.contains(key)) << "track " << t << " " << key;
      EXPECT_EQ(s[key]["value"], value) << "track " << t << " " << key;
      if (value.is_number_float() || (value.is_number() && key != "track")) {
        expect_number_shown(s[key], value.get<double>(), "track " + std::to_string(t) + " " + key);
      }
    }
  }
  EXPECT_EQ(shown["callbacks_value"], want["callbacks"]);
  ASSERT_EQ(shown["callbacks"].size(), want["callbacks"].size());
  for (std::size_t c = 0; c < want["callbacks"].size(); ++c) {
    for (const auto& [key, value] : want["callbacks"][c].items()) {
      EXPECT_EQ(shown["callbacks"][c][key]["value"], value) << "callback " << c << " " << key;
      if (value.is_number() && key != "track") {
        expect_number_shown(shown["callbacks"][c][key], value.get<double>(), key);
      }
    }
  }
  ASSERT_EQ(shown["events"].size(), want["events"].size());
  for (std::size_t e = 0; e < want["events"].size(); ++e) {
    for (const auto& [key, value] : want["events"][e].items()) {
      EXPECT_EQ(shown["events"][e][key]["value"], value) << "event " << e << " " << key;
    }
  }
}

std::string frame_png_name(long frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frames/%04ld.png", frame);
  return name;
}

// A screenshot is a real page: a plausible size, many colours, mostly not the background.
void expect_not_blank(const std::string& png_bytes, const fs::path& keep_as) {
  ASSERT_GT(png_bytes.size(), 1000u);
  const fs::path file = keep_as;
  {
    std::ofstream out(file, std::ios::binary);
    out << png_bytes;
  }
  const Pixels p = read_png(file);
  ASSERT_GE(p.width, 1400);
  ASSERT_GE(p.height, 1000);
  std::set<std::uint32_t> colours;
  std::size_t not_background = 0;
  const std::size_t n = static_cast<std::size_t>(p.width) * p.height;
  for (std::size_t i = 0; i < n; i += 7) {
    const unsigned char* px = &p.rgba[i * 4];
    colours.insert((px[0] << 16) | (px[1] << 8) | px[2]);
    // The page's background is #f4f5f7 and its cards #ffffff.
    const bool bg = (px[0] == 0xf4 && px[1] == 0xf5 && px[2] == 0xf7) ||
                    (px[0] == 0xff && px[1] == 0xff && px[2] == 0xff);
    if (!bg) ++not_background;
  }
  EXPECT_GT(colours.size(), 200u);
  EXPECT_GT(not_background, n / 7 / 10);  // more than 10 % drawn on
}

class PageBrowserTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    suite_work = new fs::path(fs::temp_directory_path() /
                              ("xanim_page_browser_" + std::to_string(getpid())));
    fs::remove_all(*suite_work);
    fs::create_directories(*suite_work);
    // The frames where the 10.9 schedule switches track 1, in both 200 s cycles.
    suite_sequencer = new Built(build_page(
        "sequencer", kSequencerFrames, {"Station", "Ship", "Probe"}, *suite_work / "sequencer"));
    // The frames where each of the twelve cues fires.
    suite_callbacks = new Built(
        build_page("callbacks", kCallbackFrames, {"Hand", "HandTip"}, *suite_work / "callbacks"));
    auto browser = test_support::Chromium::launch(*suite_work / "profile");
    if (browser) {
      suite_browser = new test_support::Chromium(std::move(*browser));
    } else {
      suite_launch_error = new std::string(to_string(browser.error()));
    }
  }
  static void TearDownTestSuite() {
    delete suite_browser;
    suite_browser = nullptr;
    delete suite_sequencer;
    delete suite_callbacks;
    delete suite_launch_error;
    suite_launch_error = nullptr;
    std::error_code ec;
    if (std::getenv("XANIM_PAGE_KEEP") == nullptr) fs::remove_all(*suite_work, ec);
    delete suite_work;
  }

  void SetUp() override {
    ASSERT_EQ(suite_launch_error, nullptr) << *suite_launch_error;
    ASSERT_NE(suite_browser, nullptr);
    ASSERT_FALSE(suite_sequencer->page_dir.empty());
    ASSERT_FALSE(suite_callbacks->page_dir.empty());
  }

  static test_support::BrowserPage open_page(int width = 1400, int height = 1000) {
    auto page = test_support::BrowserPage::open(*suite_browser, width, height);
    EXPECT_TRUE(page) << (page ? "" : to_string(page.error()));
    return std::move(*page);
  }

  static std::string file_url(const Built& b, const std::string& query) {
    return "file://" + (b.page_dir / "index.html").string() + query;
  }

  static json expected_frame(const Built& b, long frame) {
    for (const json& f : b.expected["frames"]) {
      if (f["frame"] == frame) return f;
    }
    ADD_FAILURE() << "no frame " << frame << " in the expected timeline";
    return json::object();
  }

  // The frame whose time is nearest t (ties to the earlier), from the recorded timeline.
  static long nearest_frame(const Built& b, double t) {
    long best = b.timeline.frames.front().frame;
    double best_d = INFINITY;
    for (const scenes::file::FrameRecord& f : b.timeline.frames) {
      const double d = std::fabs(f.time_s - t);
      if (d < best_d) {
        best_d = d;
        best = f.frame;
      }
    }
    return best;
  }

  // Opens `frame` through the documented test hook and checks the state, the image and that
  // the page complained of nothing; optionally keeps a screenshot.
  // The first frame opens the page with the query string, later ones seek in place through
  // the fragment (#frame=N, no reload: the way the page's own links work).
  static void check_frame(test_support::BrowserPage& page, const Built& b, const std::string& name,
                          long frame, bool reload) {
    SCOPED_TRACE(name + " frame " + std::to_string(frame));
    const std::string shown_js =
        "document.body.dataset.ready === '1' && "
        "document.body.dataset.frame === '" +
        std::to_string(frame) + "' && document.getElementById('frame-image').complete";
    if (reload) {
      auto nav = page.navigate(file_url(b, "?frame=" + std::to_string(frame)), shown_js);
      ASSERT_TRUE(nav) << to_string(nav.error());
    } else {
      auto hash = page.eval("location.hash = '#frame=" + std::to_string(frame) + "'");
      ASSERT_TRUE(hash) << to_string(hash.error());
      auto seen = page.wait_for(shown_js);
      ASSERT_TRUE(seen) << to_string(seen.error());
    }
    auto shown = page.eval(kReadState);
    ASSERT_TRUE(shown) << to_string(shown.error());
    expect_state_matches(*shown, expected_frame(b, frame));
    const json& image = (*shown)["image"];
    EXPECT_EQ(image["src"], frame_png_name(frame));
    EXPECT_EQ(image["hidden"], false);
    EXPECT_EQ(image["complete"], true);
    EXPECT_EQ(image["width"], 160);
    EXPECT_EQ(image["height"], 90);
    EXPECT_EQ(image["frame"], std::to_string(frame));
    EXPECT_EQ(image["fills"], true);
    EXPECT_EQ(image["others_shown"], json::array());
    // The file shown is the renderer's PNG of that frame, byte for byte.
    EXPECT_EQ(read_bytes(b.page_dir / frame_png_name(frame)), read_bytes(b.rendered.at(frame)));
    // The viewport (the image, the state, the top of the plot); the whole page for review.
    const char* keep = std::getenv("XANIM_PAGE_SCREENS");
    auto shot = page.screenshot(keep != nullptr);
    ASSERT_TRUE(shot) << to_string(shot.error());
    fs::path file = keep != nullptr ? fs::path(keep) : *suite_work;
    fs::create_directories(file);
    file /= name + "-frame-" + std::to_string(frame) + ".png";
    expect_not_blank(*shot, file);
    const auto problems = page.take_problems();
    EXPECT_TRUE(problems.empty()) << problems.front();
  }

  static inline const std::vector<long> kSequencerFrames = {20,  30,  70,  100, 160,
                                                            180, 201, 220, 230};
  static inline const std::vector<long> kCallbackFrames = {40,  80,  120, 200, 229, 250,
                                                           290, 310, 330, 400, 480, 560};

  static inline fs::path* suite_work = nullptr;
  static inline Built* suite_sequencer = nullptr;
  static inline Built* suite_callbacks = nullptr;
  static inline test_support::Chromium* suite_browser = nullptr;
  static inline std::string* suite_launch_error = nullptr;
};

// chapter 10.9: at each switch of track 1 (and the reset frame) the page shows the timeline
// JSON's state, the frame's own image, and no error.
TEST_F(PageBrowserTest, SequencerStateAndImageAtEveryScheduleSwitch) {
  auto page = open_page();
  for (const long frame : kSequencerFrames) {
    check_frame(page, *suite_sequencer, "sequencer", frame, frame == kSequencerFrames.front());
  }
  // Analytic spot checks against the README, so the golden file itself is not the only oracle:
  // track 1 is off at 20 (disable at 20 s) and on at 30; frame 201 follows the reset.
  EXPECT_EQ(expected_frame(*suite_sequencer, 20)["tracks"][1]["enable"], false);
  EXPECT_EQ(expected_frame(*suite_sequencer, 30)["tracks"][1]["enable"], true);
  EXPECT_EQ(expected_frame(*suite_sequencer, 201)["reset_before"], true);
  EXPECT_EQ(expected_frame(*suite_sequencer, 201)["global_time"], 1);
}

// chapter 10.10, SEMANTICS 2.3: in each cue's frame the page lists exactly that callback with
// its exact global time (Splash at 40 + 10√3 s, DoorOpen at 62.49999999999999 s as computed).
TEST_F(PageBrowserTest, CallbacksEveryCueFrameShowsItsCallbackExactly) {
  auto page = open_page();
  for (const long frame : kCallbackFrames) {
    check_frame(page, *suite_callbacks, "callbacks", frame, frame == kCallbackFrames.front());
  }
  auto nav = page.navigate(file_url(*suite_callbacks, "?frame=229"), "document.body.dataset.ready");
  ASSERT_TRUE(nav) << to_string(nav.error());
  auto label = page.eval(
      "[...document.querySelectorAll('#callbacks-now li [data-field]')].map(e =>"
      " [e.textContent, e.getAttribute('title')])");
  ASSERT_TRUE(label) << to_string(label.error());
  // label, track, set, global time (6 digits, every digit on hover), position.
  EXPECT_EQ(*label, json::parse(R"([["Splash.wav", null], ["0", null], ["Cues", null],
      ["57.3205", "57.320508075688764"], ["60", null]])"));
  EXPECT_NEAR(std::stod(label->at(3).at(1).get<std::string>()), 40.0 + 10.0 * std::sqrt(3.0),
              1e-12);
}

// A click on the plot at time t seeks to the frame nearest t; the cursor follows. Both scenes,
// at switch times, near cue times (a cue itself lies half-way between two callbacks frames by
// design), between frames and at both ends; a wide viewport so that every t is more than a
// pixel away from the midpoint between two frames.
TEST_F(PageBrowserTest, ClickOnThePlotSeeksTheNearestFrame) {
  auto page = open_page(3200, 1000);
  struct Case {
    const Built* built;
    double t;
  };
  const std::vector<Case> cases = {{suite_sequencer, 20.0},
                                   {suite_sequencer, 30.3},
                                   {suite_sequencer, 69.7},
                                   {suite_sequencer, 100.0},
                                   {suite_sequencer, 221.2},
                                   {suite_callbacks, 10.16},
                                   {suite_callbacks, 40.0 + 10.0 * std::sqrt(3.0)},
                                   {suite_callbacks, 62.6},
                                   {suite_callbacks, 139.9},
                                   {suite_callbacks, 0.0},
                                   {suite_callbacks, 149.875}};
  const Built* loaded = nullptr;
  for (const Case& c : cases) {
    SCOPED_TRACE("t = " + std::to_string(c.t));
    if (loaded != c.built) {
      auto nav = page.navigate(file_url(*c.built, ""), "document.body.dataset.ready === '1'");
      ASSERT_TRUE(nav) << to_string(nav.error());
      loaded = c.built;
    }
    // The plot's own time axis: x = left + (t - t0) / (t1 - t0) * (width - left - right), in
    // SVG units, which are CSS pixels (the SVG is drawn at its laid-out width).
    auto where = page.eval(
        "(() => { const svg = document.querySelector('#plot svg');"
        " svg.scrollIntoView({block: 'center'});"
        " const r = svg.getBoundingClientRect(); const d = svg.dataset;"
        " const w = Number(svg.getAttribute('width'));"
        " const x = Number(d.left) + (" +
        std::to_string(c.t) +
        " - Number(d.t0)) / (Number(d.t1) - Number(d.t0)) * (w - Number(d.left) - Number(d.right));"
        " return { x: r.left + x * r.width / w, y: r.top + 40, px_per_s: (w - Number(d.left) -"
        " Number(d.right)) / (Number(d.t1) - Number(d.t0)) }; })()");
    ASSERT_TRUE(where) << to_string(where.error());
    const double px_per_s = (*where)["px_per_s"].get<double>();
    const long want = nearest_frame(*c.built, c.t);
    // The nearest frame must be unambiguous at this pixel density (else the case is useless).
    double margin_s = INFINITY;
    const auto& fr = c.built->timeline.frames;
    for (std::size_t i = 0; i + 1 < fr.size(); ++i) {
      margin_s = std::min(margin_s, std::fabs(c.t - 0.5 * (fr[i].time_s + fr[i + 1].time_s)));
    }
    ASSERT_GT(margin_s * px_per_s, 1.0) << "t is within a pixel of a midpoint";
    auto clicked = page.click((*where)["x"].get<double>(), (*where)["y"].get<double>());
    ASSERT_TRUE(clicked) << to_string(clicked.error());
    auto frame = page.eval(
        "({ frame: Number(document.body.dataset.frame),"
        "   cursor: Number(document.getElementById('plot-cursor').dataset.frame) })");
    ASSERT_TRUE(frame) << to_string(frame.error());
    EXPECT_EQ((*frame)["frame"], want);
    EXPECT_EQ((*frame)["cursor"], want);
  }
  const auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

// ←/→ one frame, shift ±10, space play/pause; playback advances at the timeline's fps (4 for
// callbacks: about 4 frames per second of wall time, measured in the page's own clock).
TEST_F(PageBrowserTest, KeyboardStepsAndPlaysAtTheTimelineFps) {
  auto page = open_page();
  auto nav = page.navigate(file_url(*suite_callbacks, "?frame=40"), "document.body.dataset.ready");
  ASSERT_TRUE(nav) << to_string(nav.error());
  auto frame = [&]() {
    auto f = page.eval("Number(document.body.dataset.frame)");
    return f ? f->get<long>() : -1;
  };
  ASSERT_EQ(frame(), 40);
  ASSERT_TRUE(page.key("ArrowRight", "ArrowRight", 39));
  EXPECT_EQ(frame(), 41);
  ASSERT_TRUE(page.key("ArrowRight", "ArrowRight", 39, true));
  EXPECT_EQ(frame(), 51);
  ASSERT_TRUE(page.key("ArrowLeft", "ArrowLeft", 37));
  EXPECT_EQ(frame(), 50);
  ASSERT_TRUE(page.key("ArrowLeft", "ArrowLeft", 37, true));
  EXPECT_EQ(frame(), 40);
  // Space plays; 1.5 s later (the page's clock) it has advanced 1.5 · 4 = 6 frames, give or
  // take the frame in flight; space again pauses and the frame stays.
  auto started = page.eval("performance.now()");
  ASSERT_TRUE(page.key(" ", "Space", 32));
  auto label = page.eval("document.getElementById('play').getAttribute('aria-label')");
  EXPECT_EQ(*label, "Pause");
  auto waited = page.eval("new Promise(r => setTimeout(() => r(performance.now()), 1500))");
  ASSERT_TRUE(page.key(" ", "Space", 32));
  const long after = frame();
  const double elapsed_s = (waited->get<double>() - started->get<double>()) / 1000.0;
  const double expected = elapsed_s * suite_callbacks->timeline.fps;
  EXPECT_GE(after - 40, std::floor(expected) - 2) << elapsed_s << " s";
  EXPECT_LE(after - 40, std::ceil(expected) + 1) << elapsed_s << " s";
  auto paused =
      page.eval("new Promise(r => setTimeout(() => r(Number(document.body.dataset.frame)), 600))");
  EXPECT_EQ(*paused, after);
  const auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

// The tables: every callback row links to its frame; events recur after the reset (a row per
// occurrence); the model's hierarchy and sets are those of `info --json`.
TEST_F(PageBrowserTest, TablesLinkToTheirFramesAndShowTheModel) {
  auto page = open_page();
  auto nav = page.navigate(file_url(*suite_callbacks, ""), "document.body.dataset.ready");
  ASSERT_TRUE(nav) << to_string(nav.error());
  auto rows = page.eval(
      "[...document.querySelectorAll('#callbacks-table tbody tr')].map(tr =>"
      " [Number(tr.dataset.frame), ...[...tr.cells].map(c => c.textContent)])");
  ASSERT_TRUE(rows) << to_string(rows.error());
  ASSERT_EQ(rows->size(), kCallbackFrames.size());
  for (std::size_t i = 0; i < kCallbackFrames.size(); ++i) {
    EXPECT_EQ((*rows)[i][0], kCallbackFrames[i]);
    const json want = expected_frame(*suite_callbacks, kCallbackFrames[i]);
    ASSERT_EQ(want["callbacks"].size(), 1u);
    const json& cb = want["callbacks"][0];
    EXPECT_EQ((*rows)[i][2], cb["label"]);
    EXPECT_NEAR(std::stod((*rows)[i][5].get<std::string>()), cb["global_time"].get<double>(),
                5e-6 * cb["global_time"].get<double>());
  }
  // The global-time column: 6 digits, every digit on hover (the Splash at 40 + 10√3 s).
  auto times = page.eval(
      "[...document.querySelectorAll('#callbacks-table tbody tr')].map(tr =>"
      " ({ text: tr.cells[4].textContent, title: tr.cells[4].getAttribute('title') }))");
  ASSERT_TRUE(times) << to_string(times.error());
  for (std::size_t i = 0; i < kCallbackFrames.size(); ++i) {
    const json want = expected_frame(*suite_callbacks, kCallbackFrames[i]);
    expect_number_shown((*times)[i], want["callbacks"][0]["global_time"].get<double>(),
                        "callbacks table row " + std::to_string(i));
  }
  EXPECT_EQ((*times)[4], json::parse(R"({"text": "57.3205", "title": "57.320508075688764"})"));
  // Clicking the Splash row at 57.32 s opens frame 229.
  auto clicked = page.eval(
      "document.querySelector('#callbacks-table tr[data-frame=\"229\"] a').click();"
      "Number(document.body.dataset.frame)");
  EXPECT_EQ(*clicked, 229);

  nav = page.navigate(file_url(*suite_sequencer, ""), "document.body.dataset.ready");
  ASSERT_TRUE(nav) << to_string(nav.error());
  auto events = page.eval(
      "[...document.querySelectorAll('#events-table tbody tr')].map(tr =>"
      " [Number(tr.dataset.event), Number(tr.dataset.frame)])");
  ASSERT_TRUE(events);
  // Ten events, each reached in both cycles: 20 rows; the disable at 20 s takes effect in
  // frames 20 and 220, the enable at 30 s in 30 and 230.
  EXPECT_EQ(events->size(), 20u);
  std::set<std::pair<long, long>> occurrences;
  for (const json& e : *events) occurrences.insert({e[0].get<long>(), e[1].get<long>()});
  EXPECT_TRUE(occurrences.contains({1, 20}));
  EXPECT_TRUE(occurrences.contains({1, 220}));
  EXPECT_TRUE(occurrences.contains({2, 30}));
  EXPECT_TRUE(occurrences.contains({2, 230}));
  auto rule = page.eval("document.querySelectorAll('#plot .reset').length");
  EXPECT_EQ(*rule, 1);  // one ResetTime, before frame 201
  auto sets = page.eval(
      "[...document.querySelectorAll('#sets-table tbody tr')].map(tr =>"
      " [...tr.cells].slice(0, 5).map(c => c.textContent))");
  ASSERT_TRUE(sets);
  // sequencer.x: StationSpin 40 s, ShipFlight, ProbeDrift and ProbeLift 20 s (README).
  ASSERT_EQ(sets->size(), 4u);
  EXPECT_EQ((*sets)[0][0], "StationSpin");
  EXPECT_EQ((*sets)[0][1], "40");
  EXPECT_EQ((*sets)[1][0], "ShipFlight");
  EXPECT_EQ((*sets)[1][1], "20");
  auto tree =
      page.eval("[...document.querySelectorAll('#model .tree .fname')].map(e => e.textContent)");
  ASSERT_TRUE(tree);
  for (const char* frame : {"Station", "Ship", "Probe"}) {
    EXPECT_NE(std::find(tree->begin(), tree->end(), frame), tree->end()) << frame;
  }
  const auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

// Per-output curves: the values at the cursor are the timeline's --outputs values, and the
// Euler angles read the README's motion: the station turns 9°·g about +Y (yaw 90° at g = 10),
// the ship is at (p − 2)/16 · (160, 40, 80) = (80, 20, 40) at p = 10.
TEST_F(PageBrowserTest, OutputCurvesShowTheMixedTransform) {
  auto page = open_page();
  auto nav = page.navigate(file_url(*suite_sequencer, "#frame=10"), "document.body.dataset.ready");
  ASSERT_TRUE(nav) << to_string(nav.error());
  auto values = page.eval(
      "Object.fromEntries([...document.querySelectorAll('table[data-output-values]')].map(t =>"
      " [t.dataset.outputValues, Object.fromEntries([...t.querySelectorAll('[data-field]')].map(e "
      "=>"
      " [e.dataset.field, JSON.parse(e.dataset.value)]))]))");
  ASSERT_TRUE(values) << to_string(values.error());
  const json want = expected_frame(*suite_sequencer, 10)["outputs"];
  for (const char* name : {"Station", "Ship", "Probe"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(values->contains(name));
    EXPECT_EQ((*values)[name]["scale"], want[name]["scale"]);
    EXPECT_EQ((*values)[name]["rotation"], want[name]["rotation"]);
    EXPECT_EQ((*values)[name]["translation"], want[name]["translation"]);
  }
  EXPECT_NEAR((*values)["Station"]["euler"][0].get<double>(), 90.0, 1e-9);  // yaw
  EXPECT_NEAR((*values)["Station"]["euler"][1].get<double>(), 0.0, 1e-9);   // pitch
  EXPECT_NEAR((*values)["Station"]["euler"][2].get<double>(), 0.0, 1e-9);   // roll
  EXPECT_EQ((*values)["Ship"]["translation"], json({80, 20, 40}));
  auto charts = page.eval("document.querySelectorAll('#outputs svg path[data-series]').length");
  EXPECT_EQ(*charts, 3 * (3 + 3 + 4 + 3));  // S, Euler, quaternion, T curves per output
  const auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

// The smallest page: a timeline alone (the priority scene: priority-blend events, which have
// no track), no image, no model report, no outputs. Frames show a placeholder, the state is
// still the timeline JSON's, the blend gets its own lane, and nothing logs an error.
TEST_F(PageBrowserTest, PageWithoutImagesOrModelStillShowsTheState) {
  auto spec = scenes::file::load_scene_file(kSource / "scenes/bundled/priority/scene.json");
  ASSERT_TRUE(spec) << spec.error().message;
  auto prepared = scenes::file::prepare_scene(*spec);
  ASSERT_TRUE(prepared) << prepared.error().message;
  auto timeline = scenes::file::record_timeline(*prepared, false);
  ASSERT_TRUE(timeline) << timeline.error().message;
  scenes::page::PageInput input;
  input.source = "scenes/bundled/priority/scene.json";
  input.timeline = &*timeline;
  const fs::path dir = *suite_work / "priority" / "page";
  auto written = scenes::page::write_page(input, dir);
  ASSERT_TRUE(written) << to_string(written.error());
  std::ifstream in(kSource / "tests/scenes/bundled/expected/priority.timeline.json");
  const json expected = json::parse(in);

  auto page = open_page();
  // Frame 84: t = 10.5 s, inside the linear blend ramp 0 → 1 over 10-14 s.
  auto nav = page.navigate("file://" + (dir / "index.html").string() + "?frame=84",
                           "document.body.dataset.ready === '1'");
  ASSERT_TRUE(nav) << to_string(nav.error());
  auto shown = page.eval(kReadState);
  ASSERT_TRUE(shown) << to_string(shown.error());
  expect_state_matches(*shown, expected["frames"][84]);
  EXPECT_EQ((*shown)["image"]["hidden"], true);
  auto facts = page.eval(
      "({ placeholder: getComputedStyle(document.getElementById('no-image')).display !== 'none',"
      "   text: document.getElementById('no-image').textContent,"
      "   blend_lane: document.querySelectorAll('#plot path[data-series=blend]').length,"
      "   model: document.getElementById('model').textContent,"
      "   outputs: document.getElementById('outputs').textContent })");
  ASSERT_TRUE(facts) << to_string(facts.error());
  EXPECT_EQ((*facts)["placeholder"], true);
  EXPECT_EQ((*facts)["text"], "Frame 84 was not rendered.");
  EXPECT_EQ((*facts)["blend_lane"], 1);
  EXPECT_EQ((*facts)["model"], "No model report on this page.");
  EXPECT_NE((*facts)["outputs"].get<std::string>().find("--outputs"), std::string::npos);
  const auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

// --- issue 28: compressed sets --------------------------------------------------------------

// A run with a compressed set: Root sways about Z and Box (its child, at the root's origin)
// slides, 61 keys each over 2 s (30 ticks/s):
//   Root  rotation  0.3 sin(2π t / 2 s) rad about Z
//   Box   x         0.5 + 0.2 sin(2π t / 1 s)
// compressed at lossiness 1, played at 10 fps for frames 0-20. The page states the bound, the
// bytes before and after and the largest error, plots one error curve per output that moves
// and the bound, and puts the cursor at the track's periodic position; a page without a
// compressed set shows no such card.
TEST_F(PageBrowserTest, CompressedSetErrorIsPlottedPerOutputWithItsReport) {
  const fs::path dir = *suite_work / "compressed";
  fs::create_directories(dir);
  test_support::XFile model = test_support::box_under_root();
  test_support::XAnimationSet sway{"Sway", 30.0, {}};
  test_support::XAnimation root{"Root", {}, {}, {}}, box{"Box", {}, {}, {}};
  const double pi = std::acos(-1.0);
  for (int k = 0; k <= 60; ++k) {
    const double half = 0.15 * std::sin(2.0 * pi * k / 60.0);
    root.rotation.push_back({double(k), {std::cos(half), 0.0, 0.0, std::sin(half)}});
    box.translation.push_back({double(k), {0.5 + 0.2 * std::sin(2.0 * pi * k / 30.0), 0.0, 0.0}});
  }
  sway.animations = {root, box};
  model.sets.push_back(sway);
  test_support::write(dir / "m.x", model);
  auto spec = scenes::file::parse_scene(
      R"({"model": "m.x", "compress": [{"set": "Sway", "lossiness": 1}],
          "timeline": {"fps": 10, "frames": "0-20"}})",
      (dir / "s.json").string(), dir);
  ASSERT_TRUE(spec) << to_string(spec.error());
  auto prepared = scenes::file::prepare_scene(*spec);
  ASSERT_TRUE(prepared) << to_string(prepared.error());
  ASSERT_EQ(prepared->compressed.size(), 1u);
  const scenes::file::CompressedSetRecord& record = prepared->compressed[0];
  auto timeline = scenes::file::record_timeline(*prepared, false);
  ASSERT_TRUE(timeline) << to_string(timeline.error());
  const scenes::page::PageInput input = scenes::page::page_input_for(*prepared, *timeline, nullptr);
  auto written = scenes::page::write_page(input, dir / "page");
  ASSERT_TRUE(written) << to_string(written.error());
  std::size_t moving = 0;
  for (const anim::OutputError& o : record.error.outputs) moving += o.max > 0 ? 1 : 0;
  ASSERT_GT(moving, 0u);

  auto page = open_page();
  auto nav = page.navigate("file://" + (dir / "page/index.html").string() + "?frame=5",
                           "document.body.dataset.ready === '1'");
  ASSERT_TRUE(nav) << to_string(nav.error());
  const char* const read = R"JS((() => {
    const card = document.getElementById('compression-card');
    const cursor = card.querySelector('svg .cursor');
    return { hidden: card.hidden, report: card.querySelector('[data-report]').textContent,
             curves: [...card.querySelectorAll('svg path[data-output]')].map((p) => p.dataset.output),
             rows: card.querySelectorAll('tr[data-output]').length,
             bound: Number(card.querySelector('svg [data-bound]').dataset.bound),
             cursor: Number(cursor.dataset.position), cursor_shown: cursor.style.display !== 'none' };
  })())JS";
  auto shown = page.eval(read);
  ASSERT_TRUE(shown) << to_string(shown.error());
  EXPECT_EQ((*shown)["hidden"], false);
  const std::string report = (*shown)["report"];
  EXPECT_NE(report.find("lossiness 1 \u2192 bound "), std::string::npos) << report;
  EXPECT_NE(report.find(" bytes ("), std::string::npos) << report;
  EXPECT_NE(report.find("max error "), std::string::npos) << report;
  EXPECT_EQ((*shown)["curves"].size(), moving);
  EXPECT_EQ((*shown)["rows"], moving);
  EXPECT_EQ((*shown)["bound"], record.resolved.bound);
  EXPECT_LE(record.error.max, record.resolved.bound);
  EXPECT_DOUBLE_EQ((*shown)["cursor"].get<double>(), 0.5);  // frame 5 at 10 fps
  EXPECT_EQ((*shown)["cursor_shown"], true);
  auto seek = page.eval("window.xanimPageView.seek(15), 0");
  ASSERT_TRUE(seek) << to_string(seek.error());
  shown = page.eval(read);
  ASSERT_TRUE(shown) << to_string(shown.error());
  EXPECT_DOUBLE_EQ((*shown)["cursor"].get<double>(), 1.5);
  auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();

  nav = page.navigate(file_url(*suite_sequencer, ""), "document.body.dataset.ready === '1'");
  ASSERT_TRUE(nav) << to_string(nav.error());
  auto plain = page.eval("document.getElementById('compression-card').hidden");
  ASSERT_TRUE(plain) << to_string(plain.error());
  EXPECT_EQ(*plain, true);
  problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

// --- issue 29: numbers, Euler angles, hostile names -----------------------------------------

// 37 frames at 30000/1001 fps (t_k = k · 1001/30000 s: more digits than a label needs), one track
// whose weight is 0.1 + 0.2 = 0.30000000000000004, and three outputs turning steadily:
//   Spin    about +Y by  20°·k   yaw    0 → 720°   (atan2 wraps at ±180°, twice)
//   Tumble  about +X by  10°·k   pitch  0 → 360°   (asin folds at +90° and −90°)
//   Twist   about +Z by −15°·k   roll   0 → −540°
scenes::file::Timeline turning_timeline() {
  scenes::file::Timeline tl;
  tl.fps = 30000.0 / 1001.0;
  const double pi = std::acos(-1.0);
  auto about = [&](double x, double y, double z, double deg) {
    const double half = deg * pi / 360.0;
    anim::Srt srt;
    srt.rotation.x = static_cast<float>(x * std::sin(half));
    srt.rotation.y = static_cast<float>(y * std::sin(half));
    srt.rotation.z = static_cast<float>(z * std::sin(half));
    srt.rotation.w = static_cast<float>(std::cos(half));
    return srt;
  };
  for (int k = 0; k <= 36; ++k) {
    scenes::file::FrameRecord f;
    f.frame = k;
    f.time_s = k * 1001.0 / 30000.0;
    f.global_time_s = f.time_s;
    scenes::file::TrackState t;
    t.set = "Turn";
    t.enable = true;
    t.weight = 0.1 + 0.2;
    t.position_s = f.time_s;
    t.periodic_position_s = f.time_s;
    f.tracks = {t};
    f.outputs = {{"Spin", 0, about(0, 1, 0, 20.0 * k)},
                 {"Tumble", 1, about(1, 0, 0, 10.0 * k)},
                 {"Twist", 2, about(0, 0, 1, -15.0 * k)}};
    tl.frames.push_back(std::move(f));
  }
  return tl;
}

fs::path write_turning_page(const fs::path& dir) {
  const scenes::file::Timeline tl = turning_timeline();
  scenes::page::PageInput input;
  input.source = "turning.x";
  input.timeline = &tl;
  input.outputs = {"Spin", "Tumble", "Twist"};
  auto written = scenes::page::write_page(input, dir);
  EXPECT_TRUE(written) << (written ? "" : to_string(written.error()));
  return dir / "index.html";
}

// Numbers read at 6 significant digits (integers in full) everywhere, with every digit the JSON
// holds on hover (the title); data-value keeps the exact value.
TEST_F(PageBrowserTest, NumbersShowSixDigitsAndEveryDigitOnHover) {
  const fs::path index = write_turning_page(*suite_work / "numbers");
  auto page = open_page();
  auto nav =
      page.navigate("file://" + index.string() + "?frame=1", "document.body.dataset.ready === '1'");
  ASSERT_TRUE(nav) << to_string(nav.error());
  auto shown = page.eval(kReadState);
  ASSERT_TRUE(shown) << to_string(shown.error());
  const json& time = (*shown)["globals"]["time"];
  EXPECT_EQ(time["text"], "0.0333667 s");
  EXPECT_EQ(time["title"], "0.03336666666666667");
  EXPECT_EQ(time["value"], 1001.0 / 30000.0);
  const json& weight = (*shown)["tracks"][0]["weight"];
  EXPECT_EQ(weight["text"], "0.3");
  EXPECT_EQ(weight["title"], "0.30000000000000004");
  EXPECT_EQ(weight["value"], 0.1 + 0.2);
  const json& frame = (*shown)["globals"]["frame"];
  EXPECT_EQ(frame["text"], "1");
  EXPECT_TRUE(frame["title"].is_null());
  auto labels = page.eval(
      "(() => { const dd = [...document.querySelectorAll('#facts div')].map(d =>"
      "   [d.querySelector('dt').textContent, d.querySelector('dd').textContent,"
      "    d.querySelector('dd').getAttribute('title')]);"
      " const badge = document.getElementById('frame-badge');"
      " const out = document.querySelector('table[data-output-values=\"Spin\"] "
      "[data-field=rotation]');"
      " return { facts: Object.fromEntries(dd.map(([k, t, h]) => [k, [t, h]])),"
      "   badge: [badge.textContent, badge.title],"
      "   rotation: [out.textContent, out.getAttribute('title'), JSON.parse(out.dataset.value)] };"
      "})()");
  ASSERT_TRUE(labels) << to_string(labels.error());
  EXPECT_EQ((*labels)["facts"]["fps"], json({"29.97", "29.97002997002997"}));
  EXPECT_EQ((*labels)["facts"]["time"], json({"0 \u2013 1.2012 s", nullptr}));
  EXPECT_EQ((*labels)["badge"], json({"frame 1  \u00b7  t = 0.0333667 s",
                                      "frame 1  \u00b7  t = 0.03336666666666667 s"}));
  // Spin at 20°: y = sin 10° as a float, every digit of its double on hover.
  const double y = static_cast<float>(std::sin(10.0 * std::acos(-1.0) / 180.0));
  const json& rotation = (*labels)["rotation"];
  EXPECT_EQ(rotation[2],
            json({0, y, 0, static_cast<float>(std::cos(10.0 * std::acos(-1.0) / 180.0))}));
  char six[32];
  std::snprintf(six, sizeof six, "%.6g", y);
  EXPECT_NE(rotation[0].get<std::string>().find(std::string("0,  ") + six + ",  0"),
            std::string::npos)
      << rotation[0];
  EXPECT_NE(rotation[1].get<std::string>().find(json(y).dump()), std::string::npos) << rotation[1];
  const auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

// The yaw / pitch / roll curves are unwrapped over time: a steady turn is a straight line past
// ±180° of yaw or roll and past ±90° of pitch, not a saw tooth; the quaternions stay as mixed.
TEST_F(PageBrowserTest, EulerAnglesAreUnwrappedOverTime) {
  const fs::path index = write_turning_page(*suite_work / "euler");
  auto page = open_page();
  auto nav = page.navigate("file://" + index.string() + "#frame=30",
                           "document.body.dataset.ready === '1'");
  ASSERT_TRUE(nav) << to_string(nav.error());
  // Every frame's angles as plotted (the page keeps them beside the data: out.euler).
  auto euler = page.eval("Object.fromEntries(xanimPage.outputs.map(o => [o.name, o.euler]))");
  ASSERT_TRUE(euler) << to_string(euler.error());
  struct Want {
    const char* name;
    int axis;         // 0 yaw, 1 pitch, 2 roll
    double step_deg;  // per frame
  };
  for (const Want& w : {Want{"Spin", 0, 20.0}, Want{"Tumble", 1, 10.0}, Want{"Twist", 2, -15.0}}) {
    SCOPED_TRACE(w.name);
    const json& angles = (*euler)[w.name];
    ASSERT_EQ(angles.size(), 37u);
    for (int k = 0; k <= 36; ++k) {
      for (int a = 0; a < 3; ++a) {
        // Floats in the quaternion: within 0.05° (asin is steep at ±90° of pitch).
        EXPECT_NEAR(angles[k][a].get<double>(), a == w.axis ? w.step_deg * k : 0.0, 0.05)
            << "frame " << k << " angle " << a;
      }
    }
  }
  // The cursor's table shows the unwrapped angles too: frame 30 is Spin's 600°, not −120°.
  auto at30 = page.eval(
      "JSON.parse(document.querySelector('table[data-output-values=\"Spin\"] [data-field=euler]')"
      ".dataset.value)");
  ASSERT_TRUE(at30) << to_string(at30.error());
  EXPECT_NEAR((*at30)[0].get<double>(), 600.0, 0.05);
  // The plotted yaw path climbs: each point above the previous (SVG y grows downwards).
  auto ys = page.eval(
      "[...document.querySelectorAll('[data-output=\"Spin\"] path[data-series=\"yaw (Y)\"]')]"
      ".map(p => p.getAttribute('d').split(/[ML]/).filter(Boolean).map(xy => Number(xy.split(' "
      "')[1])))");
  ASSERT_TRUE(ys) << to_string(ys.error());
  ASSERT_EQ(ys->size(), 1u);
  ASSERT_EQ((*ys)[0].size(), 37u);
  for (std::size_t k = 1; k < 37; ++k) EXPECT_LT((*ys)[0][k], (*ys)[0][k - 1]) << "point " << k;
  const auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

// The names a model, its clip and its scene give, hostile or benign (the same page otherwise).
struct Names {
  std::string root, arm, mesh, material, texture, set, clip_set, missing, label1, label2, folder,
      clip;
};

const Names kHostile = {
    "<img src=x onerror=\"window.pwned=1\">",
    "</script><script>window.pwned=2</script>",
    "<b onmouseover=window.pwned=3>mesh</b>",
    "&amp; 'q' \"dq\"",
    "<svg onload=window.pwned=4>.png",
    "<!-- set & \"quotes\" 'x' -->",
    "clip</title><script>window.pwned=5</script>",
    "<iframe src=javascript:window.pwned=6>",
    "</script><script>window.pwned=7</script>",
    "<img src=x onerror=window.pwned=8> & \xE2\x80\xA8 line",
    "<img src=x onerror=window.pwned=9>",
    "<svg onload=window.pwned=10>.x",
};
const Names kBenign = {"Root",  "Arm",       "Body", "Paint", "paint.png", "Wave",
                       "Reach", "Elsewhere", "step", "stomp", "plain",     "clip.x"};

// A binary .X (names may hold any byte there): Frame root > Frame arm, a one-triangle mesh on
// root with a textured material, the set `set` moving arm over 1 s at 30 ticks/s; the clip's set
// moves arm and a frame the model lacks. The scene plays `set` on track 0 with two callbacks.
// Returns the scene file.
fs::path write_named_scene(const fs::path& dir, const Names& n) {
  using test_support::BinaryWriter;
  const fs::path folder = dir / n.folder;
  fs::create_directories(folder);
  const std::initializer_list<double> identity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  BinaryWriter m;
  m.name("Frame").name(n.root).open();
  m.name("FrameTransformMatrix").open().floats(identity).close();
  m.name("Mesh").name(n.mesh).open().ints({3}).floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
  m.ints({1, 3, 0, 1, 2});
  m.name("MeshMaterialList").open().ints({1, 1, 0});
  m.name("Material").name(n.material).open().floats({1, 0.5, 0.25, 1, 10, 0, 0, 0, 0, 0, 0});
  m.name("TextureFilename").open().string(n.texture).close();
  m.close().close();  // Material, MeshMaterialList
  m.close();          // Mesh
  m.name("Frame").name(n.arm).open();
  m.name("FrameTransformMatrix").open().floats(identity).close();
  m.close().close();  // arm, root
  m.name("AnimTicksPerSecond").open().ints({30}).close();
  m.name("AnimationSet").name(n.set).open();
  m.name("Animation").open().open().name(n.arm).close();
  m.name("AnimationKey").open().ints({2, 2, 0, 3}).floats({0, 0, 0});
  m.ints({30, 3}).floats({1, 0, 0}).close();
  m.close().close();  // Animation, AnimationSet
  std::ofstream(folder / "model.x", std::ios::binary) << m.file();

  BinaryWriter c;
  c.name("AnimTicksPerSecond").open().ints({30}).close();
  c.name("AnimationSet").name(n.clip_set).open();
  c.name("Animation").open().open().name(n.arm).close();
  c.name("AnimationKey").open().ints({2, 1, 0, 3}).floats({0, 1, 0}).close();
  c.close();
  c.name("Animation").open().open().name(n.missing).close();
  c.name("AnimationKey").open().ints({2, 1, 0, 3}).floats({0, 2, 0}).close();
  c.close().close();
  std::ofstream(folder / n.clip, std::ios::binary) << c.file();

  const json scene = {{"model", "model.x"},
                      {"animation_files", json::array({{{"file", n.clip}}})},
                      {"callbacks",
                       {{n.set, json::array({{{"time_s", 0.25}, {"label", n.label1}},
                                             {{"time_s", 0.5}, {"label", n.label2}}})}}},
                      {"tracks", json::array({{{"track", 0}, {"set", n.set}, {"enable", true}}})},
                      {"timeline", {{"fps", 4}, {"frames", "0-3"}}}};
  std::ofstream(folder / "scene.json", std::ios::binary) << scene.dump(2);
  return folder / "scene.json";
}

// The page `xanim page` writes for that scene (no frames rendered: the names are the point): the
// scene's timeline with outputs, the model's info report with the loader's warnings and the
// render's (a missing texture), the outputs' curves of both frames. Returns index.html and the
// frames where a callback fired.
struct NamedPage {
  fs::path index;
  std::vector<long> callback_frames;
};

NamedPage write_named_page(const fs::path& dir, const Names& n) {
  const fs::path scene_file = write_named_scene(dir, n);
  auto spec = scenes::file::load_scene_file(scene_file);
  EXPECT_TRUE(spec) << spec.error().message;
  if (!spec) return {};
  auto prepared = scenes::file::prepare_scene(*spec);
  EXPECT_TRUE(prepared) << prepared.error().message;
  if (!prepared) return {};
  auto timeline = scenes::file::record_timeline(*prepared, true);
  EXPECT_TRUE(timeline) << timeline.error().message;
  if (!timeline) return {};
  NamedPage out;
  for (const scenes::file::FrameRecord& f : timeline->frames) {
    if (!f.callbacks.empty()) out.callback_frames.push_back(f.frame);
  }
  auto model = anim::xfile::load_file(spec->model);
  EXPECT_TRUE(model) << model.error().message;
  if (!model) return {};
  auto added =
      anim::xfile::add_animation_files(*model, scenes::file::scene_animation_files(*spec, {}),
                                       scenes::file::scene_load_options(*spec, {}));
  EXPECT_TRUE(added) << added.error().message;
  anim::xfile::InfoReport info = anim::xfile::make_info(*model);
  // The loader's one list of warnings holds the missing texture, hostile path and all.
  EXPECT_TRUE(std::any_of(info.warnings.begin(), info.warnings.end(),
                          [](const anim::xfile::Warning& w) {
                            return w.kind == anim::xfile::WarningKind::texture;
                          }));
  scenes::page::PageInput input = scenes::page::page_input_for(*prepared, *timeline, &info);
  input.outputs = {n.root, n.arm};
  auto written = scenes::page::write_page(input, dir / "page");
  EXPECT_TRUE(written) << (written ? "" : to_string(written.error()));
  out.index = dir / "page" / "index.html";
  return out;
}

// Every element of the page as tag(attribute names), in document order: what the page wrote.
const char* const kStructure = R"JS([...document.querySelectorAll('*')].map(e =>
  e.tagName + '(' + [...e.attributes].map(a => a.name).sort().join(',') + ')'))JS";

// Issue 29: names, paths, labels and warnings from files are text, never markup. A page whose
// frame, mesh, material, set and callback names, texture, clip and folder paths are HTML and
// script (each would set window.pwned) has exactly the elements of the same page with plain
// names, runs no script but its own, logs nothing, and shows every name literally.
TEST_F(PageBrowserTest, HostileNamesAreShownAsTextNeverAsMarkup) {
  const NamedPage hostile = write_named_page(*suite_work / "hostile", kHostile);
  const NamedPage benign = write_named_page(*suite_work / "benign", kBenign);
  ASSERT_FALSE(hostile.index.empty());
  ASSERT_FALSE(benign.index.empty());
  // The cues at 0.25 and 0.5 s fire in two frames (the same in both pages).
  ASSERT_EQ(hostile.callback_frames.size(), 2u);
  ASSERT_EQ(hostile.callback_frames, benign.callback_frames);
  const std::string query = "?frame=" + std::to_string(hostile.callback_frames[0]);
  auto page = open_page();
  // file:// with the folder's name percent-encoded, as a browser's address bar has it.
  const auto url = [](const fs::path& p) {
    std::string out = "file://";
    for (const unsigned char c : p.string()) {
      if (std::isalnum(c) || c == '/' || c == '.' || c == '-' || c == '_') {
        out += static_cast<char>(c);
      } else {
        char hex[4];
        std::snprintf(hex, sizeof hex, "%%%02X", c);
        out += hex;
      }
    }
    return out;
  };
  auto nav = page.navigate(url(benign.index) + query, "document.body.dataset.ready === '1'");
  ASSERT_TRUE(nav) << to_string(nav.error());
  auto plain = page.eval(kStructure);
  ASSERT_TRUE(plain) << to_string(plain.error());
  nav = page.navigate(url(hostile.index) + query, "document.body.dataset.ready === '1'");
  ASSERT_TRUE(nav) << to_string(nav.error());
  auto structure = page.eval(kStructure);
  ASSERT_TRUE(structure) << to_string(structure.error());
  EXPECT_EQ(*structure, *plain);
  auto facts = page.eval(R"JS(({
    pwned: window.pwned === undefined ? null : window.pwned,
    scripts: [...document.scripts].map(s => s.getAttribute('src')),
    title: document.title,
    h1: document.getElementById('title').textContent,
    header: Object.fromEntries([...document.querySelectorAll('#facts div')].map(d =>
      [d.querySelector('dt').textContent, d.querySelector('dd').textContent])),
    tree: [...document.querySelectorAll('#model .tree .fname')].map(e => e.textContent),
    meshes: [...document.querySelectorAll('#model .tree .mesh')].map(e => e.textContent),
    sets: [...document.querySelectorAll('#sets-table tbody tr')].map(tr =>
      [tr.cells[0].textContent, tr.cells[8].textContent]),
    warnings: [...document.querySelectorAll('#model .warnings li')].map(e => e.textContent),
    track_set: document.querySelector('#tracks-table td[data-field=set]').textContent,
    legend: document.getElementById('track-legend').textContent,
    fired: [...document.querySelectorAll('#callbacks-now [data-field=label]')].map(e => e.textContent),
    callbacks: [...document.querySelectorAll('#callbacks-table tbody tr')].map(tr =>
      [tr.cells[1].textContent, tr.cells[3].textContent]),
    outputs: [...document.querySelectorAll('#outputs h3')].map(e => e.textContent),
    plot_labels: [...document.querySelectorAll('#plot text')].map(e => e.textContent),
  }))JS");
  ASSERT_TRUE(facts) << to_string(facts.error());
  const json& f = *facts;
  EXPECT_TRUE(f["pwned"].is_null()) << "a script from a name ran: " << f["pwned"];
  EXPECT_EQ(f["scripts"], json({"data.js", "page.js", "split.js"}));  // split.js: issue 27
  const Names& n = kHostile;
  EXPECT_EQ(f["h1"], n.folder);
  EXPECT_EQ(f["title"], n.folder + " \u00b7 xanim behaviour page");
  const fs::path folder = *suite_work / "hostile" / n.folder;
  EXPECT_EQ(f["header"]["source"], (folder / "scene.json").string());
  EXPECT_EQ(f["header"]["model"], (folder / "model.x").string());
  EXPECT_EQ(f["tree"], json({n.root, n.arm}));
  ASSERT_EQ(f["meshes"].size(), 1u);
  EXPECT_EQ(f["meshes"][0], "\u25a3 " + n.mesh + " (1 tris)");
  EXPECT_EQ(f["sets"], json::array({json::array({n.set, "the model"}),
                                    json::array({n.clip_set, (folder / n.clip).string()})}));
  const auto warned = [&](const std::string& name) {
    for (const json& w : f["warnings"]) {
      if (w.get<std::string>().find(name) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(warned(n.missing)) << f["warnings"];
  EXPECT_TRUE(warned(n.texture)) << f["warnings"];
  EXPECT_TRUE(warned((folder / n.clip).string())) << f["warnings"];
  EXPECT_EQ(f["track_set"], n.set);
  EXPECT_NE(f["legend"].get<std::string>().find(n.set), std::string::npos) << f["legend"];
  EXPECT_EQ(f["fired"], json({n.label1}));
  EXPECT_EQ(f["callbacks"],
            json::array({json::array({n.label1, n.set}), json::array({n.label2, n.set})}));
  EXPECT_EQ(f["outputs"], json({n.root, n.arm}));
  const std::string plot = f["plot_labels"].dump();
  EXPECT_NE(plot.find(json(n.label1).dump()), std::string::npos) << plot;
  const auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

// The same folder from a static web server (any server: here a minimal one on 127.0.0.1): it
// loads only its own files, and the image's pixels, read back through a canvas (allowed on
// http://, not on file://), are the rendered PNG's.
TEST_F(PageBrowserTest, WorksFromAStaticServerAndShowsTheFramesPixels) {
  auto server = test::StaticServer::start(suite_sequencer->page_dir);
  ASSERT_TRUE(server) << to_string(server.error());
  auto page = open_page();
  for (const long frame : {30L, 70L}) {
    SCOPED_TRACE(frame);
    auto nav = (*server)->url("index.html?frame=" + std::to_string(frame));
    auto loaded = page.navigate(nav,
                                "document.body.dataset.ready === '1' &&"
                                " document.getElementById('frame-image').complete");
    ASSERT_TRUE(loaded) << to_string(loaded.error());
    auto shown = page.eval(kReadState);
    ASSERT_TRUE(shown) << to_string(shown.error());
    expect_state_matches(*shown, expected_frame(*suite_sequencer, frame));
    auto pixels = page.eval(
        "(() => { const img = document.getElementById('frame-image');"
        " const c = document.createElement('canvas'); c.width = img.naturalWidth;"
        " c.height = img.naturalHeight; const g = c.getContext('2d');"
        " g.drawImage(img, 0, 0); return Array.from(g.getImageData(0, 0, c.width, c.height).data); "
        "})()");
    ASSERT_TRUE(pixels) << to_string(pixels.error());
    const Pixels want = read_png(suite_sequencer->rendered.at(frame));
    ASSERT_EQ(pixels->size(), want.rgba.size());
    // Opaque pixels must match exactly; a canvas stores premultiplied colour, so where alpha is
    // partial the colour may round by one step.
    int worst = 0;
    for (std::size_t i = 0; i < want.rgba.size(); i += 4) {
      const int alpha = want.rgba[i + 3];
      for (int ch = 0; ch < 4; ++ch) {
        const int d = std::abs((*pixels)[i + ch].get<int>() - want.rgba[i + ch]);
        if (alpha == 255 || alpha == 0 || ch == 3) worst = std::max(worst, alpha == 0 ? 0 : d);
      }
    }
    EXPECT_EQ(worst, 0);
    // And the other frame's image differs, so this comparison could fail.
    const Pixels other = read_png(suite_sequencer->rendered.at(frame == 30 ? 70 : 30));
    EXPECT_NE(other.rgba, want.rgba);
  }
  const auto problems = page.take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
  std::set<std::string> served;
  for (const std::string& r : (*server)->requests()) served.insert(r.substr(0, r.find(' ', 4)));
  for (const char* file : {"GET /index.html?frame=30", "GET /data.js", "GET /page.js",
                           "GET /page.css", "GET /frames/0030.png"}) {
    EXPECT_TRUE(served.contains(file)) << file;
  }
}

}  // namespace
}  // namespace xanim
