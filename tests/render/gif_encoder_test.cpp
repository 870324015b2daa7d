// SPDX-License-Identifier: MIT
// GIF previews (render/gif_encoder.h), decoded back with giflib and with ffprobe. Format
// sections cited as "GIF89a <n>" (the GIF89a specification's numbered sections: 18 logical
// screen descriptor, 20 image descriptor, 23 graphic control extension, 26 application
// extension).
#include "render/gif_encoder.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>

#include <filesystem>
#include <fstream>
#include <numeric>

#include <gtest/gtest.h>

#include "movie_test_util.h"

namespace xanim::render {
namespace {
namespace fs = std::filesystem;
using testing::decode_gif;
using testing::TempDir;
using testing::synthetic_frame;

constexpr FrameRate k30{30, 1};

// Writes `count` synthetic frames and returns them.
std::vector<Rgb8Image> write_sequence(const std::string& path, int width, int height, int count,
                                      FrameRate rate, const GifOptions& options = {},
                                      bool few_colours = false, GifStats* stats = nullptr) {
  std::vector<Rgb8Image> frames;
  auto gif = GifEncoder::open(path, width, height, rate, options);
  EXPECT_TRUE(gif) << (gif ? "" : gif.error().message);
  if (!gif) return frames;
  for (int k = 0; k < count; ++k) {
    frames.push_back(synthetic_frame(width, height, k, 2, few_colours));
    auto appended = gif->append(frames.back());
    EXPECT_TRUE(appended) << (appended ? "" : appended.error().message);
  }
  auto closed = gif->close();
  EXPECT_TRUE(closed) << (closed ? "" : closed.error().message);
  if (stats) *stats = gif->stats();
  return frames;
}

std::vector<int> delays(const testing::DecodedGif& gif) {
  std::vector<int> out;
  for (const auto& f : gif.frames) out.push_back(f.delay_cs);
  return out;
}

TEST(GifEncoder, RejectsBadSizesRatesAndOptions) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  const std::string path = dir + "/a.gif";
  auto r = GifEncoder::open(path, 0, 10, k30);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message,
            "cannot write \"" + path + "\": GIF size 0x10 is outside [1, 16384] per side");
  EXPECT_FALSE(GifEncoder::open(path, 10, 0, k30));
  EXPECT_FALSE(GifEncoder::open(path, 16385, 10, k30));
  EXPECT_FALSE(GifEncoder::open(path, 10, 10, FrameRate{0, 1}));
  EXPECT_FALSE(GifEncoder::open(path, 10, 10, FrameRate{-30, 1}));
  EXPECT_FALSE(GifEncoder::open(path, 10, 10, FrameRate{30, 0}));
  GifOptions loop;
  loop.loop_count = 65536;
  EXPECT_FALSE(GifEncoder::open(path, 10, 10, k30, loop));
  GifOptions tolerance;
  tolerance.change_tolerance = -1;
  EXPECT_FALSE(GifEncoder::open(path, 10, 10, k30, tolerance));
  // Nothing was created by the failed opens, not even a temporary.
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(GifEncoder, RejectsUnwritablePaths) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  auto r = GifEncoder::open(dir + "/missing/a.gif", 4, 4, k30);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "cannot write \"" + dir + "/missing/a.gif\": folder \"" + dir +
                                   "/missing\" does not exist");
  std::ofstream(dir + "/file") << "x";
  r = GifEncoder::open(dir + "/file/a.gif", 4, 4, k30);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("is not a folder"), std::string::npos);
  fs::create_directory(dir + "/sub.gif");
  r = GifEncoder::open(dir + "/sub.gif", 4, 4, k30);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("it is a folder"), std::string::npos);
  EXPECT_FALSE(GifEncoder::open("", 4, 4, k30));
}

