// SPDX-License-Identifier: MIT
// MP4 previews (render/mp4_writer.h), read back with ffprobe and decoded with ffmpeg, as the
// people who play them do. Box names as in ISO/IEC 14496-12 ("ISOBMFF 4.2": moov, mdat).
#include "render/mp4_writer.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "movie_test_util.h"

namespace xanim::render {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;
using testing::shell_output;
using testing::synthetic_frame;

constexpr FrameRate k30{30, 1};

// A rendered-looking frame through the display transform (H.264 4:2:0 halves colour
// resolution, so test pictures are smooth and antialiased, as renders are, not pixel art).
Rgb8Image render_like(int width, int height, int k) {
  return to_display(testing::shaded_frame(width, height, k)).value();
}

Expected<void> write_movie(const std::string& path, int width, int height, int count,
                           FrameRate rate, std::vector<Rgb8Image>* frames = nullptr,
                           const Mp4Options& options = {}) {
  auto mp4 = Mp4Writer::open(path, width, height, rate, options);
  if (!mp4) return unexpected(mp4.error());
  for (int k = 0; k < count; ++k) {
    Rgb8Image frame = render_like(width, height, k);
    if (auto r = mp4->append(frame); !r) return r;
    if (frames) frames->push_back(std::move(frame));
  }
  return mp4->close();
}

// ffprobe's "key=value" lines for the first video stream and the container.
std::string probe(const std::string& path) {
  int status = 0;
  const std::string out = shell_output(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,profile,width,height,pix_fmt,r_frame_rate,avg_frame_rate,"
      "nb_frames,nb_read_frames,duration,color_space:format=duration,format_name "
      "-of default=nw=1 '" +
          path + "'",
      &status);
  EXPECT_EQ(status, 0) << out;
  return out;
}

std::string field(const std::string& probed, const std::string& key) {
  const std::string needle = key + "=";
  size_t at = probed.rfind("\n" + needle);
  at = at == std::string::npos ? (probed.rfind(needle, 0) == 0 ? 0 : std::string::npos) : at + 1;
  if (at == std::string::npos) return "<missing " + key + ">";
  const size_t end = probed.find('\n', at);
  return probed.substr(at + needle.size(), end - at - needle.size());
}

// The top-level box types in file order (ISOBMFF 4.2: 32-bit size, type; size 1 = 64-bit).
std::vector<std::string> top_level_boxes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> types;
  while (true) {
    unsigned char header[8];
    if (!in.read(reinterpret_cast<char*>(header), 8)) break;
    uint64_t size = (uint64_t{header[0]} << 24) | (header[1] << 16) | (header[2] << 8) | header[3];
    types.emplace_back(reinterpret_cast<char*>(header + 4), 4);
    uint64_t consumed = 8;
    if (size == 1) {
      unsigned char big[8];
      if (!in.read(reinterpret_cast<char*>(big), 8)) break;
      size = 0;
      for (unsigned char b : big) size = (size << 8) | b;
      consumed = 16;
    }
    if (size < consumed) break;  // 0 = to the end of the file
    in.seekg(static_cast<std::streamoff>(size - consumed), std::ios::cur);
  }
  return types;
}

// The decoded frames as 8-bit RGB, converted with BT.709 as the file is tagged, and with
// accurate rounding and chroma interpolation as a browser's decoder does (swscale's default
// fast path is off by up to 2 codes on flat colours).
std::vector<Rgb8Image> decode(const std::string& path, int width, int height) {
  int status = 0;
  const std::string bytes = shell_output(
      "ffmpeg -v error -i '" + path +
          "' -vf scale=in_color_matrix=bt709:in_range=tv:flags=accurate_rnd+full_chroma_int"
          " -f rawvideo -pix_fmt rgb24 -",
      &status);
  EXPECT_EQ(status, 0);
  const size_t size = 3 * static_cast<size_t>(width) * height;
  std::vector<Rgb8Image> frames;
  for (size_t at = 0; at + size <= bytes.size(); at += size) {
    Rgb8Image f;
    f.width = width, f.height = height;
    f.rgb.assign(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                 bytes.begin() + static_cast<std::ptrdiff_t>(at + size));
    frames.push_back(std::move(f));
  }
  EXPECT_EQ(bytes.size() % size, 0u);
  return frames;
}

