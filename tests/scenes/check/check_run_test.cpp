// SPDX-License-Identifier: MIT
// The check as a whole (scenes/check/check_run.h), without a process: an update writes the
// references, timeline.json and check.json; a check of them passes; missing references make
// frames unusable, a changed picture a regression, an extra reference frame of a whole-shot
// check an error row; a check never renders into the references; the observer hears the notes,
// the rows and a failed render. Frames are 8x8 at 1 sample, two of them.
#include "scenes/check/check_run.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenes/check/check_json.h"
#include "tests/support/files.h"
#include "tests/support/xfile_text.h"

namespace xanim::scenes::check {
namespace {

namespace fs = std::filesystem;
namespace test = test_support;
using test::TempDir;

// A box under a root; Slide moves it along +X over 30 ticks (1 s at 30/s).
using test::sliding_box;

// Records what a command line would show.
struct Recorder final : CheckObserver {
  void on_warning(const std::string& message) override { warnings.push_back(message); }
  void on_note(const std::string& note) override { notes.push_back(note); }
  void on_job_failed() override { job_failed = true; }
  void on_row(const ReportRow& row) override { rows.push_back({row.frame, row.outcome}); }
  std::vector<std::string> warnings, notes;
  std::vector<std::pair<long, Outcome>> rows;
  bool job_failed = false;
};

class CheckRun : public ::testing::Test {
 protected:
  void SetUp() override { test::write(dir.path() / "m.x", sliding_box()); }

  // The job of m.x, frames `first`-`last`, into the check's default place.
  scenes::pipeline::CommandJob job(
      long first = 0, long last = 1,
      const std::function<void(scenes::pipeline::JobOverrides&)>& more = {}) {
    scenes::pipeline::CommandRequest r;
    r.input = dir / "m.x";
    r.flags.width = 8;
    r.flags.height = 8;
    r.flags.spp = 1;
    r.flags.frames = scenes::playback::FrameRange{first, last};
    if (more) more(r.flags);
    auto command = scenes::pipeline::resolve_command_job(r);
    EXPECT_TRUE(command) << to_string(command.error());
    return std::move(*command);
  }

  CheckRequest request(bool update) const {
    CheckRequest r;
    r.refs = dir / "refs";
    r.report_dir = dir / "report";
    r.update = update;
    r.range_given = true;
    r.recorded_flags = {{"frames", {"0-1"}, {}}, {"size", {"8x8"}, {}}, {"spp", {"1"}, {}}};
    r.update_command = "xanim check m.x --refs refs --update";
    return r;
  }

  // Makes the references of frames first-last.
  void update(long first = 0, long last = 1) {
    scenes::pipeline::CommandJob command = job(first, last);
    auto made = run_check(request(true), command);
    ASSERT_TRUE(made) << to_string(made.error());
  }

