// SPDX-License-Identifier: MIT
#include "scenes/file/scene_setup.h"

#include "anim/names.h"
#include "anim/xfile/loader.h"
#include "anim/xfile/split.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace xanim::scenes::file {

namespace {

using anim::KeyframedAnimationSet;
using SetPtr = std::shared_ptr<KeyframedAnimationSet>;

SetPtr* find_set(std::vector<SetPtr>& sets, std::string_view name) {
  for (auto& s : sets) {
    if (s->name() == name) return &s;
  }
  return nullptr;
}

std::string set_label(std::string_view name) {
  if (name.empty()) return "(unnamed)";
  // Appends only: g++ 12 warns falsely (-Wrestrict) on `"'" + std::string(name)` here.
  std::string out("'");
  out.append(name).append("'");
  return out;
}

// Builds the controller of SEMANTICS 5.2 with the given maxima (the loaded controller cloned to
// them): every named frame an output (matrix into the hierarchy, S/R/T into `outputs`), the sets
// in order, the last file set on track 0, enabled.
xanim::Expected<std::unique_ptr<anim::AnimationController>> build_controller(
    anim::xfile::Model& model, std::deque<OutputSrt>& outputs, const std::vector<SetPtr>& sets,
    std::size_t file_set_count, anim::ControllerMaxima maxima) {
  auto created = anim::AnimationController::create(maxima);
  if (!created) return xanim::unexpected(std::move(created).error());
  auto c = std::move(*created);
  anim::FrameHierarchy& h = model.hierarchy;
  for (std::size_t f = 0; f < h.size(); ++f) {
    if (h.name(f).empty() || h.find(h.name(f)) != f) continue;  // unnamed, or a duplicate name
    OutputSrt& o = outputs.emplace_back();
    o.name = std::string(h.name(f));
    o.frame = f;
    o.srt = anim::srt_from_matrix(h.parent_from_local(f));
    const anim::D3dxStatus s = c->register_output(
        o.name, {&h.parent_from_local(f), &o.srt.scale, &o.srt.rotation, &o.srt.translation});
    if (s != anim::D3dxStatus::ok) {
      outputs.pop_back();
      return xanim::unexpected("the model has more named frames than max_outputs (" +
                               std::to_string(maxima.outputs) + ")");
    }
  }
  for (const auto& s : sets) {
    if (c->register_animation_set(s) != anim::D3dxStatus::ok) {
      return xanim::unexpected("the model and the scene have " + std::to_string(sets.size()) +
                               " animation sets, more than max_sets (" +
                               std::to_string(maxima.sets) + ")");
    }
  }
  if (file_set_count > 0) {
    c->set_track_animation_set(0, sets[file_set_count - 1]);
    c->set_track_enable(0, true);
  }
  return c;
}

}  // namespace

SetPtr copy_set(const KeyframedAnimationSet& source, double ticks_per_second,
                std::span<const anim::CallbackKey> extra) {
  std::vector<anim::CallbackKey> keys(source.callback_key_count());
  source.get_callback_keys(keys);
  keys.insert(keys.end(), extra.begin(), extra.end());
  auto created =
      KeyframedAnimationSet::create(std::string(source.name()), ticks_per_second, source.playback(),
                                    std::max<std::size_t>(1, source.animation_count()), keys);
  if (!created) return nullptr;
  SetPtr copy = std::move(*created);
  for (std::size_t a = 0; a < source.animation_count(); ++a) {
    std::string_view name;
    source.animation_name(a, &name);
    copy->register_animation_srt_keys(name, source.scale_keys(a), source.rotation_keys(a),
                                      source.translation_keys(a));
  }
  return copy;
}

xanim::Expected<void> check_scene_overrides(const SceneSpec& spec,
                                            const SceneOverrides& overrides) {
  if (overrides.set && spec.tracks) {
    // What the tracks put where, so the message shows what --set would have replaced.
    std::string plays;
    for (const TrackSpec& t : *spec.tracks) {
      if (!t.set) continue;
      plays += (plays.empty() ? "" : ", ") + std::string("track ") + std::to_string(t.track) +
               " plays \"" + *t.set + "\"";
    }
    if (plays.empty()) plays = "they put no set on any track";
    const SourcePos pos = spec.pos_of("tracks").value_or(SourcePos{});
    xanim::Error e =
        scene_error(spec, pos, "tracks",
                    "--set " + *overrides.set + " conflicts with the scene's tracks (" + plays +
                        "); drop --set or edit the tracks");
    e.kind = ErrorKind::usage;
    return xanim::unexpected(std::move(e));
  }
  return xanim::ok();
}

