// SPDX-License-Identifier: MIT
#include "render/renderer.h"

#include <cmath>
#include <cstring>
#include <numbers>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "render/image_io.h"
#include "render_test_util.h"

namespace xanim::render {
namespace {

using test::plain_settings;
using test::scene_with_mesh;

Camera front_camera(float distance, float fov_deg = 40.0f) {
  Camera c;
  c.from = glm::vec3(0.0f, 0.0f, -distance);
  c.to = glm::vec3(0.0f);
  c.vertical_fov_deg = fov_deg;
  return c;
}

glm::vec2 alpha_centroid(const Framebuffer& fb) {
  double sx = 0, sy = 0, sw = 0;
  for (int y = 0; y < fb.height; ++y) {
    for (int x = 0; x < fb.width; ++x) {
      const double a = fb.rgba[static_cast<size_t>(y) * fb.width + x].a;
      sx += a * (x + 0.5);
      sy += a * (y + 0.5);
      sw += a;
    }
  }
  return glm::vec2(static_cast<float>(sx / sw), static_cast<float>(sy / sw));
}

const glm::vec4& at(const Framebuffer& fb, int x, int y) {
  return fb.rgba[static_cast<size_t>(y) * fb.width + x];
}

// --- Invalid input --------------------------------------------------------------------------

// The one validator names the field it rejects, as a path from the settings, and states the
// limit from base/limits.h.
TEST(RendererValidity, NamesTheBadField) {
  const RenderSettings good = plain_settings(16, 16, 1);
  ASSERT_TRUE(validate_settings(good).has_value());
  auto message = [&](auto mutate) {
    RenderSettings s = good;
    mutate(s);
    const Expected<void> st = validate_settings(s);
    return st.has_value() ? std::string("(accepted)") : st.error().message;
  };
  EXPECT_EQ(message([](RenderSettings& s) { s.width = 0; }),
            "settings.width: 0 is outside [1, 16384]");
  EXPECT_EQ(message([](RenderSettings& s) { s.width = kMaxImageSide + 1; }),
            "settings.width: 16385 is outside [1, 16384]");
  EXPECT_EQ(message([](RenderSettings& s) { s.height = -3; }),
            "settings.height: -3 is outside [1, 16384]");
  EXPECT_EQ(message([](RenderSettings& s) { s.spp = kMaxSpp + 1; }),
            "settings.spp: 4097 is outside [1, 4096]");
  EXPECT_EQ(message([](RenderSettings& s) { s.threads = -1; }), "settings.threads: -1 is below 0");
  EXPECT_EQ(message([](RenderSettings& s) { s.tile_size = 12; }),
            "settings.tile_size: 12 is not 4, 8, 16 or 32");
  EXPECT_EQ(message([](RenderSettings& s) { s.background.r = -1.0f; }),
            "settings.background: must be finite and >= 0");
  EXPECT_EQ(message([](RenderSettings& s) { s.background.a = 1.5f; }),
            "settings.background: alpha above 1");
  EXPECT_EQ(message([](RenderSettings& s) { s.lighting.key.direction_to_light = glm::vec3(0); }),
            "settings.lighting.key.direction_to_light: must be finite and non-zero");
  EXPECT_EQ(message([](RenderSettings& s) { s.lighting.key.radiance = glm::vec3(-1.0f); }),
            "settings.lighting.key.radiance: must be finite and >= 0");
  EXPECT_EQ(message([](RenderSettings& s) { s.lighting.key.angular_diameter_deg = 31.0f; }),
            "settings.lighting.key.angular_diameter_deg: 31.000000 is outside [0, 30]");
  EXPECT_EQ(message([](RenderSettings& s) { s.lighting.fill.radiance = glm::vec3(NAN); }),
            "settings.lighting.fill.radiance: must be finite and >= 0");
  EXPECT_EQ(message([](RenderSettings& s) { s.lighting.rim.radiance = glm::vec3(-1.0f); }),
            "settings.lighting.rim.radiance: must be finite and >= 0");
  EXPECT_EQ(message([](RenderSettings& s) { s.lighting.rim.radiance = glm::vec3(INFINITY); }),
            "settings.lighting.rim.radiance: must be finite and >= 0");
  EXPECT_EQ(message([](RenderSettings& s) { s.lighting.rim.direction_to_light = glm::vec3(0); }),
            "settings.lighting.rim.direction_to_light: must be finite and non-zero");
  EXPECT_EQ(
      message([](RenderSettings& s) { s.lighting.rim.direction_to_light = glm::vec3(NAN, 1, 0); }),
      "settings.lighting.rim.direction_to_light: must be finite and non-zero");
  EXPECT_EQ(message([](RenderSettings& s) { s.lighting.sky = glm::vec3(-0.1f); }),
            "settings.lighting.sky: must be finite and >= 0");
  EXPECT_EQ(message([](RenderSettings& s) { s.lighting.ao_samples = kMaxAoSamples + 1; }),
            "settings.lighting.ao_samples: 65 is outside [0, 64]");
  EXPECT_EQ(message([](RenderSettings& s) { s.lighting.ao_distance = INFINITY; }),
            "settings.lighting.ao_distance: must be finite and >= 0");
  EXPECT_EQ(message([](RenderSettings& s) { s.ground.height = NAN; }),
            "settings.ground.height: must be finite");
  EXPECT_EQ(message([](RenderSettings& s) { s.ground.albedo = glm::vec3(-1.0f); }),
            "settings.ground.albedo: must be finite and >= 0");
  EXPECT_EQ(message([](RenderSettings& s) { s.ground.shadow_opacity = 2.0f; }),
            "settings.ground.shadow_opacity: must be in [0, 1]");
  EXPECT_EQ(
      message([](RenderSettings& s) { s.max_transparent_layers = kMaxTransparentLayers + 1; }),
      "settings.max_transparent_layers: 65 is outside [0, 64]");
  // The edges themselves are valid.
  EXPECT_EQ(message([](RenderSettings& s) {
              s.width = s.height = kMaxImageSide;
              s.spp = kMaxSpp;
              s.lighting.ao_samples = kMaxAoSamples;
              s.lighting.key.angular_diameter_deg = kMaxKeyAngularDiameterDeg;
              s.max_transparent_layers = kMaxTransparentLayers;
            }),
            "(accepted)");
}

TEST(RendererValidity, RejectsEveryBadSetting) {
  const RenderSettings good = plain_settings(16, 16, 1);
  ASSERT_TRUE(validate_settings(good).has_value());
  auto bad = [&](auto mutate) {
    RenderSettings s = good;
    mutate(s);
    const Expected<void> st = validate_settings(s);
    EXPECT_FALSE(st.has_value());
    EXPECT_FALSE(st.error().message.empty());
  };
  bad([](RenderSettings& s) { s.width = 0; });
  bad([](RenderSettings& s) { s.height = -3; });
  bad([](RenderSettings& s) { s.width = 16385; });
  bad([](RenderSettings& s) { s.spp = 0; });
  bad([](RenderSettings& s) { s.spp = 5000; });
  bad([](RenderSettings& s) { s.threads = -1; });
  bad([](RenderSettings& s) { s.tile_size = 12; });
  bad([](RenderSettings& s) { s.tile_size = 64; });
  bad([](RenderSettings& s) { s.background = glm::vec4(NAN, 0, 0, 0); });
  bad([](RenderSettings& s) { s.background = glm::vec4(0, 0, 0, 1.5f); });
  bad([](RenderSettings& s) { s.lighting.key.direction_to_light = glm::vec3(0.0f); });
  bad([](RenderSettings& s) { s.lighting.key.direction_to_light = glm::vec3(INFINITY, 0, 0); });
  bad([](RenderSettings& s) { s.lighting.key.radiance = glm::vec3(-1.0f); });
  bad([](RenderSettings& s) { s.lighting.key.angular_diameter_deg = 31.0f; });
  bad([](RenderSettings& s) { s.lighting.fill.radiance = glm::vec3(NAN); });
  bad([](RenderSettings& s) { s.lighting.sky = glm::vec3(-0.1f); });
  bad([](RenderSettings& s) { s.lighting.ao_samples = 65; });
  bad([](RenderSettings& s) { s.lighting.ao_distance = -1.0f; });
  bad([](RenderSettings& s) { s.ground.height = NAN; });
  bad([](RenderSettings& s) { s.ground.shadow_opacity = 2.0f; });
  bad([](RenderSettings& s) { s.max_transparent_layers = -1; });
}

TEST(RendererValidity, RejectsBadCameraAndUncommittedScene) {
  Scene scene = scene_with_mesh(test::quad(1.0f));
  Framebuffer fb;
  Camera cam = front_camera(3.0f);
  cam.to = cam.from;
  Expected<RenderStats> r = render(scene, cam, plain_settings(8, 8, 1), 0, fb);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("camera"), std::string::npos) << r.error().message;

  ASSERT_TRUE(
      scene.set_transform(0, glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0))).has_value());
  r = render(scene, front_camera(3.0f), plain_settings(8, 8, 1), 0, fb);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("commit"), std::string::npos) << r.error().message;

  Expected<Scene> never = Scene::create(test::shared_device());
  ASSERT_TRUE(never.has_value());
  EXPECT_FALSE(render(*never, front_camera(3.0f), plain_settings(8, 8, 1), 0, fb).has_value());
}

TEST(RendererValidity, EmptyCommittedSceneIsBackground) {
  Expected<Scene> scene = Scene::create(test::shared_device());
  ASSERT_TRUE(scene.has_value());
  ASSERT_TRUE(scene->commit().has_value());
  RenderSettings s = plain_settings(8, 4, 2);
  s.background = glm::vec4(0.1f, 0.2f, 0.3f, 1.0f);
  const Framebuffer fb = test::render_or_die(*scene, front_camera(3.0f), s);
  ASSERT_EQ(fb.rgba.size(), 32u);
  for (const auto& p : fb.rgba) EXPECT_EQ(p, s.background);
}

// --- Analytic answers -----------------------------------------------------------------------

TEST(RendererGeometry, SphereSilhouetteMatchesProjectedRadius) {
  const float radius = 1.0f, distance = 4.0f, fov = 40.0f;
  // A wide image: the vertical field of view and square pixels must both hold.
  const int width = 160, height = 90;
  Scene scene = scene_with_mesh(test::uv_sphere(radius, 96, 192));
  for (const glm::vec3 offset : {glm::vec3(0.0f), glm::vec3(0.0f, 0.0f, 2.0f)}) {
    Camera cam = front_camera(distance, fov);
    cam.from -= offset;  // further away
    const float d = distance + offset.z;
    const Framebuffer fb = test::render_or_die(scene, cam, plain_settings(width, height, 16));
    // The silhouette of a sphere seen from its axis is a circle of angular radius asin(R / D).
    const double expected_px = std::tan(std::asin(radius / d)) /
                               std::tan(fov * std::numbers::pi_v<float> / 360.0f) * (height / 2.0);
    const double measured_px = std::sqrt(test::coverage(fb) / std::numbers::pi_v<float>);
    EXPECT_NEAR(measured_px, expected_px, 0.5) << "distance " << d;
    const glm::vec2 c = alpha_centroid(fb);
    EXPECT_NEAR(c.x, width / 2.0f, 0.5f);
    EXPECT_NEAR(c.y, height / 2.0f, 0.5f);
    // Horizontal and vertical extents agree (no aspect-ratio stretch).
    int row_px = 0, column_px = 0;
    for (int x = 0; x < width; ++x) row_px += at(fb, x, height / 2).a > 0.5f;
    for (int y = 0; y < height; ++y) column_px += at(fb, width / 2, y).a > 0.5f;
    EXPECT_NEAR(row_px, column_px, 2);
  }
}

