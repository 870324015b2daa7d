// SPDX-License-Identifier: MIT
//
// Framing: the bound of the posed model over the framing range (a first, cheap pass with no
// Embree) and the camera placed from it (render_job.h's turntable formula).
#define XANIM_PIPELINE_INTERNAL  // scenes/pipeline/internal/ is private to scenes/pipeline/
#include <memory>
#include <utility>

#include "anim/frame_hierarchy.h"
#include "scenes/file/frame_loop.h"
#include "scenes/pipeline/internal/render_job_parts.h"

namespace xanim::scenes::internal {

render::Camera Prepared::camera_at(const RenderJob& job, long frame) const {
  const CameraOptions& c = job.camera;
  if (c.from) {
    render::Camera cam;
    cam.from = *c.from;
    cam.to = c.to ? *c.to : plan.bound.center;
    cam.up = c.up;
    cam.vertical_fov_deg = c.fov_deg;
    return cam;
  }
  const double turned = static_cast<double>(plan.turntable_deg) *
                        static_cast<double>(frame - plan.framing.first) /
                        static_cast<double>(plan.framing.count());
  const float aspect = static_cast<float>(settings.width) / static_cast<float>(settings.height);
  return render::turntable(plan.bound, static_cast<float>(c.azimuth_deg + turned), c.elevation(),
                           c.fov_deg, aspect, c.margin);
}

xanim::Expected<render::Box> framing_bounds(const RenderJob& job, Prepared& p) {
  render::Box box;
  anim::xfile::Model& model = p.model;
  if (!model.controller) {
    if (auto world = p.world_matrices(); !world) return unexpected(std::move(world).error());
    return posed_bounds(p.converted, p.world_from_local);
  }
  auto clone = model.controller->clone(model.controller->maxima());
  if (!clone) {
    return unexpected(
        std::move(clone).error().with_context(model.source_name + ": cannot clone the controller"));
  }
  // The clone poses into its own copy of the frames' matrices, never into the live hierarchy.
  (*clone)->clear_output_targets();
  anim::FramePose pose(model.hierarchy, **clone);
  FrameLoop loop(**clone, job.timeline);
  for (long k = p.plan.framing.first; k <= p.plan.framing.last; ++k) {
    if (auto advanced = loop.skip_to(k); !advanced) {
      return unexpected(std::move(advanced).error().with_context("framing pass"));
    }
    if (auto posed = pose.update(**clone); !posed) return unexpected(std::move(posed).error());
    if (auto world =
            model.hierarchy.compute_world_from_local(pose.parent_from_local(), p.world_from_local);
        !world) {
      return unexpected(std::move(world).error().with_context("world matrix pass"));
    }
    box.extend(posed_bounds(p.converted, p.world_from_local));
  }
  return box;
}

}  // namespace xanim::scenes::internal
