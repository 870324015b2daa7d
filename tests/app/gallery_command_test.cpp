// SPDX-License-Identifier: MIT
// `xanim gallery` as a user runs it (app/gallery_command.cpp, scenes/gallery/): a folder of a few
// small corpus files and every kind of bad file — one cut short, a folder named ".x", a file
// without meshes, a file whose name is HTML — rendered once at 32x18, 1 spp, 3 frames, then read
// back with what users read it with: gallery.json, ffprobe for every movie, headless Chromium
// for index.html; a rerun renders nothing, a changed flag renders again.
//
//   in/anim_test.x                      one set ("cylinder_test"), loader warnings -> warnings
//   in/Cube.x                           no animation: a turntable                 -> ok
//   in/.x/quad.x                        a folder named .x is searched, not a model -> ok
//   in/<img src=x onerror=alert(1)>.x   Cube.x's bytes; its name shown as text     -> ok
//   in/nomesh.x                         one Frame, no Mesh                        -> failed,
//   no_mesh in/truncated.x                      test_cube_text.x cut at 2000 bytes         ->
//   failed, input in/notes.txt                        not a .x: not listed
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_run.h"
#include "tests/support/corpus.h"
#include "tests/support/devtools.h"
#include "tests/support/files.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
namespace test = xanim::test_support;

const std::string kHtmlName = "<img src=x onerror=alert(1)>.x";
const std::vector<std::string> kTiny = {"--size",     "32x18", "--spp", "1", "--fps",  "10",
                                        "--duration", "0.3",   "-j",    "2", "--quiet"};

test::CliRun gallery(const std::vector<std::string>& args) {
  std::vector<std::string> all = {"gallery"};
  all.insert(all.end(), args.begin(), args.end());
  return test::run_program(XANIM_BINARY, all);
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in, nullptr, /*allow_exceptions=*/false);
}

std::map<std::string, json> files_by_name(const json& doc) {
  std::map<std::string, json> out;
  for (const json& f : doc["files"]) out[f["name"].get<std::string>()] = f;
  return out;
}

long mtime_ns(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return -1;
  return st.st_mtim.tv_sec * 1000000000L + st.st_mtim.tv_nsec;
}

