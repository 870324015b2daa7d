// SPDX-License-Identifier: MIT
#include "anim/xfile/split.h"

#include "anim/xfile/loader.h"
#include "anim/xfile/writer.h"
#include "base/number_text.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <set>

namespace xanim::anim::xfile {

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// The keys of [start, end] re-based to 0. The start gets the sampled value (a step exactly at
// the start resolves to its later key, which is also where the source goes on from). The end keeps
// the source's own keys at exactly that time, so that a step there stays a step (the source
// approaches the earlier key and is sampled at the later one); without such keys it gets the
// sampled value.
template <class Key>
std::vector<Key> slice(std::span<const Key> keys, double start_ticks, double end_ticks,
                       const Key& at_start, const Key& at_end) {
  std::vector<Key> out;
  if (keys.empty()) return out;
  out.push_back(at_start);
  if (end_ticks <= start_ticks) return out;
  bool end_key = false;
  for (const Key& k : keys) {
    if (k.time_ticks > start_ticks && k.time_ticks <= end_ticks) {
      Key r = k;
      r.time_ticks = k.time_ticks == end_ticks ? at_end.time_ticks : k.time_ticks - start_ticks;
      end_key = end_key || k.time_ticks == end_ticks;
      out.push_back(r);
    }
  }
  if (!end_key) out.push_back(at_end);
  return out;
}

bool ascii_letter(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
}

bool ascii_digit(char c) {
  return c >= '0' && c <= '9';
}

// The byte length of the UTF-8 sequence at text[at], or 1 for a byte that starts none.
std::size_t utf8_length(std::string_view text, std::size_t at) {
  const auto lead = static_cast<unsigned char>(text[at]);
  const std::size_t n = lead >= 0xF0 && lead <= 0xF4   ? 4
                        : lead >= 0xE0 && lead <= 0xEF ? 3
                        : lead >= 0xC2 && lead <= 0xDF ? 2
                                                       : 1;
  if (at + n > text.size()) return 1;
  for (std::size_t i = 1; i < n; ++i) {
    if ((static_cast<unsigned char>(text[at + i]) & 0xC0) != 0x80) return 1;
  }
  return n;
}

// Whole numbers of ticks as integers ("45"), as the page's String() writes them.
std::string ticks_text(double ticks) {
  if (ticks == std::floor(ticks) && std::fabs(ticks) < 1e15) {
    return std::to_string(static_cast<long long>(ticks));
  }
  return fmt(ticks);
}

// "45 ticks (1.5 s)"
std::string when(double ticks, double ticks_per_second) {
  return ticks_text(ticks) + " ticks (" + format_g(ticks / ticks_per_second) + " s)";
}

// "range 2 'Run'", "range 2" for a range without a name.
std::string range_label(std::span<const SplitTicks> ranges, std::size_t i) {
  std::string label = "range " + std::to_string(i + 1);
  if (!ranges[i].name.empty()) label += " '" + ranges[i].name + "'";
  return label;
}

}  // namespace

bool is_x_name(std::string_view name) {
  if (name.empty() || !(ascii_letter(name[0]) || name[0] == '_')) return false;
  for (const char c : name) {
    if (!(ascii_letter(c) || ascii_digit(c) || c == '_' || c == '-')) return false;
  }
  return true;
}

std::string x_name_fix(std::string_view name) {
  std::string out;
  for (std::size_t at = 0; at < name.size();) {
    const char c = name[at];
    if (ascii_letter(c) || ascii_digit(c) || c == '_' || c == '-') {
      out += c;
      ++at;
    } else {
      out += '_';
      at += utf8_length(name, at);
    }
  }
  if (!out.empty() && (ascii_digit(out[0]) || out[0] == '-')) out.insert(0, 1, '_');
  return out;
}

std::string_view to_string(SplitProblemKind kind) {
  switch (kind) {
    case SplitProblemKind::no_ranges:
      return "no_ranges";
    case SplitProblemKind::no_name:
      return "no_name";
    case SplitProblemKind::bad_name:
      return "bad_name";
    case SplitProblemKind::name_clash:
      return "name_clash";
    case SplitProblemKind::name_taken:
      return "name_taken";
    case SplitProblemKind::reversed:
      return "reversed";
    case SplitProblemKind::empty:
      return "empty";
    case SplitProblemKind::before_zero:
      return "before_zero";
    case SplitProblemKind::past_period:
      return "past_period";
    case SplitProblemKind::overlap:
      return "overlap";
  }
  return "?";
}

