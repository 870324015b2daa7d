// SPDX-License-Identifier: MIT
// The preview fan-out (render/preview_writer.h): one display transform, every file.
#include "render/preview_writer.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "movie_test_util.h"

namespace xanim::render {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;

// A 32x24 frame: transparent left half (the background shows), an opaque white Lambertian at
// key radiance 1 on the right, moving down one row per frame.
Framebuffer frame(int k) {
  Framebuffer fb;
  fb.width = 32, fb.height = 24;
  fb.rgba.assign(32 * 24, glm::vec4(0.0f));
  for (int y = 0; y < 24; ++y) {
    for (int x = 16; x < 32; ++x) {
      if (y >= k && y < k + 8) fb.rgba[y * 32 + x] = glm::vec4(1.0f);
    }
  }
  return fb;
}

TEST(PreviewWriter, RejectsUnknownExtensionsRepeatsAndNoFiles) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  auto r = PreviewWriter::open({dir + "/a.avi"}, 32, 24, {30, 1});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message,
            "preview \"" + dir + "/a.avi\": the extension picks the format, .gif or .mp4");
  r = PreviewWriter::open({dir + "/a.gif", dir + "/./a.gif"}, 32, 24, {30, 1});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "preview \"" + dir + "/./a.gif\" is given twice");
  EXPECT_FALSE(PreviewWriter::open({}, 32, 24, {30, 1}));
  // A failure of the second file removes the first one's temporary.
  EXPECT_FALSE(PreviewWriter::open({dir + "/a.gif", dir + "/missing/a.mp4"}, 32, 24, {30, 1}));
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_TRUE(is_preview_path("x/A.GIF"));
  EXPECT_FALSE(is_preview_path("x/a.exr"));
}

TEST(PreviewWriter, FeedsTheSameDisplayFramesToEveryFile) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  auto preview = PreviewWriter::open({dir + "/a.gif", dir + "/a.mp4"}, 32, 24, {30, 1});
  ASSERT_TRUE(preview) << preview.error().message;
  Framebuffer wrong = frame(0);
  wrong.height = 12;
  EXPECT_FALSE(preview->append(wrong));
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(preview->append(frame(k)));
  ASSERT_TRUE(preview->close());
  EXPECT_EQ(preview->frame_count(), 6);
  ASSERT_NE(preview->gif_stats(), nullptr);
  EXPECT_EQ(preview->gif_stats()->frames_written, 6);
  auto gif = testing::decode_gif(dir + "/a.gif");
  ASSERT_TRUE(gif);
  ASSERT_EQ(gif->frames.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    const auto expected = to_display(frame(k));
    ASSERT_TRUE(expected);
    // Two colours: the GIF holds them exactly; background 128, white at key 1 is 225.
    EXPECT_EQ(gif->frames[k].canvas, *expected) << k;
  }
  EXPECT_EQ(gif->frames[5].canvas.rgb[0], 128);
  EXPECT_EQ(gif->frames[5].canvas.rgb[3 * (5 * 32 + 20)], 225);
  const std::string probed = testing::shell_output(
      "ffprobe -v error -count_frames -show_entries stream=nb_read_frames -of default=nw=1 '" +
      dir + "/a.mp4'");
  EXPECT_EQ(probed, "nb_read_frames=6\n");
}

}  // namespace
}  // namespace xanim::render
