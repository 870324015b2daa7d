// SPDX-License-Identifier: MIT
#include "anim/xfile/animation_files.h"

#include "anim/xfile/writer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <system_error>
#include <utility>

namespace xanim::anim::xfile {
namespace {

std::string set_label(std::string_view name) {
  return name.empty() ? std::string("the unnamed animation set")
                      : "animation set '" + std::string(name) + "'";
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", s);
  return buf;
}

// Up to four names, quoted, "and N more".
std::string names_sample(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < 4; ++i) {
    out += (i ? ", " : "") + (names[i].empty() ? std::string("(unnamed)") : "'" + names[i] + "'");
  }
  if (names.size() > 4) out += " and " + std::to_string(names.size() - 4) + " more";
  return out.empty() ? "nothing" : out;
}

std::string frames_sample(const Model& model) {
  std::vector<std::string> names;
  for (std::size_t f = 0; f < model.hierarchy.size(); ++f) {
    if (!model.hierarchy.name(f).empty()) names.emplace_back(model.hierarchy.name(f));
  }
  return names.empty() ? "all unnamed" : names_sample(names);
}

// The file a set of `model` came from, for messages.
const std::string& origin(const Model& model, std::size_t set) {
  const std::string& file = set < model.animation_set_sources.size()
                                ? model.animation_set_sources[set].file
                                : model.source_name;
  return file.empty() ? model.source_name : file;
}

}  // namespace

Expected<AnimationFile> parse_animation_file_argument(std::string_view text) {
  AnimationFile file{std::string(text), std::nullopt, {}};
  file.argument = std::string(text);
  const std::size_t at = text.rfind('@');
  if (at == std::string_view::npos) return file;
  const std::string_view rate = text.substr(at + 1);
  // A rate is digits with an optional fraction; anything else after the '@' is part of the name.
  std::size_t digits = 0, dots = 0;
  for (char c : rate) {
    if (c == '.') {
      ++dots;
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      ++digits;
    } else {
      return file;
    }
  }
  if (dots > 1 || (!rate.empty() && digits == 0) || rate.starts_with('.') || rate.ends_with('.'))
    return file;
  if (at == 0) {
    return unexpected(
        Error("'" + std::string(text) + "': no file name before the '@'", ErrorKind::usage));
  }
  file.path = std::string(text.substr(0, at));
  if (rate.empty()) return file;  // "name@": the file "name", its own rate
  const double tps = std::strtod(std::string(rate).c_str(), nullptr);
  if (!(std::isfinite(tps) && tps > 0)) {
    return unexpected(Error("'" + std::string(text) +
                                "': the ticks per second after '@' must be "
                                "> 0 (for a file whose name ends in '@" +
                                std::string(rate) + "', write '" + std::string(text) + "@')",
                            ErrorKind::usage));
  }
  file.ticks_per_second = tps;
  return file;
}

std::vector<AnimationFile> animation_files(std::span<const std::string> arguments,
                                           bool allow_unbound) {
  std::vector<AnimationFile> files;
  files.reserve(arguments.size());
  for (const std::string& a : arguments) {
    auto parsed = parse_animation_file_argument(a);
    AnimationFile file = parsed ? std::move(*parsed) : AnimationFile{a, std::nullopt, {}};
    file.argument = a;
    file.allow_unbound = allow_unbound;
    files.push_back(std::move(file));
  }
  return files;
}

std::string summary_line(const AnimationFileSummary& s, const std::string& model) {
  std::string line = s.file + ": " + std::to_string(s.bound) + " of " +
                     std::to_string(s.animations) + " animations bind to " + model + "'s frames; " +
                     std::to_string(s.unbound_keys) + " of " + std::to_string(s.keys) +
                     " keys drive nothing";
  if (!s.unbound.empty()) {
    line += " (";
    for (std::size_t i = 0; i < s.unbound.size() && i < 5; ++i) {
      line += (i ? ", " : "") + (s.unbound[i].empty() ? std::string("(unnamed)") : s.unbound[i]);
    }
    if (s.unbound.size() > 5) line += " and " + std::to_string(s.unbound.size() - 5) + " more";
    line += s.unbound.size() == 1 ? " names no frame)" : " name no frame)";
  }
  return line;
}

