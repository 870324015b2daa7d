// SPDX-License-Identifier: MIT
//
// Framing: the bound of the posed model over the framing range and the automatic camera's orbit
// fitted to the posed vertices (a first, cheap pass with no Embree; render/framing.h), and the
// camera placed from them (render_job.h's turntable formula).
#define XANIM_PIPELINE_INTERNAL  // scenes/pipeline/internal/ is private to scenes/pipeline/
#include <memory>
#include <utility>

#include "anim/frame_hierarchy.h"
#include "render/skinning.h"
#include "scenes/pipeline/internal/render_job_parts.h"
#include "scenes/playback/frame_loop.h"

namespace xanim::scenes::pipeline::internal {
namespace {

// Every posed vertex of frame `world_from_local` into `view`: what the renderer draws, so the
// fit holds the rendered silhouette exactly (rigid meshes through their matrix, skinned ones
// through the renderer's own skinning, hidden meshes left out, as ModelScene::pose does).
void measure(const ConvertedModel& model, std::span<const anim::Mat4> world_from_local,
             render::FitView& view, std::vector<glm::mat4>& world_from_bone,
             std::vector<glm::vec3>& posed) {
  for (const ConvertedMesh& mesh : model.meshes) {
    const glm::mat4 world_from_object = to_render(world_from_local[mesh.frame]);
    if (!mesh.data.skin) {
      if (!is_renderable_affine(world_from_object)) continue;
      view.extend(world_from_object, mesh.data.positions);
      continue;
    }
    view.extend(glm::mat4(1.0f),
                skinned_world_positions(mesh, world_from_local, world_from_bone, posed));
  }
}

}  // namespace

glm::dvec3 view_forward(const RenderJob& job, const JobPlan& plan, double frame) {
  const CameraOptions& c = job.camera;
  // In doubles for a fractional frame; a whole frame's difference is exact either way.
  const double turned = static_cast<double>(plan.turntable_deg) *
                        (frame - static_cast<double>(plan.framing.first)) /
                        static_cast<double>(plan.framing.count());
  return render::turntable_forward(static_cast<double>(c.azimuth_deg) + turned,
                                   static_cast<double>(c.elevation()));
}

render::Camera Prepared::camera_at(const RenderJob& job, double frame) const {
  const CameraOptions& c = job.camera;
  if (c.from) {
    render::Camera cam;
    cam.from = *c.from;
    cam.to = c.to ? *c.to : plan.bound.center;
    cam.up = c.up;
    cam.vertical_fov_deg = c.fov_deg;
    return cam;
  }
  return render::orbit_camera(plan.orbit, view_forward(job, plan, frame), c.fov_deg);
}

xanim::Expected<FramingPass> framing_pass(const RenderJob& job, Prepared& p, bool fit) {
  FramingPass out;
  const playback::FrameRange range = p.plan.framing;
  const float aspect =
      static_cast<float>(job.settings.width) / static_cast<float>(job.settings.height);
  // A still camera has one view for the whole range; a turntable one per framing frame.
  const bool turning = p.plan.turntable_deg != 0.0f;
  std::vector<render::FitView> views;
  if (fit) {
    for (long k = range.first; k <= (turning ? range.last : range.first); ++k) {
      views.push_back(render::make_fit_view(view_forward(job, p.plan, k), job.camera.fov_deg,
                                            aspect, job.camera.margin));
    }
  }
  std::vector<glm::mat4> world_from_bone;
  std::vector<glm::vec3> posed;
  auto measure_frame = [&](long k) {
    out.box.extend(posed_bounds(p.converted, p.world_from_local));
    if (fit) {
      measure(p.converted, p.world_from_local, views[turning ? k - range.first : 0],
              world_from_bone, posed);
    }
  };

  anim::xfile::Model& model = p.model;
  if (!model.controller) {
    if (auto world = p.world_matrices(); !world) return unexpected(std::move(world).error());
    // One pose; a turntable still sees it from every frame's azimuth.
    for (long k = range.first; k <= (turning && fit ? range.last : range.first); ++k) {
      measure_frame(k);
    }
  } else {
    auto clone = model.controller->clone(model.controller->maxima());
    if (!clone) {
      return unexpected(std::move(clone).error().with_context(model.source_name +
                                                              ": cannot clone the controller"));
    }
    // The clone poses into its own copy of the frames' matrices, never into the live hierarchy.
    (*clone)->clear_output_targets();
    anim::FramePose pose(model.hierarchy, **clone);
    playback::FrameLoop loop(**clone, job.timeline);
    for (long k = range.first; k <= range.last; ++k) {
      if (auto advanced = loop.skip_to(k); !advanced) {
        return unexpected(std::move(advanced).error().with_context("framing pass"));
      }
      if (auto posed_ok = pose.update(**clone); !posed_ok) {
        return unexpected(std::move(posed_ok).error());
      }
      if (auto world = model.hierarchy.compute_world_from_local(
              pose.parent_from_local(), p.world_from_local, p.world_from_model);
          !world) {
        return unexpected(std::move(world).error().with_context("world matrix pass"));
      }
      measure_frame(k);
    }
  }
  if (fit) {
    out.orbit = render::fit_orbit(views, out.box, job.camera.fov_deg, aspect, job.camera.margin);
  }
  return out;
}

}  // namespace xanim::scenes::pipeline::internal