TEST(RendererShading, PlaneUnderDirectionalLightIsLambertian) {
  MeshData quad = test::quad(4.0f);
  quad.materials[0].diffuse = glm::vec4(0.8f, 0.5f, 0.25f, 1.0f);
  Scene scene = scene_with_mesh(quad);
  for (float angle_deg : {0.0f, 30.0f, 60.0f, 80.0f}) {
    RenderSettings s = plain_settings(32, 32, 1);
    const float a = angle_deg * std::numbers::pi_v<float> / 180.0f;
    // The quad faces -Z (towards the camera); tilt the light towards +Y from the normal.
    s.lighting.key.direction_to_light = glm::vec3(0.0f, std::sin(a), -std::cos(a));
    s.lighting.key.radiance = glm::vec3(1.0f, 0.5f, 2.0f);
    const Framebuffer fb = test::render_or_die(scene, front_camera(3.0f), s);
    const glm::vec3 expected = glm::vec3(0.8f, 0.5f, 0.25f) * s.lighting.key.radiance * std::cos(a);
    for (const glm::vec4& p : fb.rgba) {
      ASSERT_EQ(p.a, 1.0f);
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(p[c], expected[c], 0.01f * expected[c] + 1e-6f) << "angle " << angle_deg;
      }
    }
  }
}

TEST(RendererShading, OpenSkyGivesAlbedoTimesSky) {
  MeshData quad = test::quad(4.0f);
  quad.materials[0].diffuse = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
  Scene scene = scene_with_mesh(quad);
  RenderSettings s = plain_settings(16, 16, 4);
  s.lighting.key.radiance = glm::vec3(0.0f);
  s.lighting.sky = glm::vec3(0.5f);
  s.lighting.ao_samples = 4;
  const Framebuffer fb = test::render_or_die(scene, front_camera(3.0f), s);
  for (const glm::vec4& p : fb.rgba) EXPECT_NEAR(p.r, 0.3f, 0.003f);
}

TEST(RendererShading, EmissiveAndSpecularAddUp) {
  MeshData quad = test::quad(4.0f);
  Material& m = quad.materials[0];
  m.diffuse = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  m.emissive = glm::vec3(0.25f, 0.0f, 0.0f);
  m.specular = glm::vec3(0.0f, 0.5f, 0.0f);
  m.power = 8.0f;
  Scene scene = scene_with_mesh(quad);
  RenderSettings s = plain_settings(9, 9, 1);
  // Light straight from the camera: at the centre pixel H = N, so the highlight is full.
  s.lighting.key.direction_to_light = glm::vec3(0.0f, 0.0f, -1.0f);
  const Framebuffer fb = test::render_or_die(scene, front_camera(3.0f), s);
  const glm::vec4 centre = at(fb, 4, 4);
  EXPECT_NEAR(centre.r, 0.25f, 1e-5f);
  EXPECT_NEAR(centre.g, 0.5f, 1e-3f);
  // Off-centre the half vector tilts and the highlight falls off.
  EXPECT_LT(at(fb, 0, 0).g, centre.g);
}

TEST(RendererGeometry, HandednessPlusXRightPlusYUp) {
  MeshData marker = test::cube();
  for (auto& p : marker.positions) p *= 0.3f;
  const Camera cam = front_camera(5.0f);
  const int w = 64, h = 48;
  {
    Scene scene = scene_with_mesh(marker, glm::translate(glm::mat4(1.0f), glm::vec3(1.2f, 0, 0)));
    const glm::vec2 c = alpha_centroid(test::render_or_die(scene, cam, plain_settings(w, h, 4)));
    EXPECT_GT(c.x, w * 0.6f);
    EXPECT_NEAR(c.y, h / 2.0f, 1.0f);
    const glm::vec2 projected = *project_to_pixel(cam, w, h, glm::vec3(1.2f, 0, 0));
    EXPECT_NEAR(c.x, projected.x, 1.0f);
  }
  {
    Scene scene = scene_with_mesh(marker, glm::translate(glm::mat4(1.0f), glm::vec3(0, 1.2f, 0)));
    const glm::vec2 c = alpha_centroid(test::render_or_die(scene, cam, plain_settings(w, h, 4)));
    EXPECT_LT(c.y, h * 0.4f);
    EXPECT_NEAR(c.x, w / 2.0f, 1.0f);
  }
}

// A mirrored, non-uniformly scaled and rotated instance must look exactly like the same
// geometry baked into world space (positions by M, normals by M^-T), and face the viewer.
TEST(RendererGeometry, MirroredInstanceMatchesBakedGeometry) {
  const glm::mat4 rotation =
      glm::rotate(glm::rotate(glm::mat4(1.0f), 0.5f, glm::vec3(0, 1, 0)), 0.3f, glm::vec3(0, 0, 1));
  const glm::mat4 world_from_object =
      glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, 1.3f, 0.8f)) * rotation;
  ASSERT_LT(glm::determinant(world_from_object), 0.0f);
  const glm::mat3 normals_from_object = glm::transpose(glm::inverse(glm::mat3(world_from_object)));
  for (bool vertex_normals : {true, false}) {
    MeshData object = test::l_shape();
    if (!vertex_normals) object.normals.clear();
    MeshData baked = object;
    for (auto& p : baked.positions) p = glm::vec3(world_from_object * glm::vec4(p, 1.0f));
    for (auto& n : baked.normals) n = glm::normalize(normals_from_object * n);

    RenderSettings s = plain_settings(64, 64, 4);
    s.lighting.key.direction_to_light = glm::vec3(-0.4f, 0.8f, -0.5f);
    s.lighting.fill.radiance = glm::vec3(0.3f);
    s.aov_normal = true;
    const Camera cam = front_camera(6.0f);
    Scene instanced = scene_with_mesh(object, world_from_object);
    Scene reference = scene_with_mesh(baked);
    const Framebuffer a = test::render_or_die(instanced, cam, s);
    const Framebuffer b = test::render_or_die(reference, cam, s);
    const test::Difference d = test::compare(a, b, 2e-3f);
    EXPECT_LE(d.pixels_over, 6) << "max error " << d.max_error;
    int covered = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i) {
      if (a.rgba[i].a < 1.0f) continue;
      ++covered;
      // Facing: the normal seen by the camera points back at it.
      ASSERT_LT(a.normal[i].z, 0.05f) << "pixel " << i;
    }
    EXPECT_GT(covered, 300);
  }
  // And the mirror really mirrors: the L's heavier bar (-X in object space) moves to the
  // right, and the silhouette is the left-right flip of the original.
  Scene plain = scene_with_mesh(test::l_shape());
  Scene mirrored =
      scene_with_mesh(test::l_shape(), glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1)));
  const Camera cam = front_camera(6.0f);
  const glm::vec2 c_plain =
      alpha_centroid(test::render_or_die(plain, cam, plain_settings(64, 64, 8)));
  const glm::vec2 c_mirror =
      alpha_centroid(test::render_or_die(mirrored, cam, plain_settings(64, 64, 8)));
  EXPECT_LT(c_plain.x, 31.0f);
  EXPECT_NEAR(c_plain.x + c_mirror.x, 64.0f, 0.2f);
  EXPECT_NEAR(c_plain.y, c_mirror.y, 0.2f);
}

TEST(RendererAovs, DepthNormalAndIdOfASphere) {
  Scene scene = scene_with_mesh(test::uv_sphere(1.0f), glm::mat4(1.0f), 42);
  RenderSettings s = plain_settings(33, 33, 1);
  s.aov_depth = s.aov_normal = s.aov_id = true;
  const Framebuffer fb = test::render_or_die(scene, front_camera(4.0f), s);
  const size_t centre = 16 * 33 + 16, corner = 0;
  EXPECT_NEAR(fb.depth[centre], 3.0f, 1e-3f);
  EXPECT_NEAR(fb.normal[centre].z, -1.0f, 1e-3f);
  EXPECT_EQ(fb.id[centre], 42u);
  EXPECT_TRUE(std::isinf(fb.depth[corner]));
  EXPECT_EQ(fb.normal[corner], glm::vec3(0.0f));
  EXPECT_EQ(fb.id[corner], kNoInstanceId);
  // AOVs off: the vectors are left empty.
  const Framebuffer plain = test::render_or_die(scene, front_camera(4.0f), plain_settings(8, 8, 1));
  EXPECT_TRUE(plain.depth.empty() && plain.normal.empty() && plain.id.empty());
  EXPECT_TRUE(plain.cryptomatte.pixels.empty());
  EXPECT_EQ(plain.cryptomatte.width, 0);
}

// Z is view-axis depth (Framebuffer::depth), not the distance along the ray: a plane facing
// the camera at distance d has Z = d in every pixel. With a 90 degree vertical field of view
// at 2:1 the corner rays leave at atan(sqrt(2^2 + 1)) = 66 degrees from the axis, where the
// ray distance is d / cos(66 deg) = 2.45 d: the corners tell the two apart.
TEST(RendererAovs, DepthIsTheViewAxisDistanceEvenInTheCorners) {
  const float d = 2.5f;
  const glm::vec3 eye(0.3f, -0.2f, -d);  // off-centre: the plane is z = 0, facing -Z
  Scene scene = scene_with_mesh(test::quad(20.0f));
  Camera cam;
  cam.from = eye;
  cam.to = eye + glm::vec3(0.0f, 0.0f, 1.0f);
  cam.vertical_fov_deg = 90.0f;
  RenderSettings s = plain_settings(40, 20, 4);
  s.aov_depth = true;
  const Framebuffer fb = test::render_or_die(scene, cam, s);
  for (int y = 0; y < fb.height; ++y) {
    for (int x = 0; x < fb.width; ++x) {
      ASSERT_NEAR(fb.depth[static_cast<size_t>(y) * fb.width + x], d, 2e-6f * d)
          << "pixel " << x << ", " << y;
    }
  }
  // The debugging trace reports the same depth for each sample of a corner pixel, while the
  // ray there is far longer.
  Expected<std::vector<SampleTrace>> corner = trace_pixel(scene, cam, s, 0, 0, 0);
  ASSERT_TRUE(corner.has_value());
  for (const SampleTrace& t : *corner) {
    EXPECT_NEAR(t.depth, d, 2e-6f * d);
    EXPECT_GT(d / glm::dot(t.direction, glm::vec3(0, 0, 1)), 2.3f * d);  // the ray distance
  }
}

// --- Ground plane ---------------------------------------------------------------------------

TEST(RendererGround, ShadowCatcherDarkensOnlyTheShadow) {
  Scene scene = scene_with_mesh(test::uv_sphere(0.5f, 32, 64));
  RenderSettings s = plain_settings(64, 64, 4);
  s.lighting.key.direction_to_light = glm::vec3(0.0f, 1.0f, 0.0f);  // straight down (camera level)
  s.ground.mode = GroundMode::shadow_catcher;
  s.ground.height = -1.0f;
  s.ground.shadow_opacity = 0.6f;
  const Camera cam = front_camera(4.0f, 50.0f);
  const Framebuffer fb = test::render_or_die(scene, cam, s);
  const glm::vec2 under = *project_to_pixel(cam, 64, 64, glm::vec3(0.0f, -1.0f, 0.0f));
  const glm::vec4 shadow = at(fb, static_cast<int>(under.x), static_cast<int>(under.y));
  EXPECT_NEAR(shadow.a, 0.6f, 1e-5f);
  EXPECT_EQ(glm::vec3(shadow), glm::vec3(0.0f));
  const glm::vec2 aside = *project_to_pixel(cam, 64, 64, glm::vec3(1.5f, -1.0f, 0.0f));
  EXPECT_EQ(at(fb, static_cast<int>(aside.x), static_cast<int>(aside.y)), glm::vec4(0.0f));
  // Above the horizon nothing changes.
  EXPECT_EQ(at(fb, 2, 2), glm::vec4(0.0f));
}

