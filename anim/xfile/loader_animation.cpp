// SPDX-License-Identifier: MIT
#define XANIM_XFILE_INTERNAL  // anim/xfile/internal/ is private to anim/xfile/
#include "anim/xfile/internal/loader_builder.h"

namespace xanim::anim::xfile::internal {

void Builder::collect_animation(const std::vector<DataObject>& objects) {
  for (const DataObject& o : objects) {
    if (o.is_reference) continue;
    // AnimTicksPerSecond and AnimationSet are collected with one sequence number in file order, so
    // each set can take the tick rate written nearest before it (kW X-port writes one before every
    // set: xfile-format.md §8.4).
    if (o.type_template == std_.ticks) {
      ticks_.push_back({sequence_++, o.numbers[0], o.offset});
      continue;
    }
    if (o.type_template == std_.animation_set) {
      sets_.push_back({sequence_++, &o});
      continue;
    }
    if (o.type_template == std_.animation) {
      warn_at(WarningKind::ignored_object, o.offset,
              "an Animation outside any AnimationSet is ignored");
      continue;
    }
    collect_animation(o.children);
  }
}

bool Builder::build_sets() {
  std::vector<TicksSeen> valid;
  for (const TicksSeen& t : ticks_) {
    // A tick rate of 0 would make every key time infinite seconds; ignoring it falls back to the
    // nearest valid one written, or the default.
    if (t.value <= 0) {
      warn_at(WarningKind::ticks_per_second, t.offset,
              "AnimTicksPerSecond 0 is invalid and ignored");
    } else {
      valid.push_back(t);
    }
  }
  for (const TicksSeen& t : valid) {
    if (t.value != valid.front().value) {
      warn_at(WarningKind::ticks_per_second, t.offset,
              std::string("AnimTicksPerSecond ") + fmt(t.value) + " differs from the earlier " +
                  fmt(valid.front().value) + "; each set uses the nearest one before it");
      break;
    }
  }
  if (options_.ticks_per_second &&
      !(std::isfinite(*options_.ticks_per_second) && *options_.ticks_per_second > 0)) {
    error_ = src_.error("the ticks-per-second override must be finite and > 0");
    return false;
  }
  if (options_.default_ticks_per_second && !(std::isfinite(*options_.default_ticks_per_second) &&
                                             *options_.default_ticks_per_second > 0)) {
    error_ = src_.error("the default ticks per second must be finite and > 0");
    return false;
  }
  for (const SetSeen& s : sets_) {
    AnimationSetSource info;
    // With no AnimTicksPerSecond, 4800: what D3DX assumes (tiny_4anim's Walk ends at tick 4800,
    // one second). assimp sets 0 here and its viewers substitute 25, which plays such files 192
    // times too slowly (xfile-format.md §8.4, assimp#6377). info says it was defaulted, since
    // frame-numbered files (dwarf.x) need an override.
    double tps = options_.default_ticks_per_second.value_or(kDefaultTicksPerSecond);
    const TicksSeen* chosen = nullptr;
    // Exporters write AnimTicksPerSecond once, at the top (before every set) or, some, after the
    // sets: the nearest one before a set is what D3DX applies to it, and the first one after covers
    // the second habit (loader.h).
    for (const TicksSeen& t : valid) {
      if (t.sequence < s.sequence) chosen = &t;
    }
    if (!chosen && !valid.empty()) chosen = &valid.front();
    if (chosen) {
      tps = chosen->value;
    } else {
      info.ticks_per_second_defaulted = true;
    }
    if (options_.ticks_per_second) {
      tps = *options_.ticks_per_second;
      info.ticks_per_second_overridden = true;
    }
    if (!build_set(*s.object, tps, info)) return false;
  }
  return true;
}

bool Builder::build_set(const DataObject& so, double tps, AnimationSetSource& info) {
  animation_key_types_.clear();
  std::size_t animations = 0;
  for (const DataObject& c : so.children) {
    if (!c.is_reference && c.type_template == std_.animation) ++animations;
  }
  // SEMANTICS 1.7: sets from a file play LOOP; AnimationOptions is reported, never applied. A set
  // of no animations still gets capacity 1, since a set cannot be created with none.
  auto created = KeyframedAnimationSet::create(so.name, tps, Playback::loop,
                                               std::max<std::size_t>(1, animations));
  if (!created) {
    return fail_at(so.offset, std::string("AnimationSet '") + so.name + "' could not be created (" +
                                  created.error().message + ")");
  }
  std::shared_ptr<KeyframedAnimationSet> set = std::move(*created);
  const std::string set_label =
      so.name.empty() ? "the unnamed AnimationSet" : std::string("AnimationSet '") + so.name + "'";
  std::vector<std::size_t> offsets;  // per registered animation, its Animation object's
  for (const DataObject& a : so.children) {
    if (a.is_reference || a.type_template != std_.animation) {
      warn_at(WarningKind::ignored_object, a.offset,
              (a.is_reference ? std::string("a data reference") : label(a)) + " in " + set_label +
                  " is ignored");
      not_kept(a.offset,
               (a.is_reference ? std::string("a data reference") : label(a)) + " in " + set_label,
               true);
      continue;
    }
    const std::size_t before = set->animation_count();
    if (!build_animation(a, *set, set_label, info)) return false;
    if (set->animation_count() > before) offsets.push_back(a.offset);
  }
  check_period(so, *set, set_label, info, offsets);
  model_.animation_sets.push_back(std::move(set));
  model_.animation_set_sources.push_back(std::move(info));
  return true;
}

bool Builder::build_animation(const DataObject& a, KeyframedAnimationSet& set,
                              const std::string& set_label, AnimationSetSource& info) {
  std::string target;
  bool has_target = false;
  std::uint32_t types = 0;  // AnimationKey types read, bit k for type k
  struct KeyOrder {
    std::size_t keys = 0, out_of_order = 0, offset = 0;
    double latest = 0;
  };
  KeyOrder key_order[5];
  std::vector<VectorKey> scale, translation;
  std::vector<QuaternionKey> rotation;
  std::vector<AnimationOptionsSeen> options;
  for (const DataObject& c : a.children) {
    if (c.is_reference) {
      if (has_target) {
        warn_at(WarningKind::ignored_object, c.offset,
                std::string("a second frame reference in an Animation of ") + set_label +
                    " is ignored");
        not_kept(c.offset, "a second frame reference in an Animation of " + set_label, true);
        continue;
      }
      has_target = true;
      if (!c.name.empty()) {
        target = c.name;
      } else {
        // A `{ <GUID> }` reference, which assimp cannot read (xfile-format.md §3): found through
        // the GUID index, and only if it names a Frame.
        auto it = by_guid_.find(to_string(*c.guid));
        if (it != by_guid_.end() && it->second->type_template == std_.frame) {
          target = it->second->name;
        } else {
          warn_at(WarningKind::missing_animation_target, c.offset,
                  std::string("reference <") + to_string(*c.guid) + std::string("> in ") +
                      set_label + " names no Frame");
        }
      }
      continue;
    }
    if (c.type_template == std_.animation_options) {
      AnimationOptionsSeen seen;
      seen.open_closed = static_cast<std::uint32_t>(c.numbers[0]);
      seen.position_quality = static_cast<std::uint32_t>(c.numbers[1]);
      options.push_back(seen);
      continue;
    }
    if (c.type_template != std_.animation_key) {
      not_kept(c.offset, label(c) + " in an Animation of " + set_label, true);
      continue;
    }
    Values v(c);
    std::uint32_t type = v.next_u32();
    std::uint32_t n = v.next_u32();
    // Key types 3 and 4 are both matrix keys (SEMANTICS 1.6: the documentation names 3, D3DX writes
    // 4); anything else is skipped softly, so one strange key object does not cost the whole set.
    if (type > 4) {
      warn_at(WarningKind::animation_key, c.offset,
              std::string("AnimationKey type ") + std::to_string(type) + std::string(" in ") +
                  set_label + " is not 0-4; its keys are ignored");
      continue;
    }
    info.key_types |= 1u << type;
    types |= 1u << type;
    static constexpr std::uint32_t kValues[] = {4, 3, 3, 16, 16};
    std::size_t dropped = 0;
    KeyOrder& order = key_order[type];
    if (order.keys == 0) order.offset = c.offset;
    for (std::uint32_t k = 0; k < n; ++k) {
      double time = v.next();
      std::uint32_t count = v.next_u32();
      // A key with the wrong value count is skipped, its values consumed so the next key is read
      // from the right place.
      if (count != kValues[type]) {
        for (std::uint32_t i = 0; i < count; ++i) v.next();
        ++dropped;
        continue;
      }
      // Keys of one type are one curve, however many AnimationKey objects hold them.
      if (order.keys > 0 && time < order.latest) ++order.out_of_order;
      order.latest = order.keys > 0 ? std::max(order.latest, time) : time;
      ++order.keys;
      switch (type) {
        case 0: {
          double w = v.next(), x = v.next(), y = v.next(), z = v.next();
          // SEMANTICS 1.5: stored as the file wrote it (w, x, y, z), not conjugated here; GetSRT
          // conjugates on sampling (xfile-format.md §8.2, measured on BCN_Epileptic.X).
          rotation.push_back({time, Quat(w, x, y, z)});
          break;
        }
        case 1:
          scale.push_back({time, v.vec3()});
          break;
        case 2:
          translation.push_back({time, v.vec3()});
          break;
        default: {
          Srt srt = srt_from_matrix(v.mat4());
          scale.push_back({time, srt.scale});
          // SEMANTICS 1.6 with 1.5: GetSRT returns the conjugate of the stored key, so the
          // decomposed rotation is stored conjugated and sampling gives the matrix's rotation back.
          rotation.push_back({time, glm::conjugate(srt.rotation)});
          translation.push_back({time, srt.translation});
          ++info.matrix_keys;
          break;
        }
      }
    }
    if (dropped > 0) {
      warn_at(WarningKind::animation_key, c.offset,
              std::to_string(dropped) + std::string(" key(s) of type ") + std::to_string(type) +
                  " in " + set_label + std::string(" do not have ") +
                  std::to_string(kValues[type]) + " values and are ignored");
    }
  }
  for (AnimationOptionsSeen& o : options) {
    o.animation = target;
    info.options.push_back(o);
  }
  const std::string anim_label =
      std::string("animation '") + target + std::string("' of ") + set_label;
  std::size_t existing = 0;
  // Animations bind to frames by name, so a second one for the same frame could never drive
  // anything: the first wins, as the frame's first reference does.
  if (set.animation_index(target, &existing) == D3dxStatus::ok) {
    warn_at(WarningKind::duplicate_animation, a.offset,
            std::string("a second ") + anim_label + " is dropped (the first one is kept)");
    return true;
  }
  // xfile-format.md §8.1: exporters write keys out of order (wark.x); sorting is what playback
  // needs, but the file said otherwise, so say where and how much.
  static constexpr const char* kKeyNames[] = {"rotation", "scale", "translation", "matrix",
                                              "matrix"};
  for (std::uint32_t type = 0; type < 5; ++type) {
    const KeyOrder& order = key_order[type];
    if (order.out_of_order == 0) continue;
    info.sorted_keys.push_back({target, type, order.keys, order.out_of_order});
    warn_at(WarningKind::key_order, order.offset,
            anim_label + ": " + std::to_string(order.out_of_order) + " of " +
                std::to_string(order.keys) + " " + kKeyNames[type] + " keys (AnimationKey type " +
                std::to_string(type) +
                ") are earlier than a key written before them; they are sorted by time");
  }
  animation_key_types_.push_back(types);
  auto by_time = [](const auto& x, const auto& y) { return x.time_ticks < y.time_ticks; };
  // SEMANTICS 1.1: stable, so keys at one time keep their file order (the later wins, a step);
  // sorting here also makes the period the largest key time, not the last written (assimp's slip:
  // xfile-format.md §8.1).
  std::stable_sort(scale.begin(), scale.end(), by_time);
  std::stable_sort(rotation.begin(), rotation.end(), by_time);
  std::stable_sort(translation.begin(), translation.end(), by_time);
  D3dxStatus st = set.register_animation_srt_keys(target, scale, rotation, translation);
  if (st != D3dxStatus::ok) {
    return fail_at(a.offset, std::string("the keys of ") + anim_label + " were rejected (" +
                                 std::string(to_string(st)) + ")");
  }
  // A clip file's animations bind to the model's frames, as D3DX binds a registered set's
  // animations to the controller's outputs by name (loader.h, LoadOptions::animation_target).
  const Model& bound_to = options_.animation_target ? *options_.animation_target : model_;
  const std::string of_model =
      options_.animation_target ? " of the model " + bound_to.source_name : std::string();
  std::size_t frame = bound_to.hierarchy.find(target);
  // A target that no frame has is kept and drives nothing, never a node made up for it
  // (xfile-format.md §8.3: D3DX leaves unknown names inert; Irrlicht's new joints and three.js'
  // crash are the alternatives). Clip files such as attack.x name frames of another file.
  if (frame == kNoFrame) {
    info.missing_targets.push_back(target);
    warn_at(WarningKind::missing_animation_target, a.offset,
            has_target
                ? anim_label + " names no frame" + of_model + "; it is kept and drives no output"
                : std::string("an Animation without a frame reference in ") + set_label +
                      " is kept and drives no output");
    return true;
  }
  // An animation without, say, translation keys plays translation as identity (SEMANTICS 1.4), not
  // as the frame's own translation: the frame jumps to the origin when it plays. Legal, but rarely
  // meant, so say so when the frame's matrix has something there.
  Srt bind = srt_from_matrix(bound_to.file_parent_from_local[frame]);
  auto missing = [&](const char* channel, const std::string& value) {
    warn_at(WarningKind::missing_channel, a.offset,
            anim_label + std::string(" has no ") + channel +
                std::string(" keys but the frame's matrix has ") + channel + std::string(" ") +
                value + "; the channel plays as identity");
  };
  if (scale.empty() && !is_identity_scale(bind.scale)) {
    missing("scale", std::string("(") + fmt(bind.scale.x) + std::string(", ") + fmt(bind.scale.y) +
                         ", " + fmt(bind.scale.z) + ")");
  }
  if (rotation.empty() && std::fabs(std::fabs(bind.rotation.w) - 1.0) > 1e-6) {
    missing("rotation", std::string("(w ") + fmt(bind.rotation.w) + std::string(", x ") +
                            fmt(bind.rotation.x) + ", y " + fmt(bind.rotation.y) +
                            std::string(", z ") + fmt(bind.rotation.z) + ")");
  }
  if (translation.empty() && glm::length(bind.translation) > 1e-6) {
    missing("translation", std::string("(") + fmt(bind.translation.x) + std::string(", ") +
                               fmt(bind.translation.y) + std::string(", ") +
                               fmt(bind.translation.z) + ")");
  }
  return true;
}

// A set plays for its period, the latest key of any animation (SEMANTICS 1.2), and loops. When
// one animation's last key lies far past every other's — an exporter's constant curve keyed at a
// stray time, typically — the set plays, then holds still (or moves that one frame) for the rest
// of every loop, and nothing on screen says why. The criterion (loader.h): the period exceeds the
// next-longest animation's last key by more than 10 % of that key and by more than a frame at
// 30 fps (1/30 s), so a slightly longer curve or a few ticks of slack say nothing; animations
// whose keys all lie at one time are poses and take no part (a set of one moving animation and
// many held poses is an ordinary set).
void Builder::check_period(const DataObject& so, const KeyframedAnimationSet& set,
                           const std::string& set_label, AnimationSetSource& info,
                           const std::vector<std::size_t>& animation_offsets) {
  constexpr double kMinOverhangS = 1.0 / 30.0;
  constexpr double kMinOverhangFraction = 0.1;
  std::size_t longest = kNoFrame;
  double last = 0, next = -1;
  std::size_t with_keys = 0;
  // An animation's span: its first and last key over its channels. One whose keys all lie at
  // one time is a pose, not a curve that ends: it sets no end for the comparison.
  auto span = [&](std::size_t a, double& first) {
    double t = -1;
    first = -1;
    auto widen = [&](auto keys) {
      if (keys.empty()) return;
      t = std::max(t, keys.back().time_ticks);
      first = first < 0 ? keys.front().time_ticks : std::min(first, keys.front().time_ticks);
    };
    widen(set.scale_keys(a));
    widen(set.rotation_keys(a));
    widen(set.translation_keys(a));
    return t;
  };
  for (std::size_t a = 0; a < set.animation_count(); ++a) {
    double first = 0;
    const double t = span(a, first);
    if (t < 0 || !(t > first)) continue;  // no keys, or a pose
    ++with_keys;
    if (longest == kNoFrame || t > last) {
      if (longest != kNoFrame) next = std::max(next, last);
      longest = a;
      last = t;
    } else {
      next = std::max(next, t);
    }
  }
  if (with_keys < 2 || next < 0 || !(last > next)) return;  // one curve, or a tie at the end
  const double overhang = last - next;
  if (!(overhang > kMinOverhangFraction * next) ||
      !(overhang / set.ticks_per_second() > kMinOverhangS)) {
    return;
  }
  PeriodSetBy by;
  std::string_view name;
  set.animation_name(longest, &name);
  by.animation = std::string(name);
  by.last_key_ticks = last;
  by.next_longest_ticks = next;
  const std::uint32_t file_types =
      longest < animation_key_types_.size() ? animation_key_types_[longest] : 0;
  bool constant = true;
  std::string channels;
  auto reaches = [&](auto keys, std::uint32_t type, const char* channel) {
    if (keys.empty() || keys.back().time_ticks != last) return;
    for (const auto& k : keys) constant = constant && k.value == keys.front().value;
    if ((file_types & 0x18u) == 0) {  // no matrix keys: name the channel's own type
      by.key_types |= 1u << type;
      channels += (channels.empty() ? "" : " and ") + std::string(channel);
    }
  };
  reaches(set.scale_keys(longest), 1, "scale");
  reaches(set.rotation_keys(longest), 0, "rotation");
  reaches(set.translation_keys(longest), 2, "translation");
  if (file_types & 0x18u) {
    by.key_types = file_types & 0x18u;
    channels = "matrix";
  }
  by.constant = constant;
  const double tps = set.ticks_per_second();
  const long percent = std::lround(100.0 * overhang / last);
  const std::string who = "'" + by.animation + "'";
  const bool bound = (options_.animation_target ? *options_.animation_target : model_)
                         .hierarchy.find(by.animation) != kNoFrame;
  std::string message =
      set_label + ": animation " + who + " sets its period of " + fmt(last / tps) + " s (" +
      fmt(last) + " ticks): its " + channels + " keys end at tick " + fmt(last) +
      (constant ? " and are all equal (it holds one value)" : "") +
      (bound ? "" : " and it names no frame, so it drives nothing") +
      "; every other animation ends by tick " + fmt(next) + " (" + fmt(next / tps) +
      " s), so for the last " + std::to_string(percent) + " % of every loop " +
      (constant || !bound ? std::string("nothing moves") : "only " + who + " moves") +
      ". To play without the tail: xanim split " + src_.display_name() +
      (so.name.empty() ? std::string() : " --set " + so.name) + " --range " +
      (so.name.empty() ? std::string("Trimmed") : so.name) + "=0:" + fmt(next / tps) + " -o OUT.x";
  const std::size_t at =
      longest < animation_offsets.size() ? animation_offsets[longest] : so.offset;
  warn_at(WarningKind::period, at, message);
  info.period_set_by = std::move(by);
}

}  // namespace xanim::anim::xfile::internal
