// SPDX-License-Identifier: MIT
//
// Lab 10.2: split one animation set into several named sets by time range, then save.
#pragma once

#include "anim/keyframed_set.h"
#include "anim/xfile/model.h"
#include "base/expected.h"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace xanim::anim::xfile {

// One new set: the source's local time [start_s, end_s] (seconds, 0 ≤ start_s ≤ end_s ≤ the
// source's period).
struct SplitRange {
  std::string name;  // the new set's name: non-empty, unique among the ranges
  double start_s = 0;
  double end_s = 0;
};

struct SplitOptions {
  // Round start and end to whole ticks first, so that every key time of the new sets is a whole
  // number of ticks when the source's are (what an .X file can store).
  bool snap_to_ticks = false;
};

// Each range becomes a new KeyframedAnimationSet with the source's ticks per second, playback and
// every animation (by name, in order). Per animation and channel that has keys in the source:
// the keys strictly inside the range, re-based so the range starts at 0, plus exact keys at 0
// and at end − start sampled from the source (the rotation stored as the conjugate of what
// sample_srt returns, so that sampling gives it back); where the source has keys exactly at the
// end, those are kept instead of the sample, so a step there stays a step. A channel empty in
// the source stays empty.
// So for every t in [0, end − start]: new.sample_srt(t) == source.sample_srt(start + t) (to
// rounding), and the new period is end − start (0 when the source has no keys). Callback keys
// in [start, end) are kept, re-based. Errors: no ranges, an empty or repeated name, a range
// outside [0, period] or with start > end, non-finite values.
Expected<std::vector<std::shared_ptr<KeyframedAnimationSet>>> split_animation_set(
    const KeyframedAnimationSet& source, std::span<const SplitRange> ranges,
    const SplitOptions& options = {});

// Applies split_animation_set (with snap_to_ticks) to model.animation_sets[set_index]: the new
// sets replace it at its place (or follow it when keep_source), their AnimationSetSource copies
// the source's, and the controller is rebuilt (rebuild_controller). Returns the number of sets
// added. The model is unchanged on error.
Expected<std::size_t> split_model_set(Model& model, std::size_t set_index,
                                      std::span<const SplitRange> ranges, bool keep_source = false);

// split_model_set, then save_text_file(model, path); what the file lacks (the writer's
// WarningKind::not_written warnings) is appended to model.warnings. Returns the bytes written.
Expected<std::size_t> split_and_save(Model& model, std::size_t set_index,
                                     std::span<const SplitRange> ranges,
                                     const std::filesystem::path& path, bool keep_source = false);

}  // namespace xanim::anim::xfile