  TempDir dir;
};

TEST_F(CheckRun, AnUpdateWritesTheReferencesTheirTimelineAndCheckJson) {
  scenes::pipeline::CommandJob command = job();
  Recorder seen;
  auto made = run_check(request(true), command, &seen);
  ASSERT_TRUE(made) << to_string(made.error());
  EXPECT_EQ(made->frames, 2);
  EXPECT_EQ(made->removed, 0);
  EXPECT_EQ(made->report, (dir.path() / "report" / "report.html").string());
  EXPECT_TRUE(fs::is_regular_file(made->report));
  EXPECT_TRUE(seen.rows.empty());  // an update decides no verdicts
  for (const char* name : {"m.0000.exr", "m.0001.exr", "timeline.json", "check.json"}) {
    EXPECT_TRUE(fs::is_regular_file(dir.path() / "refs" / name)) << name;
  }
  // The fresh frames were rendered into the report's folder, not into the references.
  EXPECT_TRUE(fs::is_regular_file(dir.path() / "report" / "frames" / "m.0000.exr"));
  auto stored = read_check_json(dir.path() / "refs" / "check.json");
  ASSERT_TRUE(stored && *stored) << (stored ? "none" : to_string(stored.error()));
  EXPECT_EQ((*stored)->files, "m.####.exr");
  EXPECT_EQ((*stored)->frames, (std::vector<long>{0, 1}));
  EXPECT_EQ((*stored)->width, 8);
  EXPECT_EQ((*stored)->spp, 1);
  EXPECT_EQ((*stored)->command, "xanim check m.x --refs refs --update");
  ASSERT_EQ((*stored)->flags.size(), 3u);
  EXPECT_EQ((*stored)->flags[0].name, "frames");
}

TEST_F(CheckRun, ACheckOfItsOwnReferencesPasses) {
  update();
  scenes::pipeline::CommandJob command = job();
  Recorder seen;
  CheckRequest r = request(false);
  auto stored = read_check_json(dir.path() / "refs" / "check.json");  // as the CLI reads it
  ASSERT_TRUE(stored && *stored);
  r.stored = **stored;
  r.junit = dir / "check.xml";
  auto checked = run_check(r, command, &seen);
  ASSERT_TRUE(checked) << to_string(checked.error());
  EXPECT_EQ(checked->frames, 2);
  EXPECT_EQ(checked->failing, 0);
  EXPECT_FALSE(checked->regression);
  EXPECT_FALSE(checked->unusable);
  // The state agrees: no row for it; one row per frame, in order.
  EXPECT_EQ(seen.rows, (std::vector<std::pair<long, Outcome>>{{0, Outcome::ok}, {1, Outcome::ok}}));
  EXPECT_TRUE(seen.notes.empty());
  EXPECT_TRUE(fs::is_regular_file(r.junit));

  // Without its check.json, the same check says that the flags given are all the settings.
  scenes::pipeline::CommandJob again = job();
  Recorder unsure;
  auto without = run_check(request(false), again, &unsure);
  ASSERT_TRUE(without) << to_string(without.error());
  EXPECT_EQ(without->failing, 0);
  ASSERT_EQ(unsure.notes.size(), 1u);
  EXPECT_NE(unsure.notes[0].find("has no check.json"), std::string::npos) << unsure.notes[0];
}

TEST_F(CheckRun, MissingReferencesMakeFramesUnusableNotRegressions) {
  scenes::pipeline::CommandJob command = job();
  Recorder seen;
  auto checked = run_check(request(false), command, &seen);
  ASSERT_TRUE(checked) << to_string(checked.error());
  EXPECT_FALSE(checked->regression);
  EXPECT_TRUE(checked->unusable);
  EXPECT_EQ(checked->failing, 3);  // the state's row and both frames
  ASSERT_EQ(seen.notes.size(), 1u);
  EXPECT_EQ(seen.notes[0], "the references' folder " + (dir / "refs") +
                               " does not exist (write it with --update): every frame is "
                               "reported missing");
  EXPECT_EQ(seen.rows, (std::vector<std::pair<long, Outcome>>{{-1, Outcome::no_reference},
                                                              {0, Outcome::no_reference},
                                                              {1, Outcome::no_reference}}));
}

TEST_F(CheckRun, AChangedPictureIsARegression) {
  update();
  // Seen from the side: the same state, other pictures.
  scenes::pipeline::CommandJob command =
      job(0, 1, [](scenes::pipeline::JobOverrides& f) { f.azimuth_deg = 90; });
  Recorder seen;
  auto checked = run_check(request(false), command, &seen);
  ASSERT_TRUE(checked) << to_string(checked.error());
  EXPECT_TRUE(checked->regression);
  EXPECT_FALSE(checked->unusable);
  EXPECT_GE(checked->failing, 1);
}

TEST_F(CheckRun, AWholeShotCheckReportsReferenceFramesItDidNotProduce) {
  update(0, 2);
  scenes::pipeline::CommandJob command = job(0, 1);
  CheckRequest r = request(false);
  r.range_given = false;  // the frames came from check.json: the whole set
  Recorder seen;
  auto checked = run_check(r, command, &seen);
  ASSERT_TRUE(checked) << to_string(checked.error());
  EXPECT_TRUE(checked->unusable);
  ASSERT_FALSE(seen.rows.empty());
  EXPECT_EQ(seen.rows.back(), (std::pair<long, Outcome>{2, Outcome::extra_reference}));

  // An update of the whole shot removes it.
  scenes::pipeline::CommandJob again = job(0, 1);
  CheckRequest u = request(true);
  u.range_given = false;
  auto made = run_check(u, again);
  ASSERT_TRUE(made) << to_string(made.error());
  EXPECT_EQ(made->removed, 1);
  EXPECT_FALSE(fs::exists(dir.path() / "refs" / "m.0002.exr"));
}

// --images: a frame of the range that is missing from the folder, or cut short there, is that
// frame's error (NO OUTPUT / UNREADABLE, naming the file, in the report and JUnit); the check
// goes on and compares the others. Frames 0-2, the middle one bad:
//   shots/  m.0000.exr  (m.0001.exr)  m.0002.exr      rows: 0 OK, 1 error, 2 OK
TEST_F(CheckRun, AFrameMissingOrDamagedInImagesIsThatFramesErrorAndTheOthersAreCompared) {
  update(0, 2);
  const fs::path shots = dir.path() / "shots";
  fs::create_directories(shots);
  for (const char* name : {"m.0000.exr", "m.0002.exr"}) {
    fs::copy_file(dir.path() / "refs" / name, shots / name);
  }
  const std::string middle = test::read_bytes(dir.path() / "refs" / "m.0001.exr");
  for (const bool truncated : {false, true}) {
    SCOPED_TRACE(truncated ? "truncated" : "missing");
    if (truncated) test::write_text(shots / "m.0001.exr", middle.substr(0, middle.size() / 2));
    scenes::pipeline::CommandJob command = job(0, 2);
    CheckRequest r = request(false);
    r.images = shots.string();
    r.junit = dir / "check.xml";
    fs::remove(r.junit);
    Recorder seen;
    auto checked = run_check(r, command, &seen);
    ASSERT_TRUE(checked) << to_string(checked.error());
    EXPECT_EQ(checked->frames, 3);
    EXPECT_EQ(checked->failing, 1);
    EXPECT_FALSE(checked->regression);
    EXPECT_TRUE(checked->unusable);
    const Outcome bad = truncated ? Outcome::unreadable : Outcome::no_output;
    EXPECT_EQ(seen.rows, (std::vector<std::pair<long, Outcome>>{
                             {0, Outcome::ok}, {1, bad}, {2, Outcome::ok}}));
    const std::string path = (shots / "m.0001.exr").string();
    const std::string junit = test::read_bytes(r.junit);
    EXPECT_NE(junit.find("tests=\"3\" failures=\"0\" errors=\"1\""), std::string::npos) << junit;
    EXPECT_NE(junit.find(truncated ? "<error message=\"UNREADABLE: " + path + ": cannot read"
                                   : "<error message=\"NO OUTPUT: " + path + " is missing"),
              std::string::npos)
        << junit;
    const std::string report = test::read_bytes(checked->report);
    EXPECT_NE(report.find(truncated ? path + ": cannot read" : path + " is missing"),
              std::string::npos);
    // Nothing was written into the images' folder.
    EXPECT_EQ(fs::exists(shots / "m.0001.exr"), truncated);
  }

  // An update copies the images into the references: a missing one is an input error naming
  // it, before any reference changes.
  fs::remove(shots / "m.0001.exr");
  const std::string ref0 = test::read_bytes(dir.path() / "refs" / "m.0000.exr");
  scenes::pipeline::CommandJob command = job(0, 2);
  CheckRequest u = request(true);
  u.images = shots.string();
  auto refused = run_check(u, command);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::input);
  EXPECT_NE(refused.error().message.find((shots / "m.0001.exr").string() + " is missing"),
            std::string::npos)
      << refused.error().message;
  EXPECT_EQ(test::read_bytes(dir.path() / "refs" / "m.0001.exr"), middle);
  EXPECT_EQ(test::read_bytes(dir.path() / "refs" / "m.0000.exr"), ref0);
}

TEST_F(CheckRun, ACheckNeverRendersIntoTheReferences) {
  fs::create_directories(dir.path() / "refs");
  scenes::pipeline::CommandJob command =
      job(0, 1, [&](scenes::pipeline::JobOverrides& f) { f.out = dir / "refs/m.####.exr"; });
  auto refused = run_check(request(false), command);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::usage);
  EXPECT_EQ(refused.error().message,
            "--out " + (dir / "refs/m.####.exr") + " would render into the references' folder " +
                (dir / "refs") + "; render elsewhere (the default is " + (dir / "report") +
                "/frames/) and use --update to replace references");
  EXPECT_FALSE(fs::exists(dir.path() / "refs" / "m.0000.exr"));
}

TEST_F(CheckRun, AFailedRenderIsTheJobsErrorAndTheObserverHearsOfIt) {
  scenes::pipeline::CommandJob command =
      job(0, 1, [](scenes::pipeline::JobOverrides& f) { f.set = "Nope"; });
  Recorder seen;
  auto failed = run_check(request(false), command, &seen);
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.error().kind, ErrorKind::input);
  EXPECT_TRUE(seen.job_failed);
  EXPECT_NE(failed.error().message.find("Slide"), std::string::npos) << failed.error().message;
}

}  // namespace
}  // namespace xanim::scenes::check
