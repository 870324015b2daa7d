// SPDX-License-Identifier: MIT
// End-to-end tests of the render pipeline: .X text written by the test → load → frame loop →
// conversion → Embree → EXR files read back.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>

#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/version.h"
#include "pipeline_test_util.h"
#include "render/cryptomatte.h"
#include "render/image_io.h"
#include "scenes/pipeline/job_overrides.h"
#include "scenes/pipeline/render_job.h"

namespace xanim::scenes::pipeline {
namespace {

namespace fs = std::filesystem;
using test::ExrImage;
using test::TempDir;
using test::XFile;
using test::XFrame;

struct Collect : JobObserver {
  std::vector<std::string> warnings;
  std::vector<FrameReport> frames;
  void on_warning(const std::string& m) override { warnings.push_back(m); }
  void on_frame(const FrameReport& r) override { frames.push_back(r); }
};

// Settings that make shading predictable: key light only, hard, no ambient.
void plain_lighting(RenderJob& job) {
  job.settings.lighting.fill.radiance = glm::vec3(0.0f);
  job.settings.lighting.sky = glm::vec3(0.0f);
  job.settings.lighting.ao_samples = 0;
  job.settings.lighting.key.angular_diameter_deg = 0.0f;
  job.settings.lighting.rim.radiance = glm::vec3(0.0f);
}

RenderJob job_for(const fs::path& model, const TempDir& dir, const std::string& name = "f") {
  RenderJob job;
  job.model = model;
  job.output.pattern = dir / (name + ".####.exr");
  job.settings.width = 64;
  job.settings.height = 48;
  job.settings.spp = 2;
  // The analytic tests' camera: eye level, still, no ground (the studio defaults have tests of
  // their own).
  job.camera.elevation_deg = 0.0f;
  job.camera.turntable_deg = 0.0f;
  job.settings.ground.mode = render::GroundMode::none;
  return job;
}

ExrImage read_or_fail(const std::string& path) {
  std::string error;
  auto img = test::read_exr(path, &error);
  EXPECT_TRUE(img.has_value()) << path << ": " << error;
  return img ? *img : ExrImage{};
}

JobSummary run_or_fail(const RenderJob& job, JobObserver* observer = nullptr) {
  auto result = run_render_job(job, observer);
  EXPECT_TRUE(result.has_value()) << (result ? "" : result.error().message);
  return result ? *result : JobSummary{};
}

// A file with one animated frame "Mover" translated along +X over 1 s at 30 ticks/s.
XFile moving_box() {
  XFile f;
  XFrame root{"Root", glm::dmat4(1.0), {}, {}};
  XFrame mover{"Mover", glm::dmat4(1.0), {test::box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5})}, {}};
  mover.meshes[0].materials = {test::XMaterial{}};
  root.children.push_back(mover);
  XFrame still{"Still", test::translate({0, -1.5, 0}), {test::box({-2, -0.2, -2}, {2, 0, 2})}, {}};
  root.children.push_back(still);
  f.frames.push_back(root);
  test::XAnimationSet set{"Move", 30.0, {}};
  set.animations.push_back({"Mover", {}, {{0, {-1, 0, 0}}, {30, {1, 0, 0}}}, {}});
  f.sets.push_back(set);
  return f;
}

// --- Analytic answers through the whole pipeline ---------------------------------------------

TEST(RenderJobAnalytic, SphereSilhouetteMatchesProjectedRadius) {
  TempDir dir;
  XFile f;
  f.frames.push_back({"Ball", glm::dmat4(1.0), {test::uv_sphere(1.0, 96, 192)}, {}});
  test::write(dir / "sphere.x", f);
  RenderJob job = job_for(dir / "sphere.x", dir);
  job.settings.width = 160;
  job.settings.height = 90;
  job.settings.spp = 16;
  const float distance = 4.0f, fov = 40.0f;
  job.camera.from = glm::vec3(0, 0, -distance);
  job.camera.to = glm::vec3(0.0f);
  job.camera.fov_deg = fov;
  run_or_fail(job);
  const ExrImage img = read_or_fail(dir / "f.0000.exr");
  const double expected_px = std::tan(std::asin(1.0 / distance)) /
                             std::tan(fov * std::numbers::pi / 360.0) * (img.height / 2.0);
  EXPECT_NEAR(std::sqrt(test::coverage(img) / std::numbers::pi), expected_px, 0.5);
  const glm::dvec2 c = test::alpha_centroid(img);
  EXPECT_NEAR(c.x, 80.0, 0.5);
  EXPECT_NEAR(c.y, 45.0, 0.5);
}

TEST(RenderJobAnalytic, DefaultCameraFitsTheSilhouetteWithTheMargin) {
  TempDir dir;
  XFile f;
  f.frames.push_back({"Ball", test::translate({3, 1, 2}), {test::uv_sphere(2.0, 48, 96)}, {}});
  test::write(dir / "sphere.x", f);
  RenderJob job = job_for(dir / "sphere.x", dir);
  job.settings.width = 96;
  job.settings.height = 96;
  job.settings.spp = 4;
  run_or_fail(job);
  const ExrImage img = read_or_fail(dir / "f.0000.exr");
  // Centred, and nothing touches the border (the margin).
  const glm::dvec2 c = test::alpha_centroid(img);
  EXPECT_NEAR(c.x, 48.0, 0.75);
  EXPECT_NEAR(c.y, 48.0, 0.75);
  for (int i = 0; i < 96; ++i) {
    EXPECT_EQ(img.rgba[i][3], 0.0f);            // top row
    EXPECT_EQ(img.rgba[95 * 96 + i][3], 0.0f);  // bottom row
    EXPECT_EQ(img.rgba[i * 96][3], 0.0f);       // left column
  }
  // The fit is to the vertices (render/framing.h), which lie on the sphere: its silhouette
  // circle reaches 1 / (1 + margin) of the half image, 48 / 1.1 = 43.6 pixels.
  EXPECT_NEAR(std::sqrt(test::coverage(img) / std::numbers::pi), 48.0 / 1.1, 0.5);
}

TEST(RenderJobAnalytic, PlaneUnderDirectionalLightIsLambertian) {
  TempDir dir;
  XFile f;
  test::XMesh quad = test::quad(4.0);
  test::XMaterial m;
  m.rgba = {0.8, 0.5, 0.25, 1.0};
  quad.materials = {m};
  f.frames.push_back({"Wall", glm::dmat4(1.0), {quad}, {}});
  test::write(dir / "wall.x", f);
  for (float angle_deg : {0.0f, 30.0f, 60.0f}) {
    RenderJob job = job_for(dir / "wall.x", dir);
    job.settings.width = job.settings.height = 32;
    job.settings.spp = 1;
    job.camera.from = glm::vec3(0, 0, -3);
    job.camera.to = glm::vec3(0.0f);
    plain_lighting(job);
    const float a = angle_deg * std::numbers::pi_v<float> / 180.0f;
    job.settings.lighting.key.direction_to_light = glm::vec3(0.0f, std::sin(a), -std::cos(a));
    job.settings.lighting.key.radiance = glm::vec3(1.0f, 0.5f, 2.0f);
    run_or_fail(job);
    const ExrImage img = read_or_fail(dir / "f.0000.exr");
    const glm::vec3 expected =
        glm::vec3(0.8f, 0.5f, 0.25f) * glm::vec3(1.0f, 0.5f, 2.0f) * std::cos(a);
    for (const auto& p : img.rgba) {
      ASSERT_EQ(p[3], 1.0f);
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(p[c], expected[c], 0.01f * expected[c]) << "angle " << angle_deg;
      }
    }
  }
}

// --- Material alpha (Direct3D 9's alpha blending) --------------------------------------------

// Direct3D 9 draws with alpha blending off unless the application turns it on
// (D3DRS_ALPHABLENDENABLE is FALSE by default), so material and vertex-colour alpha change
// nothing there: the SDK's airplane_2.x and Dwarf.x, whose every material has alpha 0, show
// solid. A box whose only material has diffuse alpha 0 and whose vertex colours are white with
// alpha 0.5 renders, by default, the very pixels of the same box with alpha 1 and no colours:
// the full coverage, the material's colour, its shadow on the catcher, its ambient occlusion;
// one warning names the model and the flag. With alpha blending on (RenderJob::alpha_blend,
// from --alpha-blend or a scene file's "alpha_blend") alpha is opacity: the alpha-0 box is not
// there at all, not even its shadow, and the warning says so; the alpha-1 box is unchanged.
TEST(RenderJobMaterials, AlphaIsIgnoredUnlessAlphaBlendingIsOn) {
  TempDir dir;
  auto write_box = [&](const std::string& file, double alpha, double vertex_alpha) {
    test::XMesh box = test::box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5});
    test::XMaterial m;
    m.rgba = {0.8, 0.5, 0.25, alpha};
    box.materials = {m};
    if (vertex_alpha < 1.0) {
      box.colors.assign(box.positions.size(), glm::dvec4(1.0, 1.0, 1.0, vertex_alpha));
    }
    XFile f;
    f.frames.push_back({"Box", glm::dmat4(1.0), {box}, {}});
    test::write(dir / file, f);
  };
  write_box("solid.x", 1.0, 1.0);
  write_box("clear.x", 0.0, 0.5);
  auto render = [&](const std::string& model, bool blend, Collect& log) {
    const std::string name = model + (blend ? "-blend" : "");
    RenderJob job = job_for(dir / model, dir, name);
    job.settings.width = 48;
    job.settings.height = 36;
    job.settings.spp = 2;
    job.frames = playback::FrameRange{0, 0};
    job.camera.elevation_deg = 30.0f;
    job.settings.ground.mode = render::GroundMode::shadow_catcher;
    if (blend) {
      JobOverrides flags;  // as --alpha-blend gives it
      flags.alpha_blend = true;
      apply(flags, job);
    }
    run_or_fail(job, &log);
    return read_or_fail(dir / (name + ".0000.exr"));
  };
  Collect solid_log, clear_log;
  const ExrImage solid = render("solid.x", false, solid_log);
  const ExrImage clear = render("clear.x", false, clear_log);
  EXPECT_GT(test::coverage(solid), 0.2 * 48 * 36);
  ASSERT_EQ(solid.rgba.size(), clear.rgba.size());
  EXPECT_TRUE(solid.rgba == clear.rgba);
  EXPECT_TRUE(solid_log.warnings.empty()) << solid_log.warnings.front();
  ASSERT_EQ(clear_log.warnings.size(), 1u);
  const std::string& w = clear_log.warnings[0];
  EXPECT_NE(w.find("clear.x"), std::string::npos) << w;
  EXPECT_NE(w.find("alpha 0"), std::string::npos) << w;
  EXPECT_NE(w.find("drawn opaque"), std::string::npos) << w;
  EXPECT_NE(w.find("--alpha-blend"), std::string::npos) << w;

  Collect solid_blend_log, clear_blend_log;
  EXPECT_TRUE(render("solid.x", true, solid_blend_log).rgba == solid.rgba);
  EXPECT_TRUE(solid_blend_log.warnings.empty()) << solid_blend_log.warnings.front();
  EXPECT_EQ(test::coverage(render("clear.x", true, clear_blend_log)), 0.0);
  ASSERT_EQ(clear_blend_log.warnings.size(), 1u);
  const std::string& wb = clear_blend_log.warnings[0];
  EXPECT_NE(wb.find("nothing of the model is seen"), std::string::npos) << wb;
  EXPECT_NE(wb.find("--alpha-blend"), std::string::npos) << wb;
}