std::vector<SplitProblem> check_split_ranges(std::span<const SplitTicks> ranges,
                                             const SplitRules& rules) {
  std::vector<SplitProblem> out;
  const double tps = rules.ticks_per_second;
  auto add = [&](SplitProblemKind kind, std::size_t range, std::size_t other, std::string message,
                 std::string fix = {}) {
    out.push_back({kind, range, other, std::move(message), std::move(fix)});
  };
  if (ranges.empty()) add(SplitProblemKind::no_ranges, 0, 0, "no ranges");
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const SplitTicks& r = ranges[i];
    const std::string label = range_label(ranges, i);
    if (r.name.empty()) {
      add(SplitProblemKind::no_name, i, 0, label + " has no name");
    } else {
      if (!is_x_name(r.name)) {
        const std::string fix = x_name_fix(r.name);
        add(SplitProblemKind::bad_name, i, 0,
            label +
                ": not an .X name (letters, digits, _ and -, not starting with a digit or -); '" +
                fix + "' is one",
            fix);
      }
      std::size_t earlier = i;
      for (std::size_t j = 0; j < i; ++j) {
        if (ranges[j].name == r.name) {
          earlier = j;
          break;
        }
      }
      if (earlier < i) {
        add(SplitProblemKind::name_clash, i, earlier,
            label + ": range " + std::to_string(earlier + 1) + " has that name too");
      } else if (std::find(rules.kept_names.begin(), rules.kept_names.end(), r.name) !=
                 rules.kept_names.end()) {
        add(SplitProblemKind::name_taken, i, 0, label + ": the file keeps a set of that name");
      }
    }
    if (r.end_ticks < r.start_ticks) {
      add(SplitProblemKind::reversed, i, 0,
          label + " ends at " + when(r.end_ticks, tps) + ", before it starts at " +
              when(r.start_ticks, tps));
    } else if (r.end_ticks == r.start_ticks && !rules.allow_empty) {
      add(SplitProblemKind::empty, i, 0,
          label + " is empty: it starts and ends at " + when(r.start_ticks, tps));
    }
    if (r.start_ticks < 0) {
      add(SplitProblemKind::before_zero, i, 0,
          label + " starts at " + when(r.start_ticks, tps) + ", before 0");
    }
    if (r.end_ticks > rules.period_ticks) {
      add(SplitProblemKind::past_period, i, 0,
          label + " ends at " + when(r.end_ticks, tps) + ", past the set's period of " +
              when(rules.period_ticks, tps));
    }
    for (std::size_t j = 0; j < i; ++j) {
      const SplitTicks& o = ranges[j];
      const double from = std::max(r.start_ticks, o.start_ticks);
      const double to = std::min(r.end_ticks, o.end_ticks);
      if (r.start_ticks < o.end_ticks && o.start_ticks < r.end_ticks && from < to) {
        add(SplitProblemKind::overlap, i, j,
            range_label(ranges, j) + " and " + label + " overlap: " + ticks_text(from) + "-" +
                ticks_text(to) + " ticks (" + format_g(from / tps) + "-" + format_g(to / tps) +
                " s) is in both");
      }
    }
  }
  return out;
}

Expected<std::vector<std::shared_ptr<KeyframedAnimationSet>>> split_animation_set(
    const KeyframedAnimationSet& source, std::span<const SplitRange> ranges,
    const SplitOptions& options) {
  try {
    const std::string src_label = std::string("split of set '") + std::string(source.name()) + "'";
    if (ranges.empty()) return unexpected(Error{src_label + ": no ranges given"});
    const double tps = source.ticks_per_second();
    const double period_s = source.period_s();
    std::set<std::string> names;
    for (const SplitRange& r : ranges) {
      if (r.name.empty()) return unexpected(Error{src_label + ": a range has no name"});
      if (!names.insert(r.name).second) {
        return unexpected(
            Error{src_label + std::string(": range name '") + r.name + "' is used twice"});
      }
      if (!std::isfinite(r.start_s) || !std::isfinite(r.end_s) || r.start_s < 0 ||
          r.start_s > r.end_s || r.end_s > period_s * (1 + 1e-12)) {
        return unexpected(Error{src_label + std::string(": range '") + r.name + std::string("' [") +
                                fmt(r.start_s) + ", " + fmt(r.end_s) +
                                std::string("] s is not within [0, ") + fmt(period_s) +
                                "] s with start <= end"});
      }
    }
    std::vector<CallbackKey> callbacks(source.callback_key_count());
    source.get_callback_keys(callbacks);

    std::vector<std::shared_ptr<KeyframedAnimationSet>> out;
    for (const SplitRange& r : ranges) {
      double start_ticks = r.start_s * tps;
      double end_ticks = std::min(r.end_s * tps, source.period_ticks());
      if (options.snap_to_ticks) {
        start_ticks = std::round(start_ticks);
        end_ticks = std::round(end_ticks);
      }
      const double length_ticks = end_ticks - start_ticks;
      std::vector<CallbackKey> kept;
      for (const CallbackKey& c : callbacks) {
        if (c.time_ticks >= start_ticks && c.time_ticks < end_ticks) {
          kept.push_back({c.time_ticks - start_ticks, c.payload});
        }
      }
      auto created = KeyframedAnimationSet::create(
          r.name, tps, source.playback(), std::max<std::size_t>(1, source.animation_count()), kept);
      if (!created) {
        return unexpected(Error{src_label + std::string(": set '") + r.name +
                                "' could not be created (" + created.error().message + ")"});
      }
      std::shared_ptr<KeyframedAnimationSet> set = std::move(*created);
      for (std::size_t a = 0; a < source.animation_count(); ++a) {
        Srt s0, s1;
        // Key times are set-local: sample the source directly, not through its playback wrap.
        source.sample_srt(start_ticks / tps, a, &s0);
        source.sample_srt(end_ticks / tps, a, &s1);
        std::vector<VectorKey> scale =
            slice<VectorKey>(source.scale_keys(a), start_ticks, end_ticks, {0.0, s0.scale},
                             {length_ticks, s1.scale});
        std::vector<QuaternionKey> rotation = slice<QuaternionKey>(
            source.rotation_keys(a), start_ticks, end_ticks, {0.0, glm::conjugate(s0.rotation)},
            {length_ticks, glm::conjugate(s1.rotation)});
        std::vector<VectorKey> translation =
            slice<VectorKey>(source.translation_keys(a), start_ticks, end_ticks,
                             {0.0, s0.translation}, {length_ticks, s1.translation});
        std::string_view name;
        source.animation_name(a, &name);
        D3dxStatus st = set->register_animation_srt_keys(name, scale, rotation, translation);
        if (st != D3dxStatus::ok) {
          return unexpected(Error{src_label + std::string(": animation '") + std::string(name) +
                                  std::string("' could not be added to set '") + r.name + "' (" +
                                  std::string(to_string(st)) + ")"});
        }
      }
      out.push_back(std::move(set));
    }
    return out;
  } catch (const std::bad_alloc&) {
    return unexpected(Error{"split: out of memory"});
  }
}