xanim::Expected<void> apply_scene(const SceneSpec& spec, const SceneOverrides& overrides,
                                  anim::xfile::Model& model, SceneBindings& out) {
  auto fail = [&](SourcePos pos, std::string_view field, std::string_view what) {
    return xanim::unexpected(scene_error(spec, pos, field, what));
  };
  if (auto checked = check_scene_overrides(spec, overrides); !checked) return checked;
  model.controller.reset();  // replaced by the scene's below

  std::vector<SetPtr> sets = model.animation_sets;
  const std::size_t file_sets = sets.size();

  // "ticks_per_second": only where the file gave none (SCENE-AND-TIMELINE.md).
  if (spec.ticks_per_second && !overrides.ticks_per_second) {
    for (std::size_t i = 0; i < file_sets; ++i) {
      // A set given its own rate (an animation file's "ticks_per_second") keeps it.
      if (model.animation_set_sources[i].ticks_per_second_defaulted &&
          !model.animation_set_sources[i].ticks_per_second_overridden) {
        sets[i] = copy_set(*sets[i], *spec.ticks_per_second, {});
      }
    }
  }

  // Splits (Lab 10.2), then playback types, in file order.
  for (const SetSpec& s : spec.sets) {
    if (!s.from) continue;
    SetPtr* source = find_set(sets, *s.from);
    if (source == nullptr) {
      return fail(s.pos, s.field + ".from", anim::no_set_named(*s.from, sets));
    }
    if (find_set(sets, s.name) != nullptr) {
      return fail(s.pos, s.field, "a set named \"" + s.name + "\" exists already");
    }
    const anim::xfile::SplitRange range{s.name, s.start_s, s.end_s};
    auto split = anim::xfile::split_animation_set(**source, {&range, 1});
    if (!split) return fail(s.pos, s.field, split.error().message);
    sets.push_back((*split)[0]);
  }
  for (const SetSpec& s : spec.sets) {
    SetPtr* set = find_set(sets, s.name);
    if (set == nullptr) {
      return fail(s.pos, s.field, anim::no_set_named(s.name, sets));
    }
    if (s.playback) (*set)->set_playback(*s.playback);
  }

  // Callback keys: each set that gets some is rebuilt with its own keys plus the scene's.
  std::map<std::string, std::vector<anim::CallbackKey>> extra;
  for (const CallbackSpec& c : spec.callbacks) {
    SetPtr* set = find_set(sets, c.set);
    if (set == nullptr) {
      return fail(c.pos, c.field, anim::no_set_named(c.set, sets));
    }
    out.labels.push_back({c.set, c.label});
    const double ticks = c.in_ticks ? c.time : c.time * (*set)->ticks_per_second();
    extra[c.set].push_back({ticks, &out.labels.back()});
  }
  for (auto& [name, keys] : extra) {
    SetPtr* set = find_set(sets, name);
    *set = copy_set(**set, (*set)->ticks_per_second(), keys);
  }

  // The controller: the loaded one (SEMANTICS 5.2) cloned to the scene's maxima.
  const std::size_t named = model.hierarchy.named_count();
  anim::ControllerMaxima maxima;
  maxima.outputs = spec.controller.max_outputs.value_or(std::max<std::size_t>(1, named));
  maxima.sets = spec.controller.max_sets.value_or(std::max<std::size_t>(1, sets.size()));
  maxima.tracks = spec.controller.max_tracks.value_or(2);
  maxima.events = spec.controller.max_events.value_or(30);
  auto built = build_controller(model, out.outputs, sets, file_sets, maxima);
  if (!built) return fail(spec.controller.pos, "controller", built.error().message);
  model.controller = std::move(*built);
  model.animation_sets = sets;
  anim::AnimationController& c = *model.controller;
  if (spec.controller.priority_blend) c.set_priority_blend(*spec.controller.priority_blend);

  if (spec.tracks) {
    // Every track starts from SEMANTICS 3.1's defaults before the scene's are applied.
    for (std::size_t t = 0; t < maxima.tracks; ++t) {
      c.set_track_animation_set(t, nullptr);
      c.set_track_desc(t, anim::TrackDesc{});
    }
    for (const TrackSpec& t : *spec.tracks) {
      if (t.track >= maxima.tracks) {
        return fail(t.pos, t.field + ".track",
                    "track " + std::to_string(t.track) + " does not exist: the controller has " +
                        std::to_string(maxima.tracks) + " tracks (raise controller.max_tracks)");
      }
      if (t.set) {
        SetPtr* set = find_set(sets, *t.set);
        if (set == nullptr) {
          return fail(t.pos, t.field + ".set", anim::no_set_named(*t.set, sets));
        }
        c.set_track_animation_set(t.track, *set);
      }
      anim::TrackDesc d;
      c.get_track_desc(t.track, &d);
      if (t.enable) d.enable = *t.enable;
      if (t.weight) d.weight = *t.weight;
      if (t.speed) d.speed = *t.speed;
      if (t.position_s) d.position_s = *t.position_s;
      if (t.priority) d.priority = *t.priority;
      if (c.set_track_desc(t.track, d) != anim::D3dxStatus::ok) {
        return fail(t.pos, t.field, "invalid track values");
      }
    }
  }

  for (const EventSpec& e : spec.events) {
    if (e.type != anim::EventType::priority_blend && e.track >= maxima.tracks) {
      return fail(e.pos, e.field + ".track",
                  "track " + std::to_string(e.track) + " does not exist: the controller has " +
                      std::to_string(maxima.tracks) + " tracks (raise controller.max_tracks)");
    }
    anim::EventHandle h = anim::kNullEvent;
    switch (e.type) {
      case anim::EventType::track_enable:
        h = c.key_track_enable(e.track, e.enable, e.start_s);
        break;
      case anim::EventType::track_position:
        h = c.key_track_position(e.track, e.value, e.start_s);
        break;
      case anim::EventType::track_speed:
        h = c.key_track_speed(e.track, e.value, e.start_s, e.duration_s, e.transition);
        break;
      case anim::EventType::track_weight:
        h = c.key_track_weight(e.track, e.value, e.start_s, e.duration_s, e.transition);
        break;
      case anim::EventType::priority_blend:
        h = c.key_priority_blend(e.value, e.start_s, e.duration_s, e.transition);
        break;
    }
    if (h == anim::kNullEvent) {
      if (c.event_count() >= maxima.events) {
        return fail(e.pos, e.field,
                    "over the controller's event capacity: it holds " +
                        std::to_string(maxima.events) + " events (raise controller.max_events)");
      }
      return fail(e.pos, e.field, "the controller refused this event");
    }
  }

  // --set last: the scene's splits, playback types and callback keys are on its sets by now.
  if (overrides.set) {
    if (auto selected = select_set(model, *overrides.set); !selected) return selected;
  }

  out.loop.fps = overrides.fps.value_or(spec.timeline.fps);
  out.loop.start_s = overrides.start_s.value_or(spec.timeline.start_s);
  out.loop.reset_time_at_s = spec.reset_time_at_s;
  if (auto valid = validate(out.loop); !valid) return fail({}, "timeline", valid.error().message);
  out.first_frame = overrides.first_frame.value_or(spec.timeline.first_frame.value_or(0));
  if (overrides.last_frame || spec.timeline.last_frame) {
    out.last_frame = overrides.last_frame.value_or(spec.timeline.last_frame.value_or(0));
  } else {
    // No range given: one period of the longest set playing, frame 0 to the frame at its end.
    out.last_frame = static_cast<long>(std::ceil(longest_enabled_period(c) * out.loop.fps));
  }
  if (out.last_frame < out.first_frame) {
    return fail({}, "timeline.frames", "the last frame comes before the first");
  }
  return xanim::ok();
}