TEST(RendererGround, VisibleGroundIsLitAndShadowed) {
  Scene scene = scene_with_mesh(test::uv_sphere(0.5f, 32, 64));
  RenderSettings s = plain_settings(64, 64, 1);
  s.lighting.key.direction_to_light = glm::vec3(0.0f, 1.0f, 0.0f);
  s.ground.mode = GroundMode::visible;
  s.ground.height = -1.0f;
  s.ground.albedo = glm::vec3(0.5f);
  const Camera cam = front_camera(4.0f, 50.0f);
  const Framebuffer fb = test::render_or_die(scene, cam, s);
  const glm::vec2 under = *project_to_pixel(cam, 64, 64, glm::vec3(0.0f, -1.0f, 0.0f));
  const glm::vec2 aside = *project_to_pixel(cam, 64, 64, glm::vec3(1.5f, -1.0f, 0.0f));
  EXPECT_EQ(at(fb, static_cast<int>(under.x), static_cast<int>(under.y)),
            glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  const glm::vec4 lit = at(fb, static_cast<int>(aside.x), static_cast<int>(aside.y));
  EXPECT_NEAR(lit.r, 0.5f, 0.005f);
  EXPECT_EQ(lit.a, 1.0f);
}

// --- Materials ------------------------------------------------------------------------------

TEST(RendererMaterials, HalfTransparentQuadCoversHalf) {
  MeshData quad = test::quad(4.0f);
  quad.materials[0].diffuse.a = 0.5f;
  quad.materials[0].alpha_blend = true;
  Scene scene = scene_with_mesh(quad);
  const Framebuffer fb = test::render_or_die(scene, front_camera(3.0f), plain_settings(24, 24, 64));
  EXPECT_NEAR(test::coverage(fb) / fb.rgba.size(), 0.5, 0.02);
  RenderSettings opaque = plain_settings(24, 24, 4);
  opaque.max_transparent_layers = 0;  // the first surface is taken as opaque
  EXPECT_NEAR(test::coverage(test::render_or_die(scene, front_camera(3.0f), opaque)), 24.0 * 24.0,
              1e-3);
}

// renderer.h: a fully transparent surface (blending on, opacity 0) adds nothing and does not
// count against max_transparent_layers, so twelve stacked quads of diffuse alpha 0 leave the
// image empty, whatever the limit (before, the ninth was taken as opaque and covered it all).
// Partly transparent ones still count: twelve of opacity 0.5 end opaque after the eighth.
TEST(RendererMaterials, FullyTransparentSurfacesNeverStopARay) {
  for (const float alpha : {0.0f, 0.5f}) {
    Expected<Scene> scene = Scene::create(test::shared_device());
    ASSERT_TRUE(scene.has_value());
    MeshData quad = test::quad(4.0f);
    quad.materials[0].diffuse.a = alpha;
    quad.materials[0].alpha_blend = true;
    const MeshId mesh = *scene->add_mesh(quad);
    for (int k = 0; k < 12; ++k) {
      const glm::mat4 at = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, 0.1f * k));
      ASSERT_TRUE(scene->add_instance(mesh, at, static_cast<uint32_t>(k)).has_value());
    }
    ASSERT_TRUE(scene->commit().has_value());
    for (const int limit : {0, 8}) {
      RenderSettings s = plain_settings(12, 12, 4);
      s.max_transparent_layers = limit;
      const double covered = test::coverage(test::render_or_die(*scene, front_camera(3.0f), s));
      if (alpha == 0.0f) {
        EXPECT_EQ(covered, 0.0) << "limit " << limit;
      } else {
        // Every sample passes at most `limit` of the 12 and ends on one.
        EXPECT_EQ(covered, 12.0 * 12.0) << "limit " << limit;
      }
    }
  }
}

TEST(RendererMaterials, DiffuseTextureModulatesTheColour) {
  test::TempDir dir;
  // 2x2 texels: red, green / blue, grey; written as linear float EXR so no sRGB decoding.
  Framebuffer texels;
  texels.width = texels.height = 2;
  texels.rgba = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {0.5f, 0.5f, 0.5f, 1}};
  ASSERT_TRUE(write_exr(dir.file("tex.exr"), texels).has_value());
  MeshData quad = test::quad(1.0f);
  quad.materials[0].diffuse = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  quad.materials[0].diffuse_texture = dir.file("tex.exr");
  std::vector<std::string> warnings;
  Expected<Scene> scene = Scene::create(test::shared_device());
  ASSERT_TRUE(scene.has_value());
  const MeshId id = *scene->add_mesh(quad, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_TRUE(scene->add_instance(id, glm::mat4(1.0f), 0).has_value());
  ASSERT_TRUE(scene->commit().has_value());
  RenderSettings s = plain_settings(80, 80, 1);
  s.lighting.key.direction_to_light = glm::vec3(0.0f, 0.0f, -1.0f);  // head-on: N.L = 1
  const Camera cam = front_camera(4.0f);
  const Framebuffer fb = test::render_or_die(*scene, cam, s);
  // Texel centres are at uv 0.25 / 0.75, i.e. object x, y = -0.5 / +0.5 (v grows downwards).
  const struct {
    glm::vec3 where, colour;
  } probes[] = {{{-0.5f, 0.5f, 0}, {0.5f, 0, 0}},
                {{0.5f, 0.5f, 0}, {0, 0.5f, 0}},
                {{-0.5f, -0.5f, 0}, {0, 0, 0.5f}},
                {{0.5f, -0.5f, 0}, {0.25f, 0.25f, 0.25f}}};
  for (const auto& p : probes) {
    const glm::vec2 px = *project_to_pixel(cam, 80, 80, p.where);
    const glm::vec4 c = at(fb, static_cast<int>(px.x), static_cast<int>(px.y));
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(c[k], p.colour[k], 0.03f) << p.where.x << "," << p.where.y;
  }
}

TEST(RendererLighting, LightsRideWithTheTurntableCamera) {
  // A sphere is symmetric about Y, so with camera-relative lights every turntable angle must
  // give the same image (up to tessellation); world-fixed lights would not.
  Scene scene = scene_with_mesh(test::uv_sphere(1.0f, 96, 192));
  RenderSettings s = plain_settings(48, 48, 4);
  s.lighting.key.direction_to_light = glm::vec3(-0.6f, 0.5f, -0.6f);
  s.lighting.fill.radiance = glm::vec3(0.2f);
  const Sphere bounds{glm::vec3(0.0f), 1.0f};  // the box's sphere would frame it loosely
  const Framebuffer a =
      test::render_or_die(scene, turntable(bounds, 0.0f, 20.0f, 40.0f, 1.0f, 0.1f), s);
  const Framebuffer b =
      test::render_or_die(scene, turntable(bounds, 90.0f, 20.0f, 40.0f, 1.0f, 0.1f), s);
  const test::Difference d = test::compare(a, b, 0.01f);
  EXPECT_LE(d.pixels_over, 4) << d.max_error;
  // The lit side is the camera's upper left at both angles.
  EXPECT_GT(at(a, 14, 14).r, at(a, 34, 34).r + 0.3f);
}

TEST(RendererLighting, SoftShadowHasAPenumbra) {
  // A quad blocks a key light straight above a visible ground: a hard light gives only 0 or
  // full light; a 20 degree disc gives intermediate values at the shadow's edge.
  MeshData blocker = test::quad(0.5f);
  const glm::mat4 flat =
      glm::rotate(glm::mat4(1.0f), std::numbers::pi_v<float> / 2, glm::vec3(1, 0, 0));
  Scene scene = scene_with_mesh(blocker, flat);
  RenderSettings s = plain_settings(64, 64, 16);
  s.lighting.key.direction_to_light = glm::vec3(0.0f, 1.0f, 0.0f);
  s.ground.mode = GroundMode::visible;
  s.ground.height = -1.0f;
  s.ground.albedo = glm::vec3(1.0f);
  const Camera cam = front_camera(4.0f, 50.0f);
  auto count_grey = [&](float diameter) {
    s.lighting.key.angular_diameter_deg = diameter;
    const Framebuffer fb = test::render_or_die(scene, cam, s);
    int grey = 0;
    for (int x = 0; x < 64; ++x) {
      const glm::vec2 row = *project_to_pixel(cam, 64, 64, glm::vec3(0.0f, -1.0f, 0.0f));
      const float v = at(fb, x, static_cast<int>(row.y)).r;
      if (v > 0.1f && v < 0.9f) ++grey;
    }
    return grey;
  };
  const int hard = count_grey(0.0f), soft = count_grey(20.0f);
  EXPECT_LE(hard, 2);
  EXPECT_GE(soft, hard + 4);
}

// --- Vertex colours -------------------------------------------------------------------------

// render/mesh.h: vertex colours are interpolated barycentrically and multiply the material's
// diffuse colour (D3DMCS_COLOR1 as the diffuse source). Triangle corners red, green, blue; a
// grey 0.5 diffuse; a head-on light of radiance 1 (N.L = 1). At the point with barycentric
// weight 0.8 on one corner and 0.1 on the others, the colour is 0.5 * (0.8, 0.1, 0.1) in that
// corner's channel order: that channel is 8 times each other one.
TEST(RendererVertexColours, CornersAreDominatedByTheirColour) {
  MeshData tri;
  const glm::vec3 corner[3] = {{-1.0f, -0.8f, 0.0f}, {1.0f, -0.8f, 0.0f}, {0.0f, 0.9f, 0.0f}};
  tri.positions.assign(std::begin(corner), std::end(corner));
  tri.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
  tri.triangles = {{0, 1, 2}};
  Material m;
  m.diffuse = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  tri.materials = {m};
  Scene scene = scene_with_mesh(tri);
  RenderSettings s = plain_settings(128, 128, 16);
  s.lighting.key.direction_to_light = glm::vec3(0.0f, 0.0f, -1.0f);
  const Camera cam = front_camera(3.0f);
  const Framebuffer fb = test::render_or_die(scene, cam, s);
  for (int k = 0; k < 3; ++k) {
    const glm::vec3 p = 0.8f * corner[k] + 0.1f * corner[(k + 1) % 3] + 0.1f * corner[(k + 2) % 3];
    const glm::vec2 px = *project_to_pixel(cam, 128, 128, p);
    const glm::vec4 c = at(fb, static_cast<int>(px.x), static_cast<int>(px.y));
    // One pixel spans about 1/60 of the triangle: the colour moves by < 0.01 across it.
    EXPECT_NEAR(c[k], 0.4f, 0.01f) << "corner " << k;
    EXPECT_NEAR(c[(k + 1) % 3], 0.05f, 0.01f) << "corner " << k;
    EXPECT_NEAR(c[(k + 2) % 3], 0.05f, 0.01f) << "corner " << k;
    EXPECT_GT(c[k], 6.0f * c[(k + 1) % 3]) << "corner " << k;
    EXPECT_GT(c[k], 6.0f * c[(k + 2) % 3]) << "corner " << k;
    EXPECT_EQ(c.a, 1.0f);
  }
  // The centroid mixes all three equally: 0.5 / 3 each.
  const glm::vec2 centre =
      *project_to_pixel(cam, 128, 128, (corner[0] + corner[1] + corner[2]) / 3.0f);
  const glm::vec4 c = at(fb, static_cast<int>(centre.x), static_cast<int>(centre.y));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], 0.5f / 3.0f, 0.01f);
}

// Vertex-colour alpha multiplies the material's opacity: 0.5 alone covers half, 0.5 x 0.5
// a quarter (camera rays pass stochastically, as for diffuse.a).
TEST(RendererVertexColours, AlphaMultipliesTheMaterialOpacity) {
  MeshData quad = test::quad(4.0f);
  quad.materials[0].alpha_blend = true;
  quad.colors.assign(quad.positions.size(), glm::vec4(1.0f, 1.0f, 1.0f, 0.5f));
  const Camera cam = front_camera(3.0f);
  const RenderSettings s = plain_settings(24, 24, 64);
  EXPECT_NEAR(test::coverage(test::render_or_die(scene_with_mesh(quad), cam, s)) / (24.0 * 24.0),
              0.5, 0.02);
  quad.materials[0].diffuse.a = 0.5f;
  EXPECT_NEAR(test::coverage(test::render_or_die(scene_with_mesh(quad), cam, s)) / (24.0 * 24.0),
              0.25, 0.02);
}

// --- Rim light ------------------------------------------------------------------------------

TEST(RendererRimLight, OffByDefault) {
  EXPECT_EQ(Lighting{}.rim.radiance, glm::vec3(0.0f));
  EXPECT_EQ(RenderSettings{}.lighting.rim.radiance, glm::vec3(0.0f));
  // Points away from the camera (+Z is into the picture) and up.
  EXPECT_GT(Lighting{}.rim.direction_to_light.z, 0.0f);
  EXPECT_GT(Lighting{}.rim.direction_to_light.y, 0.0f);
}