// --- Coordinate system ---------------------------------------------------------------------------

// D3D is left-handed, +Y up, and the default camera looks from -Z towards +Z: +X is image-right,
// +Y image-up, and -Z nearer the camera. The id AOV is the frame index (parents first: Root 0,
// Right 1, Up 2, Near 3).
TEST(RenderJobHandedness, DefaultFrontCameraPlusXRightPlusYUpMinusZNear) {
  TempDir dir;
  XFile f;
  XFrame root{"Root", glm::dmat4(1.0), {}, {}};
  const test::XMesh cube = test::box({-0.3, -0.3, -0.3}, {0.3, 0.3, 0.3});
  root.children.push_back({"Right", test::translate({1.5, 0, 0}), {cube}, {}});
  root.children.push_back({"Up", test::translate({0, 1.5, 0}), {cube}, {}});
  root.children.push_back({"Near", test::translate({-1.5, -1.5, -1.5}), {cube}, {}});
  f.frames.push_back(root);
  test::write(dir / "axes.x", f);
  RenderJob job = job_for(dir / "axes.x", dir);
  job.settings.width = job.settings.height = 96;
  job.settings.aov_depth = job.settings.aov_normal = job.settings.aov_id = true;
  run_or_fail(job);
  const ExrImage img = read_or_fail(dir / "f.0000.exr");
  ASSERT_EQ(img.id.size(), img.rgba.size());
  ASSERT_EQ(img.z.size(), img.rgba.size());
  glm::dvec2 sum[4]{};
  double count[4]{}, depth[4]{};
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * img.width + x;
      const uint32_t id = img.id[i];
      if (id > 3) continue;
      sum[id] += glm::dvec2(x + 0.5, y + 0.5);
      count[id] += 1;
      depth[id] += img.z[i];
    }
  }
  ASSERT_GT(count[1], 20);
  ASSERT_GT(count[2], 20);
  ASSERT_GT(count[3], 20);
  EXPECT_EQ(count[0], 0);  // Root holds no mesh
  const glm::dvec2 right = sum[1] / count[1], up = sum[2] / count[2], near = sum[3] / count[3];
  EXPECT_GT(right.x, 60);  // right half
  EXPECT_LT(up.y, 40);     // top half (image y grows down)
  EXPECT_LT(near.x, 48);   // -X: left, -Y: bottom
  EXPECT_GT(near.y, 48);
  EXPECT_LT(depth[3] / count[3], depth[1] / count[1]);  // -Z is closer
  // Each pixel is metadata-complete.
  EXPECT_TRUE(img.has_world_to_camera);
  EXPECT_TRUE(img.has_world_to_ndc);
}

// --- Cryptomatte ----------------------------------------------------------------------------

// A frame's pixels read back through OIIO, and what a Cryptomatte decoder makes of them.
struct CryptoFrame {
  OIIO::ImageSpec spec;
  std::vector<float> px;

  explicit CryptoFrame(OIIO::ImageInput& in) : spec(in.spec()) {
    px.resize(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
    EXPECT_TRUE(in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()))
        << in.geterror();
  }
  float at(int x, int y, const std::string& channel) const {
    return px[(static_cast<std::size_t>(y) * spec.width + x) * spec.nchannels +
              spec.channelindex(channel)];
  }
  // The decoder's matte of `name` at (x, y): the sum of the coverages of the ranks holding its
  // id (Cryptomatte 1.2.0).
  float matte(int x, int y, const std::string& name) const {
    const float id = render::cryptomatte_id_from_bits(render::cryptomatte_name_id_bits(name));
    float sum = 0.0f;
    for (const char* layer : {"CryptoObject00", "CryptoObject01", "CryptoObject02"}) {
      if (at(x, y, layer + std::string(".R")) == id) sum += at(x, y, layer + std::string(".G"));
      if (at(x, y, layer + std::string(".B")) == id) sum += at(x, y, layer + std::string(".A"));
    }
    return sum;
  }
};

// Root ─┬─ Body (a box)          frames 0, 1, 2, 3 (parents first)
//       └─ Arm ── Hand (a box)
// A mesh's Cryptomatte name is the full path of the frame that owns it. --aovs (the overrides
// the CLI and scene files use) writes Z, N and the CryptoObject layer, not the integer id.
TEST(RenderJobCryptomatte, AovsWriteTheCryptoObjectLayerNamedByFramePaths) {
  TempDir dir;
  XFile f;
  XFrame root{"Root", glm::dmat4(1.0), {}, {}};
  root.children.push_back({"Body",
                           test::translate({-0.8, 0, 0}),
                           {test::box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5})},
                           {}});
  XFrame arm{"Arm", test::translate({0.8, 0, 0}), {}, {}};
  arm.children.push_back(
      {"Hand", test::translate({0, 0.3, 0}), {test::box({-0.3, -0.3, -0.3}, {0.3, 0.3, 0.3})}, {}});
  root.children.push_back(arm);
  f.frames.push_back(root);
  test::write(dir / "arm.x", f);
  RenderJob job = job_for(dir / "arm.x", dir);
  job.settings.spp = 4;
  JobOverrides flags;
  flags.aovs = true;
  apply(flags, job);
  EXPECT_FALSE(job.settings.aov_id);
  run_or_fail(job);

  auto in = OIIO::ImageInput::open(dir / "f.0000.exr");
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec spec = in->spec();
  std::vector<std::string> expected_channels = {"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z"};
  for (const char* layer : {"CryptoObject00", "CryptoObject01", "CryptoObject02"}) {
    for (const char* c : {".R", ".G", ".B", ".A"})
      expected_channels.push_back(layer + std::string(c));
  }
  std::vector<std::string> channels = spec.channelnames;
  std::sort(channels.begin(), channels.end());
  std::sort(expected_channels.begin(), expected_channels.end());
  EXPECT_EQ(channels, expected_channels);  // no "id"
  const nlohmann::json manifest =
      nlohmann::json::parse(spec.get_string_attribute("cryptomatte/3ae39a5/manifest"));
  EXPECT_EQ(manifest,
            nlohmann::json::parse(
                R"({"Root/Arm/Hand":")" +
                render::cryptomatte_hex(render::cryptomatte_name_id_bits("Root/Arm/Hand")) +
                R"(","Root/Body":")" +
                render::cryptomatte_hex(render::cryptomatte_name_id_bits("Root/Body")) + R"("})"));
  EXPECT_EQ(spec.get_string_attribute("cryptomatte/3ae39a5/name"), "CryptoObject");
  EXPECT_NE(spec.get_string_attribute("xanim:Z").find("view-axis depth"), std::string::npos);

  const CryptoFrame frame(*in);
  // The decoder's matte per name: Body in the left half, Hand in the right, together the whole
  // alpha (every hit is one of them).
  double left[2] = {0, 0}, right[2] = {0, 0};
  const char* names[2] = {"Root/Body", "Root/Arm/Hand"};
  for (int y = 0; y < spec.height; ++y) {
    for (int x = 0; x < spec.width; ++x) {
      float sum = 0.0f;
      for (int n = 0; n < 2; ++n) {
        const float matte = frame.matte(x, y, names[n]);
        (x < spec.width / 2 ? left : right)[n] += matte;
        sum += matte;
      }
      ASSERT_NEAR(sum, frame.at(x, y, "A"), 1e-3f) << x << ", " << y;
    }
  }
  EXPECT_GT(left[0], 100.0);
  EXPECT_EQ(right[0], 0.0);
  EXPECT_GT(right[1], 30.0);
  EXPECT_EQ(left[1], 0.0);
}

