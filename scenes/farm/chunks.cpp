// SPDX-License-Identifier: MIT
#include "scenes/farm/chunks.h"

#include <cassert>
#include <limits>

#include <nlohmann/json.hpp>

namespace xanim::scenes::farm {

Expected<std::vector<Chunk>> make_chunks(FrameRange frames, long chunk_size) {
  if (frames.first < 0) {
    return unexpected("frames " + std::to_string(frames.first) + "-" + std::to_string(frames.last) +
                          ": frame numbers must be >= 0",
                      ErrorKind::usage);
  }
  if (frames.last < frames.first) {
    return unexpected("frames " + std::to_string(frames.first) + "-" + std::to_string(frames.last) +
                          ": the range is inverted (empty)",
                      ErrorKind::usage);
  }
  if (chunk_size < 1) {
    return unexpected("chunk size " + std::to_string(chunk_size) + ": must be at least 1 frame",
                      ErrorKind::usage);
  }
  std::vector<Chunk> chunks;
  chunks.reserve(static_cast<std::size_t>((frames.last - frames.first) / chunk_size + 1));
  for (long first = frames.first, index = 0;; first += chunk_size, ++index) {
    // Compared before adding so that a range ending near LONG_MAX cannot overflow.
    const long last = frames.last - first < chunk_size ? frames.last : first + chunk_size - 1;
    chunks.push_back({index, first, last});
    if (last == frames.last) break;
  }
  return chunks;
}

Chunk chunk_of(FrameRange frames, long chunk_size, long frame) {
  assert(chunk_size >= 1 && frames.first <= frame && frame <= frames.last);
  const long index = (frame - frames.first) / chunk_size;
  const long first = frames.first + index * chunk_size;
  const long last = frames.last - first < chunk_size ? frames.last : first + chunk_size - 1;
  return {index, first, last};
}

std::string frames_argument(const Chunk& chunk) {
  if (chunk.first == chunk.last) return std::to_string(chunk.first);
  return std::to_string(chunk.first) + "-" + std::to_string(chunk.last);
}

std::string chunks_text(const std::vector<Chunk>& chunks) {
  std::string out;
  for (const Chunk& c : chunks) out += frames_argument(c) + "\n";
  return out;
}

std::string chunks_json(FrameRange frames, long chunk_size, const std::vector<Chunk>& chunks) {
  nlohmann::ordered_json j;
  j["frames"] = {{"first", frames.first}, {"last", frames.last}};
  j["chunk_size"] = chunk_size;
  j["count"] = chunks.size();
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Chunk& c : chunks) {
    list.push_back(
        {{"index", c.index}, {"first", c.first}, {"last", c.last}, {"frames", frames_argument(c)}});
  }
  j["chunks"] = std::move(list);
  return j.dump(2) + "\n";
}

std::string slurm_array_spec(const std::vector<long>& task_ids, long step, long max_running) {
  assert(!task_ids.empty() && step >= 1);
  std::string spec;
  for (std::size_t i = 0; i < task_ids.size();) {
    std::size_t j = i;
    while (j + 1 < task_ids.size() && task_ids[j + 1] == task_ids[j] + step) ++j;
    if (!spec.empty()) spec += ',';
    spec += std::to_string(task_ids[i]);
    if (j > i) {
      spec += '-' + std::to_string(task_ids[j]);
      if (step > 1) spec += ':' + std::to_string(step);
    }
    i = j + 1;
  }
  if (max_running > 0) spec += '%' + std::to_string(max_running);
  return spec;
}

}  // namespace xanim::scenes::farm