// The front camera's space is the world's (+X right, +Y up, +Z forward), so the rim direction
// (0, 0.6, 0.8) is also the world direction. Lit by the rim alone:
//   - a floor quad (normal +Y) seen from above gets albedo * radiance * N.L = albedo * r * 0.6;
//   - a wall quad facing the camera (normal -Z) gets N.L = -0.8 < 0: black;
//   - a visible ground gets albedo * r * L.y, like the fill.
TEST(RendererRimLight, LightsSurfacesFacingAwayFromTheCamera) {
  const glm::vec3 albedo(0.8f, 0.5f, 0.25f), radiance(1.0f, 2.0f, 0.5f);
  RenderSettings s = plain_settings(32, 32, 1);
  s.lighting.key.radiance = glm::vec3(0.0f);
  s.lighting.rim.radiance = radiance;
  s.lighting.rim.direction_to_light = glm::vec3(0.0f, 0.6f, 0.8f);
  const Camera cam = front_camera(3.0f);

  MeshData floor = test::quad(4.0f);
  floor.materials[0].diffuse = glm::vec4(albedo, 1.0f);
  const glm::mat4 flat =
      glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -0.5f, 0.0f)) *
      glm::rotate(glm::mat4(1.0f), std::numbers::pi_v<float> / 2, glm::vec3(1, 0, 0));
  Framebuffer fb = test::render_or_die(scene_with_mesh(floor, flat), cam, s);
  const glm::vec2 px = *project_to_pixel(cam, 32, 32, glm::vec3(0.0f, -0.5f, 0.5f));
  const glm::vec4 lit = at(fb, static_cast<int>(px.x), static_cast<int>(px.y));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(lit[k], albedo[k] * radiance[k] * 0.6f, 1e-4f) << k;
  EXPECT_EQ(lit.a, 1.0f);

  fb = test::render_or_die(scene_with_mesh(floor), cam, s);  // the wall: facing the camera
  EXPECT_EQ(at(fb, 16, 16), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));

  // Normalised internally: any length gives the same light.
  s.lighting.rim.direction_to_light *= 5.0f;
  const Framebuffer longer = test::render_or_die(scene_with_mesh(floor, flat), cam, s);
  EXPECT_NEAR(at(longer, static_cast<int>(px.x), static_cast<int>(px.y)).r, lit.r, 1e-6f);

  Expected<Scene> empty = Scene::create(test::shared_device());
  ASSERT_TRUE(empty.has_value() && empty->commit().has_value());
  s.ground.mode = GroundMode::visible;
  s.ground.height = -1.0f;
  s.ground.albedo = albedo;
  fb = test::render_or_die(*empty, cam, s);
  const glm::vec2 g = *project_to_pixel(cam, 32, 32, glm::vec3(0.0f, -1.0f, 1.0f));
  const glm::vec4 ground = at(fb, static_cast<int>(g.x), static_cast<int>(g.y));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(ground[k], albedo[k] * radiance[k] * 0.6f, 1e-4f) << k;
}

// --- Transparent shadows and occlusion ------------------------------------------------------

// How a test makes the occluder half transparent: each source multiplies into the opacity
// (render/mesh.h: diffuse.a x texture alpha x vertex-colour alpha), where the material blends
// (`blend`, Material::alpha_blend; on for the opaque one too, which must change nothing).
enum class HalfBy { opaque, diffuse_alpha, vertex_alpha, texture_alpha };

MeshData occluder(HalfBy how, float half_size, const std::string& texture_path, bool blend = true) {
  MeshData q = test::quad(half_size);
  q.materials[0].alpha_blend = blend;
  switch (how) {
    case HalfBy::opaque:
      break;
    case HalfBy::diffuse_alpha:
      q.materials[0].diffuse.a = 0.5f;
      break;
    case HalfBy::vertex_alpha:
      q.colors.assign(q.positions.size(), glm::vec4(1.0f, 1.0f, 1.0f, 0.5f));
      break;
    case HalfBy::texture_alpha:
      q.materials[0].diffuse_texture = texture_path;
      break;
  }
  return q;
}

// A 2x2 texture of alpha 0.5 (white, straight alpha; EXR stores it premultiplied).
std::string half_alpha_texture(const test::TempDir& dir) {
  Framebuffer texels;
  texels.width = texels.height = 2;
  texels.rgba.assign(4, glm::vec4(0.5f, 0.5f, 0.5f, 0.5f));
  EXPECT_TRUE(write_exr(dir.file("half.exr"), texels).has_value());
  return dir.file("half.exr");
}

// A horizontal quad at y = 0 under a key light straight above (camera space (0,1,0) with the
// front camera) throws its shadow onto a shadow catcher at y = -1. The catcher's alpha is
// (1 - key visibility) * shadow_opacity: 0.6 under an opaque occluder, and half of that, 0.3,
// under one of opacity 0.5, whose shadow rays pass with probability 0.5. Mean over a 5x5 patch
// at 256 spp: 6400 shadow rays, standard error 0.6 * 0.5 / 80 = 0.004.
TEST(RendererTransparentShadows, HalfTransparentOccluderCastsHalfTheShadow) {
  test::TempDir dir;
  const std::string texture = half_alpha_texture(dir);
  const glm::mat4 flat =
      glm::rotate(glm::mat4(1.0f), std::numbers::pi_v<float> / 2, glm::vec3(1, 0, 0));
  RenderSettings s = plain_settings(64, 64, 256);
  s.lighting.key.direction_to_light = glm::vec3(0.0f, 1.0f, 0.0f);
  s.ground.mode = GroundMode::shadow_catcher;
  s.ground.height = -1.0f;
  s.ground.shadow_opacity = 0.6f;
  const Camera cam = front_camera(4.0f, 50.0f);
  const glm::vec2 under = *project_to_pixel(cam, 64, 64, glm::vec3(0.0f, -1.0f, 0.0f));
  for (HalfBy how :
       {HalfBy::opaque, HalfBy::diffuse_alpha, HalfBy::vertex_alpha, HalfBy::texture_alpha}) {
    Expected<Scene> scene = Scene::create(test::shared_device());
    ASSERT_TRUE(scene.has_value());
    std::vector<std::string> warnings;
    const Expected<MeshId> mesh = scene->add_mesh(occluder(how, 1.0f, texture), &warnings);
    ASSERT_TRUE(mesh.has_value()) << mesh.error().message;
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    ASSERT_TRUE(scene->add_instance(*mesh, flat, 1).has_value());
    ASSERT_TRUE(scene->commit().has_value());
    const Framebuffer fb = test::render_or_die(*scene, cam, s);
    double sum = 0.0;
    float lo = 1.0f, hi = 0.0f;
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const glm::vec4 p = at(fb, static_cast<int>(under.x) + dx, static_cast<int>(under.y) + dy);
        EXPECT_EQ(glm::vec3(p), glm::vec3(0.0f));
        sum += p.a;
        lo = std::min(lo, p.a);
        hi = std::max(hi, p.a);
      }
    }
    const double mean = sum / 25.0;
    if (how == HalfBy::opaque) {
      // Unchanged: every shadow ray is blocked, every pixel 0.6 (up to the sum's rounding).
      EXPECT_NEAR(lo, 0.6f, 1e-5f);
      EXPECT_NEAR(hi, 0.6f, 1e-5f);
    } else {
      EXPECT_NEAR(mean, 0.3, 0.02) << "source " << static_cast<int>(how);
      // Each pixel is an average of 256 pass/block decisions, not all-or-nothing.
      EXPECT_GT(lo, 0.15f) << "source " << static_cast<int>(how);
      EXPECT_LT(hi, 0.45f) << "source " << static_cast<int>(how);
    }
  }
}

// Ambient occlusion under a large horizontal sheet: a visible ground at y = -1, lit by the sky
// alone (radiance 1, albedo 1), under a 400 x 400 sheet at y = 0. Every cosine-distributed
// occlusion ray from the ground meets the sheet within ao_distance (except for a fraction
// below 1e-4 at grazing angles), so an opaque sheet leaves the ground black, and a sheet of
// opacity 0.5 lets half of them escape: colour 0.5. The camera sits between ground and
// sheet, looking down at the ground, so its own rays never meet the sheet there.
TEST(RendererTransparentShadows, OcclusionRaysPassHalfTransparentSurfaces) {
  const glm::mat4 flat =
      glm::rotate(glm::mat4(1.0f), std::numbers::pi_v<float> / 2, glm::vec3(1, 0, 0));
  RenderSettings s = plain_settings(16, 16, 64);
  s.lighting.key.radiance = glm::vec3(0.0f);
  s.lighting.sky = glm::vec3(1.0f);
  s.lighting.ao_samples = 16;
  s.lighting.ao_distance = 1000.0f;
  s.ground.mode = GroundMode::visible;
  s.ground.height = -1.0f;
  s.ground.albedo = glm::vec3(1.0f);
  Camera cam;
  cam.from = glm::vec3(0.0f, -0.5f, -1.0f);
  cam.to = glm::vec3(0.0f, -1.0f, 0.0f);
  cam.vertical_fov_deg = 20.0f;
  for (HalfBy how : {HalfBy::opaque, HalfBy::diffuse_alpha, HalfBy::vertex_alpha}) {
    const Framebuffer fb =
        test::render_or_die(scene_with_mesh(occluder(how, 200.0f, ""), flat), cam, s);
    // The centre 4x4 pixels: 16 * 64 * 16 = 16384 occlusion rays, standard error 0.004.
    double sum = 0.0;
    for (int y = 6; y < 10; ++y) {
      for (int x = 6; x < 10; ++x) {
        EXPECT_EQ(at(fb, x, y).a, 1.0f);
        sum += at(fb, x, y).r;
      }
    }
    const double mean = sum / 16.0;
    if (how == HalfBy::opaque) {
      EXPECT_LT(mean, 0.002);
    } else {
      EXPECT_NEAR(mean, 0.5, 0.02) << "source " << static_cast<int>(how);
    }
  }
}

// A half-transparent horizontal sheet over a visible ground, lit from above at a slant, with
// `ao_samples` occlusion rays: every shadow and occlusion ray under the sheet is a coin flip.
Scene half_sheet_scene() {
  const glm::mat4 flat =
      glm::rotate(glm::mat4(1.0f), std::numbers::pi_v<float> / 2, glm::vec3(1, 0, 0));
  return scene_with_mesh(occluder(HalfBy::diffuse_alpha, 1.0f, ""), flat);
}
RenderSettings half_sheet_settings(int side, int ao_samples) {
  RenderSettings s = plain_settings(side, side, 4);
  s.lighting.key.direction_to_light = glm::vec3(0.3f, 1.0f, 0.2f);
  s.lighting.sky = glm::vec3(0.5f);
  s.lighting.ao_samples = ao_samples;
  s.ground.mode = GroundMode::visible;
  s.ground.height = -1.0f;
  return s;
}

// mesh.h: without alpha_blend (Direct3D 9's default render state, D3DRS_ALPHABLENDENABLE
// FALSE) alpha changes nothing. A quad whose opacity would be 0.5 by each source, or 0 by a
// diffuse alpha of 0, renders the very pixels of the opaque quad: seen head-on (its coverage and
// colour), and lying flat over a lit ground (the full key-light shadow and occlusion under it).
// The same quads with blending on do change the picture.
TEST(RendererMaterials, AlphaChangesNothingWithoutAlphaBlend) {
  test::TempDir dir;
  const std::string texture = half_alpha_texture(dir);
  const glm::mat4 upright(1.0f);
  const glm::mat4 flat =
      glm::rotate(glm::mat4(1.0f), std::numbers::pi_v<float> / 2, glm::vec3(1, 0, 0));
  const Camera front = front_camera(3.0f);
  const RenderSettings head_on = plain_settings(24, 24, 4);
  const RenderSettings over_ground = half_sheet_settings(32, 2);
  const Camera above = front_camera(4.0f, 50.0f);
  auto pictures = [&](const MeshData& quad) {
    return std::pair{test::render_or_die(scene_with_mesh(quad, upright), front, head_on),
                     test::render_or_die(scene_with_mesh(quad, flat), above, over_ground)};
  };
  const auto opaque = pictures(occluder(HalfBy::opaque, 1.0f, "", false));
  // The 2 x 2 quad at distance 3 spans 1 / (3 tan 20°) of each side of the 40° view.
  const double share = 1.0 / (3.0 * std::tan(20.0 * std::numbers::pi / 180.0));
  EXPECT_NEAR(test::coverage(opaque.first), 24.0 * 24.0 * share * share, 12.0);
  for (int source = 0; source < 4; ++source) {
    const HalfBy how = source == 3 ? HalfBy::opaque : static_cast<HalfBy>(source + 1);
    for (const bool blend : {false, true}) {
      MeshData quad = occluder(how, 1.0f, texture, blend);
      if (source == 3) quad.materials[0].diffuse.a = 0.0f;
      const auto seen = pictures(quad);
      const bool same = test::compare(seen.first, opaque.first, 0.0f).pixels_over == 0 &&
                        test::compare(seen.second, opaque.second, 0.0f).pixels_over == 0;
      EXPECT_EQ(same, !blend) << "source " << source << (blend ? ", blending" : "");
    }
  }
}