TEST(GalleryCommand, RefusesFlagsItSetsItselfAndBadInputsBeforeAnyWork) {
  test::TempDir dir;
  fs::create_directories(dir / "in");
  test::write_text(dir / "in/a.x", "not an x file");
  const std::string out = dir / "out";
  for (const auto& [flag, value] : std::vector<std::pair<std::string, std::string>>{
           {"--out", "x.####.exr"}, {"--preview", "x.mp4"}, {"--contact-sheet", "x.png"}}) {
    const test::CliRun r = gallery({dir / "in", "-o", out, flag, dir / value});
    EXPECT_EQ(r.code, 2) << flag << "\n" << r.err;
    EXPECT_NE(r.err.find(flag + " is not a gallery flag"), std::string::npos) << r.err;
  }
  test::CliRun r = gallery({dir / "in", "-o", out, "--set", "Walk"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--sets"), std::string::npos) << r.err;
  r = gallery({dir / "in", "-o", out, "--sets", "all,Walk"});
  EXPECT_EQ(r.code, 2) << r.err;
  // Flags that contradict each other: one usage error, not one per card.
  r = gallery({dir / "in", "-o", out, "--camera-to", "0,0,0"});
  EXPECT_EQ(r.code, 2) << r.err;
  r = gallery({dir / "missing", "-o", out});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("missing: no such file or folder"), std::string::npos) << r.err;
  r = gallery({dir / "in", "-o", out, "--glob", "*.nothing"});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("found no .x file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing is written before the work";
}

// --compare: the files of two folders paired by path, both of a pair rendered with one camera.
//   a/Cube.x  <->  b/Cube.x (test_cube_text.x's bytes)   both rendered, the same camera flags
//                  b/only_b.x (no mesh)                  a pair with side A missing: failed
// A render flag that takes no value (--burn-in, --alpha-blend) reaches each render as itself,
// not followed by CLI11's "true" (which `render` refused as an unexpected argument).
TEST(GalleryCommand, FlagsWithoutValuesPassThrough) {
  XANIM_REQUIRE_CORPUS("dxsdk/Cube.x");
  test::TempDir dir;
  fs::copy_file(test::corpus_dir() / "dxsdk/Cube.x", dir.path() / "Cube.x");
  std::vector<std::string> args = {dir / "Cube.x", "-o", dir / "out", "--burn-in", "--alpha-blend"};
  args.insert(args.end(), kTiny.begin(), kTiny.end());
  const test::CliRun r = gallery(args);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  const json doc = read_json(dir.path() / "out/gallery.json");
  ASSERT_TRUE(doc.is_object());
  ASSERT_EQ(doc["files"].size(), 1u);
  EXPECT_EQ(doc["files"][0]["outcome"], "ok") << doc.dump();
}

TEST(GalleryCommand, CompareRendersBothSidesWithOneCamera) {
  XANIM_REQUIRE_CORPUS("dxsdk/Cube.x", "assimp/test_cube_text.x");
  test::TempDir dir;
  fs::create_directories(dir.path() / "a");
  fs::create_directories(dir.path() / "b");
  fs::copy_file(test::corpus_dir() / "dxsdk/Cube.x", dir.path() / "a/Cube.x");
  fs::copy_file(test::corpus_dir() / "assimp/test_cube_text.x", dir.path() / "b/Cube.x");
  test::write_text(dir / "b/only_b.x", "xof 0303txt 0032\nFrame Empty {\n}\n");
  std::vector<std::string> args = {dir / "a", "--compare", dir / "b", "-o", dir / "out"};
  args.insert(args.end(), kTiny.begin(), kTiny.end());
  const test::CliRun r = gallery(args);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("compare: 2 pairs, 1 failed"), std::string::npos) << r.out;
  const json doc = read_json(dir.path() / "out/gallery.json");
  ASSERT_TRUE(doc.is_object());
  EXPECT_EQ(doc["mode"], "compare");
  ASSERT_EQ(doc["pairs"].size(), 2u);
  const json& cube = doc["pairs"][0];
  EXPECT_EQ(cube["name"], "Cube.x");
  EXPECT_EQ(cube["outcome"], "ok");
  ASSERT_EQ(cube["camera"].size(), 4u);
  EXPECT_EQ(cube["camera"][0], "--camera-from");
  for (const char* side : {"a", "b"}) {
    // Each side was rendered with the pair's camera (its settings hold the flags).
    EXPECT_NE(cube[side]["settings"].get<std::string>().find(cube["camera"][1].get<std::string>()),
              std::string::npos)
        << side;
    const std::string movie =
        (dir.path() / "out" / side / cube[side]["sets"][0]["movie"].get<std::string>()).string();
    EXPECT_EQ(test::shell_output("ffprobe -v error -count_frames -select_streams v:0 "
                                 "-show_entries stream=nb_read_frames -of default=nw=1:nk=1 '" +
                                 movie + "'"),
              "3\n")
        << movie;
  }
  EXPECT_EQ(doc["pairs"][1]["name"], "only_b.x");
  EXPECT_TRUE(doc["pairs"][1]["a"].is_null());
  EXPECT_EQ(doc["pairs"][1]["b"]["error"]["kind"], "no_mesh");
  const std::string html = test::read_bytes(dir.path() / "out/index.html");
  EXPECT_NE(html.find("data-movie=\"a/files/"), std::string::npos);
  EXPECT_NE(html.find("data-movie=\"b/files/"), std::string::npos);
  EXPECT_NE(html.find("type=\"range\""), std::string::npos);
}

class GalleryFolder : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const test::CorpusCheck corpus = test::check_corpus(
        {"assimp/anim_test.x", "dxsdk/Cube.x", "dxsdk/quad.x", "assimp/test_cube_text.x"});
    if (corpus.skip || !corpus.failure.empty()) {
      suite_skip = new std::string(corpus.skip ? corpus.skip_reason : corpus.failure);
      suite_failure = !corpus.skip;
      return;
    }
    work = new test::TempDir();
    const fs::path in = work->path() / "in";
    fs::create_directories(in / ".x");
    const fs::path c = test::corpus_dir();
    fs::copy_file(c / "assimp/anim_test.x", in / "anim_test.x");
    fs::copy_file(c / "dxsdk/Cube.x", in / "Cube.x");
    fs::copy_file(c / "dxsdk/quad.x", in / ".x/quad.x");
    fs::copy_file(c / "dxsdk/Cube.x", in / kHtmlName);
    test::write_text(in / "truncated.x",
                     test::read_bytes(c / "assimp/test_cube_text.x").substr(0, 2000));
    test::write_text(
        in / "nomesh.x",
        "xof 0303txt 0032\nFrame Empty {\n FrameTransformMatrix {\n"
        "  1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0;;\n }\n}\n");
    test::write_text(in / "notes.txt", "not a model");
    std::vector<std::string> args = {in.string(), "-o", (work->path() / "out").string()};
    args.insert(args.end(), kTiny.begin(), kTiny.end());
    first = new test::CliRun(gallery(args));
  }
  static void TearDownTestSuite() {
    delete first;
    delete work;
    delete suite_skip;
  }
  void SetUp() override {
    if (suite_skip && suite_failure) FAIL() << *suite_skip;
    if (suite_skip) GTEST_SKIP() << *suite_skip;
  }
  static fs::path out() { return work->path() / "out"; }
  static fs::path in() { return work->path() / "in"; }
  static std::string name(const std::string& file) { return (in() / file).string(); }

  static inline test::TempDir* work = nullptr;
  static inline test::CliRun* first = nullptr;
  static inline std::string* suite_skip = nullptr;
  static inline bool suite_failure = false;
};

