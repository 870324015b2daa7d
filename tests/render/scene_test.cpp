// SPDX-License-Identifier: MIT
#include "render/scene.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "render/renderer.h"
#include "render_test_util.h"

namespace xanim::render {
namespace {

Scene empty_scene() {
  Expected<Scene> s = Scene::create(test::shared_device());
  EXPECT_TRUE(s.has_value()) << s.error().message;
  return std::move(s).value();
}

// An open tube along Y from -1 to 1 whose upper half follows bone 1 (a joint at y = 0.2)
// and lower half bone 0, blended linearly over y in [-0.3, 0.7].
MeshData skinned_tube() {
  MeshData m;
  const int rings = 20, segments = 24;
  Skin skin;
  skin.bone_from_mesh = {glm::mat4(1.0f),
                         glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -0.2f, 0.0f))};
  skin.influence_begin.push_back(0);
  for (int r = 0; r <= rings; ++r) {
    const float y = -1.0f + 2.0f * r / rings;
    const float w1 = glm::clamp((y + 0.3f) / 1.0f, 0.0f, 1.0f);
    for (int s = 0; s < segments; ++s) {
      const float a = 2.0f * std::numbers::pi_v<float> * s / segments;
      m.positions.emplace_back(0.3f * std::cos(a), y, 0.3f * std::sin(a));
      m.normals.emplace_back(std::cos(a), 0.0f, std::sin(a));
      if (w1 < 1.0f) skin.influences.push_back({0, 1.0f - w1});
      if (w1 > 0.0f) skin.influences.push_back({1, w1});
      skin.influence_begin.push_back(static_cast<uint32_t>(skin.influences.size()));
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = r * segments + s, b = r * segments + (s + 1) % segments;
      m.triangles.emplace_back(a, b, b + segments);
      m.triangles.emplace_back(a, b + segments, a + segments);
    }
  }
  m.materials.push_back(Material{});
  m.skin = skin;
  return m;
}

std::vector<glm::mat4> bent_pose(float angle) {
  return {glm::mat4(1.0f), glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0, 0.2f, 0)),
                                       angle, glm::vec3(0, 0, 1))};
}

// The same pose computed independently of the renderer: baked into a rigid mesh.
MeshData bake_pose(const MeshData& skinned, const std::vector<glm::mat4>& world_from_bone) {
  MeshData out = skinned;
  out.skin.reset();
  const Skin& skin = *skinned.skin;
  for (size_t v = 0; v < skinned.positions.size(); ++v) {
    glm::vec3 p(0.0f), n(0.0f);
    for (uint32_t i = skin.influence_begin[v]; i < skin.influence_begin[v + 1]; ++i) {
      const glm::mat4 m =
          world_from_bone[skin.influences[i].bone] * skin.bone_from_mesh[skin.influences[i].bone];
      p += skin.influences[i].weight * glm::vec3(m * glm::vec4(skinned.positions[v], 1.0f));
      n += skin.influences[i].weight *
           (glm::transpose(glm::inverse(glm::mat3(m))) * skinned.normals[v]);
    }
    out.positions[v] = p;
    out.normals[v] = n;
  }
  return out;
}