double longest_enabled_period(const anim::AnimationController& c) {
  double longest = 0.0;
  for (std::size_t t = 0; t < c.maxima().tracks; ++t) {
    anim::TrackDesc d;
    auto set = c.track_animation_set(t);
    if (set && c.get_track_desc(t, &d) == anim::D3dxStatus::ok && d.enable) {
      longest = std::max(longest, set->period_s());
    }
  }
  return longest;
}

xanim::Expected<void> select_set(anim::xfile::Model& model, const std::string& name) {
  const std::string file = model.source_name;
  // The loader makes a controller exactly when the file has sets, so a missing one is the same
  // unknown set (anim::no_set_named then says the model has none).
  SetPtr* chosen = model.controller ? find_set(model.animation_sets, name) : nullptr;
  // "(unnamed)" is how `info` and every message print an unnamed set, so it selects one (unless a
  // set is really called that: the exact name wins).
  if (chosen == nullptr && model.controller && name == kUnnamedSetName) {
    chosen = find_set(model.animation_sets, "");
  }
  if (chosen == nullptr) {
    return xanim::unexpected(file + ": " + anim::no_set_named(name, model.animation_sets));
  }
  anim::AnimationController& c = *model.controller;
  for (std::size_t t = 1; t < c.maxima().tracks; ++t) {
    if (c.set_track_animation_set(t, std::shared_ptr<anim::AnimationSet>()) !=
            anim::D3dxStatus::ok ||
        c.set_track_enable(t, false) != anim::D3dxStatus::ok) {
      return xanim::unexpected(file + ": cannot clear track " + std::to_string(t));
    }
  }
  anim::TrackDesc desc;
  desc.enable = true;
  if (c.set_track_animation_set(0, *chosen) != anim::D3dxStatus::ok ||
      c.set_track_desc(0, desc) != anim::D3dxStatus::ok) {
    return xanim::unexpected(file + ": cannot put set " + set_label(name) + " on track 0");
  }
  return xanim::ok();
}

