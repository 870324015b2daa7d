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
#include <string_view>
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

// ---- The rules of a set of ranges (issue 27) --------------------------------------------------
// One validator for `xanim split` (--range and --ranges) and the behaviour page's range editor:
// scenes/page/assets/split.js mirrors it rule for rule and message for message, and the cases of
// tests/anim/xfile/split_cases.json run through both (split_test.cpp and the page's browser test).

// An .X name as D3DX's text reader (Wine's d3dxof) takes it: [A-Za-z_][A-Za-z0-9_-]* (ASCII).
// Names the writer could still spell ("1st", "walk.fast") read back as numbers or break there.
bool is_x_name(std::string_view name);
// `name` made an .X name: every other character (a UTF-8 sequence, or an invalid byte, counts
// as one) becomes '_', and a leading digit or '-' gets a '_' before it. "" stays "".
std::string x_name_fix(std::string_view name);

// A range in whole ticks of the source set, as split cuts it (split_model_set rounds seconds
// to ticks first).
struct SplitTicks {
  std::string name;
  double start_ticks = 0;
  double end_ticks = 0;
};

// What the ranges are checked against.
struct SplitRules {
  double ticks_per_second = 4800;  // the source set's, > 0 (only for the seconds in messages)
  double period_ticks = 0;         // the source set's period, ≥ 0
  // Names of the sets the written file keeps besides the new ones (the model's other sets, and
  // the source itself with --keep-source): a new set may not take one.
  std::vector<std::string> kept_names;
  // An empty range (start == end) is a one-pose set of period 0: `xanim split --range P=T:T`
  // asks for one (split_model_set allows it); the page and ranges.json refuse it (a mark made the
  // wrong way round).
  bool allow_empty = false;
};

enum class SplitProblemKind {
  no_ranges,    // none at all
  no_name,      // an empty name
  bad_name,     // not is_x_name (SplitProblem::fix holds x_name_fix)
  name_clash,   // an earlier range has the same name (exactly: D3DX looks sets up by strcmp)
  name_taken,   // a set the file keeps has the name
  reversed,     // end < start
  empty,        // end == start: a set of period 0 (unless SplitRules::allow_empty)
  before_zero,  // start < 0
  past_period,  // end > the source's period
  overlap,      // start < other.end && other.start < end (touching ranges are fine)
};

// "no_ranges", "no_name", …, as the page's JS names them.
std::string_view to_string(SplitProblemKind kind);

struct SplitProblem {
  SplitProblemKind kind = SplitProblemKind::no_ranges;
  std::size_t range = 0;  // index into the ranges (0 for no_ranges)
  std::size_t other = 0;  // name_clash, overlap: the earlier range's index
  std::string message;    // a sentence naming the range(s) by number and name, ticks and seconds
  std::string fix;        // bad_name: x_name_fix(name)
};

// Every problem, in order: no_ranges; then per range i (in order) its name's (no_name or
// bad_name; then name_clash with the first earlier range of that name, else name_taken), its
// times' (reversed or empty; before_zero; past_period), and an overlap with each earlier range.
// Ranges are numbered from 1 in messages ("range 2 'Run'"); seconds are ticks / ticks per
// second written with %g (base/number_text.h), ticks as whole numbers. Empty when the ranges
// can be split as they are.
std::vector<SplitProblem> check_split_ranges(std::span<const SplitTicks> ranges,
                                             const SplitRules& rules);

// Applies split_animation_set (with snap_to_ticks) to model.animation_sets[set_index]: the new
// sets replace it at its place (or follow it when keep_source), their AnimationSetSource copies
// the source's, and the controller is rebuilt (rebuild_controller). Returns the number of sets
// added. The ranges, rounded to whole ticks, must pass check_split_ranges (the kept names: the
// model's other sets, and the source with keep_source; empty ranges, one-pose sets, allowed);
// else the error lists every problem, one per line. The model is unchanged on error.
Expected<std::size_t> split_model_set(Model& model, std::size_t set_index,
                                      std::span<const SplitRange> ranges, bool keep_source = false);

// split_model_set, then save_text_file(model, path); what the file lacks (the writer's
// WarningKind::not_written warnings) is appended to model.warnings. Returns the bytes written.
Expected<std::size_t> split_and_save(Model& model, std::size_t set_index,
                                     std::span<const SplitRange> ranges,
                                     const std::filesystem::path& path, bool keep_source = false);

}  // namespace xanim::anim::xfile