// The pass-or-block choices are a function of (pixel, sample, ray, triangle): the image is
// bit-identical for any thread count and tile size, and differs from frame to frame.
TEST(RendererTransparentShadows, DeterministicForAnyThreadCount) {
  Scene scene = half_sheet_scene();
  RenderSettings s = half_sheet_settings(40, 2);
  s.threads = 1;
  const Camera cam = front_camera(4.0f, 50.0f);
  const Framebuffer reference = test::render_or_die(scene, cam, s, 3);
  for (int threads : {1, 2}) {
    for (int tile : {4, 32}) {
      s.threads = threads;
      s.tile_size = tile;
      const Framebuffer fb = test::render_or_die(scene, cam, s, 3);
      EXPECT_EQ(
          std::memcmp(fb.rgba.data(), reference.rgba.data(), fb.rgba.size() * sizeof(glm::vec4)), 0)
          << threads << " threads, tile " << tile;
    }
  }
  const Framebuffer other = test::render_or_die(scene, cam, s, 4);
  EXPECT_NE(
      std::memcmp(other.rgba.data(), reference.rgba.data(), other.rgba.size() * sizeof(glm::vec4)),
      0);
}

// renderer.h: the shadow and occlusion rays of a packet's samples are traced as packets, each
// lane with its own ray's pass-or-block key (the ray id the filter reads): a see-through scene
// renders as with single rays, up to the rare grazing pixels opaque scenes have too. A key taken
// from another lane would change most pixels under the sheet.
TEST(RendererTransparentShadows, PacketsKeepEachRaysOwnChoices) {
  Scene scene = half_sheet_scene();
  RenderSettings s = half_sheet_settings(48, 3);
  s.packets = PacketMode::single;
  const Camera cam = front_camera(4.0f, 50.0f);
  const Framebuffer single = test::render_or_die(scene, cam, s, 2);
  for (PacketMode mode : {PacketMode::packet8, PacketMode::packet16}) {
    s.packets = mode;
    Framebuffer packets;
    const Expected<RenderStats> stats = render(scene, cam, s, 2, packets);
    ASSERT_TRUE(stats.has_value());
    EXPECT_GT(stats->shadow_rays, 2000u);
    EXPECT_GT(stats->occlusion_rays, 6000u);
    const test::Difference d = test::compare(single, packets, 1e-3f);
    EXPECT_LE(d.pixels_over, 2) << "width " << stats->packet_width << " max " << d.max_error;
  }
}

// --- Determinism ----------------------------------------------------------------------------

Scene busy_scene() {
  Expected<Scene> scene = Scene::create(test::shared_device());
  EXPECT_TRUE(scene.has_value());
  const MeshId sphere = *scene->add_mesh(test::uv_sphere(0.5f, 16, 32));
  const MeshId cube = *scene->add_mesh(test::cube());
  EXPECT_TRUE(
      scene->add_instance(sphere, glm::translate(glm::mat4(1.0f), glm::vec3(-0.6f, 0, 0)), 1)
          .has_value());
  EXPECT_TRUE(
      scene
          ->add_instance(cube,
                         glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.6f, 0, 0.3f)),
                                     0.7f, glm::vec3(1, 1, 0)),
                         2)
          .has_value());
  EXPECT_TRUE(scene->set_cryptomatte_id(0, cryptomatte_name_id_bits("Root/Sphere")).has_value());
  EXPECT_TRUE(scene->set_cryptomatte_id(1, cryptomatte_name_id_bits("Root/Cube")).has_value());
  EXPECT_TRUE(scene->commit().has_value());
  return std::move(scene).value();
}

RenderSettings busy_settings() {
  RenderSettings s;
  s.width = 72;
  s.height = 40;  // not a multiple of any tile size
  s.spp = 3;
  s.lighting.ao_samples = 2;
  s.ground.mode = GroundMode::shadow_catcher;
  s.ground.height = -0.6f;
  s.aov_depth = s.aov_normal = s.aov_id = s.aov_cryptomatte = true;
  return s;
}

bool bit_identical(const Framebuffer& a, const Framebuffer& b) {
  return a.rgba.size() == b.rgba.size() && a.cryptomatte.pixels.size() == a.rgba.size() &&
         b.cryptomatte.pixels.size() == b.rgba.size() &&
         std::memcmp(a.cryptomatte.pixels.data(), b.cryptomatte.pixels.data(),
                     a.cryptomatte.pixels.size() * sizeof(CryptomattePixel)) == 0 &&
         std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(glm::vec4)) == 0 &&
         std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0 &&
         std::memcmp(a.normal.data(), b.normal.data(), a.normal.size() * sizeof(glm::vec3)) == 0 &&
         a.id == b.id;
}

TEST(RendererDeterminism, BitIdenticalForAnyThreadCountAndTileSize) {
  Scene scene = busy_scene();
  const Camera cam = front_camera(3.5f);
  RenderSettings s = busy_settings();
  s.threads = 1;
  s.tile_size = 16;
  const Framebuffer reference = test::render_or_die(scene, cam, s, 5);
  for (int threads : {1, 2}) {
    for (int tile : {4, 8, 32}) {
      s.threads = threads;
      s.tile_size = tile;
      EXPECT_TRUE(bit_identical(reference, test::render_or_die(scene, cam, s, 5)))
          << threads << " threads, tile " << tile;
    }
  }
  // The frame number changes the noise, the same frame reproduces it.
  EXPECT_FALSE(bit_identical(reference, test::render_or_die(scene, cam, s, 6)));
}

TEST(RendererDeterminism, PacketsMatchSingleRays) {
  Scene scene = busy_scene();
  const Camera cam = front_camera(3.5f);
  RenderSettings s = busy_settings();
  s.packets = PacketMode::single;
  Framebuffer single;
  Expected<RenderStats> stats = render(scene, cam, s, 0, single);
  ASSERT_TRUE(stats.has_value());
  EXPECT_EQ(stats->packet_width, 1);
  EXPECT_EQ(stats->primary_rays, 72u * 40u * 3u);
  for (PacketMode mode : {PacketMode::packet8, PacketMode::packet16, PacketMode::automatic}) {
    s.packets = mode;
    Framebuffer packets;
    stats = render(scene, cam, s, 0, packets);
    ASSERT_TRUE(stats.has_value());
    const test::Difference d = test::compare(single, packets, 1e-3f);
    // Packet and single-ray kernels may round a grazing hit differently.
    EXPECT_LE(d.pixels_over, 2) << "width " << stats->packet_width << " max " << d.max_error;
  }
}

// The tile loop resolves and shades a packet's samples as structure of arrays, one lane per
// sample; the single-ray path is the one-lane case of the same code. Here every term of the
// shading model is on at once (emission, a Blinn-Phong highlight, soft key shadows, the fill and
// rim lights, the occluded sky, a visible ground) with every AOV: a lane that took another
// lane's material, normal, visibility or sky count would change many pixels, in colour or AOV.
TEST(RendererDeterminism, PacketLanesMatchSingleRaysInEveryShadingTerm) {
  Expected<Scene> created = Scene::create(test::shared_device());
  ASSERT_TRUE(created.has_value());
  Scene& scene = *created;
  MeshData shiny = test::uv_sphere(0.5f, 16, 32);
  shiny.materials[0].specular = glm::vec3(0.6f, 0.5f, 0.4f);
  shiny.materials[0].power = 24.0f;
  MeshData glowing = test::cube();
  glowing.materials[0].diffuse = glm::vec4(0.2f, 0.6f, 0.3f, 1.0f);
  glowing.materials[0].emissive = glm::vec3(0.1f, 0.0f, 0.05f);
  const MeshId sphere = *scene.add_mesh(shiny);
  const MeshId cube = *scene.add_mesh(glowing);
  ASSERT_TRUE(scene.add_instance(sphere, glm::translate(glm::mat4(1.0f), glm::vec3(-0.6f, 0, 0)), 1)
                  .has_value());
  ASSERT_TRUE(
      scene
          .add_instance(cube,
                        glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.6f, 0, 0.3f)), 0.7f,
                                    glm::vec3(1, 1, 0)),
                        2)
          .has_value());
  ASSERT_TRUE(scene.commit().has_value());
  const Camera cam = front_camera(3.5f);
  RenderSettings s = busy_settings();
  s.lighting.key.angular_diameter_deg = 8.0f;
  s.lighting.rim.radiance = glm::vec3(0.5f);
  s.lighting.fill.radiance = glm::vec3(0.3f);
  s.ground.mode = GroundMode::visible;
  s.packets = PacketMode::single;
  const Framebuffer single = test::render_or_die(scene, cam, s);
  for (PacketMode mode : {PacketMode::packet8, PacketMode::packet16}) {
    s.packets = mode;
    const Framebuffer packets = test::render_or_die(scene, cam, s);
    const test::Difference d = test::compare(single, packets, 1e-3f);
    // Packet and single-ray kernels may round a grazing hit differently.
    EXPECT_LE(d.pixels_over, 2) << "packet mode " << static_cast<int>(mode) << " max "
                                << d.max_error;
    int aovs_differ = 0;
    for (size_t i = 0; i < single.rgba.size(); ++i) {
      aovs_differ += single.id[i] != packets.id[i] ||
                     std::fabs(single.depth[i] - packets.depth[i]) > 1e-4f ||
                     glm::any(glm::greaterThan(glm::abs(single.normal[i] - packets.normal[i]),
                                               glm::vec3(1e-4f)));
    }
    EXPECT_LE(aovs_differ, 2) << "packet mode " << static_cast<int>(mode);
  }
}

TEST(RendererDebugging, TracePixelReproducesTheRenderedPixel) {
  Scene scene = busy_scene();
  const Camera cam = front_camera(3.5f);
  RenderSettings s = busy_settings();
  s.packets = PacketMode::single;
  const Framebuffer fb = test::render_or_die(scene, cam, s, 9);
  for (const glm::ivec2 p : {glm::ivec2(36, 20), glm::ivec2(0, 0), glm::ivec2(71, 39)}) {
    Expected<std::vector<SampleTrace>> trace = trace_pixel(scene, cam, s, 9, p.x, p.y);
    ASSERT_TRUE(trace.has_value()) << trace.error().message;
    ASSERT_EQ(trace->size(), 3u);
    glm::vec4 sum(0.0f);
    for (const SampleTrace& t : *trace) {
      EXPECT_GE(t.position.x, static_cast<float>(p.x));
      EXPECT_LT(t.position.x, static_cast<float>(p.x + 1));
      sum += t.rgba;
    }
    EXPECT_EQ(sum * (1.0f / 3.0f), at(fb, p.x, p.y)) << p.x << "," << p.y;
  }
  EXPECT_FALSE(trace_pixel(scene, cam, s, 9, 72, 0).has_value());
  EXPECT_FALSE(trace_pixel(scene, cam, s, 9, 0, -1).has_value());
}

TEST(RendererDebugging, NonFinitePixelsAreCountedAndLocated) {
  Scene scene = scene_with_mesh(test::quad(0.5f));
  RenderSettings s = plain_settings(16, 16, 1);
  Framebuffer fb;
  Expected<RenderStats> ok = render(scene, front_camera(3.0f), s, 0, fb);
  ASSERT_TRUE(ok.has_value());
  EXPECT_EQ(ok->nonfinite_pixels, 0u);
  EXPECT_EQ(ok->first_nonfinite, glm::ivec2(-1, -1));
  // Each light alone is finite; their sum overflows to infinity on the quad.
  s.lighting.key.direction_to_light = s.lighting.fill.direction_to_light = glm::vec3(0, 0, -1);
  s.lighting.key.radiance = s.lighting.fill.radiance = glm::vec3(3e38f);
  s.threads = 2;
  Expected<RenderStats> bad = render(scene, front_camera(3.0f), s, 0, fb);
  ASSERT_TRUE(bad.has_value());
  size_t expected = 0;
  glm::ivec2 first(-1, -1);
  for (int i = 0; i < 256; ++i) {
    if (std::isfinite(fb.rgba[i].r)) continue;
    if (expected++ == 0) first = glm::ivec2(i % 16, i / 16);
  }
  EXPECT_GT(expected, 4u);
  EXPECT_EQ(bad->nonfinite_pixels, expected);
  EXPECT_EQ(bad->first_nonfinite, first);
}

