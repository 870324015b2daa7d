// SPDX-License-Identifier: MIT
// The files made from a rendered range (scenes/pipeline/job_outputs.h): timeline.json and the
// contact sheet, built from EXRs on disk. The sheets are read back with OpenImageIO, the
// timeline with nlohmann::json (what a script reading it would use).
#include "scenes/pipeline/job_outputs.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "render/image_io.h"
#include "tests/support/files.h"

namespace xanim::scenes::pipeline {
namespace {

namespace fs = std::filesystem;
using xanim::test_support::TempDir;

// Frames 0..count-1 as flat grey 64x36 EXRs under dir/f.####.exr, and their timeline at 10 fps;
// `fired` lists the frames whose advance fired a callback labelled "step".
playback::OutputPattern frames_on_disk(const TempDir& dir, int count, file::Timeline& timeline,
                                       const std::vector<long>& fired = {}) {
  auto pattern = playback::OutputPattern::parse(dir / "f.####.exr");
  EXPECT_TRUE(pattern.has_value());
  timeline.fps = 10.0;
  for (long k = 0; k < count; ++k) {
    render::Framebuffer fb;
    fb.width = 64;
    fb.height = 36;
    fb.rgba.assign(64 * 36, glm::vec4(0.2f, 0.2f, 0.2f, 1.0f));
    EXPECT_TRUE(render::write_exr(pattern->exr_path(k), fb).has_value());
    file::FrameRecord frame;
    frame.frame = k;
    frame.time_s = 0.1 * static_cast<double>(k);
    if (std::find(fired.begin(), fired.end(), k) != fired.end()) {
      frame.callbacks.push_back({0, "Walk", std::string("step"), frame.time_s, frame.time_s});
    }
    timeline.frames.push_back(frame);
  }
  return *pattern;
}

std::array<int, 2> png_size(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return {0, 0};
  return {in->spec().width, in->spec().height};
}

TEST(JobContactSheet, OptionsOutOfRangeAreUsageErrorsAndWriteNothing) {
  TempDir dir;
  file::Timeline timeline;
  const playback::OutputPattern pattern = frames_on_disk(dir, 3, timeline);
  for (const JobSheetOptions& bad : {JobSheetOptions{0, 0}, JobSheetOptions{kMaxSheetTiles + 1, 0},
                                     JobSheetOptions{12, 15}, JobSheetOptions{12, 8193}}) {
    auto r = write_job_contact_sheet(dir / "s.png", pattern, timeline, bad);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().kind, ErrorKind::usage) << r.error().message;
  }
  EXPECT_FALSE(fs::exists(dir / "s.png"));
  // A frame missing on disk: an output error naming it.
  fs::remove(pattern.exr_path(1));
  auto r = write_job_contact_sheet(dir / "s.png", pattern, timeline, {3, 0});
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("f.0001.exr"), std::string::npos) << r.error().message;
  EXPECT_FALSE(fs::exists(dir / "s.png"));
  EXPECT_FALSE(write_job_contact_sheet(dir / "s.png", pattern, file::Timeline{}).has_value());
}

// 30 frames, 12 tiles by default: one label line, small against the tile.
TEST(JobContactSheet, TilesAreLargeAndTheLabelOneSmallLine) {
  TempDir dir;
  file::Timeline timeline;
  const playback::OutputPattern pattern = frames_on_disk(dir, 30, timeline);
  auto layout = write_job_contact_sheet(dir / "s.png", pattern, timeline);
  ASSERT_TRUE(layout.has_value()) << layout.error().message;
  EXPECT_EQ(layout->columns * layout->rows >= 12, true);
  EXPECT_LT((layout->columns - 1) * layout->rows, 12);  // no empty column
  EXPECT_EQ(layout->tile_width, 64);                    // min(320, the frames' width)
  EXPECT_EQ(layout->tile_height, 36);
  // Font max(9, 64 / 28) = 9 px, line 11 px: one line plus half a line of padding.
  EXPECT_EQ(layout->label_height, 11 + 5);
  EXPECT_EQ(png_size(dir / "s.png"), (std::array<int, 2>{layout->width, layout->height}));

  auto wide = write_job_contact_sheet(dir / "w.png", pattern, timeline, {5, 320});
  ASSERT_TRUE(wide.has_value()) << wide.error().message;
  EXPECT_EQ(wide->columns * wide->rows - wide->columns < 5, true);
  EXPECT_EQ(wide->tile_width, 320);
  EXPECT_EQ(wide->tile_height, 180);
  EXPECT_LT(wide->label_height * 6, wide->tile_height);  // the label is small
}

// The callback line appears only when something fired, and then names callbacks fired
// between tiles too (frame 1's step lies between tiles 0 and 2 of a 3-tile sheet of 5 frames).
TEST(JobContactSheet, CallbackLineOnlyWhenSomethingFired) {
  TempDir dir;
  file::Timeline quiet, busy;
  const playback::OutputPattern pattern = frames_on_disk(dir, 5, quiet);
  frames_on_disk(dir, 5, busy, {1});
  auto a = write_job_contact_sheet(dir / "a.png", pattern, quiet, {3, 0});
  auto b = write_job_contact_sheet(dir / "b.png", pattern, busy, {3, 0});
  ASSERT_TRUE(a.has_value() && b.has_value());
  EXPECT_EQ(b->label_height - a->label_height, 11);  // one more 11 px line
}

TEST(JobTimelineFile, WritesTheTimelineJsonBesideTheFrames) {
  TempDir dir;
  file::Timeline timeline;
  const playback::OutputPattern pattern = frames_on_disk(dir, 2, timeline, {1});
  auto path = write_timeline_file(pattern, timeline);
  ASSERT_TRUE(path.has_value()) << path.error().message;
  EXPECT_EQ(*path, dir.path() / "timeline.json");
  std::ifstream in(*path);
  const nlohmann::json json = nlohmann::json::parse(in);
  EXPECT_EQ(json["schema"], "xanim-timeline/1");
  ASSERT_EQ(json["frames"].size(), 2u);
  EXPECT_EQ(json["frames"][1]["callbacks"][0]["label"], "step");
  // Nothing but the frames and the timeline in the folder: no temporary left.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path())) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"f.0000.exr", "f.0001.exr", "timeline.json"}));
  // An unwritable folder: an output error naming the pattern.
  auto bad = playback::OutputPattern::parse("/proc/xanim/f.####.exr");
  ASSERT_TRUE(bad.has_value());
  auto failed = write_timeline_file(*bad, timeline);
  ASSERT_FALSE(failed.has_value());
  EXPECT_EQ(failed.error().kind, ErrorKind::output);
  EXPECT_NE(failed.error().message.find("/proc/xanim/f.####.exr"), std::string::npos);
}

}  // namespace
}  // namespace xanim::scenes::pipeline