// PSNR over the source's width x height (the decoded frame may be padded wider and taller).
double psnr(const Rgb8Image& source, const Rgb8Image& decoded) {
  double sum = 0.0;
  for (int y = 0; y < source.height; ++y) {
    for (int x = 0; x < source.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        const double d = source.rgb[3 * (static_cast<size_t>(y) * source.width + x) + c] -
                         decoded.rgb[3 * (static_cast<size_t>(y) * decoded.width + x) + c];
        sum += d * d;
      }
    }
  }
  const double mse = sum / (3.0 * source.width * source.height);
  return mse == 0.0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

// Sets PATH for the scope of one test.
class PathOverride {
 public:
  explicit PathOverride(const std::string& path) {
    const char* old = std::getenv("PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
    ::setenv("PATH", path.c_str(), 1);
  }
  ~PathOverride() {
    if (had_) {
      ::setenv("PATH", old_.c_str(), 1);
    } else {
      ::unsetenv("PATH");
    }
  }

 private:
  bool had_ = false;
  std::string old_;
};

void write_script(const std::string& path, const std::string& body) {
  std::ofstream(path) << "#!/bin/sh\n" << body;
  fs::permissions(path, fs::perms::owner_all);
}

TEST(Mp4Writer, RejectsBadSizesRatesAndOptions) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  const std::string path = dir + "/a.mp4";
  auto r = Mp4Writer::open(path, 0, 10, k30);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message,
            "cannot write \"" + path + "\": MP4 size 0x10 is outside [1, 16384] per side");
  EXPECT_FALSE(Mp4Writer::open(path, 10, 16385, k30));
  EXPECT_FALSE(Mp4Writer::open(path, 10, 10, FrameRate{0, 1}));
  EXPECT_FALSE(Mp4Writer::open(path, 10, 10, FrameRate{30, -1001}));
  Mp4Options crf;
  crf.crf = 52;
  EXPECT_FALSE(Mp4Writer::open(path, 10, 10, k30, crf));
  Mp4Options preset;
  preset.preset = "fastest";
  r = Mp4Writer::open(path, 10, 10, k30, preset);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "cannot write \"" + path +
                                   "\": \"fastest\" is no x264 preset (ultrafast ... veryslow)");
  Mp4Options threads;
  threads.threads = -1;
  EXPECT_FALSE(Mp4Writer::open(path, 10, 10, k30, threads));
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Mp4Writer, RejectsUnwritablePaths) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  auto r = Mp4Writer::open(dir + "/missing/a.mp4", 16, 16, k30);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "cannot write \"" + dir + "/missing/a.mp4\": folder \"" + dir +
                                   "/missing\" does not exist");
  fs::create_directory(dir + "/sub.mp4");
  EXPECT_FALSE(Mp4Writer::open(dir + "/sub.mp4", 16, 16, k30));
}