// --- Motion blur ------------------------------------------------------------------------------
//
// The camera of these tests sits at distance 1 from the z = 0 plane with tan(fov / 2) = 1/2: the
// plane's visible height is exactly 1, so one pixel is 1 / height world units there.
//
//   time   0 ..................... 1        (the steps span the shutter interval)
//   step   0                       N - 1
//   edge   E0 ------ ramp -------> E0 + W   (pixels, W = v * s)

constexpr float kUnitFov = 53.130102f;  // 2 atan(1/2) in degrees

Camera unit_camera() {
  return front_camera(1.0f, kUnitFov);
}

glm::mat4 translation(float x, float y = 0.0f) {
  return glm::translate(glm::mat4(1.0f), glm::vec3(x, y, 0.0f));
}

// A scene of one moving instance of `mesh` with the given steps.
Scene moving_scene(const MeshData& mesh, const std::vector<glm::mat4>& steps) {
  Scene scene = scene_with_mesh(mesh, steps[0]);
  EXPECT_TRUE(scene.set_motion_transforms(0, steps).has_value());
  EXPECT_TRUE(scene.commit().has_value());
  return scene;
}

bool same_pixels(const Framebuffer& a, const Framebuffer& b) {
  return a.rgba.size() == b.rgba.size() &&
         std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(glm::vec4)) == 0;
}

// Columns' alpha of a 64 x 16 image of a quad whose left edge moves from E0 = 20 to 36 pixels over
// the shutter (v = 32 pixels a frame, shutter s = 0.5: W = 16 pixels). The box-filtered ramp is
// exact: 0 left of E0, 1 right of E0 + W, and (x + 0.5 - E0) / W for the pixel at column x in
// between (a linear ramp convolved with a one-pixel box is linear wherever the box is inside it).
// Stratified times keep each pixel within 1/spp of it, plus the share of the sub-pixel jitter,
// which is independent of the time: at most half a pixel of edge, 1/(2 W) in coverage.
TEST(RendererMotionBlur, TranslatingEdgeRampIsVsWideAndLinear) {
  constexpr int kW = 64, kH = 16, kSpp = 64;
  constexpr float kE0 = 20.0f, kRamp = 16.0f, kPixel = 1.0f / kH;
  // A quad 4 wide whose left edge sits at image x = E0: world x = E0 / 16 - 2.
  const float left = kE0 * kPixel - 2.0f;
  Scene named = moving_scene(test::quad(2.0f),
                             {translation(left + 2.0f), translation(left + 2.0f + kRamp * kPixel)});
  RenderSettings s = plain_settings(kW, kH, kSpp);
  s.aov_cryptomatte = true;
  ASSERT_TRUE(named.set_cryptomatte_id(0, 0x3f800000u).has_value());
  const Framebuffer fb = test::render_or_die(named, unit_camera(), s);
  const float tolerance = 1.0f / kSpp + 0.5f / kRamp;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const float a = at(fb, x, y).a;
      if (x + 1 <= kE0) {
        EXPECT_EQ(a, 0.0f) << x << "," << y;
      } else if (x >= kE0 + kRamp) {
        EXPECT_EQ(a, 1.0f) << x << "," << y;
      } else {
        EXPECT_NEAR(a, (x + 0.5f - kE0) / kRamp, tolerance) << x << "," << y;
      }
      // Cryptomatte coverage blurs with the colour: the same samples end on the quad.
      const CryptomattePixel& matte = fb.cryptomatte.pixels[static_cast<size_t>(y) * kW + x];
      EXPECT_FLOAT_EQ(matte.ranks[0].coverage, a) << x << "," << y;
    }
  }
  // Averaged down the column, the per-pixel noise goes and the line is within 1/spp.
  for (int x = static_cast<int>(kE0); x < kE0 + kRamp; ++x) {
    double sum = 0.0;
    for (int y = 0; y < kH; ++y) sum += at(fb, x, y).a;
    EXPECT_NEAR(sum / kH, (x + 0.5f - kE0) / kRamp, 1.0f / kSpp) << x;
  }
  // The shutter's time range picks the part of the steps the rays see: [0.5, 0.5] is the edge
  // standing still at E0 + W / 2 = 28, sharp.
  s.shutter_open = s.shutter_close = 0.5f;
  const Framebuffer still = test::render_or_die(named, unit_camera(), s);
  EXPECT_EQ(at(still, 27, 8).a, 0.0f);
  EXPECT_EQ(at(still, 28, 8).a, 1.0f);
}

// A mesh of two small squares at (+-R, 0) turning a quarter turn about their common centre
// between two time steps (the worst case for chords): each square's centre moves along the arc
// from (R, 0) to (0, R). Quaternion motion covers the arc's midpoint (R, R) / sqrt 2; the chord's
// midpoint (R, R) / 2, which interpolated matrices would sweep through, stays empty.
//
//        (0,R) .
//              |  `.  arc: covered
//              |  .  `
//              |    chord: empty
//              +-------- (R,0)
TEST(RendererMotionBlur, RotationBlursAlongTheArcNotTheChord) {
  constexpr float kR = 0.35f, kHalf = 0.04f;
  MeshData blades = test::quad(kHalf);
  MeshData other = test::quad(kHalf);
  for (glm::vec3& p : blades.positions) p.x += kR;
  for (glm::vec3& p : other.positions) p.x -= kR;
  const uint32_t base = static_cast<uint32_t>(blades.positions.size());
  blades.positions.insert(blades.positions.end(), other.positions.begin(), other.positions.end());
  blades.normals.insert(blades.normals.end(), other.normals.begin(), other.normals.end());
  blades.uvs.insert(blades.uvs.end(), other.uvs.begin(), other.uvs.end());
  for (const glm::uvec3& t : other.triangles) blades.triangles.push_back(t + glm::uvec3(base));
  const glm::mat4 quarter =
      glm::rotate(glm::mat4(1.0f), std::numbers::pi_v<float> / 2.0f, glm::vec3(0.0f, 0.0f, 1.0f));
  const Scene scene = moving_scene(blades, {glm::mat4(1.0f), quarter});
  constexpr int kSize = 32;
  const Framebuffer fb =
      test::render_or_die(scene, unit_camera(), plain_settings(kSize, kSize, 64));
  // World (x, y) on the z = 0 plane to its pixel (y grows down).
  const auto pixel = [&](float x, float y) {
    return glm::ivec2(static_cast<int>((x + 0.5f) * kSize), static_cast<int>((0.5f - y) * kSize));
  };
  const float m = kR / std::numbers::sqrt2_v<float>;
  for (const float sign : {1.0f, -1.0f}) {
    const glm::ivec2 arc = pixel(sign * m, sign * m);
    const glm::ivec2 chord = pixel(sign * kR / 2, sign * kR / 2);
    EXPECT_GT(at(fb, arc.x, arc.y).a, 0.05f) << "arc midpoint " << arc.x << "," << arc.y;
    EXPECT_EQ(at(fb, chord.x, chord.y).a, 0.0f) << "chord midpoint " << chord.x << "," << chord.y;
  }
  // Both squares together always cover 2 (2 kHalf)^2 world units: the blur moves coverage, it
  // does not shrink the squares (interpolated matrices would, by up to half at the midpoint).
  const double area = 2.0 * (2.0 * kHalf * kSize) * (2.0 * kHalf * kSize);
  EXPECT_NEAR(test::coverage(fb), area, 0.03 * area);
}

// The decomposition behind quaternion motion reproduces each step's matrix, mirrors, scales and
// shears included: at ray time 0 and 1 a moving instance renders as a static one placed by the
// first and last matrix (up to rounding at a few edge pixels).
TEST(RendererMotionBlur, StepsEndsRenderTheirMatrices) {
  const glm::mat4 first =
      glm::scale(glm::rotate(translation(0.1f, -0.05f), 0.4f, glm::vec3(0.3f, 1.0f, 0.2f)),
                 glm::vec3(-0.2f, 0.25f, 0.3f));
  glm::mat4 last = glm::rotate(translation(-0.1f, 0.05f), 2.0f, glm::vec3(1.0f, 0.1f, 0.0f)) *
                   glm::scale(glm::mat4(1.0f), glm::vec3(0.15f, 0.3f, -0.2f));
  last[1][0] = 0.12f;  // a shear
  const MeshData shape = test::l_shape();
  const Scene moving = moving_scene(shape, {first, last});
  RenderSettings s = plain_settings(48, 48, 1);
  for (const float time : {0.0f, 1.0f}) {
    s.shutter_open = s.shutter_close = time;
    const Scene still = scene_with_mesh(shape, time == 0.0f ? first : last);
    const test::Difference d = test::compare(test::render_or_die(moving, unit_camera(), s),
                                             test::render_or_die(still, unit_camera(), s), 0.02f);
    EXPECT_LE(d.pixels_over, 6) << "time " << time << ", max error " << d.max_error;
  }
}

// Time steps that lie where their neighbours' matrices interpolate to (within 1e-4 of the mesh's
// size, render/scene.h) are dropped, so that Embree traces fewer time segments (far faster:
// bench/README.md §7); the steps kept stay evenly spaced. Each middle step below sits a hair
// (0.4 of the tolerance) nearer the camera than the line: where it is dropped, the mesh at its
// time is where the kept steps put it, which the depth AOV tells to the last bit.
//
//   y             three on a line     kinked: five          bent: three
//   ^                                      2                     1
//   |             0 --- 1 --- 2      0  1     3  4          0         2
//   +-----> x     (traced: 0, 2)     (traced: 0, 2, 4)      (traced: 0, 1, 2)
TEST(RendererMotionBlur, StepsOnTheInterpolationAreDropped) {
  // The L's bounds are [-1, 1]^2 x [-0.3, 0.3], scaled by 0.25: 0.361 from the centre to a
  // corner, a tolerance of 3.6e-5.
  const MeshData shape = test::l_shape();
  constexpr float kHair = 1.5e-5f;
  const auto pose = [](float x, float y, float z, float turn) {
    return glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(x, y, z)), turn,
                                  glm::vec3(0.0f, 0.0f, 1.0f)),
                      glm::vec3(0.25f));
  };
  RenderSettings s = plain_settings(48, 48, 4);
  s.lighting.sky = glm::vec3(0.3f);
  s.lighting.ao_samples = 1;
  s.aov_depth = true;
  const auto same = [&](const std::vector<glm::mat4>& a, const std::vector<glm::mat4>& b,
                        float time) {
    s.shutter_open = s.shutter_close = time;
    const Framebuffer fa = test::render_or_die(moving_scene(shape, a), unit_camera(), s);
    const Framebuffer fb = test::render_or_die(moving_scene(shape, b), unit_camera(), s);
    return same_pixels(fa, fb) && fa.depth == fb.depth;
  };
  // A hundredth of a radian's turn strays from the chord by 1.25e-5 of the size: still on the line.
  const std::vector<glm::mat4> ends = {pose(-0.2f, 0.0f, 0.0f, 0.0f),
                                       pose(0.2f, 0.0f, 0.0f, 0.01f)};
  const std::vector<glm::mat4> line = {ends[0], pose(0.0f, 0.0f, kHair, 0.005f), ends[1]};
  EXPECT_TRUE(same(line, ends, 0.5f));
  EXPECT_TRUE(same(line, ends, 0.3f));
  const std::vector<glm::mat4> bent = {ends[0], pose(0.0f, 0.1f, 0.0f, 0.005f), ends[1]};
  EXPECT_FALSE(same(bent, ends, 0.5f));
  const std::vector<glm::mat4> kinked = {
      pose(-0.2f, 0.0f, 0.0f, 0.0f), pose(-0.1f, 0.05f, kHair, 0.0f), pose(0.0f, 0.1f, 0.0f, 0.0f),
      pose(0.1f, 0.05f, kHair, 0.0f), pose(0.2f, 0.0f, 0.0f, 0.0f)};
  const std::vector<glm::mat4> kept = {kinked[0], kinked[2], kinked[4]};
  EXPECT_TRUE(same(kinked, kept, 0.25f));
  EXPECT_TRUE(same(kinked, kept, 0.75f));
  EXPECT_FALSE(same(kept, {kinked[0], kinked[4]}, 0.5f));
}