// model_scene.h: a mesh that hangs from no named frame (written at the top level, or inside
// unnamed frames only) is named after itself: its own name, else "mesh<N>" with N its index in
// the model's mesh list (the "#N" of the loader's messages; meshes inside frames come first).
// Three meshes side by side, seen from the front:
//   x:   -1.2              0                  +1.2
//        Mesh Ball         Mesh (unnamed)     Frame (unnamed) { Frame (unnamed) { Mesh } }
//        top level, #1     top level, #2      #0
// Each name has its own matte, non-zero exactly over its mesh, and iinfo (what users run) shows
// the names in the manifest. Before, all three were "" and shared one matte.
TEST(RenderJobCryptomatte, MeshesOutsideNamedFramesAreNamedAfterThemselves) {
  TempDir dir;
  auto at = [](test::XMesh m, double x) {
    for (glm::dvec3& p : m.positions) p.x += x;
    return m;
  };
  XFile f;
  test::XMesh ball = at(test::uv_sphere(0.45, 12, 24), -1.2);
  ball.name = "Ball";
  test::XMesh box = test::box({-0.4, -0.4, -0.4}, {0.4, 0.4, 0.4});
  box.name = "";
  f.meshes = {ball, box};
  XFrame inner{"", glm::dmat4(1.0), {at(box, 1.2)}, {}};
  f.frames.push_back({"", glm::dmat4(1.0), {}, {inner}});
  test::write(dir / "loose.x", f);
  RenderJob job = job_for(dir / "loose.x", dir);
  job.settings.width = 72;
  job.settings.height = 24;
  job.settings.spp = 4;
  job.camera.from = glm::vec3(0.0f, 0.0f, -6.0f);
  job.camera.to = glm::vec3(0.0f);
  // 1.2 units across 6 units away: the three thirds of the 3.6-unit-wide image, one each.
  job.camera.fov_deg = 2.0f * std::atan(0.6f / 6.0f) * 180.0f / std::numbers::pi_v<float>;
  job.frames = playback::FrameRange{0, 0};
  job.settings.aov_cryptomatte = true;
  run_or_fail(job);

  const std::string path = dir / "f.0000.exr";
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in) << OIIO::geterror();
  const nlohmann::json manifest =
      nlohmann::json::parse(in->spec().get_string_attribute("cryptomatte/3ae39a5/manifest"));
  const char* names[3] = {"Ball", "mesh2", "mesh0"};  // left to right
  nlohmann::json expected = nlohmann::json::object();
  for (const char* name : names)
    expected[name] = render::cryptomatte_hex(render::cryptomatte_name_id_bits(name));
  EXPECT_EQ(manifest, expected);
  const std::string info = test::shell_output(std::string(XANIM_IINFO) + " -v '" + path + "' 2>&1");
  const std::size_t line = info.find("cryptomatte/3ae39a5/manifest:");
  ASSERT_NE(line, std::string::npos) << info;
  const std::string manifest_line = info.substr(line, info.find('\n', line) - line);
  for (const char* name : names) {
    EXPECT_NE(manifest_line.find(std::string("\\\"") + name + "\\\""), std::string::npos)
        << name << "\n"
        << manifest_line;
  }

  // Each matte lies over its own third of the image, and the three add up to the alpha.
  const CryptoFrame frame(*in);
  double inside[3] = {0, 0, 0}, outside[3] = {0, 0, 0};
  for (int y = 0; y < frame.spec.height; ++y) {
    for (int x = 0; x < frame.spec.width; ++x) {
      float sum = 0.0f;
      for (int n = 0; n < 3; ++n) {
        const float matte = frame.matte(x, y, names[n]);
        (x * 3 / frame.spec.width == n ? inside : outside)[n] += matte;
        sum += matte;
      }
      ASSERT_NEAR(sum, frame.at(x, y, "A"), 1e-3f) << x << ", " << y;
    }
  }
  for (int n = 0; n < 3; ++n) {
    EXPECT_GT(inside[n], 20.0) << names[n];
    EXPECT_EQ(outside[n], 0.0) << names[n];
  }
}

// Compressions that change 32-bit float bits (pxr24, dwaa, dwab) would corrupt the ids: with
// --aovs they are a usage error before anything renders or is written. Without --aovs they
// stay allowed, and b44/b44a (lossy on half colour only) are allowed with it.
TEST(RenderJobCryptomatte, LossyFloatCompressionsAreRefusedBeforeRendering) {
  TempDir dir;
  XFile f;
  f.frames.push_back(
      {"Root", glm::dmat4(1.0), {test::box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5})}, {}});
  test::write(dir / "box.x", f);
  for (const render::ExrCompression c :
       {render::ExrCompression::pxr24, render::ExrCompression::dwaa,
        render::ExrCompression::dwab}) {
    RenderJob job = job_for(dir / "box.x", dir, "lossy");
    job.settings.aov_cryptomatte = true;
    job.output.compression = c;
    const auto result = run_render_job(job);
    ASSERT_FALSE(result.has_value());
    EXPECT_EQ(result.error().kind, ErrorKind::usage);
    const std::string& m = result.error().message;
    EXPECT_NE(m.find("--compression " + std::string(render::exr_compression_name(c))),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("Cryptomatte"), std::string::npos) << m;
    job.settings.aov_cryptomatte = false;
    EXPECT_TRUE(validate(job).has_value());
  }
  EXPECT_FALSE(fs::exists(dir / "lossy.0000.exr"));
  RenderJob job = job_for(dir / "box.x", dir, "b44");
  job.settings.aov_cryptomatte = true;
  job.output.compression = render::ExrCompression::b44;
  run_or_fail(job);
  EXPECT_TRUE(fs::exists(dir / "b44.0000.exr"));
}

// render_job.h: with no compression asked for, a frame of up to 640x360 pixels is written with
// ZIP and a larger one with PIZ (render::default_exr_compression); an explicit one is kept.
TEST(RenderJobOutputs, DefaultCompressionFollowsTheFrameSize) {
  EXPECT_EQ(render::default_exr_compression(640, 360), render::ExrCompression::zip);
  EXPECT_EQ(render::default_exr_compression(641, 360), render::ExrCompression::piz);
  EXPECT_EQ(render::default_exr_compression(160, 90), render::ExrCompression::zip);
  EXPECT_EQ(render::default_exr_compression(1920, 1080), render::ExrCompression::piz);
  TempDir dir;
  XFile f;
  f.frames.push_back(
      {"Root", glm::dmat4(1.0), {test::box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5})}, {}});
  test::write(dir / "box.x", f);
  struct Case {
    int width, height;
    std::optional<render::ExrCompression> asked;
    Imf::Compression written;
  };
  for (const Case& c : {Case{32, 24, std::nullopt, Imf::ZIP_COMPRESSION},
                        Case{700, 400, std::nullopt, Imf::PIZ_COMPRESSION},
                        Case{32, 24, render::ExrCompression::rle, Imf::RLE_COMPRESSION}}) {
    RenderJob job = job_for(dir / "box.x", dir, "c");
    job.frames = playback::FrameRange{0, 0};
    job.settings.width = c.width;
    job.settings.height = c.height;
    job.settings.spp = 1;
    job.output.compression = c.asked;
    run_or_fail(job);
    EXPECT_EQ(Imf::InputFile((dir / "c.0000.exr").c_str()).header().compression(), c.written)
        << c.width << "x" << c.height;
  }
}

// A frame with a mirroring matrix renders exactly like the same geometry mirrored in the file.
TEST(RenderJobHandedness, MirroredFrameMatchesMirroredGeometry) {
  TempDir dir;
  test::XMesh ell = test::l_shape();
  XFile mirrored_frame;
  mirrored_frame.frames.push_back({"M", test::scale({-1, 1, 1}), {ell}, {}});
  test::write(dir / "a.x", mirrored_frame);
  test::XMesh baked = ell;
  for (auto& p : baked.positions) p.x = -p.x;
  for (auto& n : baked.normals) n.x = -n.x;
  XFile baked_file;
  baked_file.frames.push_back({"M", glm::dmat4(1.0), {baked}, {}});
  test::write(dir / "b.x", baked_file);
  RenderJob a = job_for(dir / "a.x", dir, "a"), b = job_for(dir / "b.x", dir, "b");
  for (RenderJob* j : {&a, &b}) {
    j->camera.from = glm::vec3(0.5f, 1.0f, -4.0f);
    j->camera.to = glm::vec3(0.0f, 0.5f, 0.0f);
    j->settings.spp = 4;
    run_or_fail(*j);
  }
  const ExrImage ia = read_or_fail(dir / "a.0000.exr"), ib = read_or_fail(dir / "b.0000.exr");
  ASSERT_EQ(ia.rgba.size(), ib.rgba.size());
  int differing = 0;
  for (std::size_t i = 0; i < ia.rgba.size(); ++i) {
    for (int c = 0; c < 4; ++c) differing += std::fabs(ia.rgba[i][c] - ib.rgba[i][c]) > 2e-3f;
  }
  EXPECT_LE(differing, 3);  // rare grazing-edge pixels may round differently
  // The mirrored L's foot points to -X: most coverage left of the image centre.
  EXPECT_LT(test::alpha_centroid(ia).x, 32.0);
}

// --- Skinning
// -------------------------------------------------------------------------------------

// A skinned quad fully weighted to an animated bone renders exactly like a rigid quad carried by
// that bone, frame by frame.
TEST(RenderJobSkinning, FullyWeightedSkinFollowsItsBone) {
  TempDir dir;
  test::XMesh quad = test::quad(0.5);
  test::XAnimationSet set{"Move", 30.0, {}};
  set.animations.push_back({"Bone", {}, {{0, {-1, 0, 0}}, {30, {1, 0.5, 0}}}, {}});
  XFile rigid;
  rigid.frames.push_back({"Root", glm::dmat4(1.0), {}, {{"Bone", glm::dmat4(1.0), {quad}, {}}}});
  rigid.sets = {set};
  test::write(dir / "rigid.x", rigid);
  XFile skinned;
  test::XMesh skin_quad = quad;
  // The bone's file matrix (+2 Y) is replaced by the animation; with an identity offset the
  // skinned vertices are world_from_bone · p, exactly the rigid quad's.
  skin_quad.skin = {{"Bone", {0, 1, 2, 3}, {1, 1, 1, 1}, glm::dmat4(1.0)}};
  skinned.frames.push_back(
      {"Root", glm::dmat4(1.0), {skin_quad}, {{"Bone", test::translate({0, 2, 0}), {}, {}}}});
  skinned.sets = {set};
  test::write(dir / "skinned.x", skinned);
  RenderJob a = job_for(dir / "rigid.x", dir, "a"), b = job_for(dir / "skinned.x", dir, "b");
  for (RenderJob* j : {&a, &b}) {
    j->frames = playback::FrameRange{0, 3};
    j->timeline.fps = 10;
    j->camera.from = glm::vec3(0, 0, -4);
    run_or_fail(*j);
  }
  for (int k = 0; k <= 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, ".%04d.exr", k);
    const ExrImage ia = read_or_fail(dir / ("a" + std::string(name)));
    const ExrImage ib = read_or_fail(dir / ("b" + std::string(name)));
    ASSERT_EQ(ia.rgba.size(), ib.rgba.size());
    EXPECT_NEAR(test::coverage(ia), test::coverage(ib), 1.0) << "frame " << k;
    const glm::dvec2 ca = test::alpha_centroid(ia), cb = test::alpha_centroid(ib);
    EXPECT_NEAR(ca.x, cb.x, 0.05) << "frame " << k;
    EXPECT_NEAR(ca.y, cb.y, 0.05) << "frame " << k;
  }
}