TEST(SceneValidity, RejectsBadMeshesAndInstances) {
  Scene scene = empty_scene();
  MeshData bad = test::quad(1.0f);
  bad.triangles[0].x = 9;
  Expected<MeshId> m = scene.add_mesh(bad);
  ASSERT_FALSE(m.has_value());
  EXPECT_NE(m.error().message.find("mesh 0: triangle 0: index 9 out of range"), std::string::npos)
      << m.error().message;
  EXPECT_EQ(scene.mesh_count(), 0u);

  const MeshId quad = *scene.add_mesh(test::quad(1.0f));
  EXPECT_FALSE(scene.add_instance(quad + 1, glm::mat4(1.0f), 0).has_value());
  EXPECT_FALSE(scene.add_instance(quad, glm::mat4(1.0f), kNoInstanceId).has_value());
  EXPECT_FALSE(scene.add_instance(quad, glm::mat4(0.0f), 0).has_value());
  glm::mat4 nan(1.0f);
  nan[3][1] = NAN;
  EXPECT_FALSE(scene.add_instance(quad, nan, 0).has_value());
  EXPECT_FALSE(scene.add_skinned_instance(quad, 0).has_value());  // no skin data
  EXPECT_FALSE(scene.add_skinned_instance(quad + 5, 0).has_value());
  EXPECT_EQ(scene.instance_count(), 0u);

  const InstanceId rigid = *scene.add_instance(quad, glm::mat4(1.0f), 3);
  EXPECT_FALSE(scene.set_transform(rigid + 1, glm::mat4(1.0f)).has_value());
  EXPECT_FALSE(
      scene.set_transform(rigid, glm::scale(glm::mat4(1.0f), glm::vec3(0, 1, 1))).has_value());
  EXPECT_FALSE(scene.set_visible(rigid + 1, false).has_value());
  const std::vector<glm::mat4> bones(2, glm::mat4(1.0f));
  EXPECT_NE(scene.set_bone_matrices(rigid, bones).error().message.find("not skinned"),
            std::string::npos);
  EXPECT_FALSE(scene.set_bone_matrices(rigid + 1, bones).has_value());

  const MeshId tube = *scene.add_mesh(skinned_tube());
  const InstanceId skinned = *scene.add_skinned_instance(tube, 4);
  EXPECT_NE(scene.set_bone_matrices(skinned, std::vector<glm::mat4>(3, glm::mat4(1.0f)))
                .error()
                .message.find("has 2 bones, got 3"),
            std::string::npos);
  std::vector<glm::mat4> bad_bones = bones;
  bad_bones[1][0][0] = INFINITY;
  EXPECT_FALSE(scene.set_bone_matrices(skinned, bad_bones).has_value());
  bad_bones = bones;
  bad_bones[0][2][3] = 1.0f;
  EXPECT_FALSE(scene.set_bone_matrices(skinned, bad_bones).has_value());
  // A bone collapsed to a point is legal.
  std::vector<glm::mat4> collapsed = bones;
  collapsed[1] = glm::scale(glm::mat4(1.0f), glm::vec3(0.0f));
  collapsed[1][3][3] = 1.0f;
  EXPECT_TRUE(scene.set_bone_matrices(skinned, collapsed).has_value());
  EXPECT_TRUE(scene.commit().has_value());

  EXPECT_FALSE(Scene::create(nullptr).has_value());
}

TEST(SceneCommit, TracksChangesAndBounds) {
  Scene scene = empty_scene();
  EXPECT_FALSE(scene.committed());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_TRUE(scene.committed());
  EXPECT_TRUE(scene.world_bounds().empty());
  const MeshId cube = *scene.add_mesh(test::cube());
  const InstanceId a =
      *scene.add_instance(cube, glm::translate(glm::mat4(1.0f), glm::vec3(2, 0, 0)), 0);
  EXPECT_FALSE(scene.committed());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_NEAR(scene.world_bounds().lo.x, 1.5f, 1e-6f);
  EXPECT_NEAR(scene.world_bounds().hi.x, 2.5f, 1e-6f);
  ASSERT_TRUE(
      scene.set_transform(a, glm::translate(glm::mat4(1.0f), glm::vec3(0, 3, 0))).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_NEAR(scene.world_bounds().lo.y, 2.5f, 1e-6f);
  ASSERT_TRUE(scene.set_visible(a, false).has_value());
  EXPECT_FALSE(scene.committed());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_TRUE(scene.world_bounds().empty());
}

TEST(SceneInstances, HiddenInstancesDisappearAndSharedPrototypesRenderTwice) {
  Scene scene = empty_scene();
  const MeshId cube = *scene.add_mesh(test::cube());
  const InstanceId left =
      *scene.add_instance(cube, glm::translate(glm::mat4(1.0f), glm::vec3(-1, 0, 0)), 10);
  const InstanceId right =
      *scene.add_instance(cube, glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0)), 11);
  ASSERT_TRUE(scene.commit().has_value());
  Camera cam;
  RenderSettings s = test::plain_settings(48, 24, 2);
  s.aov_id = true;
  const Framebuffer both = test::render_or_die(scene, cam, s);
  int ids[2] = {0, 0};
  for (uint32_t id : both.id) {
    if (id == 10) ++ids[0];
    if (id == 11) ++ids[1];
  }
  EXPECT_GT(ids[0], 20);
  EXPECT_NEAR(ids[0], ids[1], 6);  // mirror-symmetric placement, up to edge sampling
  ASSERT_TRUE(scene.set_visible(left, false).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  const Framebuffer one = test::render_or_die(scene, cam, s);
  EXPECT_NEAR(test::coverage(one) * 2.0, test::coverage(both), 4.0);
  for (uint32_t id : one.id) EXPECT_NE(id, 10u);
  (void)right;
}

