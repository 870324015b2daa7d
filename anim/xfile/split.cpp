// SPDX-License-Identifier: MIT
#include "anim/xfile/split.h"

#include "anim/xfile/loader.h"
#include "anim/xfile/writer.h"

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

}  // namespace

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
  SplitOptions options;
  options.snap_to_ticks = true;
  auto sets = split_animation_set(*model.animation_sets[set_index], ranges, options);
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