// --- Frame loop, determinism, chunks
// ----------------------------------------------------------------

TEST(RenderJobDeterminism, BitIdenticalFilesForAnyThreadCount) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob one = job_for(dir / "m.x", dir, "one"), two = job_for(dir / "m.x", dir, "two");
  one.settings.threads = 1;
  two.settings.threads = 2;
  for (RenderJob* j : {&one, &two}) {
    j->frames = playback::FrameRange{0, 2};
    j->settings.spp = 3;
    j->settings.aov_depth = j->settings.aov_normal = j->settings.aov_id = true;
    j->settings.ground.mode = render::GroundMode::shadow_catcher;
    j->camera.elevation_deg = 20;
    run_or_fail(*j);
  }
  for (const char* k : {"0000", "0001", "0002"}) {
    const std::string a = test::read_bytes(dir / ("one." + std::string(k) + ".exr"));
    const std::string b = test::read_bytes(dir / ("two." + std::string(k) + ".exr"));
    ASSERT_GT(a.size(), 100u);
    EXPECT_TRUE(a == b) << "frame " << k << " differs between 1 and 2 threads";
  }
}

// Frames before a chunk are simulated and the camera frames the shot whatever frames are
// rendered, so a chunk is the same frames of a full render, byte for byte, turntable, ground
// and moving bound included, with no extra flag. The shot of a bare model is its default range
// (one 1 s period = frames 0-5 at 6 fps); a scene file's is its timeline frames.
TEST(RenderJobFrameLoop, ChunkEqualsTheSameFramesOfAFullRender) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob full = job_for(dir / "m.x", dir, "full"), chunk = job_for(dir / "m.x", dir, "chunk");
  chunk.frames = playback::FrameRange{3, 5};
  for (RenderJob* j : {&full, &chunk}) {
    j->camera.turntable_deg = 90;
    j->settings.ground.mode = render::GroundMode::shadow_catcher;
    j->timeline.fps = 6;
    EXPECT_EQ(run_or_fail(*j).plan.framing, (playback::FrameRange{0, 5}));
  }
  EXPECT_FALSE(fs::exists(dir / "chunk.0002.exr"));
  for (const char* k : {"0003", "0004", "0005"}) {
    EXPECT_TRUE(test::read_bytes(dir / ("full." + std::string(k) + ".exr")) ==
                test::read_bytes(dir / ("chunk." + std::string(k) + ".exr")))
        << "frame " << k;
  }
  // A shot given as such (a scene file's timeline frames) frames every chunk the same way, and
  // --framing still overrides it.
  RenderJob shot = job_for(dir / "m.x", dir, "shot");
  shot.frames = playback::FrameRange{4, 4};
  shot.shot = playback::FrameRange{0, 5};
  shot.camera.turntable_deg = 90;
  shot.settings.ground.mode = render::GroundMode::shadow_catcher;
  shot.timeline.fps = 6;
  run_or_fail(shot);
  EXPECT_TRUE(test::read_bytes(dir / "full.0004.exr") == test::read_bytes(dir / "shot.0004.exr"));
  shot.framing = playback::FrameRange{4, 4};
  EXPECT_EQ(run_or_fail(shot).plan.framing, (playback::FrameRange{4, 4}));
  EXPECT_FALSE(test::read_bytes(dir / "full.0004.exr") == test::read_bytes(dir / "shot.0004.exr"));
}

// A frame list renders its frames only, each the same bytes as in a full render (the frames in
// between are simulated), reported in order with their positions among the listed frames.
TEST(RenderJobFrameLoop, AFrameListRendersTheSameFramesAsTheFullRange) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob full = job_for(dir / "m.x", dir, "full"), listed = job_for(dir / "m.x", dir, "list");
  listed.frames = playback::FrameRange{1, 5};
  listed.frame_list = {1, 4, 5};
  for (RenderJob* j : {&full, &listed}) j->timeline.fps = 6;
  run_or_fail(full);
  Collect c;
  const JobSummary s = run_or_fail(listed, &c);
  EXPECT_EQ(s.plan.frame_count(), 3);
  EXPECT_EQ(s.plan.frames_text(), "1,4-5");
  ASSERT_EQ(c.frames.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(c.frames[i].frame, listed.frame_list[i]);
    EXPECT_EQ(c.frames[i].index, static_cast<long>(i));
    EXPECT_EQ(c.frames[i].count, 3);
  }
  for (const char* k : {"0000", "0002", "0003"}) {
    EXPECT_FALSE(fs::exists(dir / ("list." + std::string(k) + ".exr"))) << k;
  }
  for (const char* k : {"0001", "0004", "0005"}) {
    EXPECT_TRUE(test::read_bytes(dir / ("full." + std::string(k) + ".exr")) ==
                test::read_bytes(dir / ("list." + std::string(k) + ".exr")))
        << "frame " << k;
  }
  // A list outside its range, unsorted, or with a preview movie (which needs consecutive
  // frames) is refused before anything is done.
  RenderJob bad = listed;
  bad.frame_list = {1, 7};
  EXPECT_FALSE(validate(bad).has_value());
  bad.frame_list = {4, 1};
  EXPECT_FALSE(validate(bad).has_value());
  bad.frame_list = {1, 4};
  bad.output.previews = {(dir / "p.mp4")};
  auto refused = validate(bad);
  ASSERT_FALSE(refused.has_value());
  EXPECT_NE(refused.error().message.find("not a frame list"), std::string::npos)
      << refused.error().message;
}

TEST(RenderJobFrameLoop, MetadataRecordsFrameTimesAndModel) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.frames = playback::FrameRange{2, 3};
  job.timeline.fps = 10;
  job.timeline.start_s = 0.25;
  Collect c;
  const JobSummary s = run_or_fail(job, &c);
  EXPECT_EQ(s.rendered, 2);
  ASSERT_EQ(c.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(c.frames[0].time_s, 0.45);
  const ExrImage img = read_or_fail(dir / "f.0003.exr");
  EXPECT_EQ(img.attributes.at("xanim:frame"), "3");
  EXPECT_DOUBLE_EQ(std::stod(img.attributes.at("xanim:time_s")), 0.25 + 3 / 10.0);
  EXPECT_DOUBLE_EQ(std::stod(img.attributes.at("xanim:global_time_s")), 0.25 + 3 / 10.0);
  EXPECT_EQ(img.attributes.at("xanim:model"), (dir.path() / "m.x").string());
  EXPECT_EQ(img.attributes.at("xanim:set"), "Move");
  EXPECT_EQ(img.attributes.at("software"), "xanim " + xanim::version_string());
  EXPECT_EQ(img.channels.size(), 4u);  // R G B A without --aovs
}

// The default range is one period; a model without animation is a preview turntable: a full
// turn over 4 s, which comes back to the start on the frame after the last.
TEST(RenderJobFrameLoop, DefaultRangeIsOnePeriodAndStillModelsTurnAFullCircleIn4s) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());  // 1 s period
  RenderJob job = job_for(dir / "m.x", dir);
  job.camera.turntable_deg.reset();
  job.timeline.fps = 8;
  const JobSummary animated = run_or_fail(job);
  EXPECT_EQ(animated.rendered, 8);
  EXPECT_EQ(animated.plan.turntable_deg, 0.0f);  // an animated model keeps a still camera
  XFile still;
  still.frames.push_back({"Box", glm::dmat4(1.0), {test::box({0, 0, 0}, {1, 1, 1})}, {}});
  test::write(dir / "still.x", still);
  RenderJob s = job_for(dir / "still.x", dir, "still");
  s.camera.turntable_deg.reset();
  s.timeline.fps = 2;
  s.settings.width = s.settings.height = 16;
  const JobSummary summary = run_or_fail(s);
  EXPECT_EQ(summary.rendered, 8);  // 4 s at 2 fps
  EXPECT_EQ(summary.plan.frames, (playback::FrameRange{0, 7}));
  EXPECT_EQ(summary.plan.turntable_deg, 360.0f);
  EXPECT_FALSE(summary.plan.animated);
  // The turntable circles the box, which stays in the middle of every frame.
  for (const char* k : {"0000", "0004", "0007"}) {
    const ExrImage img = read_or_fail(dir / ("still." + std::string(k) + ".exr"));
    EXPECT_GT(img.rgba[8 * 16 + 8][3], 0.99f) << "frame " << k;
  }
  EXPECT_FALSE(fs::exists(dir / "still.0008.exr"));
}

// `xanim render MODEL` with nothing else: elevation 20°, a shadow-catching ground, a soft key.
TEST(RenderJobDefaults, StudioLook) {
  const RenderJob job;
  EXPECT_EQ(job.camera.elevation(), 20.0f);
  EXPECT_FALSE(job.camera.turntable_deg.has_value());
  EXPECT_EQ(job.settings.ground.mode, render::GroundMode::shadow_catcher);
  EXPECT_EQ(job.settings.lighting.key.angular_diameter_deg, 8.0f);
  EXPECT_EQ(job.settings.lighting.rim.radiance, glm::vec3(0.35f));
  EXPECT_EQ(job.settings.spp, 16);
  // A lit box over the catcher: its shadow adds coverage where the ground is (alpha beyond the
  // box's own), and the top corner, above the horizon, stays transparent.
  TempDir dir;
  XFile still;
  still.frames.push_back({"Box", glm::dmat4(1.0), {test::box({0, 0, 0}, {1, 1, 1})}, {}});
  test::write(dir / "still.x", still);
  RenderJob studio;
  studio.model = dir / "still.x";
  studio.output.pattern = dir / "s.####.exr";
  studio.frames = playback::FrameRange{0, 0};
  studio.settings.width = 64;
  studio.settings.height = 48;
  studio.settings.spp = 4;
  run_or_fail(studio);
  studio.settings.ground.mode = render::GroundMode::none;
  studio.output.pattern = dir / "n.####.exr";
  run_or_fail(studio);
  auto coverage = [](const ExrImage& img) {
    double sum = 0;
    for (const auto& p : img.rgba) sum += p[3];
    return sum;
  };
  const ExrImage with_ground = read_or_fail(dir / "s.0000.exr");
  const ExrImage without = read_or_fail(dir / "n.0000.exr");
  EXPECT_GT(coverage(with_ground), coverage(without) + 5.0);  // several pixels of shadow
  EXPECT_EQ(with_ground.rgba[0][3], 0.0f);
}

