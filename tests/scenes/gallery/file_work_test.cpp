// SPDX-License-Identifier: MIT
// One file's work (scenes/gallery/file_work.h) against a fake `xanim`: a bash script that, per
// model, prints the info JSON beside it (<model>.info) or fails, and renders as <model>.mode
// says — writes three frames, a movie and a sheet; sleeps; crashes; fails — logging every
// command line to <model>.log.
#include "scenes/gallery/file_work.h"

#include <sys/stat.h>

#include <chrono>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/files.h"

namespace xanim::scenes::gallery {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFakeXanim = R"(#!/bin/bash
verb=$1; file=$2; shift 2
echo "$verb $*" >> "$file.log"
mode=$(cat "$file.mode" 2>/dev/null)
if [ "$verb" = info ]; then
  if [ "$mode" = bad ]; then echo "xanim info: $file:3:1: expected a template" >&2; exit 3; fi
  cat "$file.info"; exit 0
fi
case "$mode" in
  sleep) sleep 30 ;;
  crash) kill -SEGV $$ ;;
  fail) echo "xanim render: frame 0: cannot render" >&2; exit 1 ;;
esac
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift ;;
    --preview) movie=$2; shift ;;
    --contact-sheet) sheet=$2; shift ;;
  esac
  shift
done
dir=$(dirname "$out"); mkdir -p "$dir"
for k in 0000 0001 0002; do echo exr > "$dir/frame.$k.exr"; echo "png $k" > "$dir/frame.$k.png"; done
echo '{"fps": 10}' > "$dir/timeline.json"
echo mp4 > "$movie"; echo sheet > "$sheet"
)";

constexpr const char* kTwoSets =
    R"({"meshes": {"triangles": 12, "total": 1, "skin_weights": 2},
        "animation_sets": [{"name": "Walk"}, {"name": ""}],
        "warnings": [{"kind": "texture", "message": "texture 'a.dds' not found"}]})";

class FileWork : public ::testing::Test {
 protected:
  void SetUp() override {
    fake_ = dir_.write("xanim", kFakeXanim);
    fs::permissions(fake_, fs::perms::owner_all);
    fs::create_directories(dir_.path() / "in");
    model_.source = dir_.path() / "in/m.x";
    model_.name = "in/m.x";
    model_.id = file_id(model_.name);
    dir_.write("in/m.x", "xof 0303txt 0032\n");
    dir_.write("in/m.x.info", kTwoSets);
    settings_.xanim = fake_.string();
    settings_.render_flags = {"--size", "32x18"};
    settings_.threads = 1;
  }
  fs::path out() const { return dir_.path() / "out"; }
  void mode(const std::string& m) { dir_.write("in/m.x.mode", m); }
  std::string log() const { return test_support::read_bytes(dir_ / "in/m.x.log"); }

  test_support::TempDir dir_;
  fs::path fake_;
  GalleryFile model_;
  GallerySettings settings_;
};

TEST_F(FileWork, EverySetGetsAMoviePosterAndSheetAndTheFramesAreRemoved) {
  const FileEntry e = process_file(model_, out(), settings_);
  EXPECT_EQ(e.outcome, Outcome::warnings);  // the loader's warning
  EXPECT_FALSE(e.failure);
  EXPECT_EQ(e.triangles, 12);
  EXPECT_EQ(e.bones, 2);
  ASSERT_EQ(e.sets.size(), 2u);
  EXPECT_EQ(e.sets[0].label, "Walk");
  EXPECT_EQ(e.sets[1].label, "(unnamed)");
  EXPECT_EQ(e.sets[1].set, "(unnamed)");
  EXPECT_EQ(e.sets[0].frames, 3);
  EXPECT_DOUBLE_EQ(e.sets[0].duration_s, 0.3);
  const fs::path set0 = out() / "files" / model_.id / "0";
  EXPECT_EQ(e.sets[0].movie, "files/" + model_.id + "/0/movie.mp4");
  // The poster is the middle frame.
  EXPECT_EQ(test_support::read_bytes(set0 / "poster.png"), "png 0001\n");
  EXPECT_FALSE(fs::exists(set0 / "frames"));
  EXPECT_TRUE(fs::exists(out() / "files" / model_.id / "entry.json"));
  // The flags as given, then the gallery's own; --threads as the settings_ say.
  const std::string frames = (set0 / "frames/frame.####.exr").string();
  EXPECT_NE(log().find("render --size 32x18 --set Walk --out " + frames + " --png --preview " +
                       (set0 / "movie.mp4").string() + " --contact-sheet " +
                       (set0 / "sheet.png").string() + " --threads 1 --quiet"),
            std::string::npos)
      << log();
}