TEST(SceneSkinning, RefitPosesMatchRigidReferences) {
  const MeshData tube = skinned_tube();
  Scene scene = empty_scene();
  const InstanceId skinned = *scene.add_skinned_instance(*scene.add_mesh(tube), 1);
  Camera cam;
  cam.from = glm::vec3(0.0f, 0.0f, -4.0f);
  RenderSettings s = test::plain_settings(48, 64, 2);
  s.lighting.fill.radiance = glm::vec3(0.3f);
  s.aov_normal = true;

  Framebuffer poses[2];
  const float angles[2] = {0.6f, -0.9f};
  for (int k = 0; k < 2; ++k) {
    const std::vector<glm::mat4> pose = bent_pose(angles[k]);
    ASSERT_TRUE(scene.set_bone_matrices(skinned, pose).has_value());
    ASSERT_TRUE(scene.commit().has_value());
    poses[k] = test::render_or_die(scene, cam, s);
    const Framebuffer reference =
        test::render_or_die(test::scene_with_mesh(bake_pose(tube, pose)), cam, s);
    const test::Difference d = test::compare(poses[k], reference, 1e-3f);
    EXPECT_LE(d.pixels_over, 4) << "pose " << k << " max error " << d.max_error;
  }
  // The two poses differ visibly.
  EXPECT_GT(test::compare(poses[0], poses[1], 0.1f).pixels_over, 100);
  // Refitting back to the first pose reproduces it exactly.
  ASSERT_TRUE(scene.set_bone_matrices(skinned, bent_pose(angles[0])).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_EQ(test::compare(poses[0], test::render_or_die(scene, cam, s), 0.0f).pixels_over, 0);
}

TEST(SceneSkinning, BindPoseByDefaultAndUnweightedVerticesFollowTheTransform) {
  MeshData tube = skinned_tube();
  Scene scene = empty_scene();
  const MeshId mesh = *scene.add_mesh(tube);
  const InstanceId skinned = *scene.add_skinned_instance(mesh, 1);
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_NEAR(scene.world_bounds().lo.y, -1.0f, 1e-5f);
  EXPECT_NEAR(scene.world_bounds().hi.y, 1.0f, 1e-5f);

  // Zero every weight: the whole tube follows world_from_object.
  for (auto& inf : tube.skin->influences) inf.weight = 0.0f;
  Scene unweighted = empty_scene();
  const InstanceId inst = *unweighted.add_skinned_instance(*unweighted.add_mesh(tube), 1);
  ASSERT_TRUE(unweighted.set_transform(inst, glm::translate(glm::mat4(1.0f), glm::vec3(0, 5, 0)))
                  .has_value());
  ASSERT_TRUE(unweighted.commit().has_value());
  EXPECT_NEAR(unweighted.world_bounds().lo.y, 4.0f, 1e-5f);
  (void)skinned;
}

TEST(SceneTextures, MissingTextureIsAWarningAndTheColourIsUsed) {
  MeshData quad = test::quad(4.0f);
  quad.materials[0].diffuse = glm::vec4(0.2f, 0.4f, 0.6f, 1.0f);
  MeshData textured = quad;
  textured.materials[0].diffuse_texture = "/nonexistent/dir/skin.png";
  Scene scene = empty_scene();
  std::vector<std::string> warnings;
  Expected<MeshId> id = scene.add_mesh(textured, &warnings);
  ASSERT_TRUE(id.has_value()) << id.error().message;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("/nonexistent/dir/skin.png"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("not found"), std::string::npos) << warnings[0];
  // The same path again is reported once per scene.
  ASSERT_TRUE(scene.add_mesh(textured, &warnings).has_value());
  EXPECT_EQ(warnings.size(), 1u);
  ASSERT_TRUE(scene.add_instance(*id, glm::mat4(1.0f), 0).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  Camera cam;
  cam.from = glm::vec3(0, 0, -3);
  const RenderSettings s = test::plain_settings(16, 16, 1);
  const Framebuffer with_missing = test::render_or_die(scene, cam, s);
  const Framebuffer plain = test::render_or_die(test::scene_with_mesh(quad), cam, s);
  EXPECT_EQ(test::compare(with_missing, plain, 0.0f).pixels_over, 0);
  EXPECT_GT(with_missing.rgba[0].b, 0.1f);
}

// --- Fixed placement ---------------------------------------------------------------------------

// Two spheres and a half-transparent cube, each placed fixed or moving; `fixed` picks which.
Scene placement_scene(const std::vector<bool>& fixed) {
  Scene scene = empty_scene();
  const MeshId sphere = *scene.add_mesh(test::uv_sphere(0.4f, 16, 32));
  MeshData glass = test::cube();
  glass.materials[0].diffuse.a = 0.5f;
  glass.materials[0].alpha_blend = true;
  const MeshId cube = *scene.add_mesh(glass);
  const glm::mat4 at[3] = {
      glm::translate(glm::mat4(1.0f), glm::vec3(-0.6f, 0.0f, 0.0f)),
      glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(0.6f, 0.1f, 0.2f)), glm::vec3(-1, 1, 1)),
      glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.5f, -0.4f)), 0.7f,
                  glm::vec3(1, 1, 0))};
  const MeshId mesh[3] = {sphere, sphere, cube};
  for (int i = 0; i < 3; ++i) {
    const Placement p = fixed[static_cast<size_t>(i)] ? Placement::fixed : Placement::moving;
    const Expected<InstanceId> id =
        scene.add_instance(mesh[i], at[i], static_cast<uint32_t>(20 + i), p);
    EXPECT_TRUE(id.has_value() && *id == static_cast<InstanceId>(i));
    EXPECT_TRUE(scene.set_cryptomatte_id(*id, 0x3f800000u + static_cast<uint32_t>(i)).has_value());
  }
  EXPECT_TRUE(scene.commit().has_value());
  return scene;
}