TEST(RenderJobFrameLoop, SetChoiceChangesThePose) {
  TempDir dir;
  XFile f = moving_box();
  test::XAnimationSet other{"Stay", 30.0, {}};
  other.animations.push_back({"Mover", {}, {{0, {0, 2, 0}}, {30, {0, 2, 0}}}, {}});
  f.sets.insert(f.sets.begin(), other);  // "Move" is last: the file controller's track 0
  test::write(dir / "m.x", f);
  RenderJob a = job_for(dir / "m.x", dir, "a"), b = job_for(dir / "m.x", dir, "b");
  b.set = "Stay";
  for (RenderJob* j : {&a, &b}) {
    j->frames = playback::FrameRange{0, 0};
    j->camera.from = glm::vec3(0, 0, -10);
    j->camera.to = glm::vec3(0, 0, 0);
    j->settings.aov_depth = j->settings.aov_normal = j->settings.aov_id = true;
    run_or_fail(*j);
  }
  // The centroid of the Mover's pixels (frame 1 in the id AOV): "Move" starts at x = -1 (left
  // of centre, at the height of the centre), "Stay" holds y = 2 (above, centred).
  auto mover = [](const ExrImage& img) {
    glm::dvec2 sum(0);
    double n = 0;
    for (std::size_t i = 0; i < img.id.size(); ++i) {
      if (img.id[i] != 1) continue;
      sum += glm::dvec2(i % img.width + 0.5, i / img.width + 0.5);
      n += 1;
    }
    return n > 0 ? sum / n : glm::dvec2(-1);
  };
  const glm::dvec2 ca = mover(read_or_fail(dir / "a.0000.exr"));
  const glm::dvec2 cb = mover(read_or_fail(dir / "b.0000.exr"));
  EXPECT_LT(ca.x, 30);
  EXPECT_NEAR(ca.y, 24, 1);
  EXPECT_NEAR(cb.x, 32, 1);
  EXPECT_LT(cb.y, 15);
}

// ffprobe's answer for one stream field ("nb_read_frames", "r_frame_rate") of a movie.
std::string probe_field(const fs::path& movie, const std::string& key) {
  std::string out = test::shell_output(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=" +
      key + " -of default=nw=1:nk=1 '" + movie.string() + "' 2>&1");
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// The movies are fed while the frames render; a resume that finds every frame on disk feeds
// them from the EXRs instead. Both must give the same files, byte for byte (the farm's
// assembly step relies on it), at the exact NTSC rate.
TEST(RenderJobOutput, PngAndPreviewMoviesAreTheSameFromARenderAndFromTheFiles) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.frames = playback::FrameRange{0, 3};
  job.timeline.fps = 30000.0 / 1001.0;
  job.output.png = true;
  job.output.previews = {dir / "preview.mp4", dir / "preview.gif"};
  run_or_fail(job);
  for (const char* k : {"0000", "0001", "0002", "0003"}) {
    const std::string png = test::read_bytes(dir / ("f." + std::string(k) + ".png"));
    ASSERT_GT(png.size(), 8u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
  }
  const std::string gif = test::read_bytes(dir / "preview.gif");
  const std::string mp4 = test::read_bytes(dir / "preview.mp4");
  EXPECT_EQ(gif.substr(0, 6), "GIF89a");
  EXPECT_EQ(probe_field(dir / "preview.mp4", "nb_read_frames"), "4");
  EXPECT_EQ(probe_field(dir / "preview.mp4", "r_frame_rate"), "30000/1001");
  EXPECT_EQ(probe_field(dir / "preview.gif", "nb_read_frames"), "4");

  fs::remove(dir / "preview.gif");
  fs::remove(dir / "preview.mp4");
  job.output.skip_existing = true;
  const JobSummary s = run_or_fail(job);
  EXPECT_EQ(s.skipped, 4);
  EXPECT_EQ(test::read_bytes(dir / "preview.gif"), gif);
  EXPECT_EQ(test::read_bytes(dir / "preview.mp4"), mp4);
}

TEST(RenderJobErrors, PreviewMoviesAreCheckedBeforeAnyWork) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.output.previews = {dir / "p.avi"};
  EXPECT_NE(validate(job).error().message.find("must end in .mp4 or .gif"), std::string::npos);
  job.output.previews = {dir / "p.gif", dir / "./p.gif"};
  EXPECT_NE(validate(job).error().message.find("given twice"), std::string::npos);
  job.output.previews = {dir / "p.gif"};
  job.timeline.fps = 5000;  // a movie holds at most 1000 fps
  ASSERT_FALSE(validate(job).has_value());
  EXPECT_NE(validate(job).error().message.find("preview"), std::string::npos);
  EXPECT_FALSE(run_render_job(job).has_value());
  EXPECT_FALSE(fs::exists(dir / "f.0000.exr"));
}

TEST(RenderJobOutput, SkipExistingKeepsFilesAndRendersTheRest) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.frames = playback::FrameRange{0, 3};
  run_or_fail(job);
  const std::string frame2 = test::read_bytes(dir / "f.0002.exr");
  fs::remove(dir / "f.0001.exr");
  fs::remove(dir / "f.0003.exr");
  // A stale temporary of a process that no longer exists (pid 2^22 + 1 is above pid_max's
  // default) is cleaned up.
  test::write_text(dir / ".f.0001.tmp-4194305-0.exr", "partial");
  job.output.skip_existing = true;
  Collect c;
  const JobSummary s = run_or_fail(job, &c);
  EXPECT_EQ(s.rendered, 2);
  EXPECT_EQ(s.skipped, 2);
  EXPECT_TRUE(fs::exists(dir / "f.0001.exr"));
  EXPECT_EQ(test::read_bytes(dir / "f.0002.exr"), frame2);
  for (const std::string& e : dir.entries()) EXPECT_EQ(e.find(".tmp-"), std::string::npos) << e;
}

// A resume keeps a file only when it is whole and this job's frame: one cut short, one of
// another job (other spp; other size; another frame's file under this name) and one whose PNG
// is gone are rendered again, each with its reason; the frames then equal a fresh render's.
//
//   frame   0     1          2             3            4            5
//   file    kept  cut short  spp 4, not 2  96x48        frame 0's    PNG removed
TEST(RenderJobOutput, SkipExistingRendersDamagedAndOtherJobsFramesAgain) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.frames = playback::FrameRange{0, 5};
  job.output.png = true;
  run_or_fail(job);
  std::vector<std::string> fresh;
  for (long k = 0; k <= 5; ++k)
    fresh.push_back(
        test::read_bytes(dir / playback::OutputPattern::parse("f.####.exr")->exr_path(k)));

  const std::string f1 = dir / "f.0001.exr";
  test::write_text(f1, fresh[1].substr(0, fresh[1].size() - 7));
  RenderJob other = job_for(dir / "m.x", dir, "g");
  other.frames = playback::FrameRange{2, 3};
  other.settings.spp = 4;
  run_or_fail(other);
  fs::copy_file(dir / "g.0002.exr", dir / "f.0002.exr", fs::copy_options::overwrite_existing);
  other.settings.spp = 2;
  other.settings.width = 96;
  run_or_fail(other);
  fs::copy_file(dir / "g.0003.exr", dir / "f.0003.exr", fs::copy_options::overwrite_existing);
  fs::copy_file(dir / "f.0000.exr", dir / "f.0004.exr", fs::copy_options::overwrite_existing);
  fs::remove(dir / "f.0005.png");

  job.output.skip_existing = true;
  Collect c;
  const JobSummary s = run_or_fail(job, &c);
  EXPECT_EQ(s.skipped, 1);
  EXPECT_EQ(s.rendered, 5);
  ASSERT_EQ(c.frames.size(), 6u);
  EXPECT_EQ(c.frames[0].rendered_again, "");
  EXPECT_TRUE(c.frames[1].rendered_again.starts_with("the EXR there was damaged ("))
      << c.frames[1].rendered_again;
  EXPECT_EQ(c.frames[2].rendered_again,
            "the EXR there was another job's frame (xanim:spp is 4 there, 2 in this job)");
  EXPECT_EQ(c.frames[3].rendered_again,
            "the EXR there was another job's frame (it is 96x48, this job's frames are 64x48)");
  EXPECT_EQ(c.frames[4].rendered_again,
            "the EXR there was another job's frame (xanim:frame is 0 there, 4 in this job)");
  EXPECT_EQ(c.frames[5].rendered_again, "its PNG was missing");
  for (long k = 0; k <= 5; ++k) {
    EXPECT_TRUE(test::read_bytes(dir / playback::OutputPattern::parse("f.####.exr")->exr_path(k)) ==
                fresh[k])
        << k;
  }
  EXPECT_TRUE(fs::exists(dir / "f.0005.png"));
}