// A static scene renders the image it always did, whatever the shutter; so does a scene given
// one step, or N equal steps, through the motion calls, and one that moved and stands still again.
TEST(RendererMotionBlur, StaticScenesAreTheStaticImageBitForBit) {
  const glm::mat4 place = glm::rotate(translation(0.05f), 0.5f, glm::vec3(0.2f, 1.0f, 0.1f)) *
                          glm::scale(glm::mat4(1.0f), glm::vec3(0.25f));
  const MeshData shape = test::l_shape();
  RenderSettings s = plain_settings(40, 24, 4);
  s.lighting.sky = glm::vec3(0.3f);
  s.lighting.ao_samples = 2;
  s.aov_depth = s.aov_normal = s.aov_id = true;
  const Scene reference_scene = scene_with_mesh(shape, place);
  const Framebuffer reference = test::render_or_die(reference_scene, unit_camera(), s);
  Scene scene = scene_with_mesh(shape, place);
  ASSERT_TRUE(scene.set_motion_transforms(0, std::vector<glm::mat4>{place, place, place}));
  ASSERT_TRUE(scene.commit().has_value());
  for (const glm::vec2 shutter : {glm::vec2(0, 1), glm::vec2(0, 0), glm::vec2(0.3f, 0.9f)}) {
    RenderSettings t = s;
    t.shutter_open = shutter.x;
    t.shutter_close = shutter.y;
    const Framebuffer fb = test::render_or_die(scene, unit_camera(), t);
    EXPECT_TRUE(same_pixels(fb, reference)) << shutter.x << " " << shutter.y;
    EXPECT_EQ(fb.depth, reference.depth);
  }
  // Moved, then one step again: the Embree instance goes back to its static transform.
  ASSERT_TRUE(scene.set_motion_transforms(0, std::vector<glm::mat4>{place, translation(0.2f)}));
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_FALSE(same_pixels(test::render_or_die(scene, unit_camera(), s), reference));
  ASSERT_TRUE(scene.set_transform(0, place).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_TRUE(same_pixels(test::render_or_die(scene, unit_camera(), s), reference));
  // One camera in a span is the single-camera render.
  Framebuffer spanned;
  const Camera camera = unit_camera();
  ASSERT_TRUE(render(scene, std::span<const Camera>(&camera, 1), s, 0, spanned).has_value());
  EXPECT_TRUE(same_pixels(spanned, reference));
}

// A pixel is a function of (scene, cameras, settings, pixel, sample) with motion too: the thread
// count and the tile size change nothing, trace_pixel re-traces the single-ray path's samples
// with their times, and each pixel's times are stratified over the shutter.
TEST(RendererMotionBlur, DeterministicForAnyThreadsAndTiles) {
  const MeshData shape = test::l_shape();
  const glm::mat4 base = glm::scale(glm::mat4(1.0f), glm::vec3(0.2f));
  Scene scene = moving_scene(
      shape, {base, glm::rotate(translation(0.1f), 0.6f, glm::vec3(0, 1, 0)) * base,
              glm::rotate(translation(0.15f, 0.05f), 1.2f, glm::vec3(0, 1, 0)) * base});
  RenderSettings s = plain_settings(37, 21, 8);
  s.lighting.sky = glm::vec3(0.3f);
  s.lighting.ao_samples = 1;
  s.aov_cryptomatte = true;
  ASSERT_TRUE(scene.set_cryptomatte_id(0, 0x3f800000u).has_value());
  Camera moved = unit_camera();
  moved.from.x += 0.1f;
  moved.to.x += 0.05f;
  const std::vector<Camera> cameras{unit_camera(), moved};
  const auto render_with = [&](int threads, int tile, PacketMode packets) {
    RenderSettings t = s;
    t.threads = threads;
    t.tile_size = tile;
    t.packets = packets;
    Framebuffer fb;
    EXPECT_TRUE(render(scene, cameras, t, 3, fb).has_value());
    return fb;
  };
  const Framebuffer one = render_with(1, 16, PacketMode::automatic);
  const Framebuffer two = render_with(2, 8, PacketMode::automatic);
  EXPECT_TRUE(same_pixels(one, two));
  ASSERT_EQ(one.cryptomatte.pixels.size(), two.cryptomatte.pixels.size());
  EXPECT_EQ(std::memcmp(one.cryptomatte.pixels.data(), two.cryptomatte.pixels.data(),
                        one.cryptomatte.pixels.size() * sizeof(CryptomattePixel)),
            0);
  const Framebuffer single = render_with(2, 32, PacketMode::single);
  for (const glm::ivec2 px : {glm::ivec2(18, 10), glm::ivec2(3, 4), glm::ivec2(25, 12)}) {
    Expected<std::vector<SampleTrace>> samples = trace_pixel(scene, cameras, s, 3, px.x, px.y);
    ASSERT_TRUE(samples.has_value()) << samples.error().message;
    glm::vec4 sum(0.0f);
    std::vector<int> strata(s.spp, 0);
    for (const SampleTrace& t : *samples) {
      sum += t.rgba;
      ASSERT_GE(t.time, 0.0f);
      ASSERT_LT(t.time, 1.0f);
      ++strata[static_cast<int>(t.time * s.spp)];
    }
    EXPECT_EQ(sum * (1.0f / s.spp), at(single, px.x, px.y));
    EXPECT_EQ(strata, std::vector<int>(s.spp, 1)) << "one time in each stratum";
  }
}

// The key light's shadow ray takes its camera ray's time: a strip moving in front of a wall casts
// a blurred shadow. The wall pixel below is in the strip's shadow at time 0 only (times up to
// about 0.1), so about 90 % of its samples are lit; shadow rays traced at time 0 would leave it
// black.
//
//   light (-1, 0, -1)   strip at z = 0, x in [0.3 t, 0.3 t + 0.1]   wall at z = 1
//   shadow on the wall: x in [1 + 0.3 t, 1.1 + 0.3 t]
TEST(RendererMotionBlur, ShadowRaysTakeTheCameraRaysTime) {
  Expected<Scene> made = Scene::create(test::shared_device());
  ASSERT_TRUE(made.has_value());
  Scene scene = std::move(made).value();
  const MeshId wall_mesh = *scene.add_mesh(test::quad(4.0f));
  ASSERT_TRUE(
      scene.add_instance(wall_mesh, glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 1)), 1));
  MeshData strip = test::quad(0.5f);
  for (glm::vec3& p : strip.positions) p = glm::vec3((p.x + 0.5f) * 0.1f, p.y * 4.0f, p.z);
  const MeshId strip_mesh = *scene.add_mesh(strip);
  const InstanceId moving = *scene.add_instance(strip_mesh, glm::mat4(1.0f), 2);
  ASSERT_TRUE(scene.set_motion_transforms(
      moving, std::vector<glm::mat4>{glm::mat4(1.0f), translation(0.3f)}));
  ASSERT_TRUE(scene.commit().has_value());
  RenderSettings s = plain_settings(64, 32, 64);
  s.lighting.key.direction_to_light = glm::vec3(-1.0f, 0.0f, -1.0f);
  const Framebuffer fb = test::render_or_die(scene, unit_camera(), s);
  // Pixel 48's centre is at 0.516 of the half width: wall x 1.031, in the shadow while
  // 1 + 0.3 t <= 1.031 (the strip's shadow spans [1 + 0.3 t, 1.1 + 0.3 t]), i.e. for t below
  // about 0.1. Pixel 60 (wall x 1.78) is never in it.
  const float lit = at(fb, 60, 16).r;
  ASSERT_GT(lit, 0.1f);
  const float ratio = at(fb, 48, 16).r / lit;
  EXPECT_GT(ratio, 0.75f);
  EXPECT_LT(ratio, 0.98f);
  EXPECT_EQ(at(fb, 48, 16).a, 1.0f);  // the wall, not the strip
}

