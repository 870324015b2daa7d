// SPDX-License-Identifier: MIT
#include "anim/file_controller.h"

#include <algorithm>

namespace xanim::anim {

Expected<std::unique_ptr<AnimationController>> make_file_controller(
    FrameHierarchy& hierarchy, std::span<const std::shared_ptr<AnimationSet>> sets) {
  if (sets.empty()) return unexpected("invalid_call: a file controller needs at least one set");
  for (std::size_t i = 0; i < sets.size(); ++i) {
    if (!sets[i]) {
      return unexpected("invalid_call: animation set " + std::to_string(i) +
                        " of the file is null");
    }
  }
  ControllerMaxima maxima;
  // A hierarchy without named frames still gets a controller (its sets drive nothing).
  maxima.outputs = std::max<std::size_t>(1, hierarchy.named_count());
  maxima.sets = sets.size();
  // SEMANTICS 5.2 fixes a file's controller: 2 tracks and 30 events, the file's last set on track 0
  // (enabled) and track 1 empty.
  maxima.tracks = 2;
  maxima.events = 30;
  auto created = AnimationController::create(maxima);
  if (!created) return created;
  std::unique_ptr<AnimationController> controller = std::move(*created);
  if (auto registered = hierarchy.register_named_outputs(*controller); !registered) {
    return unexpected(std::move(registered).error());
  }
  for (std::size_t i = 0; i < sets.size(); ++i) {
    // The same set object twice would be refused: the file gives distinct objects.
    if (const D3dxStatus st = controller->register_animation_set(sets[i]); st != D3dxStatus::ok) {
      return unexpected(std::string(to_string(st)) + ": registering animation set " +
                        std::to_string(i) + " (\"" + std::string(sets[i]->name()) + "\")");
    }
  }
  controller->set_track_animation_set(0, sets.back());
  controller->set_track_enable(0, true);
  return controller;
}

}  // namespace xanim::anim