RenderSettings placement_settings() {
  RenderSettings s = test::plain_settings(64, 40, 4);
  s.lighting.key.direction_to_light = glm::vec3(0.3f, 1.0f, -0.2f);
  s.lighting.sky = glm::vec3(0.3f);
  s.lighting.ao_samples = 2;
  s.ground.mode = GroundMode::visible;
  s.ground.height = -0.6f;
  s.aov_id = s.aov_cryptomatte = true;
  return s;
}

// scene.h: Placement changes how an instance is traced, never what is seen. Fixed instances
// are world-space triangles in one merged BVH, moving ones Embree instances: the image agrees up
// to float rounding at a few edge pixels, ids and mattes name the same instances (the hit's
// instance is found from either kind of Embree id), and see-through shadows (the occlusion
// filter's per-instance choices) agree too. Mixed placements in one scene included.
TEST(ScenePlacement, FixedAndMovingInstancesRenderTheSameImage) {
  const Camera cam =
      Camera{glm::vec3(0.3f, 1.2f, -3.5f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 40.0f};
  const RenderSettings s = placement_settings();
  const Framebuffer moving = test::render_or_die(placement_scene({false, false, false}), cam, s);
  for (const std::vector<bool>& fixed : std::vector<std::vector<bool>>{
           {true, true, true}, {true, false, true}, {false, true, false}}) {
    const Framebuffer fb = test::render_or_die(placement_scene(fixed), cam, s);
    const test::Difference d = test::compare(moving, fb, 1e-3f);
    EXPECT_LE(d.pixels_over, 8) << fixed[0] << fixed[1] << fixed[2] << " max " << d.max_error;
    int ids_differ = 0, ids_seen[3] = {0, 0, 0};
    for (size_t i = 0; i < fb.id.size(); ++i) {
      ids_differ += fb.id[i] != moving.id[i];
      if (fb.id[i] >= 20 && fb.id[i] < 23) ++ids_seen[fb.id[i] - 20];
    }
    EXPECT_LE(ids_differ, 8);
    for (int k = 0; k < 3; ++k) EXPECT_GT(ids_seen[k], 20) << k;
  }
}

// scene.h: a fixed instance still moves, hides and reappears when asked (each rebuilds the merged
// BVH at the next commit), and the same matrix again changes nothing.
TEST(ScenePlacement, FixedInstancesMoveAndHideWhenAsked) {
  Scene scene = empty_scene();
  const MeshId cube = *scene.add_mesh(test::cube());
  const glm::mat4 left = glm::translate(glm::mat4(1.0f), glm::vec3(-1, 0, 0));
  const glm::mat4 right = glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0));
  const InstanceId a = *scene.add_instance(cube, left, 10, Placement::fixed);
  ASSERT_TRUE(scene.commit().has_value());
  RenderSettings s = test::plain_settings(48, 24, 2);
  s.aov_id = true;
  const Camera cam;
  auto centre_x = [&] {
    const Framebuffer fb = test::render_or_die(scene, cam, s);
    double sum = 0.0, n = 0.0;
    for (int y = 0; y < fb.height; ++y) {
      for (int x = 0; x < fb.width; ++x) {
        if (fb.id[static_cast<size_t>(y) * fb.width + x] == 10) sum += x, n += 1.0;
      }
    }
    return n > 0.0 ? sum / n : -1.0;
  };
  const double at_left = centre_x();
  EXPECT_GT(at_left, 0.0);
  EXPECT_LT(at_left, 24.0);
  EXPECT_NEAR(scene.world_bounds().hi.x, -0.5f, 1e-6f);

  ASSERT_TRUE(scene.set_transform(a, left).has_value());
  EXPECT_TRUE(scene.committed());  // the same matrix: no change
  ASSERT_TRUE(scene.set_transform(a, right).has_value());
  EXPECT_FALSE(scene.committed());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_NEAR(centre_x(), 47.0 - at_left, 0.5);  // mirror image of the left placement
  EXPECT_NEAR(scene.world_bounds().lo.x, 0.5f, 1e-6f);

  ASSERT_TRUE(scene.set_visible(a, false).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_EQ(centre_x(), -1.0);
  EXPECT_TRUE(scene.world_bounds().empty());
  ASSERT_TRUE(scene.set_visible(a, true).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_NEAR(centre_x(), 47.0 - at_left, 0.5);
}

// --- Motion blur: time steps (render/scene.h) ---------------------------------------------------

// Every way to hand motion in wrongly, each named: the step count, a bad step, a fixed instance
// that moves, bone matrices that are no whole number of steps, and a skinned instance whose
// transforms and bones disagree on the step count (refused by commit, which then changes nothing).
TEST(SceneMotion, RejectsBadTimeSteps) {
  Scene scene = empty_scene();
  const MeshId quad = *scene.add_mesh(test::quad(0.5f));
  const InstanceId moving = *scene.add_instance(quad, glm::mat4(1.0f), 1);
  const InstanceId fixed = *scene.add_instance(quad, glm::mat4(1.0f), 2, Placement::fixed);
  const glm::mat4 a(1.0f), b = glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0));
  const auto message = [](const Expected<void>& e) {
    return e.has_value() ? std::string("(accepted)") : e.error().message;
  };
  EXPECT_EQ(message(scene.set_motion_transforms(moving, {})),
            "set transform: instance 0 got 0 time steps, outside [1, 129]");
  const std::vector<glm::mat4> too_many(kMaxMotionSteps + 1, a);
  EXPECT_EQ(message(scene.set_motion_transforms(moving, too_many)),
            "set transform: instance 0 got 130 time steps, outside [1, 129]");
  EXPECT_EQ(message(scene.set_motion_transforms(9, std::vector<glm::mat4>{a, b})),
            "set transform: unknown instance 9");
  glm::mat4 not_affine = b;
  not_affine[0][3] = 1.0f;
  EXPECT_EQ(message(scene.set_motion_transforms(moving, std::vector<glm::mat4>{a, not_affine})),
            "instance 0 time step 1 world_from_object: matrix is not affine (bottom row must be 0 "
            "0 0 1)");
  EXPECT_EQ(message(scene.set_motion_transforms(fixed, std::vector<glm::mat4>{a, b})),
            "set transform: instance 1 is fixed (Placement::fixed) and cannot move within a frame; "
            "add it as Placement::moving");
  // A fixed instance given the same matrix at every step does not move: accepted.
  EXPECT_TRUE(scene.set_motion_transforms(fixed, std::vector<glm::mat4>{b, b, b}).has_value());
  EXPECT_EQ(message(scene.set_motion_bone_matrices(moving, std::vector<glm::mat4>{a})),
            "set bones: instance 0 is not skinned");

  const MeshId tube = *scene.add_mesh(skinned_tube());
  const InstanceId skinned = *scene.add_skinned_instance(tube, 3);
  EXPECT_EQ(message(scene.set_motion_bone_matrices(skinned, std::vector<glm::mat4>{a, a, a})),
            "set bones: instance 2 has 2 bones, got 3 matrices, not a whole number of time steps "
            "in [1, 129]");
  glm::mat4 bad_bone = a;
  bad_bone[3][0] = NAN;
  EXPECT_EQ(
      message(scene.set_motion_bone_matrices(skinned, std::vector<glm::mat4>{a, a, a, bad_bone})),
      "set bones: time step 1 bone 1 matrix has a non-finite element");
  std::vector<glm::mat4> three_steps;
  for (float angle : {0.0f, 0.3f, 0.6f}) {
    for (const glm::mat4& m : bent_pose(angle)) three_steps.push_back(m);
  }
  ASSERT_TRUE(scene.set_motion_bone_matrices(skinned, three_steps).has_value());
  ASSERT_TRUE(scene.set_motion_transforms(skinned, std::vector<glm::mat4>{a, b}).has_value());
  EXPECT_EQ(message(scene.commit()),
            "commit: skinned instance 2 has 2 time steps of transforms but 3 of bone matrices");
  EXPECT_FALSE(scene.committed());
  // One transform for every step is fine with any number of bone steps.
  ASSERT_TRUE(scene.set_transform(skinned, b).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_TRUE(scene.has_motion());
}

