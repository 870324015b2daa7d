// SPDX-License-Identifier: MIT
// PRIVATE to anim/: the chapter's GetAnimationIndexByName and GetAnimationNameByIndex over a
// set's animations, for every set type that stores them as a vector of records with a `name`
// (KeyframedAnimationSet, CompressedAnimationSet), so both answer alike.
#pragma once

#include <cstddef>
#include <string_view>

#include "anim/d3dx_status.h"

namespace xanim::anim::internal {

// The index of the first animation called `name` into `*index` (left alone when null); not_found
// when none is.
template <class Animations>
D3dxStatus animation_index_by_name(const Animations& animations, std::string_view name,
                                   std::size_t* index) {
  for (std::size_t i = 0; i < animations.size(); ++i) {
    if (animations[i].name == name) {
      if (index != nullptr) *index = i;
      return D3dxStatus::ok;
    }
  }
  return D3dxStatus::not_found;
}

// The name of animation `index` into `*name`, a view into `animations` (valid while they are);
// invalid_call for an index out of range or a null `name`.
template <class Animations>
D3dxStatus animation_name_by_index(const Animations& animations, std::size_t index,
                                   std::string_view* name) {
  if (index >= animations.size() || name == nullptr) return D3dxStatus::invalid_call;
  *name = animations[index].name;
  return D3dxStatus::ok;
}

}  // namespace xanim::anim::internal