// An assembly (existing_only, existing_must_match) reads only whole frames of this job: the
// first that is not is an input error naming it and why, before any movie is written.
TEST(RenderJobOutput, AssemblyRefusesDamagedAndOtherJobsFrames) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.frames = playback::FrameRange{0, 3};
  run_or_fail(job);
  const std::string frame2 = test::read_bytes(dir / "f.0002.exr");
  job.output.existing_only = true;
  job.output.existing_must_match = true;
  job.output.previews = {dir / "p.gif"};
  run_or_fail(job);
  EXPECT_TRUE(fs::exists(dir / "p.gif"));
  fs::remove(dir / "p.gif");

  test::write_text(dir / "f.0002.exr", frame2.substr(0, frame2.size() / 2));
  auto r = run_render_job(job);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::input);
  EXPECT_TRUE(r.error().message.starts_with("frame 2 (" + dir / "f.0002.exr" +
                                            ") cannot be used: the EXR there was damaged"))
      << r.error().message;

  fs::copy_file(dir / "f.0001.exr", dir / "f.0002.exr", fs::copy_options::overwrite_existing);
  r = run_render_job(job);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("another job's frame (xanim:frame is 1 there, 2 in this job)"),
            std::string::npos)
      << r.error().message;
  EXPECT_FALSE(fs::exists(dir / "p.gif"));

  // Without existing_must_match (`xanim check --images`) the frames are taken as they are, and
  // a missing one is reported and passed over (the check judges it) unless a movie needs it.
  job.output.existing_must_match = false;
  job.output.previews.clear();
  run_or_fail(job);
  fs::remove(dir / "f.0002.exr");
  Collect seen;
  const JobSummary summary = run_or_fail(job, &seen);
  EXPECT_EQ(summary.skipped, 3);
  EXPECT_EQ(summary.rendered, 0);
  ASSERT_EQ(seen.frames.size(), 4u);
  EXPECT_TRUE(seen.frames[2].missing);
  EXPECT_FALSE(seen.frames[2].skipped);
  EXPECT_FALSE(seen.frames[1].missing);
  EXPECT_FALSE(fs::exists(dir / "f.0002.exr"));
  job.output.previews = {dir / "p.gif"};
  r = run_render_job(job);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::input);
  EXPECT_EQ(r.error().message, "frame 2: " + dir / "f.0002.exr" +
                                   " is missing, and the preview movie needs every frame");
}

// frame_identity is what every frame carries: a scene job's set and scene path, a still
// model's absent set; a frame written by one matches the other's identity.
TEST(RenderJobOutput, FrameIdentityNamesWhatTheFramesCarry) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.frames = playback::FrameRange{0, 0};
  auto plan = plan_job(job);
  ASSERT_TRUE(plan) << plan.error().message;
  const render::ExrIdentity id = frame_identity(job, *plan);
  EXPECT_EQ(id.width, 64);
  EXPECT_EQ(id.height, 48);
  ASSERT_EQ(id.attributes.size(), 7u);
  EXPECT_EQ(id.attributes[0], (render::ExpectedAttribute{"xanim:fps", job.timeline.fps}));
  EXPECT_EQ(id.attributes[1], (render::ExpectedAttribute{"xanim:model", job.model.string(), true}));
  EXPECT_EQ(id.attributes[2], (render::ExpectedAttribute{"xanim:scene", std::nullopt, true}));
  EXPECT_EQ(id.attributes[3].name, "xanim:set");
  EXPECT_TRUE(id.attributes[3].value.has_value());  // the box is animated
  EXPECT_EQ(id.attributes[4], (render::ExpectedAttribute{"xanim:spp", 2}));
  // The default sampler (issue 25); absent for stratified, as in frames made before it.
  EXPECT_EQ(id.attributes[5], (render::ExpectedAttribute{"xanim:sampler", std::string("sobol")}));
  // Absent without motion blur (issue 22): a blurred frame is another job's.
  EXPECT_EQ(id.attributes[6], (render::ExpectedAttribute{"xanim:shutter", std::nullopt}));
  run_or_fail(job);
  job.settings.sampler = render::sampling::Sampler::stratified;
  EXPECT_EQ(frame_identity(job, *plan).attributes[5],
            (render::ExpectedAttribute{"xanim:sampler", std::nullopt}));
  render::ExrIdentity with_frame = id;
  with_frame.attributes.push_back({"xanim:frame", 0});
  const render::ExrFileCheck c =
      render::check_exr_file(dir / "f.0000.exr", render::ExrCheckDepth::full, &with_frame);
  EXPECT_EQ(c.state, render::ExrFileState::complete) << c.problem;
}

// --- Motion blur (issue 22; scenes/playback/shutter.h) -----------------------------------------

// A closed shutter is today's render, bit for bit, whatever the other shutter settings say.
TEST(RenderJobShutter, AClosedShutterIsByteIdenticalToNoShutter) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob plain = job_for(dir / "m.x", dir, "plain"),
            closed = job_for(dir / "m.x", dir, "closed");
  closed.shutter = {0.0, playback::ShutterPosition::end, 7, true};
  for (RenderJob* j : {&plain, &closed}) {
    j->frames = playback::FrameRange{0, 1};
    j->settings.width = 32;
    j->settings.height = 24;
    j->camera.turntable_deg = 90;
    run_or_fail(*j);
  }
  for (const char* k : {"0000", "0001"}) {
    EXPECT_TRUE(test::read_bytes(dir / ("plain." + std::string(k) + ".exr")) ==
                test::read_bytes(dir / ("closed." + std::string(k) + ".exr")))
        << "frame " << k;
  }
}

// Each shutter step is posed from the loop's own states and each ray's time comes from the
// pixel's samples, so a blurred frame rendered alone, inside a range, in a chunk and with
// another thread count is the same file (turntable, camera blur and AOVs included).
TEST(RenderJobShutter, ABlurredFrameAloneEqualsItInARangeAChunkAndAnyThreadCount) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob full = job_for(dir / "m.x", dir, "full"), alone = job_for(dir / "m.x", dir, "alone"),
            chunk = job_for(dir / "m.x", dir, "chunk");
  full.frames = playback::FrameRange{0, 3};
  alone.frames = playback::FrameRange{2, 2};
  chunk.frames = playback::FrameRange{2, 3};
  chunk.settings.threads = 1;
  for (RenderJob* j : {&full, &alone, &chunk}) {
    j->settings.width = 32;
    j->settings.height = 24;
    j->timeline.fps = 6;
    j->camera.turntable_deg = 90;
    j->shutter = {0.75, playback::ShutterPosition::center, 3, true};
    j->settings.aov_depth = j->settings.aov_normal = j->settings.aov_cryptomatte = true;
    run_or_fail(*j);
  }
  const std::string frame2 = test::read_bytes(dir / "full.0002.exr");
  EXPECT_TRUE(frame2 == test::read_bytes(dir / "alone.0002.exr"));
  EXPECT_TRUE(frame2 == test::read_bytes(dir / "chunk.0002.exr"));
  EXPECT_TRUE(test::read_bytes(dir / "full.0003.exr") == test::read_bytes(dir / "chunk.0003.exr"));
  // And it is blurred: not the instant's picture.
  RenderJob sharp = full;
  sharp.shutter = {};
  sharp.output.pattern = dir / "sharp.####.exr";
  sharp.frames = playback::FrameRange{2, 2};
  run_or_fail(sharp);
  EXPECT_FALSE(frame2 == test::read_bytes(dir / "sharp.0002.exr"));
}

// A box translating at v pixels per frame, shutter s, centred: its leading edge, a step
// without blur, is a ramp v·s pixels wide centred where the edge is at the frame's time. The
// box moves 2 units/s; at 6 fps and 4.5 units from the camera (fov 40°, 48 px high: 14.65 px
// per unit) that is v = 4.88 px per frame; s = 1 gives a 4.9 px ramp.
//   alpha  1 ┤■■■■■■╲
//            │       ╲   ← v·s
//          0 ┤        ╲________
TEST(RenderJobShutter, ATranslatingEdgeRampsOverVTimesSPixels) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  auto row_alpha = [&](const std::string& name, double shutter) {
    RenderJob job = job_for(dir / "m.x", dir, name);
    job.frames = playback::FrameRange{3, 3};  // t = 0.5 s: the box at x = 0
    job.timeline.fps = 6;
    job.settings.spp = 64;
    job.camera.from = glm::vec3(0, 0, -5);
    job.camera.to = glm::vec3(0, 0, 0);
    job.shutter = {shutter, playback::ShutterPosition::center, 3, false};
    run_or_fail(job);
    const ExrImage img = read_or_fail(dir / (name + ".0003.exr"));
    std::vector<double> a;
    for (int x = 0; x < img.width; ++x) a.push_back(img.rgba[(img.height / 2) * img.width + x][3]);
    return a;
  };
  const double v_px = 2.0 / 6.0 * (24.0 / (4.5 * std::tan(20.0 * std::numbers::pi / 180.0)));
  // The edge on the screen's right (D3D: +X is right looking down +Z), where alpha falls.
  auto ramp = [](const std::vector<double>& a) {
    double partial = 0.0, half = -1.0;
    for (std::size_t x = a.size() / 2; x + 1 < a.size(); ++x) {
      partial += std::clamp(a[x], 0.0, 1.0) > 0.02 && a[x] < 0.98 ? 1.0 : 0.0;
      if (half < 0.0 && a[x] >= 0.5 && a[x + 1] < 0.5)
        half = static_cast<double>(x) + (a[x] - 0.5) / (a[x] - a[x + 1]) + 0.5;
    }
    return std::pair{partial, half};
  };
  const auto [sharp_partial, sharp_half] = ramp(row_alpha("sharp", 0.0));
  const auto [blur_partial, blur_half] = ramp(row_alpha("blur", 1.0));
  EXPECT_LE(sharp_partial, 1.0);
  EXPECT_NEAR(blur_partial, v_px, 1.5);
  // The ramp's middle is the sharp edge: the centred shutter smears symmetrically.
  EXPECT_NEAR(blur_half, sharp_half, 0.5);
}

