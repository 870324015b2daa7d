// SPDX-License-Identifier: MIT
//
// The automatic camera's framing (scenes/pipeline/job_framing.cpp, render/framing.h) and the up
// axis (scenes/playback/up_axis.h) through the whole pipeline: generated models rendered with the
// id AOV, every frame's id mask measured.
//
// The walker: a box figure 1.8 tall (feet, legs, body, head; one frame each) walking 2 units
// along its x over one second while its feet swing 0.3 forward and back (30 frames at 30 fps):
//
//   ticks   0 ........ 15 ........ 30
//   root x -1 .........0 ......... +1
//   foot L  fwd ...... back ...... fwd     (foot R the opposite)
//
// Built upright along model +Y, or along model +Z (a 3ds Max export, tiny_4anim.x's convention).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "anim/xfile/loader.h"
#include "pipeline_test_util.h"
#include "render/framebuffer.h"
#include "scenes/pipeline/render_job.h"

namespace xanim::scenes::pipeline {
namespace {

namespace fs = std::filesystem;
using test::ExrImage;
using test::TempDir;
using test::XFile;
using test::XFrame;

// Model coordinates of (x, up, forward) for a figure built along +Y or +Z.
glm::dvec3 at(bool z_up, double x, double up, double fwd) {
  return z_up ? glm::dvec3(x, -fwd, up) : glm::dvec3(x, up, fwd);
}

test::XMesh block(bool z_up, glm::dvec3 lo, glm::dvec3 hi) {  // lo, hi as (x, up, fwd)
  const glm::dvec3 a = at(z_up, lo.x, lo.y, lo.z), b = at(z_up, hi.x, hi.y, hi.z);
  test::XMesh m = test::box(glm::min(a, b), glm::max(a, b));
  m.materials = {test::XMaterial{}};
  return m;
}

XFile walker(bool z_up) {
  XFile f;
  XFrame root{"Walker", glm::dmat4(1.0), {}, {}};
  root.children.push_back(
      {"Body", glm::dmat4(1.0), {block(z_up, {-0.25, 0.8, -0.12}, {0.25, 1.45, 0.12})}, {}});
  root.children.push_back(
      {"Head", glm::dmat4(1.0), {block(z_up, {-0.13, 1.5, -0.13}, {0.13, 1.8, 0.13})}, {}});
  root.children.push_back(
      {"FootL", glm::dmat4(1.0), {block(z_up, {-0.22, 0.0, -0.1}, {-0.05, 0.8, 0.15})}, {}});
  root.children.push_back(
      {"FootR", glm::dmat4(1.0), {block(z_up, {0.05, 0.0, -0.1}, {0.22, 0.8, 0.15})}, {}});
  f.frames.push_back(root);
  test::XAnimationSet set{"Walk", 30.0, {}};
  set.animations.push_back({"Walker", {}, {{0, at(z_up, -1, 0, 0)}, {30, at(z_up, 1, 0, 0)}}, {}});
  set.animations.push_back(
      {"FootL",
       {},
       {{0, at(z_up, 0, 0, 0.3)}, {15, at(z_up, 0, 0, -0.3)}, {30, at(z_up, 0, 0, 0.3)}},
       {}});
  set.animations.push_back(
      {"FootR",
       {},
       {{0, at(z_up, 0, 0, -0.3)}, {15, at(z_up, 0, 0, 0.3)}, {30, at(z_up, 0, 0, -0.3)}},
       {}});
  f.sets.push_back(set);
  return f;
}

// A bat-like flat subject: a 2 × 0.8 plate 0.01 thick (body and wings in one plane) whose
// wings flap ±30° about the body's axis: at elevation 0 the resting pose is edge-on.
XFile bat() {
  XFile f;
  XFrame root{"Bat", glm::dmat4(1.0), {}, {}};
  root.meshes.push_back(test::box({-0.15, -0.005, -0.4}, {0.15, 0.005, 0.4}));
  XFrame left{"WingL", glm::dmat4(1.0), {test::box({-1.0, -0.005, -0.3}, {-0.15, 0.005, 0.3})}, {}};
  XFrame right{"WingR", glm::dmat4(1.0), {test::box({0.15, -0.005, -0.3}, {1.0, 0.005, 0.3})}, {}};
  root.children.push_back(left);
  root.children.push_back(right);
  f.frames.push_back(root);
  // Rotations about z (the body's axis) by ±30°, stored as the file stores them (wxyz).
  const double c = std::cos(std::numbers::pi / 12), s = std::sin(std::numbers::pi / 12);
  test::XAnimationSet set{"Flap", 30.0, {}};
  set.animations.push_back(
      {"WingL", {}, {}, {{0, {c, 0, 0, s}}, {15, {c, 0, 0, -s}}, {30, {c, 0, 0, s}}}});
  set.animations.push_back(
      {"WingR", {}, {}, {{0, {c, 0, 0, -s}}, {15, {c, 0, 0, s}}, {30, {c, 0, 0, -s}}}});
  f.sets.push_back(set);
  return f;
}

RenderJob id_job(const fs::path& model, const TempDir& dir, const std::string& name) {
  RenderJob job;
  job.model = model;
  job.output.pattern = dir / (name + ".####.exr");
  job.settings.width = 96;
  job.settings.height = 64;
  job.settings.spp = 1;
  job.settings.aov_id = true;
  job.settings.lighting.ao_samples = 0;
  return job;
}

struct Mask {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  bool touches_border = false;
  // The mask's extent as a fraction of the image's width or height, whichever is larger.
  double fill(int width, int height) const {
    if (x1 < 0) return 0.0;
    return std::max(static_cast<double>(x1 - x0 + 1) / width,
                    static_cast<double>(y1 - y0 + 1) / height);
  }
};

Mask mask_of(const ExrImage& img) {
  Mask m;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.id[static_cast<std::size_t>(y) * img.width + x] == render::kNoInstanceId) continue;
      m.x0 = std::min(m.x0, x);
      m.x1 = std::max(m.x1, x);
      m.y0 = std::min(m.y0, y);
      m.y1 = std::max(m.y1, y);
      if (x == 0 || y == 0 || x == img.width - 1 || y == img.height - 1) m.touches_border = true;
    }
  }
  return m;
}