TEST_F(GalleryFolder, ListsEveryFileWithItsOutcomeAndExitsOneForTheFailures) {
  EXPECT_EQ(first->code, 1) << first->out << first->err;
  EXPECT_NE(first->out.find("gallery: 6 files: 3 ok, 1 with warnings, 2 failed; 4 movies "
                            "(6 files processed, 0 up to date)"),
            std::string::npos)
      << first->out;
  EXPECT_NE(first->out.find("failed: " + name("truncated.x") + ": input: "), std::string::npos)
      << first->out;
  const json doc = read_json(out() / "gallery.json");
  ASSERT_TRUE(doc.is_object());
  EXPECT_EQ(doc["schema"], "xanim-gallery/1");
  EXPECT_EQ(doc["summary"]["files"], 6);
  EXPECT_EQ(doc["summary"]["ok"], 3);
  EXPECT_EQ(doc["summary"]["warnings"], 1);
  EXPECT_EQ(doc["summary"]["failed"], 2);
  EXPECT_EQ(doc["summary"]["movies"], 4);
  auto files = files_by_name(doc);
  ASSERT_EQ(files.size(), 6u) << doc.dump(1);
  const std::map<std::string, std::string> expected = {
      {"anim_test.x", "warnings"}, {"Cube.x", "ok"},       {".x/quad.x", "ok"},
      {kHtmlName, "ok"},           {"nomesh.x", "failed"}, {"truncated.x", "failed"}};
  for (const auto& [file, outcome] : expected) {
    ASSERT_TRUE(files.count(name(file))) << file << " missing from " << doc.dump(1);
    EXPECT_EQ(files[name(file)]["outcome"], outcome) << file;
  }
  EXPECT_EQ(files[name("nomesh.x")]["error"]["kind"], "no_mesh");
  EXPECT_EQ(files[name("truncated.x")]["error"]["kind"], "input");
  // The loader's message with the place: the line and column where the file ends.
  EXPECT_NE(files[name("truncated.x")]["error"]["message"].get<std::string>().find("truncated.x:"),
            std::string::npos);
  const json& anim = files[name("anim_test.x")];
  EXPECT_EQ(anim["triangles"], 840);
  EXPECT_EQ(anim["bones"], 4);
  ASSERT_EQ(anim["sets"].size(), 1u);
  EXPECT_EQ(anim["sets"][0]["label"], "cylinder_test");
  EXPECT_EQ(anim["sets"][0]["frames"], 3);
  EXPECT_DOUBLE_EQ(anim["sets"][0]["duration_s"].get<double>(), 0.3);
  EXPECT_FALSE(anim["warnings"].empty());
  const json& cube = files[name("Cube.x")];
  EXPECT_EQ(cube["triangles"], 12);
  ASSERT_EQ(cube["sets"].size(), 1u);
  EXPECT_EQ(cube["sets"][0]["label"], "turntable");
  EXPECT_TRUE(cube["sets"][0]["set"].is_null());
  // Only the movie, the poster and the sheet are left of a set: the frames were material.
  for (const auto& [n, f] : files) {
    for (const json& set : f["sets"]) {
      for (const char* key : {"movie", "poster", "contact_sheet"}) {
        EXPECT_TRUE(fs::is_regular_file(out() / set[key].get<std::string>())) << n << " " << key;
      }
      EXPECT_FALSE(
          fs::exists(out() / fs::path(set["movie"].get<std::string>()).parent_path() / "frames"));
    }
    EXPECT_EQ(read_json(out() / "files" / f["id"].get<std::string>() / "entry.json"), f) << n;
  }
}