Expected<std::size_t> add_animation_files(Model& model, std::span<const AnimationFile> files,
                                          const LoadOptions& options) {
  // Everything is collected first and committed at the end, so an error leaves the model as it
  // was (its controller included).
  std::vector<std::shared_ptr<KeyframedAnimationSet>> sets;
  std::vector<AnimationSetSource> sources;
  std::vector<Warning> warnings;
  std::vector<AnimationFileSummary> summaries;
  std::vector<Model::NotKept> not_kept;
  for (const AnimationFile& file : files) {
    auto fail = [&file](std::string message) {
      return unexpected(file.named_at.empty() ? std::move(message)
                                              : file.named_at + ": " + message);
    };
    if (file.ticks_per_second &&
        !(std::isfinite(*file.ticks_per_second) && *file.ticks_per_second > 0)) {
      return fail(file.path.string() + ": the ticks per second must be finite and > 0");
    }
    LoadOptions load = options;
    load.animation_target = &model;
    if (file.ticks_per_second) load.ticks_per_second = file.ticks_per_second;
    auto loaded = load_file(file.path, load);
    if (!loaded) {
      // The file's own error, with its place (a scene's "animation_files[0]" goes before it).
      std::string message = to_string(loaded.error());
      // "walk.x@30" read as walk.x at 30 ticks/s, but the file is "walk.x@30": say how to name it.
      std::error_code ec;
      if (!file.argument.empty() && file.argument != file.path.string() &&
          std::filesystem::exists(file.argument, ec)) {
        message += " (the file '" + file.argument + "' exists: the part after its last '@' was " +
                   "read as a rate; write '" + file.argument + "@' to name it as it is)";
      }
      return fail(std::move(message));
    }
    Model& clip = *loaded;
    const std::string& name = clip.source_name;
    // Only its sets are used: what its loader said about its meshes and materials (skin bones,
    // normals, mesh data) concerns nothing that plays, and the ignored_object warning below says
    // they are ignored.
    for (Warning& w : clip.warnings) {
      if (w.kind == WarningKind::missing_skin_bone || w.kind == WarningKind::mesh ||
          w.kind == WarningKind::normals || w.kind == WarningKind::material ||
          w.kind == WarningKind::texture) {
        continue;
      }
      warnings.push_back(std::move(w));
    }
    // What the clip's sets hold that the model will not keep either (a file written from the
    // model lacks it too); the rest of the clip is not used.
    for (Model::NotKept& n : clip.not_kept) {
      if (n.in_animation_set) not_kept.push_back(std::move(n));
    }
    AnimationFileSummary summary;
    summary.file = name;
    summary.sets = clip.animation_sets.size();
    for (const auto& set : clip.animation_sets) {
      for (std::size_t a = 0; a < set->animation_count(); ++a) {
        std::string_view target;
        set->animation_name(a, &target);
        const std::size_t keys =
            set->scale_key_count(a) + set->rotation_key_count(a) + set->translation_key_count(a);
        ++summary.animations;
        summary.keys += keys;
        if (model.hierarchy.find(target) != kNoFrame) {
          ++summary.bound;
        } else {
          summary.unbound_keys += keys;
          if (std::find(summary.unbound.begin(), summary.unbound.end(), target) ==
              summary.unbound.end()) {
            summary.unbound.emplace_back(target);
          }
        }
      }
    }

    const std::size_t frames =
        clip.hierarchy.size() - (clip.top_level_frame != kNoFrame ? std::size_t{1} : 0);
    if (frames > 0 || !clip.meshes.empty()) {
      warnings.push_back({WarningKind::ignored_object,
                          name + ": an animation file: its " + std::to_string(frames) +
                              " frames and " + std::to_string(clip.meshes.size()) +
                              " meshes are ignored; only its animation sets are used (bound to " +
                              model.source_name + "'s frames by name)"});
    }
    for (std::size_t s = 0; s < clip.animation_sets.size(); ++s) {
      std::shared_ptr<KeyframedAnimationSet>& set = clip.animation_sets[s];
      AnimationSetSource& source = clip.animation_set_sources[s];
      source.file = name;
      // A set name is how scene files, --set and the controller's lookups find a set: two
      // sets of one name would make the second unreachable.
      for (std::size_t e = 0; e < model.animation_sets.size(); ++e) {
        if (model.animation_sets[e]->name() == set->name()) {
          return fail(name + ": " + set_label(set->name()) + " is also in " + origin(model, e) +
                      "; set names must be unique");
        }
      }
      for (std::size_t e = 0; e < sets.size(); ++e) {
        if (sets[e]->name() == set->name()) {
          return fail(name + ": " + set_label(set->name()) + " is also in " + sources[e].file +
                      "; set names must be unique");
        }
      }
      if (source.ticks_per_second_defaulted && !source.ticks_per_second_overridden &&
          !options.default_ticks_per_second) {
        warnings.push_back(
            {WarningKind::ticks_per_second,
             name + ": no AnimTicksPerSecond: " + set_label(set->name()) +
                 " plays at D3DX's default of 4800 ticks per second, so its " +
                 seconds(set->period_ticks()) + " ticks last " + seconds(set->period_s()) +
                 " s; give the file its ticks per second: --anim " + name +
                 "@T for this file, --ticks-per-second T for every set, a scene file's "
                 "animation_files[i].ticks_per_second or xanim merge --ticks-per-second " +
                 name + "=T"});
      }
      sets.push_back(std::move(set));
      sources.push_back(std::move(source));
    }
    // After the set names: a clash is the more precise error.
    if (summary.bound == 0) {
      const std::string what =
          summary.animations == 0
              ? name + ": it holds no animation (no AnimationSet with an Animation)"
              : name + ": none of its " + std::to_string(summary.animations) +
                    " animations names a frame of " + model.source_name + " (they name " +
                    names_sample(summary.unbound) + "; " + model.source_name + "'s frames are " +
                    frames_sample(model) + ")";
      if (!file.allow_unbound) {
        return fail(what +
                    ": is it another model's animation file? --allow-unbound adds it "
                    "anyway (its sets then drive nothing)");
      }
      warnings.push_back({WarningKind::unbound_animation_file,
                          what + "; added as --allow-unbound asks, its sets drive nothing"});
    }
    summaries.push_back(std::move(summary));
  }
  const std::size_t added = sets.size();
  std::vector<std::shared_ptr<KeyframedAnimationSet>> old_sets = model.animation_sets;
  std::vector<AnimationSetSource> old_sources = model.animation_set_sources;
  model.animation_set_sources.resize(model.animation_sets.size());
  for (std::size_t i = 0; i < added; ++i) {
    model.animation_sets.push_back(std::move(sets[i]));
    model.animation_set_sources.push_back(std::move(sources[i]));
  }
  if (added > 0) {
    if (auto rebuilt = rebuild_controller(model); !rebuilt) {
      model.animation_sets = std::move(old_sets);
      model.animation_set_sources = std::move(old_sources);
      (void)rebuild_controller(model);
      return unexpected(model.source_name + ": the animation controller could not be made (" +
                        rebuilt.error().message + ")");
    }
  }
  for (Warning& w : warnings) model.warnings.push_back(std::move(w));
  for (AnimationFileSummary& summary : summaries)
    model.animation_files.push_back(std::move(summary));
  for (Model::NotKept& n : not_kept) model.not_kept.push_back(std::move(n));
  return added;
}

Expected<std::size_t> merge_and_save(const AnimationFile& model,
                                     std::span<const AnimationFile> files,
                                     const std::filesystem::path& out, Model& merged,
                                     const LoadOptions& options) {
  LoadOptions load = options;
  if (model.ticks_per_second) load.ticks_per_second = model.ticks_per_second;
  auto loaded = load_file(model.path, load);
  if (!loaded) return unexpected(std::move(loaded).error());
  LoadOptions clips = options;
  clips.ticks_per_second.reset();
  if (auto added = add_animation_files(*loaded, files, clips); !added) {
    return unexpected(std::move(added).error());
  }
  merged = std::move(*loaded);
  std::vector<Warning> lacks;
  auto written = save_text_file(merged, out, &lacks);
  if (!written) {
    Error e = std::move(written).error();
    e.kind = ErrorKind::output;
    return unexpected(std::move(e));
  }
  for (Warning& w : lacks) merged.warnings.push_back(std::move(w));
  return written;
}

}  // namespace xanim::anim::xfile
