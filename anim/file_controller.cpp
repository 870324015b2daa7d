// SPDX-License-Identifier: MIT
#include "anim/file_controller.h"

#include <algorithm>

namespace xanim::anim {

Expected<std::unique_ptr<AnimationController>, Status> make_file_controller(
    FrameHierarchy& hierarchy, std::span<const std::shared_ptr<AnimationSet>> sets) {
  if (sets.empty()) return unexpected(Status::invalid_call);
  for (const auto& s : sets) {
    if (!s) return unexpected(Status::invalid_call);
  }
  ControllerMaxima maxima;
  // A hierarchy without named frames still gets a controller (its sets drive nothing).
  maxima.outputs = std::max<std::size_t>(1, hierarchy.named_count());
  maxima.sets = sets.size();
  maxima.tracks = 2;
  maxima.events = 30;
  auto created = AnimationController::create(maxima);
  if (!created) return created;
  std::unique_ptr<AnimationController> controller = std::move(*created);
  if (const Status s = hierarchy.register_named_outputs(*controller); s != Status::ok) {
    return unexpected(s);
  }
  for (const auto& s : sets) {
    // The same set object twice would be refused: the file gives distinct objects.
    if (const Status st = controller->register_animation_set(s); st != Status::ok) {
      return unexpected(st);
    }
  }
  controller->set_track_animation_set(0, sets.back());
  controller->set_track_enable(0, true);
  return controller;
}

}  // namespace xanim::anim
