// SPDX-License-Identifier: MIT
// Whether a frame's EXR on disk is whole and a given job's (render/exr_check.h): what is
// missing, what is not an EXR, EXRs cut short or corrupted at every kind of place in both
// depths, and frames of another job (size, every attribute type, absent and present, paths).
#include "render/exr_check.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "render/image_io.h"
#include "tests/support/files.h"

namespace xanim::render {
namespace {

namespace fs = std::filesystem;
using test_support::TempDir;

constexpr ExrCheckDepth kDepths[] = {ExrCheckDepth::structure, ExrCheckDepth::full};

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// A frame as the renderer writes it: varied pixels (so compression cannot shrink them away and
// a cut always cuts pixel data), a depth AOV, and the attributes of a job.
void write_frame(const std::string& path, int width, int height, const Metadata& metadata,
                 ExrCompression compression = ExrCompression::zip) {
  Framebuffer fb;
  fb.width = width;
  fb.height = height;
  for (int i = 0; i < width * height; ++i) {
    const float v = static_cast<float>((i * 7919) % 97) / 97.0f;
    fb.rgba.emplace_back(v, 1.0f - v, v * v, 1.0f);
    fb.depth.push_back(1.0f + v);
  }
  ExrOptions options;
  options.compression = compression;
  options.metadata = metadata;
  ASSERT_TRUE(write_exr(path, fb, options));
}

const Metadata kJob = {{"xanim:frame", 7},
                       {"xanim:fps", 30000.0 / 1001.0},
                       {"xanim:model", std::string("m.x")},
                       {"xanim:spp", 16}};

ExrIdentity job_identity() {
  return {32,
          24,
          {{"xanim:frame", 7},
           {"xanim:fps", 30000.0 / 1001.0},
           {"xanim:model", std::string("m.x"), true},
           {"xanim:scene", std::nullopt},
           {"xanim:spp", 16}}};
}

TEST(CheckExrFile, MissingFile) {
  TempDir dir;
  for (ExrCheckDepth depth : kDepths) {
    const ExrFileCheck c = check_exr_file(dir / "f.0003.exr", depth);
    EXPECT_EQ(c.state, ExrFileState::missing);
    EXPECT_EQ(c.problem, "");
  }
}

TEST(CheckExrFile, NotAnExrIsDamaged) {
  TempDir dir;
  fs::create_directory(dir / "folder.exr");
  write_bytes(dir / "empty.exr", "");
  write_bytes(dir / "text.exr", "this is not an image\n");
  for (ExrCheckDepth depth : kDepths) {
    const ExrFileCheck folder = check_exr_file(dir / "folder.exr", depth);
    EXPECT_EQ(folder.state, ExrFileState::damaged);
    EXPECT_EQ(folder.problem, "not a regular file");
    for (const char* name : {"empty.exr", "text.exr"}) {
      const ExrFileCheck c = check_exr_file(dir / name, depth);
      EXPECT_EQ(c.state, ExrFileState::damaged) << name;
      EXPECT_FALSE(c.problem.empty()) << name;
    }
  }
}

TEST(CheckExrFile, WholeFrameOfTheJobIsComplete) {
  TempDir dir;
  const std::string path = dir / "f.exr";
  write_frame(path, 32, 24, kJob);
  const ExrIdentity identity = job_identity();
  for (ExrCheckDepth depth : kDepths) {
    EXPECT_EQ(check_exr_file(path, depth).state, ExrFileState::complete);
    const ExrFileCheck c = check_exr_file(path, depth, &identity);
    EXPECT_EQ(c.state, ExrFileState::complete) << c.problem;
  }
}

// Cut after the magic number, inside the header, inside the offset table, in the middle of the
// pixel data and one byte before the end: every cut is found, in both depths, whatever the
// compression (zip: 16 lines a block, piz: 32, none: 1).
TEST(CheckExrFile, TruncatedFrameIsDamagedWhereverItIsCut) {
  TempDir dir;
  for (ExrCompression compression :
       {ExrCompression::zip, ExrCompression::piz, ExrCompression::none}) {
    const std::string whole = dir / "whole.exr";
    write_frame(whole, 160, 90, kJob, compression);
    const std::string bytes = bytes_of(whole);
    ASSERT_GT(bytes.size(), 2000u);
    for (std::size_t size :
         {std::size_t{4}, std::size_t{100}, std::size_t{400}, bytes.size() / 2, bytes.size() - 1}) {
      const std::string cut = dir / ("cut" + std::to_string(size) + ".exr");
      write_bytes(cut, bytes.substr(0, size));
      for (ExrCheckDepth depth : kDepths) {
        const ExrFileCheck c = check_exr_file(cut, depth);
        EXPECT_EQ(c.state, ExrFileState::damaged)
            << exr_compression_name(compression) << ": " << size << " of " << bytes.size()
            << " bytes, depth " << static_cast<int>(depth);
        EXPECT_FALSE(c.problem.empty());
      }
    }
  }
}

// Garbage in the middle of the compressed pixel data: only a full read decodes it. This is the
// price of a resume's structure check (a file cut short is the damage that happens: interrupted
// copies, full disks; a flipped block in the middle is a disk fault).
TEST(CheckExrFile, CorruptDataInTheMiddleIsFoundByAFullRead) {
  TempDir dir;
  const std::string path = dir / "f.exr";
  write_frame(path, 64, 256, kJob);  // zip: 16 blocks of 16 lines
  std::string bytes = bytes_of(path);
  for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i) bytes[i] = '\xff';
  write_bytes(path, bytes);
  const ExrFileCheck full = check_exr_file(path, ExrCheckDepth::full);
  EXPECT_EQ(full.state, ExrFileState::damaged);
  EXPECT_FALSE(full.problem.empty());
  EXPECT_EQ(check_exr_file(path, ExrCheckDepth::structure).state, ExrFileState::complete);
}

// Whole frames of other jobs: each difference is named, with both values.
TEST(CheckExrFile, FrameOfAnotherJobNamesTheDifference) {
  TempDir dir;
  const ExrIdentity identity = job_identity();
  auto problem_with = [&](int width, int height, const Metadata& metadata) {
    const std::string path = dir / "f.exr";
    write_frame(path, width, height, metadata);
    ExrFileCheck c = check_exr_file(path, ExrCheckDepth::structure, &identity);
    EXPECT_EQ(c.state, c.problem.empty() ? ExrFileState::complete : ExrFileState::other_job);
    return c.problem;
  };
  auto edited = [](const std::string& key, std::optional<MetadataValue> value) {
    Metadata m;
    for (const auto& entry : kJob) {
      if (entry.first != key) m.push_back(entry);
    }
    if (value) m.emplace_back(key, *value);
    return m;
  };
  EXPECT_EQ(problem_with(64, 48, kJob), "it is 64x48, this job's frames are 32x24");
  EXPECT_EQ(problem_with(32, 24, edited("xanim:spp", 4)), "xanim:spp is 4 there, 16 in this job");
  EXPECT_EQ(problem_with(32, 24, edited("xanim:fps", 30.0)),
            "xanim:fps is 30 there, 29.97002997002997 in this job");
  EXPECT_EQ(problem_with(32, 24, edited("xanim:frame", std::nullopt)),
            "it has no xanim:frame, this job's is 7");
  EXPECT_EQ(problem_with(32, 24, edited("xanim:scene", std::string("s.json"))),
            "it has xanim:scene \"s.json\", this job has none");
  EXPECT_EQ(problem_with(32, 24, edited("xanim:spp", std::string("16"))),
            "xanim:spp is of type string there, not int");
  EXPECT_EQ(problem_with(32, 24, edited("xanim:model", std::string("other.x"))),
            "xanim:model is \"other.x\" there, \"m.x\" in this job");
  // A frame written by another program: no xanim attributes at all.
  EXPECT_EQ(problem_with(32, 24, {}), "it has no xanim:frame, this job's is 7");
}

// A path attribute matches when both spellings name the same existing file, and only then.
TEST(CheckExrFile, PathsMatchTheSameFileSpelledDifferently) {
  TempDir dir;
  write_bytes(dir / "m.x", "xof 0303txt 0032\n");
  write_bytes(dir / "n.x", "xof 0303txt 0032\n");
  const std::string path = dir / "f.exr";
  write_frame(path, 32, 24, {{"xanim:model", (fs::path(dir.path()) / "." / "m.x").string()}});
  ExrIdentity identity{32, 24, {{"xanim:model", dir / "m.x", true}}};
  EXPECT_EQ(check_exr_file(path, ExrCheckDepth::structure, &identity).state,
            ExrFileState::complete);
  identity.attributes[0].is_path = false;
  EXPECT_EQ(check_exr_file(path, ExrCheckDepth::structure, &identity).state,
            ExrFileState::other_job);
  identity.attributes[0] = {"xanim:model", dir / "n.x", true};
  EXPECT_EQ(check_exr_file(path, ExrCheckDepth::structure, &identity).state,
            ExrFileState::other_job);
}

TEST(CheckExrFile, StateNames) {
  EXPECT_STREQ(to_string(ExrFileState::complete), "complete");
  EXPECT_STREQ(to_string(ExrFileState::missing), "missing");
  EXPECT_STREQ(to_string(ExrFileState::damaged), "damaged");
  EXPECT_STREQ(to_string(ExrFileState::other_job), "another job's");
}

}  // namespace
}  // namespace xanim::render