TEST_F(FileWork, SetChoiceDefaultAndNamed) {
  settings_.sets = SetChoice::file_default;
  FileEntry e = process_file(model_, out(), settings_);
  ASSERT_EQ(e.sets.size(), 1u);
  EXPECT_EQ(e.sets[0].label, "(unnamed)");  // the last set plays (SEMANTICS 5.2)
  EXPECT_FALSE(e.sets[0].set);
  EXPECT_EQ(log().find("--set"), std::string::npos);
  settings_.sets = SetChoice::named;
  settings_.set_names = {"Run"};
  e = process_file(model_, out(), settings_);
  EXPECT_EQ(e.outcome, Outcome::skipped);
  ASSERT_TRUE(e.failure);
  EXPECT_EQ(e.failure->kind, "no_set");
  EXPECT_EQ(e.failure->message, "no set of that name (--sets); the file's sets: Walk, (unnamed)");
  // No animation at all: one turntable, without --set.
  dir_.write("in/m.x.info",
             R"({"meshes": {"triangles": 2, "total": 1, "skin_weights": 0},
                "animation_sets": [], "warnings": []})");
  settings_.sets = SetChoice::all;
  e = process_file(model_, out(), settings_);
  EXPECT_EQ(e.outcome, Outcome::ok);
  ASSERT_EQ(e.sets.size(), 1u);
  EXPECT_EQ(e.sets[0].label, "turntable");
}

TEST_F(FileWork, FailuresAreTheEntrysOutcomeWithTheirKind) {
  mode("bad");
  FileEntry e = process_file(model_, out(), settings_);
  EXPECT_EQ(e.outcome, Outcome::failed);
  ASSERT_TRUE(e.failure);
  EXPECT_EQ(e.failure->kind, "input");
  EXPECT_EQ(e.failure->message, "info: " + model_.source.string() + ":3:1: expected a template");
  mode("fail");
  e = process_file(model_, out(), settings_);
  ASSERT_TRUE(e.failure);
  EXPECT_EQ(e.failure->kind, "render");
  EXPECT_EQ(e.failure->message, "Walk: render: frame 0: cannot render");
  ASSERT_EQ(e.sets.size(), 2u);
  EXPECT_TRUE(e.sets[1].failure);
  mode("crash");
  e = process_file(model_, out(), settings_);
  ASSERT_TRUE(e.failure);
  EXPECT_EQ(e.failure->kind, "crashed");
  EXPECT_EQ(e.failure->message, "Walk: render: killed by signal 11");
  dir_.write("in/m.x.info", R"({"meshes": {"triangles": 0, "total": 0, "skin_weights": 0},
                               "animation_sets": [], "warnings": []})");
  mode("");
  fs::remove(dir_ / "in/m.x.log");
  e = process_file(model_, out(), settings_);
  ASSERT_TRUE(e.failure);
  EXPECT_EQ(e.failure->kind, "no_mesh");
  EXPECT_EQ(log().find("render"), std::string::npos) << "nothing to render: no render";
}

TEST_F(FileWork, TheTimeoutStopsTheFilesWholeWork) {
  mode("sleep");
  settings_.file_timeout_s = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  const FileEntry e = process_file(model_, out(), settings_);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 5.0) << "the second set must not get a budget of its own";
  EXPECT_EQ(e.outcome, Outcome::failed);
  ASSERT_TRUE(e.failure);
  EXPECT_EQ(e.failure->kind, "timeout");
  EXPECT_EQ(e.failure->message, "Walk: render: stopped after 1 s (--file-timeout)");
  ASSERT_EQ(e.sets.size(), 2u);
  EXPECT_EQ(e.sets[1].failure->kind, "timeout");
}

TEST_F(FileWork, AnEntryIsReusedOnlyWhileBytesSettingsAndOutputsStand) {
  EXPECT_FALSE(reusable_entry(model_, out(), settings_)) << "nothing done yet";
  const FileEntry done = process_file(model_, out(), settings_);
  auto again = reusable_entry(model_, out(), settings_);
  ASSERT_TRUE(again);
  EXPECT_TRUE(again->reused);
  EXPECT_EQ(entry_json(*again), entry_json(done));
  // --threads is not part of the settings_.
  GallerySettings other = settings_;
  other.threads = 2;
  EXPECT_TRUE(reusable_entry(model_, out(), other));
  other.render_flags.push_back("--spp");
  other.render_flags.push_back("2");
  EXPECT_FALSE(reusable_entry(model_, out(), other)) << "a changed flag";
  other = settings_;
  other.pages = true;
  EXPECT_FALSE(reusable_entry(model_, out(), other)) << "pages asked for";
  dir_.write("in/m.x", "xof 0303txt 0032\n ");
  EXPECT_FALSE(reusable_entry(model_, out(), settings_)) << "changed bytes";
  process_file(model_, out(), settings_);
  ASSERT_TRUE(reusable_entry(model_, out(), settings_));
  fs::remove(out() / "files" / model_.id / "1/poster.png");
  EXPECT_FALSE(reusable_entry(model_, out(), settings_)) << "an output gone";
  // A parse error stands; a timeout is tried again.
  mode("bad");
  process_file(model_, out(), settings_);
  EXPECT_TRUE(reusable_entry(model_, out(), settings_));
  mode("sleep");
  settings_.file_timeout_s = 0.2;
  process_file(model_, out(), settings_);
  EXPECT_FALSE(reusable_entry(model_, out(), settings_));
}

}  // namespace
}  // namespace xanim::scenes::gallery