TEST(GifEncoder, RejectsFramesOfAnotherSizeAndUseAfterClose) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  const std::string path = dir + "/a.gif";
  auto gif = GifEncoder::open(path, 8, 6, k30);
  ASSERT_TRUE(gif);
  auto r = gif->append(synthetic_frame(6, 8, 0));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "cannot write \"" + path + "\": frame 0 is 6x8, the GIF is 8x6");
  Rgb8Image truncated = synthetic_frame(8, 6, 0);
  truncated.rgb.pop_back();
  EXPECT_FALSE(gif->append(truncated));
  ASSERT_TRUE(gif->append(synthetic_frame(8, 6, 0)));
  ASSERT_TRUE(gif->close());
  r = gif->append(synthetic_frame(8, 6, 1));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "GIF: append after close");
  EXPECT_FALSE(gif->close());
  EXPECT_TRUE(fs::exists(path));
}

TEST(GifEncoder, NoFramesOrNoCloseLeavesNoFileAndKeepsAnOldOne) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  const std::string path = dir + "/a.gif";
  {
    auto gif = GifEncoder::open(path, 4, 4, k30);
    ASSERT_TRUE(gif);
    auto r = gif->close();
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message, "cannot write \"" + path + "\": no frames");
  }
  EXPECT_TRUE(fs::is_empty(dir));
  std::ofstream(path) << "old";
  {
    auto gif = GifEncoder::open(path, 4, 4, k30);
    ASSERT_TRUE(gif);
    ASSERT_TRUE(gif->append(synthetic_frame(4, 4, 0)));
    ASSERT_TRUE(gif->append(synthetic_frame(4, 4, 1)));
  }  // destroyed unclosed: abandoned
  std::ifstream in(path);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(GifEncoder, AFullDiskIsAnErrorAndLeavesNoFile) {
  // A file size limit of 4 KiB stands in for a full disk (writes fail with EFBIG). It is set
  // in a child process so the test runner's own files are not limited; the child reports by
  // its exit status: 0 = an error naming the file, 1 = success, 2 = another error.
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  const std::string path = dir + "/a.gif";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    auto gif = GifEncoder::open(path, 256, 192, k30);  // the first frame alone is over 4 KiB
    if (!gif) ::_exit(2);
    Expected<void> result;
    for (int k = 0; k < 10 && result; ++k) result = gif->append(synthetic_frame(256, 192, k, 7));
    if (result) result = gif->close();
    if (result) ::_exit(1);
    ::_exit(result.error().message.rfind("cannot write \"" + path + "\": ", 0) == 0 ? 0 : 2);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(GifEncoder, DelaysAt30FpsAddUpToTheDuration) {
  // GIF89a 23: delays in 1/100 s. Frame k starts at floor(100 k / 30) cs:
  //   k      0  1  2   3   4   5   6   7   8   9  | 10
  //   start  0  3  6  10  13  16  20  23  26  30  | 33
  //   delay  3  3  4   3   3   4   3   3   4   3    -> sum 33 = floor(10 / 30 s) in cs
  const TempDir scratch;
  const std::string path = scratch / "a.gif";
  GifStats stats;
  write_sequence(path, 32, 24, 10, k30, {}, false, &stats);
  std::string error;
  auto gif = decode_gif(path, &error);
  ASSERT_TRUE(gif) << error;
  EXPECT_EQ(gif->version, "GIF89a");
  EXPECT_EQ(delays(*gif), (std::vector<int>{3, 3, 4, 3, 3, 4, 3, 3, 4, 3}));
  EXPECT_EQ(stats.delay_sum_cs, 33);
  EXPECT_EQ(stats.frames_written, 10);
  EXPECT_EQ(stats.frames_dropped, 0);
  EXPECT_EQ(stats.bytes, static_cast<int64_t>(fs::file_size(path)));
}

TEST(GifEncoder, DelaysAtFractionalRatesAddUpToTheDuration) {
  // 30000/1001 fps, 60 frames: 2.002 s -> the delays add up to floor(200.2) = 200 cs, each is
  // floor(100 (k+1) 1001 / 30000) - floor(100 k 1001 / 30000), i.e. 3 or 4.
  struct Case {
    FrameRate rate;
    int frames;
    int sum_cs;
  };
  for (const Case& c :
       {Case{{30000, 1001}, 60, 200}, Case{{24000, 1001}, 48, 200}, Case{{24, 1}, 48, 200},
        Case{{25, 1}, 10, 40}, Case{{25, 2}, 5, 40}, Case{{7, 1}, 7, 100}}) {
    const TempDir scratch;
    const std::string path = scratch / "a.gif";
    write_sequence(path, 16, 12, c.frames, c.rate);
    auto gif = decode_gif(path);
    ASSERT_TRUE(gif);
    const std::vector<int> d = delays(*gif);
    ASSERT_EQ(static_cast<int>(d.size()), c.frames) << c.rate.to_string();
    EXPECT_EQ(std::accumulate(d.begin(), d.end(), 0), c.sum_cs) << c.rate.to_string();
    for (int k = 0; k < c.frames; ++k) {
      EXPECT_EQ(d[k], c.rate.frame_start_ticks(k + 1, 100) - c.rate.frame_start_ticks(k, 100))
          << c.rate.to_string() << " frame " << k;
    }
  }
}

TEST(GifEncoder, AboveFiftyFpsDropsFramesToKeepDelaysPlayable) {
  // 60 fps: frame   0  1  2  3  4  5   6   7   8   9 | 10
  //         start   0  1  3  5  6  8  10  11  13  15 | 16 cs
  // A frame starting less than 2 cs after the last one written is dropped (1, 4, 7); the
  // others show until the next written one: 0 (3 cs), 2 (2), 3 (3), 5 (2), 6 (3), 8 (2), and
  // 9 until 16 cs, 1 cs, raised to the playable 2: the sum is 17 cs, 1 cs over 10/60 s.
  const TempDir scratch;
  const std::string path = scratch / "a.gif";
  GifStats stats;
  write_sequence(path, 16, 12, 10, FrameRate{60, 1}, {}, false, &stats);
  auto gif = decode_gif(path);
  ASSERT_TRUE(gif);
  EXPECT_EQ(delays(*gif), (std::vector<int>{3, 2, 3, 2, 3, 2, 2}));
  EXPECT_EQ(stats.frames_dropped, 3);
  EXPECT_EQ(stats.frames_written, 7);
  EXPECT_EQ(stats.delay_sum_cs, 17);
}

TEST(GifEncoder, LoopsForeverByDefault) {
  // GIF89a 26 (application extension) with Netscape's NETSCAPE2.0 loop sub-block.
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  write_sequence(dir + "/forever.gif", 8, 8, 3, k30);
  GifOptions thrice;
  thrice.loop_count = 3;
  write_sequence(dir + "/thrice.gif", 8, 8, 3, k30, thrice);
  GifOptions once;
  once.loop_count = -1;
  write_sequence(dir + "/once.gif", 8, 8, 3, k30, once);
  EXPECT_EQ(decode_gif(dir + "/forever.gif")->loop_count, 0);
  EXPECT_EQ(decode_gif(dir + "/thrice.gif")->loop_count, 3);
  EXPECT_EQ(decode_gif(dir + "/once.gif")->loop_count, std::nullopt);
}

TEST(GifEncoder, FewColoursComeBackExactlyWithZeroTolerance) {
  const TempDir scratch;
  const std::string path = scratch / "a.gif";
  GifOptions exact;
  exact.change_tolerance = 0;
  const auto source = write_sequence(path, 48, 32, 8, k30, exact, true);
  auto gif = decode_gif(path);
  ASSERT_TRUE(gif);
  ASSERT_EQ(gif->frames.size(), source.size());
  for (size_t k = 0; k < source.size(); ++k) {
    EXPECT_EQ(gif->frames[k].canvas, source[k]) << "frame " << k;
  }
}

TEST(GifEncoder, ToleranceBoundsTheErrorOfKeptPixels) {
  // A flat frame brightening by 1 code per frame: with tolerance 3 it is re-encoded every
  // 4th frame (when 4 codes off), so players show at most 3 codes of lag, and with the
  // exact palette nothing else.
  //   frame      0   1   2   3   4   5   6   7   8
  //   source   100 101 102 103 104 105 106 107 108
  //   shown    100 100 100 100 104 104 104 104 108
  const TempDir scratch;
  const std::string path = scratch / "a.gif";
  auto gif = GifEncoder::open(path, 8, 8, k30);
  ASSERT_TRUE(gif);
  for (int k = 0; k < 9; ++k) {
    Rgb8Image flat;
    flat.width = 8, flat.height = 8;
    flat.rgb.assign(3 * 64, static_cast<uint8_t>(100 + k));
    ASSERT_TRUE(gif->append(flat));
  }
  ASSERT_TRUE(gif->close());
  auto decoded = decode_gif(path);
  ASSERT_TRUE(decoded);
  const int shown[9] = {100, 100, 100, 100, 104, 104, 104, 104, 108};
  for (int k = 0; k < 9; ++k) EXPECT_EQ(decoded->frames[k].canvas.rgb[0], shown[k]) << k;
  EXPECT_EQ(decoded->frames[2].width, 1);  // unchanged: the 1x1 transparent frame
  EXPECT_EQ(decoded->frames[4].width, 8);
  EXPECT_NEAR(gif->stats().mean_abs_error, (0 + 1 + 2 + 3 + 0 + 1 + 2 + 3 + 0) / 9.0, 1e-9);
}

TEST(GifEncoder, ManyColoursStayCloseOnFlatRegions) {
  const TempDir scratch;
  const std::string path = scratch / "a.gif";
  GifStats stats;
  const auto source = write_sequence(path, 96, 64, 12, k30, {}, false, &stats);
  auto gif = decode_gif(path);
  ASSERT_TRUE(gif);
  ASSERT_EQ(gif->frames.size(), source.size());
  double sum = 0.0, worst = 0.0;
  for (size_t k = 0; k < source.size(); ++k) {
    EXPECT_LE(testing::mean_error(source[k], gif->frames[k].canvas, true), 2.0) << k;
    const double error = testing::mean_error(source[k], gif->frames[k].canvas, false);
    EXPECT_LE(error, 4.0) << k;
    sum += error;
    worst = std::max(worst, error);
  }
  // The encoder's own account of its error is what giflib decodes.
  EXPECT_GT(stats.mean_abs_error, 0.0);
  EXPECT_NEAR(stats.mean_abs_error, sum / static_cast<double>(source.size()), 1e-9);
  EXPECT_NEAR(stats.worst_frame_error, worst, 1e-9);
}

TEST(GifEncoder, LaterFramesEncodeOnlyTheChangedRectangle) {
  // GIF89a 20: the square (8 px, at x = 2k, y = 6) moves 2 px right per frame, so frame k > 0
  // covers x in [2(k-1), 2k + 8), y in [6, 14): the old square's left edge and the new right
  // edge; inside, the unchanged pixels are transparent (GIF89a 23).
  const TempDir scratch;
  const std::string path = scratch / "a.gif";
  write_sequence(path, 64, 48, 4, k30, {}, true);
  auto gif = decode_gif(path);
  ASSERT_TRUE(gif);
  ASSERT_EQ(gif->frames.size(), 4u);
  EXPECT_EQ(gif->frames[0].width, 64);
  EXPECT_EQ(gif->frames[0].height, 48);
  for (int k = 1; k < 4; ++k) {
    const auto& f = gif->frames[k];
    EXPECT_EQ(f.left, 2 * (k - 1)) << k;
    EXPECT_EQ(f.top, 6) << k;
    EXPECT_EQ(f.width, 10) << k;
    EXPECT_EQ(f.height, 8) << k;
    EXPECT_GE(f.transparent, 0) << k;
    EXPECT_EQ(f.disposal, 1) << k;  // 1: do not dispose
  }
}

TEST(GifEncoder, AStillSequenceCostsAFewBytesPerFrame) {
  const TempDir scratch;
  const std::string path = scratch / "a.gif";
  auto gif = GifEncoder::open(path, 64, 48, k30);
  ASSERT_TRUE(gif);
  const Rgb8Image still = synthetic_frame(64, 48, 0, 2, true);  // < 256 colours: exact
  ASSERT_TRUE(gif->append(still));
  ASSERT_TRUE(gif->close());
  const auto one = fs::file_size(path);
  gif = GifEncoder::open(path, 64, 48, k30);
  for (int k = 0; k < 31; ++k) ASSERT_TRUE(gif->append(still));
  ASSERT_TRUE(gif->close());
  auto decoded = decode_gif(path);
  ASSERT_TRUE(decoded);
  ASSERT_EQ(decoded->frames.size(), 31u);  // every frame kept, as a 1x1 transparent one
  EXPECT_EQ(decoded->frames[30].width, 1);
  EXPECT_EQ(decoded->frames[30].canvas, still);
  // Each: graphic control extension 8 bytes, image descriptor 10, LZW data 7 (GIF89a 20-23).
  EXPECT_LE(fs::file_size(path), one + 30 * 25);
}

TEST(GifEncoder, NewColoursGetALocalTableWhereTheGlobalOneFails) {
  // Frame 0 is grey only; frame 1 adds a saturated gradient the global table cannot show.
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  Rgb8Image grey;
  grey.width = 64, grey.height = 32;
  grey.rgb.assign(3 * 64 * 32, 128);
  Rgb8Image colour = grey;
  for (int y = 8; y < 24; ++y) {
    for (int x = 0; x < 64; ++x) {
      uint8_t* p = &colour.rgb[3 * (y * 64 + x)];
      p[0] = static_cast<uint8_t>(4 * x), p[1] = static_cast<uint8_t>(255 - 4 * x),
      p[2] = static_cast<uint8_t>(16 * (y - 8));
    }
  }
  double error[2] = {};
  int local[2] = {};
  for (int mode = 0; mode < 2; ++mode) {
    GifOptions options;
    options.palette = mode == 0 ? GifPalette::global : GifPalette::automatic;
    const std::string path = dir + "/" + std::to_string(mode) + ".gif";
    auto gif = GifEncoder::open(path, 64, 32, k30, options);
    ASSERT_TRUE(gif->append(grey));
    ASSERT_TRUE(gif->append(colour));
    ASSERT_TRUE(gif->close());
    local[mode] = gif->stats().local_palettes;
    auto decoded = decode_gif(path);
    ASSERT_TRUE(decoded);
    EXPECT_EQ(decoded->frames[1].local_palette, mode == 1);
    error[mode] = testing::mean_error(colour, decoded->frames[1].canvas, false);
  }
  EXPECT_EQ(local[0], 0);
  EXPECT_EQ(local[1], 1);
  EXPECT_GT(error[0], 20.0);  // every colour maps to the one grey
  EXPECT_LT(error[1], 2.0);   // 1024 colours into 255, over the whole image
}

TEST(GifEncoder, FfprobeReadsTheFramesAndTheDuration) {
  // ffmpeg's own GIF demuxer, independent of giflib: 45 frames at 30 fps = 1.50 s (150 cs).
  const TempDir scratch;
  const std::string path = scratch / "a.gif";
  write_sequence(path, 40, 30, 45, k30);
  int status = 0;
  const std::string out = testing::shell_output(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height:format=duration -of default=nw=1 '" +
          path + "'",
      &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("width=40\n"), std::string::npos) << out;
  EXPECT_NE(out.find("height=30\n"), std::string::npos) << out;
  EXPECT_NE(out.find("nb_read_frames=45\n"), std::string::npos) << out;
  EXPECT_NE(out.find("duration=1.500000\n"), std::string::npos) << out;
}

}  // namespace
}  // namespace xanim::render