// Mean image y of the pixels whose id is `id`; NaN when there is none.
// The mean image row of the pixels whose id is `id` (or `other`, when given): NaN for none.
double mean_y(const ExrImage& img, uint32_t id, std::optional<uint32_t> other = std::nullopt) {
  double sum = 0.0;
  long n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const uint32_t at = img.id[static_cast<std::size_t>(y) * img.width + x];
      if (at != id && (!other || at != *other)) continue;
      sum += y + 0.5;
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : std::nan("");
}

ExrImage read_or_fail(const std::string& path) {
  std::string error;
  auto img = test::read_exr(path, &error);
  EXPECT_TRUE(img.has_value()) << path << ": " << error;
  EXPECT_TRUE(img && !img->id.empty()) << path << ": no id channel";
  return img ? *img : ExrImage{};
}

// Renders the job and returns the largest frame's fill; fails the test when a frame's mask
// touches the border or is empty.
double largest_fill(const RenderJob& job, const TempDir& dir, const std::string& name) {
  auto summary = run_render_job(job);
  EXPECT_TRUE(summary.has_value()) << (summary ? "" : summary.error().message);
  if (!summary) return 0.0;
  double largest = 0.0;
  for (long k = summary->plan.frames.first; k <= summary->plan.frames.last; ++k) {
    char file[64];
    std::snprintf(file, sizeof file, "%s.%04ld.exr", name.c_str(), k);
    const ExrImage img = read_or_fail(dir / file);
    if (img.id.empty()) return 0.0;
    const Mask m = mask_of(img);
    EXPECT_GE(m.x1, 0) << name << " frame " << k << ": nothing visible";
    EXPECT_FALSE(m.touches_border) << name << " frame " << k << " touches the image border";
    largest = std::max(largest, m.fill(img.width, img.height));
  }
  return largest;
}

