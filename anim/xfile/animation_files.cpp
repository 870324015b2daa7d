// SPDX-License-Identifier: MIT
#include "anim/xfile/animation_files.h"

#include "anim/xfile/writer.h"

#include <cmath>
#include <cstdio>
#include <string>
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

// The file a set of `model` came from, for messages.
const std::string& origin(const Model& model, std::size_t set) {
  const std::string& file = set < model.animation_set_sources.size()
                                ? model.animation_set_sources[set].file
                                : model.source_name;
  return file.empty() ? model.source_name : file;
}

}  // namespace

std::vector<AnimationFile> animation_files(std::span<const std::string> paths) {
  std::vector<AnimationFile> files;
  files.reserve(paths.size());
  for (const std::string& p : paths) files.push_back({p, std::nullopt, {}});
  return files;
}

Expected<std::size_t> add_animation_files(Model& model, std::span<const AnimationFile> files,
                                          const LoadOptions& options) {
  // Everything is collected first and committed at the end, so an error leaves the model as it
  // was (its controller included).
  std::vector<std::shared_ptr<KeyframedAnimationSet>> sets;
  std::vector<AnimationSetSource> sources;
  std::vector<Warning> warnings;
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
    if (!loaded) return fail(std::move(loaded).error().message);
    Model& clip = *loaded;
    const std::string& name = clip.source_name;
    for (Warning& w : clip.warnings) warnings.push_back(std::move(w));

    const std::size_t frames =
        clip.hierarchy.size() - (clip.top_level_frame != kNoFrame ? std::size_t{1} : 0);
    if (frames > 0 || !clip.meshes.empty()) {
      warnings.push_back({WarningKind::ignored_object,
                          name + ": an animation file: its " + std::to_string(frames) +
                              " frames and " + std::to_string(clip.meshes.size()) +
                              " meshes are ignored; only its animation sets are used (bound to " +
                              model.source_name + "'s frames by name)"});
    }
    if (clip.animation_sets.empty()) {
      warnings.push_back({WarningKind::ignored_object,
                          name + ": an animation file without animation sets adds nothing"});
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
                 " s; give the file its ticks per second (a scene file's animation_files[i]"
                 ".ticks_per_second, xanim merge --ticks-per-second FILE=T)"});
      }
      sets.push_back(std::move(set));
      sources.push_back(std::move(source));
    }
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
  return added;
}

Expected<std::size_t> merge_and_save(const AnimationFile& model,
                                     std::span<const AnimationFile> files,
                                     const std::filesystem::path& out, Model& merged) {
  LoadOptions load;
  load.ticks_per_second = model.ticks_per_second;
  auto loaded = load_file(model.path, load);
  if (!loaded) return unexpected(std::move(loaded).error());
  if (auto added = add_animation_files(*loaded, files); !added) {
    return unexpected(std::move(added).error());
  }
  merged = std::move(*loaded);
  auto written = save_text_file(merged, out);
  if (!written) return unexpected(Error(std::move(written).error().message, ErrorKind::output));
  return written;
}

}  // namespace xanim::anim::xfile
