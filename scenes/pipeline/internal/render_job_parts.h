// SPDX-License-Identifier: MIT
//
// PRIVATE to scenes/pipeline/: the render job's parts, shared by the .cpp files that implement
// render_job.h. render_job.cpp prepares the job and runs the frame loop; job_framing.cpp runs the
// framing pass (the bound of the posed model over the framing range) and places the camera;
// output_dir.cpp readies the output folder (and clears the stale temporaries a killed run left
// there). Each defines XANIM_PIPELINE_INTERNAL first, as
// anim/internal/ does, and this header refuses to compile anywhere else.
#pragma once

#ifndef XANIM_PIPELINE_INTERNAL
#error "scenes/pipeline/internal/ headers are private to scenes/pipeline/: include render_job.h"
#endif

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "anim/math.h"
#include "anim/xfile/model.h"
#include "base/expected.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "scenes/pipeline/model_scene.h"
#include "scenes/pipeline/render_job.h"

namespace xanim::scenes::pipeline::internal {

// The job's failures carry the ErrorKind that run_render_job documents.
inline Error fail(ErrorKind kind, std::string message) {
  return Error(std::move(message), kind);
}

// Everything resolved before the first rendered frame.
struct Prepared {
  anim::xfile::Model model;
  ConvertedModel converted;
  JobPlan plan;
  render::RenderSettings settings;
  std::optional<playback::OutputPattern> pattern;
  std::vector<anim::Mat4> world_from_local;  // scratch, one per frame
  // The up axis's turn (scenes/playback/up_axis.h), the root of every world matrix.
  anim::Mat4 world_from_model{1.0};

  // The job's camera at `frame`: the explicit one, else the turntable fitted over the framing
  // range (job_framing.cpp).
  // `frame` may be fractional: a shutter step's time between frames (camera blur).
  render::Camera camera_at(const RenderJob& job, double frame) const;

  // The anim error passes through: it says what was wrong with the matrices' storage.
  Expected<void> world_matrices() {
    if (auto world = model.hierarchy.compute_world_from_local(world_from_local, world_from_model);
        !world) {
      return unexpected(std::move(world).error().with_context("world matrix pass"));
    }
    return ok();
  }
};

// output_dir.cpp

// Removes hidden temporaries (render/image_io.h: ".<stem>.tmp-<pid>-<n><ext>") of the given
// stems whose writing process no longer exists: what a killed run leaves behind.
void remove_stale_temporaries(const std::filesystem::path& dir, const std::set<std::string>& stems);

// Creates `dir` and checks that a file can be created in it.
// Fails with an output error.
Expected<void> prepare_output_dir(const std::filesystem::path& dir);

// The folder of `p`; "." for a bare file name.
std::filesystem::path parent_or_dot(const std::filesystem::path& p);

// job_framing.cpp

// The automatic camera's viewing direction at `frame` (its turntable azimuth and elevation).
// `frame` may be fractional (a shutter step's time).
glm::dvec3 view_forward(const RenderJob& job, const JobPlan& plan, double frame);

struct FramingPass {
  render::Box box;         // of the posed meshes over the framing range; empty when none shows
  render::OrbitFit orbit;  // the automatic camera's fit (when `fit` was asked for)
};

// The framing pass over the framing range, on a clone of the controller so the real one stays
// fresh: the bound of the posed meshes and, when `fit`, the automatic camera's orbit fitted to
// their vertices as each frame's view sees them.
xanim::Expected<FramingPass> framing_pass(const RenderJob& job, Prepared& p, bool fit);

}  // namespace xanim::scenes::pipeline::internal