// A skinned mesh blurs by its posed vertex buffers: a quad whose one bone moves it by W pixels
// gives the rigid instance's ramp (the same steps, traced through vertex interpolation instead of
// an instance transform).
TEST(RendererMotionBlur, DeformingMeshesBlurLikeRigidOnes) {
  constexpr float kPixel = 1.0f / 16;
  MeshData skinned = test::quad(2.0f);
  Skin skin;
  skin.bone_from_mesh = {glm::mat4(1.0f)};
  skin.influence_begin.push_back(0);
  for (size_t v = 0; v < skinned.positions.size(); ++v) {
    skin.influences.push_back({0, 1.0f});
    skin.influence_begin.push_back(static_cast<uint32_t>(skin.influences.size()));
  }
  skinned.skin = skin;
  const std::vector<glm::mat4> steps{translation(20 * kPixel), translation(36 * kPixel)};
  Expected<Scene> made = Scene::create(test::shared_device());
  ASSERT_TRUE(made.has_value());
  Scene scene = std::move(made).value();
  const InstanceId inst = *scene.add_skinned_instance(*scene.add_mesh(skinned), 1);
  ASSERT_TRUE(scene.set_motion_bone_matrices(inst, steps).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_TRUE(scene.has_motion());
  const Scene rigid = moving_scene(test::quad(2.0f), steps);
  const RenderSettings s = plain_settings(64, 16, 16);
  const test::Difference d = test::compare(test::render_or_die(scene, unit_camera(), s),
                                           test::render_or_die(rigid, unit_camera(), s), 1e-3f);
  EXPECT_LE(d.pixels_over, 4) << d.max_error;
  // Back to one step: sharp again.
  ASSERT_TRUE(scene.set_bone_matrices(inst, std::vector<glm::mat4>{steps[0]}).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_FALSE(scene.has_motion());
  const Framebuffer sharp = test::render_or_die(scene, unit_camera(), s);
  EXPECT_EQ(at(sharp, 19, 8).a, 0.0f);
  EXPECT_EQ(at(sharp, 20, 8).a, 1.0f);
}

// The camera blurs too: a camera sliding W pixels left over the shutter shows a static edge as the
// ramp of an edge sliding right; cameras out of range are refused by name.
TEST(RendererMotionBlur, CameraStepsBlurTheView) {
  constexpr float kPixel = 1.0f / 16;
  const Scene scene = scene_with_mesh(test::quad(2.0f), translation(20 * kPixel));
  Camera start = unit_camera(), end = unit_camera();
  end.from.x -= 16 * kPixel;
  end.to.x -= 16 * kPixel;
  const RenderSettings s = plain_settings(64, 16, 64);
  Framebuffer fb;
  ASSERT_TRUE(render(scene, std::vector<Camera>{start, end}, s, 0, fb).has_value());
  // The edge at pixel 20 seen from the start, 36 from the end.
  for (int y = 0; y < 16; ++y) {
    EXPECT_EQ(at(fb, 19, y).a, 0.0f);
    EXPECT_EQ(at(fb, 36, y).a, 1.0f);
    EXPECT_NEAR(at(fb, 28, y).a, 8.5f / 16, 1.0f / 64 + 0.5f / 16);
  }
  const auto message = [&](const std::vector<Camera>& cameras) {
    Framebuffer out;
    Expected<RenderStats> r = render(scene, cameras, s, 0, out);
    return r.has_value() ? std::string("(accepted)") : r.error().message;
  };
  EXPECT_EQ(message({}), "render: 0 camera time steps, outside [1, 129]");
  Camera bad = start;
  bad.to = bad.from;
  EXPECT_EQ(message({start, bad}), "camera time step 1: camera: from and to are the same point");
}

TEST(RendererMotionBlur, RejectsABadShutter) {
  RenderSettings s = plain_settings(8, 8, 1);
  s.shutter_open = -0.1f;
  EXPECT_EQ(validate_settings(s).error().message,
            "settings.shutter_open: -0.100000 is outside [0, 1]");
  s.shutter_open = 0.6f;
  s.shutter_close = 0.5f;
  EXPECT_EQ(validate_settings(s).error().message,
            "settings.shutter_close: 0.500000 is outside [shutter_open, 1] (shutter_open "
            "0.600000)");
  s.shutter_close = NAN;
  EXPECT_FALSE(validate_settings(s).has_value());
}

// --- Adaptive sampling (RenderSettings::noise_threshold) ---------------------------------------

TEST(RendererAdaptive, RejectsABadThreshold) {
  RenderSettings s = plain_settings(8, 8, 1);
  s.noise_threshold = -0.01f;
  EXPECT_EQ(validate_settings(s).error().message,
            "settings.noise_threshold: -0.010000 must be finite and >= 0 (0 = off)");
  s.noise_threshold = NAN;
  EXPECT_FALSE(validate_settings(s).has_value());
  s.noise_threshold = INFINITY;
  EXPECT_FALSE(validate_settings(s).has_value());
  s.noise_threshold = 0.0f;
  EXPECT_TRUE(validate_settings(s).has_value());
}

// The rounds end at 4, 8, then every max(8, spp / 4) rounded up to even, never past spp:
//   spp 32:  |4|8 . . . . . . .|16 . . . . . . .|24 . . . . . . .|32
//   spp 64:  |4|8 . . . |24 . . . |40 . . . |56 . |64        (rounds of 16)
TEST(RendererAdaptive, RoundSchedule) {
  EXPECT_EQ(adaptive_round_size(1), 1);
  EXPECT_EQ(adaptive_round_size(8), 8);
  EXPECT_EQ(adaptive_round_size(32), 8);
  EXPECT_EQ(adaptive_round_size(64), 16);
  EXPECT_EQ(adaptive_round_size(36), 10);  // 9, made even
  EXPECT_EQ(adaptive_round_size(1024), 256);
  const auto ends = [](int spp) {
    std::vector<int> e;
    for (int done = 0; done < spp; done = adaptive_round_end(spp, done)) {
      e.push_back(adaptive_round_end(spp, done));
    }
    return e;
  };
  EXPECT_EQ(ends(1), (std::vector<int>{1}));
  EXPECT_EQ(ends(3), (std::vector<int>{3}));
  EXPECT_EQ(ends(4), (std::vector<int>{4}));
  EXPECT_EQ(ends(6), (std::vector<int>{4, 6}));
  EXPECT_EQ(ends(8), (std::vector<int>{4, 8}));
  EXPECT_EQ(ends(9), (std::vector<int>{4, 8, 9}));
  EXPECT_EQ(ends(32), (std::vector<int>{4, 8, 16, 24, 32}));
  EXPECT_EQ(ends(64), (std::vector<int>{4, 8, 24, 40, 56, 64}));
}

// The spp AOV of `fb` as integers, with every value checked to be one a round can end at, and
// the same for the pixels of each aligned 4 x 4 block (they stop together).
std::vector<int> sample_counts(const Framebuffer& fb, int spp) {
  std::vector<int> ends;
  for (int done = 0; done < spp; done = adaptive_round_end(spp, done)) {
    ends.push_back(adaptive_round_end(spp, done));
  }
  std::vector<int> n;
  for (const float v : fb.spp) {
    const int k = static_cast<int>(v);
    EXPECT_EQ(static_cast<float>(k), v);
    EXPECT_NE(std::find(ends.begin(), ends.end(), k), ends.end()) << k;
    n.push_back(k);
  }
  for (int y = 0; y < fb.height; ++y) {
    for (int x = 0; x < fb.width; ++x) {
      const size_t first = static_cast<size_t>(y - y % kAdaptiveBlock) * fb.width +
                           static_cast<size_t>(x - x % kAdaptiveBlock);
      EXPECT_EQ(n[static_cast<size_t>(y) * fb.width + x], n[first]) << x << "," << y;
    }
  }
  return n;
}

// A quad filling the view under a hard light, no sky: every sample of every pixel has the same
// colour, the noise estimate is exactly 0, and all stop after the first pass (4 of 32 samples);
// the camera rays say so too.
TEST(RendererAdaptive, FlatLitQuadStopsAtTheMinimum) {
  Scene scene = scene_with_mesh(test::quad(4.0f));
  RenderSettings s = plain_settings(24, 16, 32);
  s.lighting.key.direction_to_light = glm::vec3(0.0f, 0.3f, -1.0f);
  s.noise_threshold = 0.01f;
  s.aov_spp = true;
  Framebuffer fb;
  Expected<RenderStats> stats = render(scene, front_camera(3.0f), s, 0, fb);
  ASSERT_TRUE(stats.has_value());
  for (const int n : sample_counts(fb, 32)) EXPECT_EQ(n, 4);
  EXPECT_EQ(stats->primary_rays, 24u * 16u * 4u);
  // The same colour as 32 samples, to rounding of the sums.
  s.noise_threshold = 0.0f;
  const Framebuffer full = test::render_or_die(scene, front_camera(3.0f), s);
  EXPECT_LE(test::compare(fb, full, 1e-6f).pixels_over, 0);
  // Without a threshold the AOV says spp everywhere.
  for (const float v : full.spp) EXPECT_EQ(v, 32.0f);
}

// The soft shadow of a quad on a lit ground (RendererLighting.SoftShadowHasAPenumbra): the
// lit ground far from the shadow is flat (4 samples), the penumbra's pixels keep sampling.
//
//   ground row of the shadow:  lit . . . . [penumbra] umbra [penumbra] . . . . lit
//   samples:                   4                >8      4       >8              4
TEST(RendererAdaptive, PenumbraGetsMoreSamplesThanFlatGround) {
  const glm::mat4 flat =
      glm::rotate(glm::mat4(1.0f), std::numbers::pi_v<float> / 2, glm::vec3(1, 0, 0));
  Scene scene = scene_with_mesh(test::quad(0.5f), flat);
  RenderSettings s = plain_settings(48, 48, 32);
  s.lighting.key.direction_to_light = glm::vec3(0.0f, 1.0f, 0.0f);
  s.lighting.key.angular_diameter_deg = 20.0f;
  s.ground.mode = GroundMode::visible;
  s.ground.height = -1.0f;
  s.ground.albedo = glm::vec3(1.0f);
  s.noise_threshold = 0.02f;
  s.aov_spp = true;
  const Camera cam = front_camera(4.0f, 50.0f);
  const Framebuffer fb = test::render_or_die(scene, cam, s);
  const std::vector<int> n = sample_counts(fb, 32);
  const int row = static_cast<int>(project_to_pixel(cam, 48, 48, glm::vec3(0, -1, 0))->y);
  int most = 0, penumbra = 0;
  for (int x = 0; x < 48; ++x) {
    const int k = n[static_cast<size_t>(row) * 48 + x];
    most = std::max(most, k);
    const float v = at(fb, x, row).r;
    if (v > 0.1f && v < 0.9f) {
      ++penumbra;
      EXPECT_GT(k, 8) << "penumbra pixel " << x << " value " << v;
    }
  }
  EXPECT_GE(penumbra, 4);
  EXPECT_EQ(most, 32);
  // Fully lit ground, far right of the shadow, and the sky above the horizon: the minimum.
  for (int x : {0, 1, 46, 47}) EXPECT_EQ(n[static_cast<size_t>(row) * 48 + x], 4) << x;
  EXPECT_EQ(n[0], 4);
}

// A pixel that took every sample is the T = 0 pixel bit for bit (same sums, same 1 / spp); one
// that stopped at n is trace_pixel's first n samples times 1 / n, and trace_pixel stops there
// too. So the resolve used exactly the count the spp AOV reports.
TEST(RendererAdaptive, EachPixelIsTheMeanOfTheSamplesItsAovCounts) {
  Scene scene = busy_scene();
  const Camera cam = front_camera(3.5f);
  RenderSettings s = busy_settings();
  s.spp = 16;
  s.lighting.key.angular_diameter_deg = 8.0f;
  s.packets = PacketMode::single;
  s.aov_spp = true;
  const Framebuffer full = test::render_or_die(scene, cam, s, 3);
  s.noise_threshold = 0.05f;
  const Framebuffer fb = test::render_or_die(scene, cam, s, 3);
  const std::vector<int> n = sample_counts(fb, 16);
  int stopped = 0, all = 0;
  for (size_t i = 0; i < n.size(); ++i) {
    if (n[i] < 16) {
      ++stopped;
      continue;
    }
    ++all;
    EXPECT_EQ(fb.rgba[i], full.rgba[i]) << i;
    EXPECT_EQ(std::memcmp(&fb.cryptomatte.pixels[i], &full.cryptomatte.pixels[i],
                          sizeof(CryptomattePixel)),
              0)
        << i;
  }
  EXPECT_GT(stopped, 0);
  EXPECT_GT(all, 0);
  int traced = 0;
  for (size_t i = 0; i < n.size(); i += 97) {
    const int x = static_cast<int>(i % 72), y = static_cast<int>(i / 72);
    Expected<std::vector<SampleTrace>> trace = trace_pixel(scene, cam, s, 3, x, y);
    ASSERT_TRUE(trace.has_value()) << trace.error().message;
    ASSERT_EQ(trace->size(), static_cast<size_t>(n[i])) << x << "," << y;
    glm::vec4 sum(0.0f);
    for (const SampleTrace& t : *trace) sum += t.rgba;
    EXPECT_EQ(sum * (1.0f / static_cast<float>(n[i])), fb.rgba[i]) << x << "," << y;
    ++traced;
  }
  EXPECT_GT(traced, 20);
}

// The decisions are per pixel: threads, tile size and tile order never change them, nor the
// image; packet widths agree with single rays but for rare grazing hits.
TEST(RendererAdaptive, DeterministicForAnyThreadsTilesAndPackets) {
  Scene scene = busy_scene();
  const Camera cam = front_camera(3.5f);
  RenderSettings s = busy_settings();
  s.spp = 16;
  s.lighting.key.angular_diameter_deg = 8.0f;
  s.noise_threshold = 0.05f;
  s.aov_spp = true;
  s.threads = 1;
  const Framebuffer reference = test::render_or_die(scene, cam, s, 5);
  for (int threads : {1, 2}) {
    for (int tile : {4, 32}) {
      s.threads = threads;
      s.tile_size = tile;
      const Framebuffer fb = test::render_or_die(scene, cam, s, 5);
      EXPECT_TRUE(bit_identical(reference, fb)) << threads << " threads, tile " << tile;
      EXPECT_EQ(reference.spp, fb.spp);
    }
  }
  s.tile_size = 16;
  for (PacketMode mode : {PacketMode::single, PacketMode::packet8, PacketMode::packet16}) {
    s.packets = mode;
    const Framebuffer fb = test::render_or_die(scene, cam, s, 5);
    int counts_differ = 0;
    for (size_t i = 0; i < fb.spp.size(); ++i) counts_differ += fb.spp[i] != reference.spp[i];
    EXPECT_LE(counts_differ, 2) << static_cast<int>(mode);
    EXPECT_LE(test::compare(reference, fb, 1e-3f).pixels_over, 2) << static_cast<int>(mode);
  }
}

// The spp AOV goes to the EXR as a FLOAT channel "spp", which OIIO reads back.
TEST(RendererAdaptive, SppChannelReadsBackWithOiio) {
  Scene scene = scene_with_mesh(test::quad(4.0f));
  RenderSettings s = plain_settings(16, 8, 16);
  s.noise_threshold = 0.01f;
  s.aov_spp = true;
  const Framebuffer fb = test::render_or_die(scene, front_camera(3.0f), s);
  test::TempDir dir;
  const std::string path = dir.file("spp.exr");
  ASSERT_TRUE(write_exr(path, fb).has_value());
  // One oiiotool run (OIIO's start-up is most of this test's time): the channel list, then the
  // spp channel's statistics. Every pixel of this flat scene stopped at the minimum, 4.
  const std::string info = test::shell_output(std::string(XANIM_OIIOTOOL) + " --info -v '" + path +
                                              "' --ch spp --printstats");
  EXPECT_NE(info.find("R (half), G (half), B (half), A (half), spp (float)"), std::string::npos)
      << info;
  EXPECT_NE(info.find("Stats Min: 4.000000 (float)"), std::string::npos) << info;
  EXPECT_NE(info.find("Stats Max: 4.000000 (float)"), std::string::npos) << info;
}

}  // namespace
}  // namespace xanim::render
