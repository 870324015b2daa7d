// SPDX-License-Identifier: MIT
// The overlays and the burn-in label end to end: a two-bone rig written as .X text, rendered
// through the job with an explicit camera whose projection the tests work out by hand; the EXRs
// read back with OpenEXR, the PNGs with oiiotool and the movie with ffmpeg.
//
// The rig, seen from the eye at (0, 0, -5) looking at +Z (fov 40°, 96x63 pixels: the focal
// length f = 31.5 / tan 20° = 86.55 pixels, a point (x, y, z) at pixel (48 + f·x/(z+5),
// 31.5 − f·y/(z+5))):
//
//        Hip (0,-1,0) ── Knee (0,0,0) ── Foot (1,0,0)      joints; bones Hip–Knee, Knee–Foot
//                                        ▓▓▓ Wall           a box x 0.5…1.5, y −0.5…0.5,
//                                                           z −2.5…−1.5: in front of Foot only
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline_test_util.h"
#include "render/burn_in.h"
#include "scenes/pipeline/overlay_layers.h"
#include "scenes/pipeline/render_job.h"

namespace xanim::scenes::pipeline {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::XFile;
using test::XFrame;

constexpr int kWidth = 96, kHeight = 63;
const double kFocal = 31.5 / std::tan(20.0 * std::acos(-1.0) / 180.0);

glm::dvec2 pixel_of(glm::dvec3 p) {
  return {48.0 + kFocal * p.x / (p.z + 5.0), 31.5 - kFocal * p.y / (p.z + 5.0)};
}

XFile two_bones() {
  XFile f;
  XFrame foot{"Foot", test::translate({1, 0, 0}), {}, {}};
  XFrame knee{"Knee", test::translate({0, 1, 0}), {}, {foot}};
  XFrame hip{"Hip", test::translate({0, -1, 0}), {}, {knee}};
  f.frames = {hip};
  // Outside any frame: it hangs from the loader's synthetic frame, which is no joint.
  f.meshes = {test::box({0.5, -0.5, -2.5}, {1.5, 0.5, -1.5})};
  return f;
}

RenderJob rig_job(const TempDir& dir, const std::string& name) {
  RenderJob job;
  job.model = dir / "rig.x";
  job.output.pattern = dir / (name + ".####.exr");
  job.settings.width = kWidth;
  job.settings.height = kHeight;
  job.settings.spp = 1;
  job.settings.ground.mode = render::GroundMode::none;
  job.camera.from = glm::vec3(0, 0, -5);
  job.camera.to = glm::vec3(0, 0, 0);
  job.frames = playback::FrameRange{0, 0};
  return job;
}

test::ExrImage render_rig(const TempDir& dir, const std::string& name,
                          playback::Overlays overlays) {
  RenderJob job = rig_job(dir, name);
  job.overlays = overlays;
  auto done = run_render_job(job);
  EXPECT_TRUE(done) << (done ? "" : done.error().message);
  std::string error;
  auto image = test::read_exr(dir / (name + ".0000.exr"), &error);
  EXPECT_TRUE(image) << error;
  return image ? *image : test::ExrImage{};
}

std::array<float, 4> at(const test::ExrImage& image, glm::dvec2 pixel) {
  const int x = static_cast<int>(std::floor(pixel.x)), y = static_cast<int>(std::floor(pixel.y));
  return image.rgba[static_cast<std::size_t>(y) * image.width + x];
}

// The pixel shows `color` (half precision) over everything.
void expect_color(const std::array<float, 4>& p, glm::vec3 color, const char* what) {
  EXPECT_NEAR(p[0], color.r, 2e-3) << what;
  EXPECT_NEAR(p[1], color.g, 2e-3) << what;
  EXPECT_NEAR(p[2], color.b, 2e-3) << what;
  EXPECT_EQ(p[3], 1.0f) << what;
}

TEST(OverlayLayers, TheSkeletonIsTheHierarchyWithoutTheSyntheticFrame) {
  TempDir dir;
  test::write(dir / "rig.x", two_bones());
  auto model = anim::xfile::load_file(dir / "rig.x");
  ASSERT_TRUE(model) << model.error().message;
  std::vector<anim::Mat4> world(model->hierarchy.size());
  ASSERT_TRUE(model->hierarchy.compute_world_from_local(world));
  const Skeleton s = posed_skeleton(*model, world);
  ASSERT_EQ(s.joints.size(), 3u);
  EXPECT_EQ(s.joints[0], glm::vec3(0, -1, 0));
  EXPECT_EQ(s.joints[1], glm::vec3(0, 0, 0));
  EXPECT_EQ(s.joints[2], glm::vec3(1, 0, 0));
  ASSERT_EQ(s.bones.size(), 2u);
  EXPECT_EQ(s.bones[1].a, glm::vec3(0, 0, 0));
  EXPECT_EQ(s.bones[1].b, glm::vec3(1, 0, 0));
  // The box's faces share no render vertex (a normal per face corner), so each face has its
  // own 4 sides and the diagonal of its two triangles: 30 edges.
  auto converted = convert_model(*model, {});
  ASSERT_TRUE(converted);
  EXPECT_EQ(posed_edges(*converted, world).size(), 30u);
  EXPECT_TRUE(overlay_layers({}, *model, *converted, world, 1.0f, 63).empty());
}

TEST(OverlayLayers, JointsLandWhereTheProjectionSaysAndTheWallHidesTheFootUnlessXray) {
  TempDir dir;
  test::write(dir / "rig.x", two_bones());
  playback::Overlays skeleton, xray;
  skeleton.skeleton = true;
  xray.skeleton_xray = true;
  const test::ExrImage plain = render_rig(dir, "plain", {});
  const test::ExrImage tested = render_rig(dir, "tested", skeleton);
  const test::ExrImage seen = render_rig(dir, "xray", xray);
  const glm::dvec2 hip = pixel_of({0, -1, 0}), knee = pixel_of({0, 0, 0}),
                   foot = pixel_of({1, 0, 0});
  // Knee (48, 31.5) and hip (48, 48.8): joint dots over the transparent background.
  for (const test::ExrImage* image : {&tested, &seen}) {
    expect_color(at(*image, knee), kJointColor, "knee");
    expect_color(at(*image, hip), kJointColor, "hip");
    // A quarter of the way from the knee to the foot, on the row the bone runs along (31.5),
    // left of the wall: the bone's colour.
    expect_color(at(*image, pixel_of({0.25, 0, 0})), kSkeletonColor, "knee-foot bone");
    EXPECT_EQ(at(*image, {10.5, 10.5})[3], 0.0f);  // far from everything: background
  }
  // Foot (65.3, 31.5) is behind the wall: the wall's own shading when depth-tested, the joint
  // with x-ray.
  EXPECT_EQ(at(tested, foot), at(plain, foot));
  expect_color(at(seen, foot), kJointColor, "foot through the wall");
  // The Z AOV was filled for the test only: the EXR has the channels the job asked for.
  EXPECT_TRUE(tested.z.empty());
  EXPECT_EQ(tested.attributes.at("xanim:overlay"), "skeleton");
  EXPECT_EQ(seen.attributes.at("xanim:overlay"), "skeleton-xray");
  EXPECT_EQ(plain.attributes.count("xanim:overlay"), 0u);
}

TEST(OverlayLayers, WireframeEdgesShowOnTheVisibleFacesOnly) {
  TempDir dir;
  test::write(dir / "rig.x", two_bones());
  playback::Overlays wire;
  wire.wireframe = true;
  const test::ExrImage plain = render_rig(dir, "plain", {});
  const test::ExrImage drawn = render_rig(dir, "wire", wire);
  // The front face's left edge x = 0.5 at depth 2.5: column 65.3, rows 14.2 to 48.8.
  const double edge_x = pixel_of({0.5, 0, -2.5}).x;
  EXPECT_NEAR(edge_x, 65.31, 0.01);
  const auto p = at(drawn, {edge_x, 31.5});
  EXPECT_NEAR(p[2], kWireframeColor.b, 0.25);  // most of the pixel is the edge's
  EXPECT_NE(p, at(plain, {edge_x, 31.5}));
  // The back face's right edge (x = 1.5 at depth 3.5, column 85.1) and its diagonals (x = 1 on
  // row 31, column 72.7) are behind the front face: hidden.
  EXPECT_EQ(at(drawn, {85.5, 31.5}), at(plain, {85.5, 31.5}));
  EXPECT_EQ(at(drawn, {72.5, 31.5}), at(plain, {72.5, 31.5}));
  EXPECT_EQ(at(drawn, {72.5, 25.5}), at(plain, {72.5, 25.5}));
}

TEST(OverlayLayers, ThreadCountsGiveTheSameBytes) {
  TempDir dir;
  test::write(dir / "rig.x", two_bones());
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (int threads : {1, 2}) {
    RenderJob job = rig_job(dir, std::string(threads == 1 ? "t1" : "t2"));
    job.overlays.skeleton = job.overlays.wireframe = true;
    job.settings.threads = threads;
    job.settings.tile_size = threads == 1 ? 8 : 16;
    job.settings.spp = 4;
    ASSERT_TRUE(run_render_job(job));
  }
  EXPECT_EQ(bytes(dir / "t1.0000.exr"), bytes(dir / "t2.0000.exr"));
}

// --- burn-in -----------------------------------------------------------------------------------

std::string oiiotool(const std::string& args) {
  return test::shell_output(std::string(XANIM_OIIOTOOL) + " " + args + " 2>&1");
}

TEST(BurnIn, TheLabelIsInThePngsAndTheMovieAndNotInTheExrs) {
  TempDir dir;
  test::write(dir / "rig.x", two_bones());
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (bool burn : {false, true}) {
    RenderJob job = rig_job(dir, burn ? "burn" : "clean");
    job.settings.width = 160;
    job.settings.height = 90;
    job.frames = playback::FrameRange{0, 1};
    job.output.png = true;
    job.output.burn_in = burn;
    job.output.previews = {dir / (burn ? "burn.mp4" : "clean.mp4")};
    auto done = run_render_job(job);
    ASSERT_TRUE(done) << done.error().message;
    if (burn) {
      JobPlan plan = done->plan;
      EXPECT_EQ(burn_in_lines(job, plan, 1),
                (std::vector<std::string>{"rig.x", "frame 1  0.033 s  00:00:00:01"}));
    }
  }
  // EXRs: the same bytes with and without the label.
  for (const char* k : {"0000", "0001"}) {
    EXPECT_EQ(bytes(dir / (std::string("burn.") + k + ".exr")),
              bytes(dir / (std::string("clean.") + k + ".exr")));
  }
  // PNGs (oiiotool): the label's box is dark with white text; outside it they are the same.
  const std::vector<std::string> lines = {"rig.x", "frame 0  0.000 s  00:00:00:00"};
  const render::LabelBox box = render::label_box(90, lines);
  const std::string crop = std::to_string(std::min(box.width, 160 - box.x)) + "x" +
                           std::to_string(box.height) + "+" + std::to_string(box.x) + "+" +
                           std::to_string(box.y);
  const std::string burn_png = dir / "burn.0000.png";
  const std::string clean_png = dir / "clean.0000.png";
  const std::string stats = oiiotool("'" + burn_png + "' --cut " + crop + " --printstats");
  EXPECT_NE(stats.find("Min: 0.062745 0.062745 0.062745 1.000000"), std::string::npos) << stats;
  EXPECT_NE(stats.find("Max: 1.000000 1.000000 1.000000 1.000000"), std::string::npos) << stats;
  const std::string band = "160x" + std::to_string(90 - box.y) + "+0+" + std::to_string(box.y);
  const std::string diff = oiiotool("'" + burn_png + "' --fill:color=0,0,0,0 " + band + " '" +
                                    clean_png + "' --fill:color=0,0,0,0 " + band + " --diff");
  EXPECT_NE(diff.find("PASS"), std::string::npos) << diff;
  EXPECT_EQ(oiiotool("'" + burn_png + "' '" + clean_png + "' --diff").find("PASS"),
            std::string::npos);
  // The movie's first frame (ffmpeg, RGB): the box is dark where the clean movie shows the
  // grey background, and some of its pixels are the text's white.
  auto first_frame = [&](const char* movie) {
    return test::shell_output("ffmpeg -v error -i '" + (dir / movie) +
                              "' -frames:v 1 -f rawvideo -pix_fmt rgb24 -");
  };
  const std::string burn_rgb = first_frame("burn.mp4"), clean_rgb = first_frame("clean.mp4");
  ASSERT_EQ(burn_rgb.size(), 160u * 90u * 3u);
  ASSERT_EQ(clean_rgb.size(), burn_rgb.size());
  double burn_sum = 0, clean_sum = 0;
  int white = 0, n = 0;
  for (int y = box.y; y < box.y + box.height; ++y) {
    for (int x = box.x; x < std::min(160, box.x + box.width); ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * 160 + x) * 3;
      burn_sum += static_cast<unsigned char>(burn_rgb[i]);
      clean_sum += static_cast<unsigned char>(clean_rgb[i]);
      white += static_cast<unsigned char>(burn_rgb[i]) > 200;
      ++n;
    }
  }
  EXPECT_LT(burn_sum / n, 90.0);
  EXPECT_NEAR(clean_sum / n, 128.0, 8.0);
  EXPECT_GT(white, 20);
}

}  // namespace
}  // namespace xanim::scenes::pipeline
