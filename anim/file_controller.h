// SPDX-License-Identifier: MIT
#pragma once

#include "anim/controller.h"
#include "anim/frame_hierarchy.h"
#include "base/expected.h"

#include <memory>
#include <span>

namespace xanim::anim {

// The controller D3DXLoadMeshHierarchyFromX returns (SEMANTICS 5.2): outputs = every named frame
// of `hierarchy` (its matrices registered as outputs), sets = `sets` registered in order, 2
// tracks, 30 events, the last set on track 0 (enabled), track 1 empty and disabled.
// An error ("invalid_call: ...") when `sets` is empty (a file without animation has no
// controller) or holds null.
Expected<std::unique_ptr<AnimationController>> make_file_controller(
    FrameHierarchy& hierarchy, std::span<const std::shared_ptr<AnimationSet>> sets);

}  // namespace xanim::anim
