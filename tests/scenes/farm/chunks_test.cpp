// SPDX-License-Identifier: MIT
// Frame chunks (scenes/farm/chunks.h): the cut, the last chunk clamped, `xanim chunks` output
// and Slurm --array values whose task ids are first frames.
#include "scenes/farm/chunks.h"

#include <climits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace xanim::scenes::farm {
namespace {

std::vector<Chunk> cut(long first, long last, long size) {
  auto chunks = make_chunks({first, last}, size);
  EXPECT_TRUE(chunks.has_value()) << (chunks ? "" : chunks.error().message);
  return chunks ? *chunks : std::vector<Chunk>{};
}

TEST(Chunks, RejectsANegativeFirstFrame) {
  auto chunks = make_chunks({-1, 10}, 4);
  ASSERT_FALSE(chunks);
  EXPECT_EQ(chunks.error().message, "frames -1-10: frame numbers must be >= 0");
}

TEST(Chunks, RejectsAnInvertedRange) {
  auto chunks = make_chunks({10, 9}, 4);
  ASSERT_FALSE(chunks);
  EXPECT_EQ(chunks.error().message, "frames 10-9: the range is inverted (empty)");
}

TEST(Chunks, RejectsChunkSizesBelowOne) {
  for (long size : {0L, -1L, LONG_MIN}) {
    auto chunks = make_chunks({0, 9}, size);
    ASSERT_FALSE(chunks) << size;
    EXPECT_EQ(chunks.error().message,
              "chunk size " + std::to_string(size) + ": must be at least 1 frame");
  }
}

// frames 0-47, chunk 8:  [0-7] [8-15] [16-23] [24-31] [32-39] [40-47]
TEST(Chunks, EvenCut) {
  const std::vector<Chunk> chunks = cut(0, 47, 8);
  ASSERT_EQ(chunks.size(), 6u);
  for (long i = 0; i < 6; ++i) EXPECT_EQ(chunks[i], (Chunk{i, 8 * i, 8 * i + 7})) << i;
}

// frames 3-20, chunk 8:  [3-10] [11-18] [19-20]  (the last clamped to 20)
TEST(Chunks, LastChunkIsClamped) {
  EXPECT_EQ(cut(3, 20, 8), (std::vector<Chunk>{{0, 3, 10}, {1, 11, 18}, {2, 19, 20}}));
}

TEST(Chunks, ChunkLargerThanTheRangeIsOneChunk) {
  EXPECT_EQ(cut(5, 9, 100), (std::vector<Chunk>{{0, 5, 9}}));
}

TEST(Chunks, OneFrameRangeAndOneFrameChunks) {
  EXPECT_EQ(cut(7, 7, 8), (std::vector<Chunk>{{0, 7, 7}}));
  EXPECT_EQ(cut(4, 6, 1), (std::vector<Chunk>{{0, 4, 4}, {1, 5, 5}, {2, 6, 6}}));
}

TEST(Chunks, RangeEndingAtTheLargestFrameNumberDoesNotOverflow) {
  EXPECT_EQ(cut(LONG_MAX - 5, LONG_MAX, 4),
            (std::vector<Chunk>{{0, LONG_MAX - 5, LONG_MAX - 2}, {1, LONG_MAX - 1, LONG_MAX}}));
}

TEST(Chunks, ChunkOfAFrameMatchesTheCut) {
  const FrameRange frames{3, 20};
  const std::vector<Chunk> chunks = cut(3, 20, 8);
  for (long f = 3; f <= 20; ++f) {
    const Chunk c = chunk_of(frames, 8, f);
    EXPECT_EQ(c, chunks[static_cast<std::size_t>((f - 3) / 8)]) << f;
    EXPECT_LE(c.first, f);
    EXPECT_GE(c.last, f);
  }
}

TEST(Chunks, FramesArgumentIsWhatRenderTakes) {
  EXPECT_EQ(frames_argument({0, 40, 47}), "40-47");
  EXPECT_EQ(frames_argument({0, 7, 7}), "7");
}

TEST(Chunks, TextIsOneRangePerLine) {
  EXPECT_EQ(chunks_text(cut(3, 20, 8)), "3-10\n11-18\n19-20\n");
  EXPECT_EQ(chunks_text(cut(19, 19, 8)), "19\n");
}

TEST(Chunks, JsonShape) {
  const std::string text = chunks_json({3, 20}, 8, cut(3, 20, 8));
  EXPECT_EQ(text,
            "{\n"
            "  \"frames\": {\n"
            "    \"first\": 3,\n"
            "    \"last\": 20\n"
            "  },\n"
            "  \"chunk_size\": 8,\n"
            "  \"count\": 3,\n"
            "  \"chunks\": [\n"
            "    {\n"
            "      \"index\": 0,\n"
            "      \"first\": 3,\n"
            "      \"last\": 10,\n"
            "      \"frames\": \"3-10\"\n"
            "    },\n"
            "    {\n"
            "      \"index\": 1,\n"
            "      \"first\": 11,\n"
            "      \"last\": 18,\n"
            "      \"frames\": \"11-18\"\n"
            "    },\n"
            "    {\n"
            "      \"index\": 2,\n"
            "      \"first\": 19,\n"
            "      \"last\": 20,\n"
            "      \"frames\": \"19-20\"\n"
            "    }\n"
            "  ]\n"
            "}\n");
  EXPECT_EQ(nlohmann::json::parse(text)["chunks"][2]["frames"], "19-20");
}

std::vector<long> indices(const std::vector<Chunk>& chunks) {
  std::vector<long> ids;
  for (const Chunk& c : chunks) ids.push_back(c.index);
  return ids;
}

// Task ids are chunk indices: a shot of any length needs ids 0 .. chunks - 1 only.
TEST(Chunks, SlurmArrayOfTheWholeShot) {
  EXPECT_EQ(slurm_array_spec(indices(cut(0, 47, 8)), 1, 0), "0-5");
  EXPECT_EQ(slurm_array_spec(indices(cut(0, 47, 8)), 1, 2), "0-5%2");
  EXPECT_EQ(slurm_array_spec(indices(cut(3, 20, 8)), 1, 0), "0-2");  // frames 3, 11, 19
  EXPECT_EQ(slurm_array_spec(indices(cut(5, 9, 100)), 1, 0), "0");
  EXPECT_EQ(slurm_array_spec(indices(cut(0, 2999, 100)), 1, 4), "0-29%4");
}

TEST(Chunks, SlurmArrayOfSomeChunks) {
  EXPECT_EQ(slurm_array_spec({1}, 1, 0), "1");
  EXPECT_EQ(slurm_array_spec({0, 2, 3, 4}, 1, 0), "0,2-4");
  EXPECT_EQ(slurm_array_spec({0, 2, 4}, 1, 3), "0,2,4%3");
}

// The first frames that version 1 farm records used as ids: runs a chunk size apart.
TEST(Chunks, SlurmArrayOfFirstFrames) {
  EXPECT_EQ(slurm_array_spec({0, 8, 16, 24, 32, 40}, 8, 0), "0-40:8");
  EXPECT_EQ(slurm_array_spec({0, 16, 24, 32}, 8, 2), "0,16-32:8%2");
  EXPECT_EQ(slurm_array_spec({8}, 8, 0), "8");
}

}  // namespace
}  // namespace xanim::scenes::farm
