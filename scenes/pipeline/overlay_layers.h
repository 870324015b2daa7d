// SPDX-License-Identifier: MIT
//
// The overlays of one posed frame (RenderJob::overlays, render_job.h) as render/ layers of
// world-space segments and dots (render/overlay.h): the skeleton from the hierarchy's world
// matrices, the wireframe from the posed triangles, exactly the vertices that are traced.
#pragma once

#include <span>
#include <vector>

#include "anim/math.h"
#include "anim/xfile/model.h"
#include "render/overlay.h"
#include "scenes/pipeline/model_scene.h"
#include "scenes/playback/overlays.h"

namespace xanim::scenes::pipeline {

// The joints of the skeleton overlay: per hierarchy frame but the loader's synthetic top-level
// one (Model::top_level_frame), its world position; and the bones, a (joint, parent joint) pair
// of hierarchy frames for each joint whose parent is one. Frames whose world matrix is not
// finite are left out, with their bones.
struct Skeleton {
  std::vector<glm::vec3> joints;
  std::vector<render::OverlaySegment> bones;
};
Skeleton posed_skeleton(const anim::xfile::Model& model,
                        std::span<const anim::Mat4> world_from_local);

// Every distinct edge of the posed triangles of `converted` (rigid meshes placed by their
// frame's world matrix, skinned ones skinned; a mesh hidden by a singular matrix has none).
std::vector<render::OverlaySegment> posed_edges(const ConvertedModel& converted,
                                                std::span<const anim::Mat4> world_from_local);

// The layers to draw, in order (wireframe, bones, joints), for an image `image_height` pixels
// high of a model whose framing bound has radius `bound_radius` (the wireframe's depth
// tolerance). Empty when no overlay is asked for.
std::vector<render::OverlayLayer> overlay_layers(const playback::Overlays& overlays,
                                                 const anim::xfile::Model& model,
                                                 const ConvertedModel& converted,
                                                 std::span<const anim::Mat4> world_from_local,
                                                 float bound_radius, int image_height);

}  // namespace xanim::scenes::pipeline