// has_motion and the bounds follow the steps: steps that are all one matrix are no motion, the
// bounds cover every step, a hidden moving instance moves nothing, and a return to one step
// is static again.
TEST(SceneMotion, StepsDecideMotionAndBounds) {
  Scene scene = empty_scene();
  const MeshId quad = *scene.add_mesh(test::quad(0.5f));
  const InstanceId inst = *scene.add_instance(quad, glm::mat4(1.0f), 1);
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_FALSE(scene.has_motion());
  const glm::mat4 left = glm::translate(glm::mat4(1.0f), glm::vec3(-2, 0, 0));
  const glm::mat4 right = glm::translate(glm::mat4(1.0f), glm::vec3(3, 0, 0));
  ASSERT_TRUE(scene.set_motion_transforms(inst, std::vector<glm::mat4>{left, left, left}));
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_FALSE(scene.has_motion());
  EXPECT_FLOAT_EQ(scene.world_bounds().lo.x, -2.5f);
  EXPECT_FLOAT_EQ(scene.world_bounds().hi.x, -1.5f);
  ASSERT_TRUE(
      scene.set_motion_transforms(inst, std::vector<glm::mat4>{left, glm::mat4(1.0f), right}));
  EXPECT_FALSE(scene.committed());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_TRUE(scene.has_motion());
  EXPECT_FLOAT_EQ(scene.world_bounds().lo.x, -2.5f);
  EXPECT_FLOAT_EQ(scene.world_bounds().hi.x, 3.5f);
  // The same steps again are no change.
  ASSERT_TRUE(
      scene.set_motion_transforms(inst, std::vector<glm::mat4>{left, glm::mat4(1.0f), right}));
  EXPECT_TRUE(scene.committed());
  ASSERT_TRUE(scene.set_visible(inst, false).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_FALSE(scene.has_motion());
  ASSERT_TRUE(scene.set_visible(inst, true).has_value());
  ASSERT_TRUE(scene.set_transform(inst, right).has_value());
  ASSERT_TRUE(scene.commit().has_value());
  EXPECT_FALSE(scene.has_motion());
  EXPECT_FLOAT_EQ(scene.world_bounds().lo.x, 2.5f);
}

}  // namespace
}  // namespace xanim::render
