// SPDX-License-Identifier: MIT
//
// render/image_compare: reading channels, then the comparison against the installed idiff
// (OpenImageIO 2.4's own program) on the same files, verdict by verdict.
#include "render/image_compare.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <OpenImageIO/imagebuf.h>

#include "tests/support/files.h"

namespace xanim::render {
namespace {

using xanim::test_support::TempDir;

constexpr float kInf = std::numeric_limits<float>::infinity();

// A w×h float EXR with the given channels, every pixel `pixel` except those listed.
std::string write_exr(const TempDir& dir, const std::string& name, int w, int h,
                      const std::vector<std::string>& channels, const std::vector<float>& pixel,
                      const std::vector<std::pair<int, std::vector<float>>>& exceptions = {}) {
  OIIO::ImageSpec spec(w, h, static_cast<int>(channels.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = channels;
  std::vector<float> values;
  for (int i = 0; i < w * h; ++i) values.insert(values.end(), pixel.begin(), pixel.end());
  for (const auto& [index, v] : exceptions) {
    std::copy(v.begin(), v.end(), values.begin() + static_cast<long>(index * channels.size()));
  }
  OIIO::ImageBuf buf(spec, values.data());
  const std::string path = dir / name;
  EXPECT_TRUE(buf.write(path)) << buf.geterror();
  return path;
}

ChannelImage read(const std::string& path, const std::vector<std::string>& channels = {}) {
  auto image = read_channels(path, channels);
  EXPECT_TRUE(image.has_value()) << image.error().message;
  return image ? *image : ChannelImage{};
}

// --- invalid input ---------------------------------------------------------------------------

TEST(ReadChannels, NamesTheFileAndTheMissingChannel) {
  TempDir dir;
  auto missing = read_channels(dir / "nope.exr");
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find(dir / "nope.exr"), std::string::npos);
  dir.write("text.exr", "not an image");
  auto text = read_channels(dir / "text.exr");
  ASSERT_FALSE(text.has_value());
  EXPECT_NE(text.error().message.find(dir / "text.exr"), std::string::npos);
  const std::string rgba = write_exr(dir, "rgba.exr", 2, 2, {"R", "G", "B", "A"}, {1, 2, 3, 4});
  auto z = read_channels(rgba, {"R", "Z"});
  ASSERT_FALSE(z.has_value());
  EXPECT_EQ(z.error().message, rgba + ": no channel 'Z' (the file has R, G, B, A)");
}

TEST(ReadChannels, TakesTheChannelsInTheOrderAsked) {
  TempDir dir;
  const std::string path = write_exr(dir, "a.exr", 3, 2, {"R", "G", "B", "A"}, {1, 2, 3, 4});
  const ChannelImage all = read(path);
  EXPECT_EQ(all.channels, (std::vector<std::string>{"R", "G", "B", "A"}));
  const ChannelImage ab = read(path, {"A", "B"});
  ASSERT_EQ(ab.width, 3);
  ASSERT_EQ(ab.height, 2);
  EXPECT_EQ(ab.at(2, 1, 0), 4.0f);
  EXPECT_EQ(ab.at(2, 1, 1), 3.0f);
}

TEST(CheckComparable, DescribesBothSides) {
  TempDir dir;
  const ChannelImage a = read(write_exr(dir, "a.exr", 4, 4, {"R", "G", "B", "A"}, {0, 0, 0, 0}));
  const ChannelImage b = read(write_exr(dir, "b.exr", 4, 2, {"R", "G", "B", "A"}, {0, 0, 0, 0}));
  const ChannelImage c = read(write_exr(dir, "c.exr", 4, 4, {"R", "G", "B"}, {0, 0, 0}));
  auto size = check_comparable(a, "new.exr", b, "ref.exr");
  ASSERT_FALSE(size.has_value());
  EXPECT_EQ(size.error().message,
            "new.exr is 4x4 with R, G, B, A but the reference ref.exr is 4x2 with R, G, B, A");
  EXPECT_FALSE(check_comparable(a, "new.exr", c, "ref.exr").has_value());
  EXPECT_TRUE(check_comparable(a, "new.exr", a, "ref.exr").has_value());
}

// --- the comparison, analytically -----------------------------------------------------------

// 4×4 RGBA of 1.0 against 1.05 everywhere but one pixel: 15 pixels differ by 0.05 (as floats:
// 1.05f − 1 = 0.04999995).
TEST(CompareImages, CountsPixelsNotValues) {
  TempDir dir;
  const ChannelImage a = read(write_exr(dir, "a.exr", 4, 4, {"R", "G", "B", "A"}, {1, 1, 1, 1}));
  const ChannelImage b = read(write_exr(dir, "b.exr", 4, 4, {"R", "G", "B", "A"},
                                        {1.05f, 1.05f, 1.05f, 1}, {{5, {1, 1, 1, 1}}}));
  CompareThresholds t;
  t.fail = 0.01;
  t.fail_percent = 0;
  const CompareResult r = compare_images(a, b, t);
  EXPECT_EQ(r.failed_pixels, 15);
  EXPECT_EQ(r.warned_pixels, 15);
  EXPECT_NEAR(r.max_error, 0.05, 1e-6);
  EXPECT_EQ(r.max_x, 0);
  EXPECT_EQ(r.max_y, 0);
  EXPECT_EQ(r.max_channel, 0u);
  EXPECT_NEAR(r.failed_percent, 100.0 * 15 / 16, 1e-9);
  EXPECT_NEAR(r.mean_error, 0.05 * 45 / 64, 1e-6);  // 45 of 64 values differ
  EXPECT_EQ(r.verdict, CompareVerdict::fail);
  t.fail_percent = 100;  // within the limits: a warning (idiff's WARNING)
  t.hard_fail = 1;
  EXPECT_EQ(compare_images(a, b, t).verdict, CompareVerdict::warn);
  t.fail_percent = 0;
  t.allow_failures = 15;  // within allow_failures nothing else counts
  EXPECT_EQ(compare_images(a, b, t).verdict, CompareVerdict::pass);
}

TEST(CompareImages, NonFiniteValuesAgreeOnlyWithTheirLike) {
  TempDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Z: +inf background on both sides; pixel 1 is a NaN on both; pixel 2 is finite on one side.
  const ChannelImage a =
      read(write_exr(dir, "a.exr", 4, 1, {"Z"}, {kInf}, {{0, {3}}, {1, {nan}}, {2, {5}}}));
  const ChannelImage b =
      read(write_exr(dir, "b.exr", 4, 1, {"Z"}, {kInf}, {{0, {3}}, {1, {nan}}, {3, {-kInf}}}));
  CompareThresholds t;
  t.fail_percent = 0;
  const CompareResult r = compare_images(a, b, t);
  // Pixel 2 (5 against +inf) and pixel 3 (+inf against −inf) disagree; 0 and 1 agree.
  EXPECT_EQ(r.nonfinite_mismatches, 2);
  EXPECT_EQ(r.failed_pixels, 2);
  EXPECT_EQ(r.max_error, 0.0);  // the only finite pair is equal
  EXPECT_EQ(r.verdict, CompareVerdict::fail);
  t.fail_percent = 50;  // 2 of 4 pixels may fail
  EXPECT_EQ(compare_images(a, b, t).verdict, CompareVerdict::warn);
}

// --- the same verdicts as idiff ---------------------------------------------------------------

int idiff(const std::string& args, const std::string& a, const std::string& b) {
  const int status =
      std::system(("idiff " + args + " '" + a + "' '" + b + "' > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int verdict_code(CompareVerdict v) {
  return v == CompareVerdict::pass ? 0 : v == CompareVerdict::warn ? 1 : 2;
}

TEST(CompareImages, AgreesWithIdiffOnItsThresholds) {
  if (std::system("command -v idiff > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "idiff (openimageio-tools) is not installed";
  }
  TempDir dir;
  // 1.0 against 1.05 in 12 of 16 pixels, 1.2 in one (an outlier), equal in three.
  const std::string pa = write_exr(dir, "a.exr", 4, 4, {"R", "G", "B"}, {1, 1, 1});
  const std::string pb =
      write_exr(dir, "b.exr", 4, 4, {"R", "G", "B"}, {1.05f, 1, 1},
                {{0, {1.2f, 1, 1}}, {1, {1, 1, 1}}, {2, {1, 1, 1}}, {3, {1, 1, 1}}});
  const ChannelImage a = read(pa), b = read(pb);
  struct Row {
    std::string args;
    CompareThresholds t;
  };
  std::vector<Row> rows;
  auto row = [&](std::string args, auto&& set) {
    CompareThresholds t;
    // idiff's defaults, which the args below then change.
    t.fail = 1e-6;
    t.fail_percent = 0;
    t.hard_fail = std::numeric_limits<double>::infinity();
    t.warn = 1e-6;
    t.warn_percent = 0;
    set(t);
    rows.push_back({std::move(args), t});
  };
  row("", [](CompareThresholds&) {});
  row("-fail 0.3", [](CompareThresholds& t) { t.fail = 0.3; });
  row("-fail 0.3 -warn 0.3", [](CompareThresholds& t) { t.fail = t.warn = 0.3; });
  row("-fail 0.01 -failpercent 81", [](CompareThresholds& t) {
    t.fail = 0.01;
    t.fail_percent = 81;
  });
  row("-fail 0.01 -failpercent 80", [](CompareThresholds& t) {
    t.fail = 0.01;
    t.fail_percent = 80;
  });
  row("-fail 0.01 -failpercent 100 -hardfail 0.1", [](CompareThresholds& t) {
    t.fail = 0.01;
    t.fail_percent = 100;
    t.hard_fail = 0.1;
  });
  row("-fail 0.01 -failpercent 100 -hardfail 0.3", [](CompareThresholds& t) {
    t.fail = 0.01;
    t.fail_percent = 100;
    t.hard_fail = 0.3;
  });
  row("-fail 0.01 -allowfailures 13 -hardfail 0.1", [](CompareThresholds& t) {
    t.fail = 0.01;
    t.allow_failures = 13;
    t.hard_fail = 0.1;
  });
  row("-fail 0.01 -allowfailures 12", [](CompareThresholds& t) {
    t.fail = 0.01;
    t.allow_failures = 12;
  });
  // Relative: 0.05 is 4.9 % of the mean 1.025 and 0.2 is 18 % of 1.1.
  row("-fail 0.01 -failrelative 0.0485", [](CompareThresholds& t) {
    t.fail = 0.01;
    t.fail_relative = 0.0485;
  });
  row("-fail 0.01 -failrelative 0.049 -warn 1", [](CompareThresholds& t) {
    t.fail = 0.01;
    t.fail_relative = 0.049;
    t.warn = 1;
  });
  row("-fail 0.01 -failrelative 0.2 -warn 1", [](CompareThresholds& t) {
    t.fail = 0.01;
    t.fail_relative = 0.2;
    t.warn = 1;
  });
  row("-fail 1 -warn 0.01", [](CompareThresholds& t) {  // no failing pixel: no warning
    t.fail = 1;
    t.warn = 0.01;
  });
  row("-fail 0.01 -failpercent 100 -warn 0.01 -warnpercent 81", [](CompareThresholds& t) {
    t.fail = 0.01;
    t.fail_percent = 100;
    t.warn = 0.01;
    t.warn_percent = 81;
  });
  row("-fail 0.01 -failpercent 100 -warn 0.01 -warnpercent 100 -hardwarn 0.1",
      [](CompareThresholds& t) {
        t.fail = 0.01;
        t.fail_percent = 100;
        t.warn = 0.01;
        t.warn_percent = 100;
        t.hard_warn = 0.1;
      });
  row("-fail 0.01 -failpercent 100 -warn 0.01 -warnpercent 100 -hardwarn 0.3",
      [](CompareThresholds& t) {
        t.fail = 0.01;
        t.fail_percent = 100;
        t.warn = 0.01;
        t.warn_percent = 100;
        t.hard_warn = 0.3;
      });
  for (const Row& r : rows) {
    EXPECT_EQ(verdict_code(compare_images(a, b, r.t).verdict), idiff(r.args, pa, pb))
        << "idiff " << r.args;
  }
}

// --- report pictures -------------------------------------------------------------------------

TEST(ReportPictures, AreOpaquePngsOfTheImageSize) {
  TempDir dir;
  const ChannelImage a =
      read(write_exr(dir, "a.exr", 5, 3, {"R", "G", "B", "A"}, {0.5, 0, 0, 0.5}));
  const ChannelImage b = read(write_exr(dir, "b.exr", 5, 3, {"R", "G", "B", "A"}, {0.5, 0, 0, 1}));
  const ChannelImage z = read(write_exr(dir, "z.exr", 5, 3, {"Z"}, {kInf}, {{0, {2}}, {1, {4}}}));
  ASSERT_TRUE(write_display_png(dir / "a.png", a).has_value());
  ASSERT_TRUE(write_display_png(dir / "z.png", z).has_value());
  ASSERT_TRUE(write_diff_png(dir / "d.png", a, b).has_value());
  for (const char* name : {"a.png", "z.png", "d.png"}) {
    OIIO::ImageBuf png(dir / name);
    ASSERT_TRUE(png.read()) << name << ": " << png.geterror();
    EXPECT_EQ(png.spec().width, 5) << name;
    EXPECT_EQ(png.spec().height, 3) << name;
    EXPECT_EQ(png.spec().nchannels, 3) << name;
  }
  // The diff shows alpha's 0.5 × 16, clamped: white.
  OIIO::ImageBuf d(dir / "d.png");
  float px[3];
  d.getpixel(2, 1, px, 3);
  EXPECT_FLOAT_EQ(px[0], 1.0f);
  EXPECT_FALSE(write_display_png("/nonexistent-dir/a.png", a).has_value());
}

}  // namespace
}  // namespace xanim::render