TEST_F(GalleryFolder, EveryMovieIsAnH264MovieFfprobeReadsWhole) {
  const json doc = read_json(out() / "gallery.json");
  int movies = 0;
  for (const json& f : doc["files"]) {
    for (const json& set : f["sets"]) {
      const std::string movie = (out() / set["movie"].get<std::string>()).string();
      int status = 0;
      const std::string probe = test::shell_output(
          "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=codec_name,width,height,nb_read_frames -of default=nw=1 '" +
              movie + "' 2>&1",
          &status);
      EXPECT_EQ(status, 0) << probe;
      EXPECT_EQ(probe, "codec_name=h264\nwidth=32\nheight=18\nnb_read_frames=3\n") << movie;
      ++movies;
    }
  }
  EXPECT_EQ(movies, 4);
}

TEST_F(GalleryFolder, IndexInChromiumShowsCardsFiltersAndPlaysWithoutErrors) {
  auto browser = test::Chromium::launch(work->path() / "profile");
  ASSERT_TRUE(browser) << to_string(browser.error());
  auto page = test::BrowserPage::open(*browser, 1280, 900);
  ASSERT_TRUE(page) << to_string(page.error());
  ASSERT_TRUE(page->navigate("file://" + (out() / "index.html").string(),
                             "document.querySelectorAll('.card').length > 0"));
  auto eval = [&](const std::string& js) {
    auto v = page->eval(js);
    EXPECT_TRUE(v) << js << ": " << (v ? "" : to_string(v.error()));
    return v ? *v : json();
  };
  EXPECT_EQ(eval("document.querySelectorAll('.card').length"), 6);
  // The HTML name is text: no element came of it, and the card shows it as it is.
  EXPECT_EQ(eval("document.querySelectorAll('img[src=\"x\"]').length"), 0);
  EXPECT_EQ(eval("Array.from(document.querySelectorAll('.card .name')).some("
                 "e => e.textContent === " +
                 json(name(kHtmlName)).dump() + ")"),
            true);
  EXPECT_EQ(eval("document.querySelectorAll('.card.failed').length"), 2);
  EXPECT_EQ(eval("document.querySelector('.card.failed .error').textContent.length > 0"), true);
  // Filter by name, then by outcome.
  auto visible = "document.querySelectorAll('.card:not([hidden])').length";
  eval(
      "const f = document.getElementById('filter'); f.value = 'CUBE';"
      "f.dispatchEvent(new Event('input')); 0");
  EXPECT_EQ(eval(visible), 1);
  eval(
      "const g = document.getElementById('filter'); g.value = '';"
      "g.dispatchEvent(new Event('input'));"
      "const s = document.getElementById('show'); s.value = 'problems';"
      "s.dispatchEvent(new Event('change')); 0");
  EXPECT_EQ(eval(visible), 3);  // two failed, one with warnings
  eval(
      "const t = document.getElementById('show'); t.value = 'failed';"
      "t.dispatchEvent(new Event('change')); 0");
  EXPECT_EQ(eval(visible), 2);
  eval(
      "const u = document.getElementById('show'); u.value = 'all';"
      "u.dispatchEvent(new Event('change')); 0");
  EXPECT_EQ(eval(visible), 6);
  // A click on a poster plays its movie (a real click, at the poster's centre).
  const json box = eval(
      "(() => { const r = document.querySelector('.media[data-movie]').getBoundingClientRect();"
      " return [r.x + r.width / 2, r.y + r.height / 2]; })()");
  ASSERT_TRUE(box.is_array());
  ASSERT_TRUE(page->click(box[0].get<double>(), box[1].get<double>()));
  EXPECT_TRUE(
      page->wait_for("(() => { const v = document.querySelector('.media[data-movie] video');"
                     " return v && !v.paused && v.currentTime > 0 && v.videoWidth === 32; })()",
                     15));
  const std::vector<std::string> problems = page->take_problems();
  EXPECT_TRUE(problems.empty()) << problems.front();
}