// A skinned quad fully weighted to a moving bone blurs as the rigid quad that bone carries:
// one posed vertex buffer per step against one instance transform per step.
TEST(RenderJobShutter, ASkinnedMeshBlursAsItsRigidTwin) {
  TempDir dir;
  test::XMesh quad = test::quad(0.5);
  test::XAnimationSet set{"Move", 30.0, {}};
  set.animations.push_back({"Bone", {}, {{0, {-1, 0, 0}}, {30, {1, 0.5, 0}}}, {}});
  XFile rigid;
  rigid.frames.push_back({"Root", glm::dmat4(1.0), {}, {{"Bone", glm::dmat4(1.0), {quad}, {}}}});
  rigid.sets = {set};
  test::write(dir / "rigid.x", rigid);
  XFile skinned;
  test::XMesh skin_quad = quad;
  skin_quad.skin = {{"Bone", {0, 1, 2, 3}, {1, 1, 1, 1}, glm::dmat4(1.0)}};
  skinned.frames.push_back(
      {"Root", glm::dmat4(1.0), {skin_quad}, {{"Bone", test::translate({0, 2, 0}), {}, {}}}});
  skinned.sets = {set};
  test::write(dir / "skinned.x", skinned);
  RenderJob a = job_for(dir / "rigid.x", dir, "a"), b = job_for(dir / "skinned.x", dir, "b");
  for (RenderJob* j : {&a, &b}) {
    j->frames = playback::FrameRange{2, 2};
    j->timeline.fps = 4;
    j->settings.spp = 16;
    j->camera.from = glm::vec3(0, 0, -4);
    j->shutter = {1.0, playback::ShutterPosition::start, 3, false};
    run_or_fail(*j);
  }
  const ExrImage ia = read_or_fail(dir / "a.0002.exr");
  const ExrImage ib = read_or_fail(dir / "b.0002.exr");
  ASSERT_EQ(ia.rgba.size(), ib.rgba.size());
  EXPECT_NEAR(test::coverage(ia), test::coverage(ib), 1.0);
  const glm::dvec2 ca = test::alpha_centroid(ia), cb = test::alpha_centroid(ib);
  EXPECT_NEAR(ca.x, cb.x, 0.1);
  EXPECT_NEAR(ca.y, cb.y, 0.1);
  // Blurred: more pixels partly covered than the sharp quad's two edges' worth.
  long partial = 0;
  for (const auto& p : ia.rgba) partial += p[3] > 0.02f && p[3] < 0.98f ? 1 : 0;
  EXPECT_GT(partial, 60);
}

// The shutter is part of a frame's identity: a resume without blur renders a blurred frame
// again and says why; bad shutter values are usage errors before anything renders.
TEST(RenderJobShutter, TheShutterIsPartOfTheFramesIdentityAndIsValidated) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.frames = playback::FrameRange{1, 1};
  job.settings.width = 16;
  job.settings.height = 12;
  job.shutter.fraction = 0.5;
  run_or_fail(job);
  job.shutter.fraction = 0.0;
  job.output.skip_existing = true;
  Collect c;
  run_or_fail(job, &c);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].rendered_again,
            "the EXR there was another job's frame (it has xanim:shutter \"0.5 center, 3 "
            "steps\", this job has none)");
  for (const playback::ShutterSpec& bad :
       {playback::ShutterSpec{1.5}, playback::ShutterSpec{-0.5},
        playback::ShutterSpec{0.5, playback::ShutterPosition::center, 1}}) {
    job.shutter = bad;
    auto r = run_render_job(job);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().kind, ErrorKind::usage);
  }
}

// --- Bad input
// -------------------------------------------------------------------------------------

TEST(RenderJobErrors, FrameRanges) {
  EXPECT_FALSE(playback::parse_frame_range("5-2"));
  EXPECT_NE(playback::parse_frame_range("5-2").error().message.find("inverted"), std::string::npos);
  EXPECT_FALSE(playback::parse_frame_range(""));
  EXPECT_FALSE(playback::parse_frame_range("-3"));
  EXPECT_FALSE(playback::parse_frame_range("1-x"));
  EXPECT_EQ(*playback::parse_frame_range("7"), (playback::FrameRange{7, 7}));
  EXPECT_EQ(*playback::parse_frame_range("2-10"), (playback::FrameRange{2, 10}));
  // Output patterns alone: tests/scenes/playback/output_pattern_test.cpp.
}

TEST(RenderJobErrors, InvalidJobsAreRejectedBeforeAnyWork) {
  TempDir dir;
  RenderJob job = job_for(dir / "missing.x", dir);
  job.frames = playback::FrameRange{4, 2};
  auto r = run_render_job(job);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::usage);
  EXPECT_NE(r.error().message.find("inverted"), std::string::npos);
  job.frames.reset();
  job.camera.to = glm::vec3(0.0f);
  ASSERT_FALSE(validate(job));
  EXPECT_EQ(validate(job).error().message,
            "a camera target needs a camera position (--camera-from)");
  job.camera.to.reset();
  job.settings.spp = 0;
  EXPECT_FALSE(validate(job));
  job.settings.spp = 1;
  // A missing model is an input error naming the file.
  r = run_render_job(job);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::input);
  EXPECT_NE(r.error().where.file.find("missing.x"), std::string::npos) << to_string(r.error());
  EXPECT_TRUE(dir.entries().empty());
}

TEST(RenderJobErrors, MultipleFramesNeedAPlaceholder) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.output.pattern = dir / "single.exr";
  job.frames = playback::FrameRange{0, 1};
  auto r = run_render_job(job);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::usage);
  EXPECT_NE(r.error().message.find("placeholder"), std::string::npos);
}

TEST(RenderJobErrors, UnwritableOutputFailsBeforeRendering) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  test::write_text(dir / "file", "not a folder");
  RenderJob job = job_for(dir / "m.x", dir);
  job.output.pattern = dir / "file/sub/f.####.exr";
  Collect c;
  auto r = run_render_job(job, &c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::output);
  EXPECT_NE(r.error().message.find(dir / "file"), std::string::npos) << r.error().message;
  EXPECT_TRUE(c.frames.empty());
}

// A frame that cannot be written stops the job with an error naming it; the frames before it are
// complete and nothing partial is left under its name.
TEST(RenderJobErrors, AFailedFrameWriteNamesTheFrame) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.frames = playback::FrameRange{0, 4};
  fs::create_directories(dir.path() / "f.0002.exr" / "occupied");  // a folder where frame 2 goes
  auto r = run_render_job(job);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::runtime);
  EXPECT_EQ(r.error().message.rfind("frame 2: ", 0), 0u) << r.error().message;
  EXPECT_TRUE(test::read_exr(dir / "f.0000.exr").has_value());
  EXPECT_TRUE(test::read_exr(dir / "f.0001.exr").has_value());
  EXPECT_TRUE(fs::is_directory(dir / "f.0002.exr"));
  EXPECT_FALSE(fs::exists(dir / "f.0004.exr"));
  for (const std::string& e : dir.entries()) EXPECT_EQ(e.find(".tmp-"), std::string::npos) << e;
}

TEST(RenderJobErrors, UnknownSetListsTheSets) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.set = "Run";
  auto r = run_render_job(job);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::input);
  EXPECT_NE(r.error().message.find("no animation set named \"Run\" (the model has: \"Move\")"),
            std::string::npos)
      << r.error().message;
}

TEST(RenderJobErrors, MissingTextureIsAWarningAndTheColourIsUsed) {
  TempDir dir;
  XFile f;
  test::XMesh quad = test::quad(4.0);
  test::XMaterial m;
  m.rgba = {0.5, 0.25, 1.0, 1.0};
  m.texture = "textures\\nowhere.png";
  quad.materials = {m};
  f.frames.push_back({"Wall", glm::dmat4(1.0), {quad}, {}});
  test::write(dir / "wall.x", f);
  RenderJob job = job_for(dir / "wall.x", dir);
  job.camera.from = glm::vec3(0, 0, -3);
  plain_lighting(job);
  job.settings.lighting.key.direction_to_light = glm::vec3(0, 0, -1);
  Collect c;
  run_or_fail(job, &c);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("nowhere.png"), std::string::npos) << c.warnings[0];
  EXPECT_NE(c.warnings[0].find("not found"), std::string::npos) << c.warnings[0];
  const ExrImage img = read_or_fail(dir / "f.0000.exr");
  EXPECT_NEAR(img.rgba[24 * 64 + 32][0], 0.5f, 0.005f);
  EXPECT_NEAR(img.rgba[24 * 64 + 32][2], 1.0f, 0.005f);
}

TEST(RenderJobTextures, TextureResolvesBesideTheModel) {
  TempDir dir;
  // A 4x1 texture as a PPM (OpenImageIO reads it): left half red, right half blue, so the
  // bilinear lookups at u = 0.25 and 0.75 see one colour each.
  const char ppm[] = "P6 4 1 255\n\xff\x00\x00\xff\x00\x00\x00\x00\xff\x00\x00\xff";
  test::write_text(dir / "tex.ppm", std::string(ppm, sizeof ppm - 1));
  XFile f;
  test::XMesh quad = test::quad(1.0);
  test::XMaterial m;
  m.rgba = {1, 1, 1, 1};
  m.texture = "some\\artist\\folder\\tex.ppm";  // only the bare name exists
  quad.materials = {m};
  f.frames.push_back({"Wall", glm::dmat4(1.0), {quad}, {}});
  test::write(dir / "wall.x", f);
  RenderJob job = job_for(dir / "wall.x", dir);
  job.camera.from = glm::vec3(0, 0, -2);
  plain_lighting(job);
  job.settings.lighting.key.direction_to_light = glm::vec3(0, 0, -1);
  Collect c;
  run_or_fail(job, &c);
  for (const std::string& w : c.warnings) ADD_FAILURE() << w;
  const ExrImage img = read_or_fail(dir / "f.0000.exr");
  // World x = ∓0.5 (u = 0.25, 0.75) falls on pixel columns 15 and 48.
  const auto& left = img.rgba[24 * 64 + 15];
  const auto& right = img.rgba[24 * 64 + 48];
  EXPECT_GT(left[0], 0.5f);
  EXPECT_LT(left[2], 0.1f);
  EXPECT_GT(right[2], 0.5f);
  EXPECT_LT(right[0], 0.1f);
}

TEST(RenderJobDebugging, TracePixelMatchesTheRenderedPixel) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  RenderJob job = job_for(dir / "m.x", dir);
  job.frames = playback::FrameRange{2, 2};
  job.settings.packets = render::PacketMode::single;
  job.settings.spp = 3;
  run_or_fail(job);
  const ExrImage img = read_or_fail(dir / "f.0002.exr");
  // The first fully covered pixel in row-major order.
  std::size_t i = 0;
  while (i < img.rgba.size() && img.rgba[i][3] < 1.0f) ++i;
  ASSERT_LT(i, img.rgba.size());
  const int x = static_cast<int>(i % 64), y = static_cast<int>(i / 64);
  auto pixel = trace_job_pixel(job, x, y);
  ASSERT_TRUE(pixel) << pixel.error().message;
  EXPECT_EQ(pixel->samples.size(), 3u);
  EXPECT_EQ(pixel->frame, 2);
  const auto& p = img.rgba[i];
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(pixel->rgba[c], p[c], 2e-3f);  // half precision
  EXPECT_FALSE(trace_job_pixel(job, 64, 0));
}