// Writes the generated models into $XANIM_FRAMING_MODELS (when set), for measuring them with
// the CLI.
void keep(const XFile& file, const std::string& name) {
  if (const char* dir = std::getenv("XANIM_FRAMING_MODELS"))
    test::write(fs::path(dir) / name, file);
}

// The default margin (0.1): a still camera fits the subject to 1 / 1.1 = 0.91 of the limiting
// dimension; at 64 pixels that is 58 rows, so >= 0.8 holds with room for the pixel grid and the
// boxes' own shading-free silhouettes. No frame may touch the border.
TEST(TightFraming, WalkerFillsTheImageAndNeverTouchesTheBorder) {
  TempDir dir;
  const XFile file = walker(/*z_up=*/false);
  keep(file, "walker.x");
  test::write(dir / "walker.x", file);
  for (float elevation : {0.0f, 20.0f}) {
    RenderJob still = id_job(dir / "walker.x", dir, "still");
    still.camera.elevation_deg = elevation;
    const double still_fill = largest_fill(still, dir, "still");
    EXPECT_GE(still_fill, 0.8) << "still camera, elevation " << elevation;
    // A pixel counts when its one (jittered) sample hits: up to a pixel beyond each side.
    EXPECT_LE(still_fill, 1.0 / 1.1 + 2.0 / 64) << "still camera, elevation " << elevation;

    RenderJob turning = id_job(dir / "walker.x", dir, "turn");
    turning.camera.turntable_deg = 360.0f;
    turning.camera.elevation_deg = elevation;
    const double turning_fill = largest_fill(turning, dir, "turn");
    EXPECT_GE(turning_fill, 0.8) << "360° turntable, elevation " << elevation;
    std::printf("walker, elevation %g: fill %.3f still, %.3f turntable\n", elevation, still_fill,
                turning_fill);
  }
}

// A flat flapping subject, edge-on in its resting pose at elevation 0.
TEST(TightFraming, FlatSubjectFillsTheImageAndNeverTouchesTheBorder) {
  TempDir dir;
  const XFile file = bat();
  keep(file, "bat.x");
  test::write(dir / "bat.x", file);
  for (float elevation : {0.0f, 20.0f}) {
    RenderJob still = id_job(dir / "bat.x", dir, "still");
    still.camera.elevation_deg = elevation;
    const double still_fill = largest_fill(still, dir, "still");
    EXPECT_GE(still_fill, 0.8) << "still camera, elevation " << elevation;
    RenderJob turning = id_job(dir / "bat.x", dir, "turn");
    turning.camera.turntable_deg = 360.0f;
    turning.camera.elevation_deg = elevation;
    const double turning_fill = largest_fill(turning, dir, "turn");
    EXPECT_GE(turning_fill, 0.8) << "360° turntable, elevation " << elevation;
    std::printf("bat, elevation %g: fill %.3f still, %.3f turntable\n", elevation, still_fill,
                turning_fill);
  }
}

// Farm chunks frame identically: the fit is a pure function of the scene and the framing range.
TEST(TightFraming, ChunksWithTheSameFramingRangeGiveTheSameCamera) {
  TempDir dir;
  test::write(dir / "walker.x", walker(false));
  RenderJob full = id_job(dir / "walker.x", dir, "full");
  full.camera.turntable_deg = 360.0f;
  full.camera.elevation_deg = 20.0f;
  full.framing = playback::FrameRange{0, 29};
  RenderJob chunk = full;
  chunk.output.pattern = dir / "chunk.####.exr";
  chunk.frames = playback::FrameRange{10, 14};
  auto a = run_render_job(full);
  auto b = run_render_job(chunk);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->plan.orbit.target, b->plan.orbit.target);
  EXPECT_EQ(a->plan.orbit.distance, b->plan.orbit.distance);
  for (long k = 10; k <= 14; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%04ld.exr", k);
    EXPECT_EQ(test::read_bytes(dir / ("full." + std::string(name))),
              test::read_bytes(dir / ("chunk." + std::string(name))))
        << k;
  }
}

// --- The up axis -------------------------------------------------------------------------------

