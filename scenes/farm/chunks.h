// SPDX-License-Identifier: MIT
//
// Frame chunks: the unit of work a render farm hands to one task. A shot's frames A..B are cut
// into chunks of N consecutive frames, in order; the last chunk ends at B (it is shorter when N
// does not divide the count). Every engine gets the same chunks (`xanim chunks` prints them for
// engines we do not drive ourselves); on Slurm, an array task's id is its chunk's first frame.
//
//   frames 0-47, chunk 8:   [0-7] [8-15] [16-23] [24-31] [32-39] [40-47]
//   frames 3-20, chunk 8:   [3-10] [11-18] [19-20]        (last clamped)
#pragma once

#include <string>
#include <vector>

#include "base/expected.h"
#include "scenes/file/frame_loop.h"

namespace xanim::farm {

using scenes::FrameRange;

// One chunk: frames first..last (inclusive) of a shot, the index-th chunk counting from 0.
struct Chunk {
  long index = 0;
  long first = 0;
  long last = 0;

  long count() const { return last - first + 1; }
  friend bool operator==(const Chunk&, const Chunk&) = default;
};

// `frames` cut into chunks of `chunk_size` frames. Errors (naming the value): a negative first
// frame, an inverted range, chunk_size < 1.
Expected<std::vector<Chunk>> make_chunks(FrameRange frames, long chunk_size);

// The chunk that holds `frame`. Contract: make_chunks(frames, chunk_size) succeeds and `frame`
// is in `frames`.
Chunk chunk_of(FrameRange frames, long chunk_size, long frame);

// "A-B", or "A" for a one-frame chunk: the value of `xanim render --frames`.
std::string frames_argument(const Chunk& chunk);

// `xanim chunks` output: one "A-B" (or "A") per line, in order.
std::string chunks_text(const std::vector<Chunk>& chunks);

// `xanim chunks --json` output, a stable shape for scripts:
//   {"frames": {"first": 0, "last": 47}, "chunk_size": 8, "count": 6,
//    "chunks": [{"index": 0, "first": 0, "last": 7, "frames": "0-7"}, ...]}
// ("frames" of a chunk is frames_argument; keys in this order; two-space indentation.)
std::string chunks_json(FrameRange frames, long chunk_size, const std::vector<Chunk>& chunks);

// A Slurm `--array` value whose task ids are the chunks' first frames: runs of consecutive
// chunks become "first-last:chunk_size" ("0-40:8"; "0-47" when chunk_size is 1), single chunks
// their first frame, runs are joined by ',' ("0,16-32:8"), and "%K" caps the running tasks when
// max_running > 0. Contract: `chunks` is non-empty, sorted by index, from one make_chunks call
// with this chunk_size.
std::string slurm_array_spec(const std::vector<Chunk>& chunks, long chunk_size, long max_running);

}  // namespace xanim::farm