TEST(Mp4Writer, AMissingProgramSaysWhatToInstall) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  const std::string path = dir + "/a.mp4";
  {
    PathOverride empty_path(dir);  // a PATH on which no ffmpeg exists
    auto r = Mp4Writer::open(path, 16, 16, k30);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message,
              "cannot write \"" + path +
                  "\": the encoder program \"ffmpeg\" was not found on PATH; install Debian's "
                  "ffmpeg package (apt-get install ffmpeg), which includes libx264");
  }
  Mp4Options options;
  options.ffmpeg = dir + "/no/ffmpeg";
  auto r = Mp4Writer::open(path, 16, 16, k30, options);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("\"" + dir + "/no/ffmpeg\" was not found; install"),
            std::string::npos)
      << r.error().message;
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Mp4Writer, AnFfmpegWithoutX264SaysWhatToInstall) {
  // An ffmpeg built without libx264 answers "-h encoder=libx264" like this.
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  write_script(dir + "/ffmpeg", "echo \"Codec 'libx264' is not recognized by FFmpeg.\"\n");
  PathOverride path_override(dir);
  auto r = Mp4Writer::open(dir + "/a.mp4", 16, 16, k30);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "cannot write \"" + dir + "/a.mp4\": " + dir +
                                   "/ffmpeg has no libx264 H.264 encoder; install Debian's "
                                   "ffmpeg package (apt-get install ffmpeg), which includes "
                                   "libx264");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(Mp4Writer, AnEncoderThatFailsIsReportedWithItsMessage) {
  // Passes the probe, then fails as an encoder would on a full disk.
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  write_script(dir + "/ffmpeg",
               "for a in \"$@\"; do [ \"$a\" = -h ] && { echo 'Encoder libx264 [fake]'; exit 0; }; "
               "done\necho 'fake: No space left on device' >&2\nexit 1\n");
  std::ofstream(dir + "/a.mp4") << "old";
  Mp4Options options;
  options.ffmpeg = dir + "/ffmpeg";
  auto mp4 = Mp4Writer::open(dir + "/a.mp4", 64, 48, k30, options);
  ASSERT_TRUE(mp4) << mp4.error().message;
  // The failure shows at an append (the socket is closed) or at close, never as a crash.
  Expected<void> result;
  for (int k = 0; k < 20 && result; ++k) result = mp4->append(synthetic_frame(64, 48, k));
  if (result) result = mp4->close();
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find("fake: No space left on device"), std::string::npos)
      << result.error().message;
  EXPECT_NE(result.error().message.find("ffmpeg exit status 1"), std::string::npos)
      << result.error().message;
  // The old file is untouched and no temporary is left.
  std::ifstream in(dir + "/a.mp4");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
}

TEST(Mp4Writer, ZeroFramesWriteNoFile) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  auto mp4 = Mp4Writer::open(dir + "/a.mp4", 16, 16, k30);
  ASSERT_TRUE(mp4) << mp4.error().message;
  auto r = mp4->close();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "cannot write \"" + dir + "/a.mp4\": no frames");
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_FALSE(mp4->close());
}

TEST(Mp4Writer, RejectsFramesOfAnotherSizeAndUseAfterClose) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  auto mp4 = Mp4Writer::open(dir + "/a.mp4", 16, 16, k30);
  ASSERT_TRUE(mp4);
  auto r = mp4->append(synthetic_frame(16, 18, 0));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message,
            "cannot write \"" + dir + "/a.mp4\": frame 0 is 16x18, the movie is 16x16");
  ASSERT_TRUE(mp4->append(synthetic_frame(16, 16, 0)));
  ASSERT_TRUE(mp4->close());
  EXPECT_FALSE(mp4->append(synthetic_frame(16, 16, 1)));
  EXPECT_EQ(mp4->frame_count(), 1);
}

TEST(Mp4Writer, AbandonedWritersLeaveNothing) {
  const TempDir scratch;
  const std::string dir = scratch.path().string();
  {
    auto mp4 = Mp4Writer::open(dir + "/a.mp4", 16, 16, k30);
    ASSERT_TRUE(mp4);
    ASSERT_TRUE(mp4->append(synthetic_frame(16, 16, 0)));
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Mp4Writer, ThirtyFpsMovieReadsBackExactly) {
  const TempDir scratch;
  const std::string path = scratch / "a.mp4";
  std::vector<Rgb8Image> source;
  auto written = write_movie(path, 96, 64, 15, k30, &source);
  ASSERT_TRUE(written) << written.error().message;
  const std::string p = probe(path);
  EXPECT_EQ(field(p, "codec_name"), "h264");
  EXPECT_EQ(field(p, "pix_fmt"), "yuv420p");
  EXPECT_EQ(field(p, "color_space"), "bt709");
  EXPECT_EQ(field(p, "width"), "96");
  EXPECT_EQ(field(p, "height"), "64");
  EXPECT_EQ(field(p, "r_frame_rate"), "30/1");
  EXPECT_EQ(field(p, "avg_frame_rate"), "30/1");
  EXPECT_EQ(field(p, "nb_frames"), "15");
  EXPECT_EQ(field(p, "nb_read_frames"), "15");
  // 15 frames at 30 fps: 0.5 s, to one frame.
  EXPECT_NEAR(std::stod(field(p, "duration")), 0.5, 1.0 / 30.0) << p;
  // +faststart (ISOBMFF 4.2): the movie box precedes the media data.
  const auto boxes = top_level_boxes(path);
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
  const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  ASSERT_NE(moov, boxes.end());
  ASSERT_NE(mdat, boxes.end());
  EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin());
  const auto decoded = decode(path, 96, 64);
  ASSERT_EQ(decoded.size(), source.size());
  for (size_t k = 0; k < source.size(); ++k) {
    EXPECT_GE(psnr(source[k], decoded[k]), 35.0) << "frame " << k;
  }
}