uint32_t frame_id(const fs::path& model, const std::string& frame) {
  auto loaded = anim::xfile::load_file(model);
  EXPECT_TRUE(loaded.has_value());
  return loaded ? static_cast<uint32_t>(loaded->hierarchy.find(frame)) : 0;
}

// The Z-up walker with --up-axis +Z stands: in every frame, still or turning, its head is above
// its feet on screen (image y grows down). With -Z it stands on its head; with the default +Y
// it lies along the view direction (nothing to assert about its height there).
TEST(UpAxis, ZUpWalkerStandsWithPlusZ) {
  TempDir dir;
  const XFile file = walker(/*z_up=*/true);
  keep(file, "walker_zup.x");
  test::write(dir / "walker.x", file);
  const uint32_t head = frame_id(dir / "walker.x", "Head");
  // Both feet: as the turntable turns, one hides the other (at 1 spp which frames show a sliver
  // of the hidden one depends on the sample pattern).
  const uint32_t foot = frame_id(dir / "walker.x", "FootL");
  const uint32_t other_foot = frame_id(dir / "walker.x", "FootR");
  ASSERT_NE(head, foot);
  ASSERT_NE(foot, other_foot);
  for (playback::UpAxis axis : {playback::UpAxis::pos_z, playback::UpAxis::neg_z}) {
    for (float turntable : {0.0f, 360.0f}) {
      const std::string name = std::string(axis == playback::UpAxis::pos_z ? "pz" : "nz") +
                               (turntable != 0.0f ? "t" : "s");
      RenderJob job = id_job(dir / "walker.x", dir, name);
      job.up_axis = axis;
      job.camera.turntable_deg = turntable;
      job.camera.elevation_deg = 10.0f;
      auto summary = run_render_job(job);
      ASSERT_TRUE(summary.has_value()) << summary.error().message;
      for (long k = 0; k <= summary->plan.frames.last; ++k) {
        char file_name[64];
        std::snprintf(file_name, sizeof file_name, "%s.%04ld.exr", name.c_str(), k);
        const ExrImage img = read_or_fail(dir / file_name);
        if (img.id.empty()) return;
        const double head_y = mean_y(img, head), foot_y = mean_y(img, foot, other_foot);
        ASSERT_FALSE(std::isnan(head_y) || std::isnan(foot_y)) << name << " frame " << k;
        if (axis == playback::UpAxis::pos_z) {
          EXPECT_LT(head_y + 10.0, foot_y) << name << " frame " << k;
        } else {
          EXPECT_GT(head_y, foot_y + 10.0) << name << " frame " << k;
        }
      }
      // The ground sits under the turned model: its lowest point is the feet's (up = 0).
      if (axis == playback::UpAxis::pos_z) {
        EXPECT_NEAR(summary->plan.ground_height, 0.0f, 1e-5f);
      }
    }
  }
}

// at(): the Z-up figure's (x, up, fwd) is model (x, −fwd, up), which +Z turns to world
// (x, up, fwd), the Y-up figure's model = world coordinates: the same figure, the same bound,
// ground and orbit.
TEST(UpAxis, TurnedZUpModelMatchesTheYUpOne) {
  TempDir dir;
  test::write(dir / "y.x", walker(false));
  test::write(dir / "z.x", walker(true));
  RenderJob y = id_job(dir / "y.x", dir, "y");
  RenderJob z = id_job(dir / "z.x", dir, "z");
  z.up_axis = playback::UpAxis::pos_z;
  y.frames = z.frames = playback::FrameRange{0, 0};
  auto a = run_render_job(y);
  auto b = run_render_job(z);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(glm::length(a->plan.bound.center - b->plan.bound.center), 0.0f, 1e-5f);
  EXPECT_NEAR(a->plan.bound.radius, b->plan.bound.radius, 1e-5f);
  EXPECT_NEAR(a->plan.ground_height, b->plan.ground_height, 1e-5f);
  EXPECT_NEAR(glm::length(a->plan.orbit.target - b->plan.orbit.target), 0.0f, 1e-4f);
  EXPECT_NEAR(a->plan.orbit.distance, b->plan.orbit.distance, 1e-4f);
}

}  // namespace
}  // namespace xanim::scenes::pipeline