std::vector<anim::xfile::AnimationFile> scene_animation_files(const SceneSpec& spec,
                                                              const SceneOverrides& overrides) {
  std::vector<anim::xfile::AnimationFile> files;
  for (const AnimationFileSpec& a : spec.animation_files) {
    // The file's place in the scene, put before its own errors: "<file>:<line>:<column>: <field>".
    std::string at = to_string(scene_error(spec, a.pos, a.field, ""));
    at.resize(at.size() - 2);  // scene_error's ": " before the (empty) message
    // The command line's ticks per second replaces every set's, this file's included.
    files.push_back({a.file,
                     overrides.ticks_per_second ? std::optional<double>() : a.ticks_per_second,
                     std::move(at)});
    files.back().allow_unbound = overrides.allow_unbound;
  }
  files.insert(files.end(), overrides.animation_files.begin(), overrides.animation_files.end());
  return files;
}

anim::xfile::LoadOptions scene_load_options(const SceneSpec& spec,
                                            const SceneOverrides& overrides) {
  anim::xfile::LoadOptions load;
  load.ticks_per_second = overrides.ticks_per_second;
  load.default_ticks_per_second = spec.ticks_per_second;
  return load;
}

xanim::Expected<PreparedScene> prepare_scene(SceneSpec spec, const SceneOverrides& overrides) {
  const anim::xfile::LoadOptions load = scene_load_options(spec, overrides);
  auto loaded = anim::xfile::load_file(spec.model, load);
  if (!loaded) {
    if (spec.file == spec.model) return xanim::unexpected(loaded.error());  // no scene file
    return xanim::unexpected(scene_error(spec, spec.model_pos, "model", to_string(loaded.error())));
  }
  const std::size_t warnings_before = loaded->warnings.size();
  const auto files = scene_animation_files(spec, overrides);
  if (auto added = anim::xfile::add_animation_files(*loaded, files, load); !added) {
    return xanim::unexpected(added.error());
  }
  PreparedScene out;
  out.model = std::move(*loaded);
  out.animation_file_warnings_begin = warnings_before;
  if (auto applied = apply_scene(spec, overrides, out.model, out); !applied) {
    return xanim::unexpected(applied.error());
  }
  const std::vector<CompressRequest> compress =
      merge_compress_requests(scene_compress_requests(spec), overrides.compress);
  if (auto compressed = compress_sets(out.model, compress, out.compressed); !compressed) {
    return xanim::unexpected(compressed.error());
  }
  out.spec = std::move(spec);
  return out;
}

xanim::Expected<PreparedScene> prepare_model(const std::filesystem::path& model,
                                             const SceneOverrides& overrides) {
  SceneSpec spec;
  spec.file = model;
  spec.base_dir = model.parent_path();
  spec.model = model;
  return prepare_scene(std::move(spec), overrides);
}

xanim::Expected<PreparedScene> prepare_input(const std::filesystem::path& input,
                                             const SceneOverrides& overrides) {
  if (!is_scene_file_name(input)) return prepare_model(input, overrides);
  auto spec = load_scene_file(input);
  if (!spec) return xanim::unexpected(std::move(spec).error());
  return prepare_scene(std::move(*spec), overrides);
}

}  // namespace xanim::scenes::file