TEST(Mp4Writer, FractionalRatesAreExact) {
  struct Case {
    FrameRate rate;
    const char* text;
  };
  for (const Case& c : {Case{{30000, 1001}, "30000/1001"}, Case{{24000, 1001}, "24000/1001"},
                        Case{{25, 2}, "25/2"}}) {
    const TempDir scratch;
    const std::string path = scratch / "a.mp4";
    std::vector<Rgb8Image> source;
    auto written = write_movie(path, 48, 32, 12, c.rate, &source);
    ASSERT_TRUE(written) << written.error().message;
    const std::string p = probe(path);
    EXPECT_EQ(field(p, "r_frame_rate"), c.text) << p;
    EXPECT_EQ(field(p, "avg_frame_rate"), c.text) << p;
    EXPECT_EQ(field(p, "nb_read_frames"), "12");
    EXPECT_NEAR(std::stod(field(p, "duration")), 12.0 / c.rate.fps(), 1.0 / c.rate.fps()) << p;
    const auto decoded = decode(path, 48, 32);
    ASSERT_EQ(decoded.size(), source.size());
    for (size_t k = 0; k < source.size(); ++k) EXPECT_GE(psnr(source[k], decoded[k]), 35.0);
  }
}

TEST(Mp4Writer, OddSizesArePaddedByRepeatingTheLastColumnAndRow) {
  const TempDir scratch;
  const std::string path = scratch / "a.mp4";
  std::vector<Rgb8Image> source;
  auto mp4 = Mp4Writer::open(path, 33, 17, k30);
  ASSERT_TRUE(mp4);
  EXPECT_EQ(mp4->encoded_width(), 34);
  EXPECT_EQ(mp4->encoded_height(), 18);
  for (int k = 0; k < 6; ++k) {
    source.push_back(render_like(33, 17, k));
    ASSERT_TRUE(mp4->append(source.back()));
  }
  ASSERT_TRUE(mp4->close());
  const std::string p = probe(path);
  EXPECT_EQ(field(p, "width"), "34");
  EXPECT_EQ(field(p, "height"), "18");
  const auto decoded = decode(path, 34, 18);
  ASSERT_EQ(decoded.size(), 6u);
  for (size_t k = 0; k < 6; ++k) {
    EXPECT_GE(psnr(source[k], decoded[k]), 35.0);
    // The padded column repeats column 32, the padded row repeats row 16.
    const Rgb8Image& s = source[k];
    double edge = 0.0;
    for (int y = 0; y < 17; ++y) {
      edge += std::abs(s.rgb[3 * (y * 33 + 32)] - decoded[k].rgb[3 * (y * 34 + 33)]);
    }
    for (int x = 0; x < 33; ++x) {
      edge += std::abs(s.rgb[3 * (16 * 33 + x)] - decoded[k].rgb[3 * (17 * 34 + x)]);
    }
    EXPECT_LE(edge / 50.0, 4.0) << "frame " << k;
  }
}

}  // namespace
}  // namespace xanim::render