Expected<std::size_t> split_model_set(Model& model, std::size_t set_index,
                                      std::span<const SplitRange> ranges, bool keep_source) {
  if (set_index >= model.animation_sets.size() || !model.animation_sets[set_index]) {
    return unexpected(Error{model.source_name + std::string(": split: set index ") +
                            std::to_string(set_index) + std::string(" is out of range (") +
                            std::to_string(model.animation_sets.size()) + " sets)"});
  }
  const KeyframedAnimationSet& source = *model.animation_sets[set_index];
  // The rules, on the ticks split cuts (snap_to_ticks below).
  SplitRules rules;
  rules.ticks_per_second = source.ticks_per_second();
  rules.period_ticks = source.period_ticks();
  rules.allow_empty = true;
  for (std::size_t i = 0; i < model.animation_sets.size(); ++i) {
    if ((i != set_index || keep_source) && model.animation_sets[i]) {
      rules.kept_names.emplace_back(model.animation_sets[i]->name());
    }
  }
  std::vector<SplitTicks> ticks;
  for (const SplitRange& r : ranges) {
    ticks.push_back({r.name, std::round(r.start_s * rules.ticks_per_second),
                     std::round(r.end_s * rules.ticks_per_second)});
  }
  if (const auto problems = check_split_ranges(ticks, rules); !problems.empty()) {
    std::string message =
        model.source_name + ": split of set '" + std::string(source.name()) + "': ";
    for (std::size_t p = 0; p < problems.size(); ++p) {
      message += (p ? "\n" : "") + problems[p].message;
    }
    return unexpected(Error{message});
  }
  SplitOptions options;
  options.snap_to_ticks = true;
  auto sets = split_animation_set(source, ranges, options);
  if (!sets) return unexpected(Error{model.source_name + std::string(": ") + sets.error().message});
  try {
    AnimationSetSource info = set_index < model.animation_set_sources.size()
                                  ? model.animation_set_sources[set_index]
                                  : AnimationSetSource{};
    info.key_types = 0;
    info.matrix_keys = 0;
    auto new_sets = model.animation_sets;
    auto new_sources = model.animation_set_sources;
    new_sources.resize(new_sets.size());
    std::size_t at = keep_source ? set_index + 1 : set_index;
    if (!keep_source) {
      new_sets.erase(new_sets.begin() + static_cast<std::ptrdiff_t>(set_index));
      new_sources.erase(new_sources.begin() + static_cast<std::ptrdiff_t>(set_index));
    }
    new_sets.insert(new_sets.begin() + static_cast<std::ptrdiff_t>(at), sets->begin(), sets->end());
    new_sources.insert(new_sources.begin() + static_cast<std::ptrdiff_t>(at), sets->size(), info);
    model.animation_sets = std::move(new_sets);
    model.animation_set_sources = std::move(new_sources);
  } catch (const std::bad_alloc&) {
    return unexpected(Error{"split: out of memory"});
  }
  if (auto rebuilt = rebuild_controller(model); !rebuilt) {
    return unexpected(Error{model.source_name + ": split: the controller could not be rebuilt (" +
                            rebuilt.error().message + ")"});
  }
  return sets->size();
}

Expected<std::size_t> split_and_save(Model& model, std::size_t set_index,
                                     std::span<const SplitRange> ranges,
                                     const std::filesystem::path& path, bool keep_source) {
  auto added = split_model_set(model, set_index, ranges, keep_source);
  if (!added) return unexpected(added.error());
  std::vector<Warning> lacks;
  auto written = save_text_file(model, path, &lacks);
  for (Warning& w : lacks) model.warnings.push_back(std::move(w));
  return written;
}

}  // namespace xanim::anim::xfile
