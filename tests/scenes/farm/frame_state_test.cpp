// SPDX-License-Identifier: MIT
// Complete frames (scenes/farm/frame_state.h): what is missing, what is not an EXR, EXRs cut
// short at every kind of place, in both check modes, and frames of another job.
#include "scenes/farm/frame_state.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "farm_test_util.h"

namespace xanim::scenes::farm {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

TEST(CheckFrame, MissingFile) {
  TempDir dir;
  const FrameCheck c = check_frame(3, (dir.path() / "f.0003.exr").string());
  EXPECT_EQ(c.state, FrameState::missing);
  EXPECT_EQ(c.frame, 3);
  EXPECT_EQ(c.path, (dir.path() / "f.0003.exr").string());
  EXPECT_EQ(c.problem, "");
}

TEST(CheckFrame, NotAnExr) {
  TempDir dir;
  fs::create_directory(dir.path() / "folder.exr");
  test::write_file(dir.path() / "empty.exr", "");
  test::write_file(dir.path() / "text.exr", "this is not an image\n");
  for (ExrCheck mode : {ExrCheck::full, ExrCheck::structure}) {
    const FrameCheck folder = check_frame(0, (dir.path() / "folder.exr").string(), mode);
    EXPECT_EQ(folder.state, FrameState::incomplete);
    EXPECT_EQ(folder.problem, "not a regular file");
    for (const char* name : {"empty.exr", "text.exr"}) {
      const FrameCheck c = check_frame(0, (dir.path() / name).string(), mode);
      EXPECT_EQ(c.state, FrameState::incomplete) << name;
      EXPECT_FALSE(c.problem.empty()) << name;
    }
  }
}

TEST(CheckFrame, CompleteExr) {
  TempDir dir;
  const std::string path = (dir.path() / "f.exr").string();
  test::write_test_exr(path, 160, 90, 1);
  for (ExrCheck mode : {ExrCheck::full, ExrCheck::structure}) {
    const FrameCheck c = check_frame(0, path, mode);
    EXPECT_EQ(c.state, FrameState::complete) << c.problem;
  }
}

// Cut after the magic number, inside the header, inside the offset table, in the middle of the
// pixel data and one byte before the end: every cut is found, in both modes.
TEST(CheckFrame, TruncatedExrIsIncompleteWhereverItIsCut) {
  TempDir dir;
  const std::string whole = (dir.path() / "whole.exr").string();
  test::write_test_exr(whole, 160, 90, 2);
  const std::string bytes = test::read_file(whole);
  ASSERT_GT(bytes.size(), 2000u);
  for (std::size_t size :
       {std::size_t{4}, std::size_t{100}, std::size_t{400}, bytes.size() / 2, bytes.size() - 1}) {
    const std::string cut = (dir.path() / ("cut" + std::to_string(size) + ".exr")).string();
    test::write_file(cut, bytes.substr(0, size));
    for (ExrCheck mode : {ExrCheck::full, ExrCheck::structure}) {
      const FrameCheck c = check_frame(0, cut, mode);
      EXPECT_EQ(c.state, FrameState::incomplete)
          << size << " of " << bytes.size() << " bytes, mode " << static_cast<int>(mode);
      EXPECT_FALSE(c.problem.empty());
    }
  }
}

// With the job's identity, the file must also be this frame's: xanim:frame is added to it.
TEST(CheckFrame, FrameOfAnotherJobOrAnotherFrame) {
  TempDir dir;
  const std::string path = (dir.path() / "f.exr").string();
  test::write_test_exr(path, 16, 8, 1, {{"xanim:frame", 7}, {"xanim:spp", 4}});
  const render::ExrIdentity job{16, 8, {{"xanim:spp", 4}}};
  EXPECT_EQ(check_frame(7, path, ExrCheck::full, &job).state, FrameState::complete);
  const FrameCheck other_frame = check_frame(8, path, ExrCheck::full, &job);
  EXPECT_EQ(other_frame.state, FrameState::other_job);
  EXPECT_EQ(other_frame.problem, "xanim:frame is 7 there, 8 in this job");
  const render::ExrIdentity other_spp{16, 8, {{"xanim:spp", 16}}};
  const FrameCheck other = check_frame(7, path, ExrCheck::structure, &other_spp);
  EXPECT_EQ(other.state, FrameState::other_job);
  EXPECT_EQ(other.problem, "xanim:spp is 4 there, 16 in this job");
  EXPECT_EQ(other.frame, 7);
  EXPECT_EQ(other.path, path);
}

TEST(CheckFrame, StateNames) {
  EXPECT_STREQ(to_string(FrameState::complete), "complete");
  EXPECT_STREQ(to_string(FrameState::missing), "missing");
  EXPECT_STREQ(to_string(FrameState::incomplete), "incomplete");
  EXPECT_STREQ(to_string(FrameState::other_job), "another job's");
}

}  // namespace
}  // namespace xanim::scenes::farm
