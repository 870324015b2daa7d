// SPDX-License-Identifier: MIT
//
// Frame chunks: the unit of work a render farm hands to one task. A shot's frames A..B are cut
// into chunks of N consecutive frames, in order; the last chunk ends at B (it is shorter when N
// does not divide the count). Every engine gets the same chunks (`xanim chunks` prints them for
// engines we do not drive ourselves); on Slurm, an array task's id is its chunk's index.
//
//   frames 0-47, chunk 8:   [0-7] [8-15] [16-23] [24-31] [32-39] [40-47]
//   frames 3-20, chunk 8:   [3-10] [11-18] [19-20]        (last clamped)
#pragma once

#include <string>
#include <vector>

#include "base/expected.h"
#include "scenes/playback/frame_loop.h"

namespace xanim::scenes::farm {

using scenes::playback::FrameRange;

// One chunk: frames first..last (inclusive) of a shot, the index-th chunk counting from 0.
struct Chunk {
  long index = 0;
  long first = 0;
  long last = 0;

  long count() const { return last - first + 1; }
  friend bool operator==(const Chunk&, const Chunk&) = default;
};

// `frames` cut into chunks of `chunk_size` frames. Usage errors (naming the value): a negative
// first frame, an inverted range, chunk_size < 1.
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

// A Slurm `--array` value for these task ids: runs of ids `step` apart become "a-b" (step 1:
// "0-5") or "a-b:step" ("0-40:8"), single ids stay alone, runs are joined by ',' ("0,2-4"), and
// "%K" caps the running tasks when max_running > 0. Chunk indices use step 1; step is the chunk
// size for the first frames that version 1 farm records used as ids. Contract: `task_ids` is
// non-empty, ascending and unique; step >= 1.
std::string slurm_array_spec(const std::vector<long>& task_ids, long step, long max_running);

}  // namespace xanim::scenes::farm