// --- Real files (when the shared corpus is present)
// -------------------------------------------------

TEST(RenderJobCorpus, TinyWalksWithAChangingSilhouette) {
  const auto tiny = test::corpus_file("dxsdk/tiny.x");
  if (!tiny) GTEST_SKIP() << "shared corpus (dxsdk/tiny.x) not present";
  TempDir dir;
  RenderJob job = job_for(*tiny, dir, "tiny");
  job.frames = playback::FrameRange{0, 8};
  job.framing = playback::FrameRange{0, 8};
  job.settings.spp = 1;
  job.settings.width = job.settings.height = 64;
  Collect c;
  const JobSummary s = run_or_fail(job, &c);
  EXPECT_EQ(s.plan.skinned_meshes, 1u);
  // The texture is not in the corpus: a warning, not an error.
  EXPECT_FALSE(c.warnings.empty());
  const ExrImage a = read_or_fail(dir / "tiny.0000.exr"), b = read_or_fail(dir / "tiny.0008.exr");
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  int changed = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i)
    changed += (a.rgba[i][3] > 0.5f) != (b.rgba[i][3] > 0.5f);
  EXPECT_GT(changed, 20) << "the skinned walk should move the silhouette";
  EXPECT_GT(test::coverage(a), 100.0);
}

TEST(RenderJobCorpus, TestwusonRendersEachOfItsThreeSets) {
  const auto wuson = test::corpus_file("assimp/Testwuson.X");
  if (!wuson) GTEST_SKIP() << "shared corpus (assimp/Testwuson.X) not present";
  TempDir dir;
  for (const char* set : {"Wuson_Run", "Wuson_Walk", "Wuson_Bind"}) {
    RenderJob job = job_for(*wuson, dir, set);
    job.set = set;
    job.frames = playback::FrameRange{0, 1};
    job.settings.spp = 1;
    const JobSummary s = run_or_fail(job);
    EXPECT_EQ(s.plan.set_name, set);
    EXPECT_EQ(s.rendered, 2) << set;
    const ExrImage img = read_or_fail(dir / (std::string(set) + ".0001.exr"));
    EXPECT_GT(test::coverage(img), 50.0) << set;
  }
}

// Every material of the DirectX SDK's airplane_2.x and Dwarf.x has diffuse alpha 0; Direct3D 9
// (alpha blending off by default) and Assimp -> Blender show both solid, and so must we: at a
// small size the automatic camera frames each to 91 % of the limiting side, and the alpha
// covers a good part of the image, by our EXR reader and by oiiotool's statistics, which users
// run. Before, both gave an empty image and a few specks (alpha well under 1 %).
TEST(RenderJobCorpus, SdkModelsWithAlphaZeroMaterialsRenderSolid) {
  XANIM_REQUIRE_CORPUS();
  TempDir dir;
  for (const char* name : {"airplane_2.x", "Dwarf.x"}) {
    const auto model = test::corpus_file(std::string("dxsdk/") + name);
    if (!model) GTEST_SKIP() << "shared corpus (dxsdk/" << name << ") not present";
    RenderJob job = job_for(*model, dir, name);
    job.camera.elevation_deg.reset();  // the default view, a little from above
    job.settings.width = 64;
    job.settings.height = 48;
    job.settings.spp = 1;
    job.frames = playback::FrameRange{0, 0};
    Collect log;
    run_or_fail(job, &log);
    const std::string path = dir / (std::string(name) + ".0000.exr");
    const double covered = test::coverage(read_or_fail(path)) / (64.0 * 48.0);
    EXPECT_GT(covered, 0.05) << name;  // 13 % and 19 % at the time of writing
    // "Stats Avg: R G B A (float)": the mean of each channel.
    const std::string stats =
        test::shell_output(std::string(XANIM_OIIOTOOL) + " --stats '" + path + "' 2>&1");
    const std::size_t avg = stats.find("Stats Avg:");
    ASSERT_NE(avg, std::string::npos) << stats;
    std::istringstream values(stats.substr(avg + 10));
    double r = 0, g = 0, b = 0, a = -1;
    values >> r >> g >> b >> a;
    EXPECT_NEAR(a, covered, 1e-3) << name << "\n" << stats;
    // Said once, with the flag that would make it transparent.
    int said = 0;
    for (const std::string& w : log.warnings) said += w.find("--alpha-blend") != std::string::npos;
    EXPECT_EQ(said, 1) << name;
  }
}

// --- The plan (issue 29, wrong result 6) -----------------------------------------------------

// The turntable spans the framing range, the shot by default, whatever frames are rendered. A
// 60-frame render of a 91-frame shot:
//   frame       0 ........ 59 ............ 90 | 91
//   turn        0° ...... 233° ......... 356° | 360° (= frame 0 again)
TEST(RenderJobPlan, TurntableTextSaysWhatTheRenderedFramesTurn) {
  JobPlan plan;
  plan.frames = {0, 59};
  plan.shot = plan.framing = {0, 90};
  plan.turntable_deg = 360.0f;
  EXPECT_DOUBLE_EQ(plan.turn_deg(0), 0.0);
  EXPECT_DOUBLE_EQ(plan.turn_deg(59), 360.0 * 59 / 91);
  EXPECT_DOUBLE_EQ(plan.turn_deg(91), 360.0);
  EXPECT_EQ(plan.turntable_text(),
            "turntable 360° over shot 0-90; these frames 0-59 turn 0°-233° (for a full turn over "
            "them: --framing 0-59)");
  plan.framing = {0, 59};  // --framing 0-59
  EXPECT_EQ(plan.turntable_text(), "turntable 360° over framing 0-59 (shot 0-90)");
  plan.frames = plan.framing = plan.shot;  // the whole shot
  EXPECT_EQ(plan.turntable_text(), "turntable 360° over shot 0-90");
  plan.frames = {40, 47};  // a chunk
  plan.turntable_deg = -22.5f;
  // -22.5 · 40/91 and -22.5 · 47/91; a negative end reads "to", not "--".
  EXPECT_EQ(plan.turntable_text(),
            "turntable -22.5° over shot 0-90; these frames 40-47 turn -10° to -12° (for a full "
            "turn over them: --framing 40-47)");
  plan.frames = {40, 40};  // one frame: where it is
  plan.turntable_deg = 360.0f;
  EXPECT_EQ(plan.turntable_text(), "turntable 360° over shot 0-90; frame 40 at 158°");
  plan.turntable_deg = 0.0f;
  EXPECT_EQ(plan.turntable_text(), "");
}

// An explicit camera does not turn, whatever the default for a still model says.
TEST(RenderJobPlan, AnExplicitCameraHasNoTurntable) {
  TempDir dir;
  XFile still;
  still.frames.push_back({"Box", glm::dmat4(1.0), {test::box({0, 0, 0}, {1, 1, 1})}, {}});
  test::write(dir / "still.x", still);
  RenderJob job = job_for(dir / "still.x", dir);
  job.camera.turntable_deg.reset();
  job.camera.elevation_deg.reset();
  auto plan = plan_job(job);
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->turntable_deg, 360.0f);  // a still model's preview turns
  EXPECT_EQ(plan->shot, (playback::FrameRange{0, 119}));
  job.camera.from = glm::vec3(0, 0, -5);
  plan = plan_job(job);
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->turntable_deg, 0.0f);
  EXPECT_EQ(plan->turntable_text(), "");
}

// --- Nothing to render, and outputs checked first (issue 29, friction) -----------------------

TEST(RenderJobErrors, AModelWithNothingToRenderIsAnInputErrorUnlessAllowed) {
  TempDir dir;
  XFile empty;
  empty.frames.push_back({"Root", glm::dmat4(1.0), {}, {}});
  test::write(dir / "empty.x", empty);
  RenderJob job = job_for(dir / "empty.x", dir);
  job.frames = playback::FrameRange{0, 1};
  auto result = run_render_job(job);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().kind, ErrorKind::input);
  EXPECT_EQ(result.error().message,
            (dir / "empty.x") +
                " has no mesh to render (no mesh with triangles); give --allow-empty to render "
                "the empty frames anyway");
  EXPECT_TRUE(dir.entries().size() == 1) << "nothing written";
  job.allow_empty = true;
  Collect seen;
  EXPECT_EQ(run_or_fail(job, &seen).rendered, 2);
  EXPECT_TRUE(std::any_of(seen.warnings.begin(), seen.warnings.end(), [](const std::string& w) {
    return w.find(
               "has no mesh to render (no mesh with triangles); the frames are empty "
               "(--allow-empty)") != std::string::npos;
  })) << testing::PrintToString(seen.warnings);
}

TEST(RenderJobErrors, LaterOutputsAreCheckedBeforeTheFirstFrame) {
  TempDir dir;
  test::write(dir / "m.x", moving_box());
  test::write_text(dir / "file", "x");
  RenderJob job = job_for(dir / "m.x", dir);
  job.frames = playback::FrameRange{0, 1};
  job.output.contact_sheet = dir / "sheet.tif";
  auto valid = validate(job);
  ASSERT_FALSE(valid);
  EXPECT_EQ(valid.error().message,
            "contact sheet " + (dir / "sheet.tif") + ": the file must end in .png");
  job.output.contact_sheet = dir / "SHEET.PNG";
  EXPECT_TRUE(validate(job));
  job.output.contact_sheet = dir / "file/sheet.png";
  auto run = run_render_job(job);
  ASSERT_FALSE(run);
  EXPECT_EQ(run.error().kind, ErrorKind::output);
  EXPECT_EQ(run.error().message.rfind("contact sheet " + (dir / "file/sheet.png") + ": ", 0), 0u)
      << run.error().message;
  job.output.contact_sheet.clear();
  job.output.page_dir = dir / "file/page";
  run = run_render_job(job);
  ASSERT_FALSE(run);
  EXPECT_EQ(run.error().kind, ErrorKind::output);
  EXPECT_FALSE(fs::exists(dir / "f.0000.exr"));
  job.output.page_dir = dir / "new/page";
  run_or_fail(job);
  EXPECT_TRUE(fs::is_directory(dir / "new/page"));
}

}  // namespace
}  // namespace xanim::scenes::pipeline