TEST_F(GalleryFolder, ARerunRendersNothingAndAChangedFlagRendersAgain) {
  const json before = read_json(out() / "gallery.json");
  const auto files = files_by_name(before);
  const fs::path cube_movie =
      out() / files.at(name("Cube.x"))["sets"][0]["movie"].get<std::string>();
  const fs::path anim_movie =
      out() / files.at(name("anim_test.x"))["sets"][0]["movie"].get<std::string>();
  const long cube_time = mtime_ns(cube_movie), anim_time = mtime_ns(anim_movie);
  std::vector<std::string> args = {in().string(), "-o", out().string()};
  args.insert(args.end(), kTiny.begin(), kTiny.end());
  const test::CliRun again = gallery(args);
  EXPECT_EQ(again.code, 1) << again.err;  // the same two files still fail
  EXPECT_NE(again.out.find("4 movies (0 files processed, 6 up to date)"), std::string::npos)
      << again.out;
  EXPECT_EQ(mtime_ns(cube_movie), cube_time);
  EXPECT_EQ(mtime_ns(anim_movie), anim_time);
  // --pages for one file given by name: it alone is rendered again, with its behaviour page.
  args = {name("Cube.x"), "-o", out().string(), "--pages"};
  args.insert(args.end(), kTiny.begin(), kTiny.end());
  const test::CliRun changed = gallery(args);
  EXPECT_EQ(changed.code, 0) << changed.err;
  EXPECT_NE(changed.out.find("1 file: 1 ok; 1 movie (1 file processed, 0 up to date)"),
            std::string::npos)
      << changed.out;
  EXPECT_NE(mtime_ns(cube_movie), cube_time);
  EXPECT_EQ(mtime_ns(anim_movie), anim_time);
  const json cube = files_by_name(read_json(out() / "gallery.json"))[name("Cube.x")];
  const std::string page = cube["sets"][0]["page"].get<std::string>();
  EXPECT_TRUE(fs::is_regular_file(out() / page)) << page;
  EXPECT_NE(test::read_bytes(out() / "index.html").find("class=\"page\" href=\"" + page + "\""),
            std::string::npos);
}

}  // namespace
