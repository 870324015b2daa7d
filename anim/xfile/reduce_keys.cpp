// SPDX-License-Identifier: MIT
#include "anim/xfile/reduce_keys.h"

#include "anim/names.h"
#include "anim/xfile/loader.h"

#include <algorithm>

namespace xanim::anim::xfile {

Expected<std::vector<ReducedModelSet>> reduce_model_keys(Model& model, const CompressTarget& target,
                                                         std::span<const std::string> sets) {
  auto fail = [&](std::string what) {
    return unexpected(Error(std::move(what), FileLocation{model.source_name}, ErrorKind::input));
  };
  if (model.animation_sets.empty()) return fail("the file has no animation sets");
  std::vector<std::size_t> chosen;
  if (sets.empty()) {
    for (std::size_t i = 0; i < model.animation_sets.size(); ++i) chosen.push_back(i);
  }
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const std::string& name = sets[k];
    if (std::find(sets.begin(), sets.begin() + static_cast<std::ptrdiff_t>(k), name) !=
        sets.begin() + static_cast<std::ptrdiff_t>(k)) {
      return fail("--set " + name + " is given twice");
    }
    std::size_t found = model.animation_sets.size();
    for (std::size_t i = 0; i < model.animation_sets.size() && found == model.animation_sets.size();
         ++i) {
      if (model.animation_sets[i]->name() == name) found = i;
    }
    // "(unnamed)" is how info prints a set without a name; a set really named so wins.
    for (std::size_t i = 0; i < model.animation_sets.size() && found == model.animation_sets.size();
         ++i) {
      if (name == "(unnamed)" && model.animation_sets[i]->name().empty()) found = i;
    }
    if (found == model.animation_sets.size()) {
      return fail(no_set_named(name, model.animation_sets));
    }
    chosen.push_back(found);
  }
  const FrameHierarchy* hierarchy = model.hierarchy.empty() ? nullptr : &model.hierarchy;
  std::vector<ReducedModelSet> out;
  for (std::size_t i : chosen) {
    const KeyframedAnimationSet& set = *model.animation_sets[i];
    auto reduced = reduce_keys(set, target, hierarchy);
    if (!reduced) {
      const std::string label = set.name().empty() ? "(unnamed)" : std::string(set.name());
      return fail("set " + label + ": " + reduced.error().message);
    }
    out.push_back({i, std::string(set.name()), std::move(*reduced)});
  }
  auto sets_before = model.animation_sets;
  for (const ReducedModelSet& r : out) model.animation_sets[r.index] = r.reduction.set;
  if (auto rebuilt = rebuild_controller(model); !rebuilt) {
    model.animation_sets = std::move(sets_before);
    return fail("the controller could not be rebuilt (" + rebuilt.error().message + ")");
  }
  return out;
}

}  // namespace xanim::anim::xfile
