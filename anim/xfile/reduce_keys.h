// SPDX-License-Identifier: MIT
//
// `xanim compress`'s model edit: sets of a loaded model replaced, at their place, by keyframed
// sets that keep only the keys a world-space bound needs (anim/key_reduction.h), the controller
// rebuilt; everything else of the model is left as loaded, so the writer carries it as merge and
// split do (writer.h).
#pragma once

#include "anim/compressed_set.h"
#include "anim/key_reduction.h"
#include "anim/xfile/model.h"
#include "base/expected.h"

#include <span>
#include <string>
#include <vector>

namespace xanim::anim::xfile {

struct ReducedModelSet {
  std::size_t index = 0;  // in model.animation_sets
  std::string name;
  KeyReduction reduction;  // reduction.set is now model.animation_sets[index]
};

// Reduces the sets named `sets` (every set when empty; "(unnamed)" names an unnamed set, as
// `info` prints it) with anim::reduce_keys against `target`, with the model's hierarchy (in its
// bind pose, as loaded) when it has frames, so the bound holds for the world pose; a file
// without frames (an animation file) bounds each animation's local transform. The reduced sets
// take the originals' places; the controller is rebuilt. Errors (input errors, naming
// model.source_name, the model unchanged): no sets, a name that is no set (listing the model's),
// a name given twice, what reduce_keys refuses.
Expected<std::vector<ReducedModelSet>> reduce_model_keys(Model& model, const CompressTarget& target,
                                                         std::span<const std::string> sets = {});

}  // namespace xanim::anim::xfile
