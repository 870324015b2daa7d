// SPDX-License-Identifier: MIT
//
// Conventions shared by every model here:
// - Units are arbitrary "metres"; D3D left-handed, +Y up; the front camera looks from −Z
//   towards +Z, so +X is to the right on screen.
// - 4800 ticks per second (D3DX's default rate, which real exports use), so every key time
//   below is a whole number of ticks.
// - Every independently moving object has its own named frame carrying its own mesh, and that
//   mesh is point-symmetric about the frame's origin (p → −p) unless its README says otherwise:
//   then the centroid of its silhouette is (up to perspective) the projection of the frame's
//   origin, which is what golden-image tests check against the positions the READMEs give.
// - Translations are piecewise linear and rotations turn about one axis in steps of 45° (slerp
//   between keys 45° apart turns at a constant rate), so every pose is a closed formula of the
//   periodic position.
#include "scenes/bundled/generator/scene_models.h"

#include "scenes/bundled/generator/mesh_builder.h"

#include <cstdlib>
#include <memory>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "anim/xfile/writer.h"

namespace xanim::scenes::bundled::generator {

namespace {

using anim::kNoFrame;
using anim::QuaternionKey;
using anim::VectorKey;

constexpr double kTps = 4800.0;

double ticks(double seconds) {
  return seconds * kTps;
}

const Vec3 kAxisY{0.0, 1.0, 0.0};
const Vec3 kAxisZ{0.0, 0.0, 1.0};

// One key every 45° for `eighths` eighth-turns (negative: the other way) from t0 to t1.
std::vector<QuaternionKey> steady_turn(double t0_s, double t1_s, int eighths, Vec3 axis) {
  std::vector<QuaternionKey> keys;
  const int steps = eighths < 0 ? -eighths : eighths;
  const int dir = eighths < 0 ? -1 : 1;
  for (int i = 0; i <= steps; ++i) {
    keys.push_back(turn_key(ticks(t0_s + (t1_s - t0_s) * i / steps), dir * i, axis));
  }
  return keys;
}

// The diamond-hulled ship of spaceport and sequencer: an octahedron hull (nose faces in red)
// with a flat wing, both centred on the frame's origin. `along_x`: the hull's long axis is X
// (nose +X), else Z (nose −Z). Unscaled it is 12 long with a 12 wide wing.
anim::xfile::Mesh ship_mesh(ModelBuilder& mb, bool along_x, double scale) {
  const std::size_t hull = mb.material("ShipHull", {0.85, 0.86, 0.9}, 40.0, {0.6, 0.6, 0.6});
  const std::size_t nose = mb.material("ShipNose", {0.8, 0.12, 0.1}, 40.0, {0.6, 0.6, 0.6});
  const std::size_t wing = mb.material("ShipWing", {0.15, 0.25, 0.6}, 10.0, {0.2, 0.2, 0.2});
  MeshBuilder m("ShipMesh");
  if (along_x) {
    m.add_octahedron({0, 0, 0}, scale * Vec3(6.0, 1.2, 2.0), hull, {1, 0, 0}, nose);
    m.add_box(scale * Vec3(-2.0, -0.2, -6.0), scale * Vec3(2.0, 0.2, 6.0), wing);
  } else {
    m.add_octahedron({0, 0, 0}, scale * Vec3(2.0, 1.2, 6.0), hull, {0, 0, -1}, nose);
    m.add_box(scale * Vec3(-6.0, -0.2, -2.0), scale * Vec3(6.0, 0.2, 2.0), wing);
  }
  return std::move(m).finish();
}

// A rail along X at the foot of the blending and priority cubes, with marker posts.
struct Marker {
  double x;
  std::size_t material;
};
anim::xfile::Mesh rail_mesh(std::size_t rail, std::span<const Marker> markers) {
  MeshBuilder m("RailMesh");
  m.add_box({-115.0, -12.0, -12.0}, {115.0, -10.0, 12.0}, rail);
  for (const Marker& k : markers)
    m.add_box({k.x - 1.5, -10.0, 12.0}, {k.x + 1.5, 0.0, 15.0}, k.material);
  return std::move(m).finish();
}

xanim::Expected<anim::xfile::Model> spaceport() {
  ModelBuilder mb;
  const std::size_t concrete = mb.material("Concrete", {0.42, 0.43, 0.45});
  const std::size_t runway = mb.material("Runway", {0.2, 0.2, 0.22});
  const std::size_t stripe = mb.material("Stripe", {0.92, 0.9, 0.8});
  const std::size_t wall = mb.material("HangarWall", {0.55, 0.6, 0.66}, 8.0, {0.1, 0.1, 0.1});
  const std::size_t roof = mb.material("HangarRoof", {0.32, 0.36, 0.42});
  const std::size_t door = mb.material("HangarDoor", {0.88, 0.55, 0.12}, 12.0, {0.2, 0.2, 0.2});
  const std::size_t tower_a = mb.material("BuildingA", {0.62, 0.55, 0.45});
  const std::size_t tower_b = mb.material("BuildingB", {0.48, 0.55, 0.62});
  const std::size_t mast = mb.material("Mast", {0.3, 0.3, 0.3});
  const std::size_t dome = mb.material("RadarDome", {0.92, 0.92, 0.92}, 30.0, {0.5, 0.5, 0.5});
  const std::size_t dish = mb.material("RadarDish", {0.2, 0.62, 0.3}, 10.0, {0.2, 0.2, 0.2});

  // Ground: a concrete pad with a runway and centre stripes leading from the hangar to −Z.
  const std::size_t ground = mb.frame(kNoFrame, "Ground", {0, 0, 0});
  {
    MeshBuilder m("GroundMesh");
    m.add_box({-45.0, -1.0, -50.0}, {45.0, 0.0, 45.0}, concrete);
    m.add_box({-5.0, 0.0, -50.0}, {5.0, 0.05, -1.0}, runway);
    for (double z = -46.0; z < -4.0; z += 8.0)
      m.add_box({-0.4, 0.05, z}, {0.4, 0.1, z + 4.0}, stripe);
    mb.attach(ground, std::move(m).finish());
  }
  // Hangar: open towards −Z; inside x ∈ [−11, 11], y ∈ [0, 11], z ∈ [0, 29].
  const std::size_t hangar = mb.frame(kNoFrame, "Hangar", {0, 0, 0});
  {
    MeshBuilder m("HangarMesh");
    m.add_box({-12.0, 0.0, 0.0}, {-11.0, 12.0, 30.0}, wall);
    m.add_box({11.0, 0.0, 0.0}, {12.0, 12.0, 30.0}, wall);
    m.add_box({-12.0, 0.0, 29.0}, {12.0, 12.0, 30.0}, wall);
    m.add_box({-12.0, 11.0, 0.0}, {12.0, 12.0, 30.0}, roof);
    mb.attach(hangar, std::move(m).finish());
  }
  // The doors (11 × 11 × 1) close the opening side by side and slide apart by 11 each.
  const Vec3 left_closed{-5.5, 5.5, -0.5}, left_open{-16.5, 5.5, -0.5};
  const Vec3 right_closed{5.5, 5.5, -0.5}, right_open{16.5, 5.5, -0.5};
  const std::size_t door_l = mb.frame(kNoFrame, "HangarDoorLeft", left_closed);
  const std::size_t door_r = mb.frame(kNoFrame, "HangarDoorRight", right_closed);
  for (const std::size_t f : {door_l, door_r}) {
    MeshBuilder m(f == door_l ? "HangarDoorLeftMesh" : "HangarDoorRightMesh");
    m.add_box({-5.5, -5.5, -0.5}, {5.5, 5.5, 0.5}, door);
    mb.attach(f, std::move(m).finish());
  }
  const Vec3 ship_docked{0.0, 3.0, 15.0};
  const std::size_t ship = mb.frame(kNoFrame, "Ship", ship_docked);
  mb.attach(ship, ship_mesh(mb, false, 1.5));  // 18 long, 18 wide: fits the 22-wide door

  // Two buildings with radar domes on masts: a ball with a dish bar through it.
  struct Building {
    const char* name;
    const char* dome;
    Vec3 at;
    double half, height;
    std::size_t material;
  };
  const Building buildings[2] = {
      {"BuildingA", "RadarDomeA", {-30.0, 0.0, 22.0}, 5.0, 20.0, tower_a},
      {"BuildingB", "RadarDomeB", {30.0, 0.0, 28.0}, 6.0, 14.0, tower_b}};
  for (const Building& b : buildings) {
    const std::size_t f = mb.frame(kNoFrame, b.name, b.at);
    MeshBuilder m(std::string(b.name) + "Mesh");
    m.add_box({-b.half, 0.0, -b.half}, {b.half, b.height, b.half}, b.material);
    m.add_cylinder_y({0.0, b.height, 0.0}, 0.6, 2.0, mast);
    mb.attach(f, std::move(m).finish());
    // The dome's centre is 4 above the roof (the ball of radius 2 sits on the 2-high mast).
    const std::size_t d = mb.frame(f, b.dome, {0.0, b.height + 4.0, 0.0});
    MeshBuilder dm(std::string(b.dome) + "Mesh");
    dm.add_sphere({0, 0, 0}, 2.0, dome);
    dm.add_box({-5.0, -0.3, -0.6}, {5.0, 0.3, 0.6}, dish);
    mb.attach(d, std::move(dm).finish());
  }

  // One set, five animations, every one lasting the ship's 20 s (the chapter's note on the
  // 2003 SDK: animations no longer loop on their own, so the domes' keys run the whole 20 s).
  auto& set = mb.add_set("Launch", kTps, 5);
  const double end = ticks(20.0);
  mb.animate(set, "Ship", {}, {},
             {{0.0, ship_docked},
              {ticks(5.0), ship_docked},
              {ticks(8.0), {0.0, 3.0, -15.0}},
              {ticks(10.0), {0.0, 9.0, -22.0}},
              {ticks(18.0), {0.0, 33.0, -70.0}},
              {end, {0.0, 33.0, -70.0}}});
  auto door_keys = [&](Vec3 closed, Vec3 open) {
    return std::vector<VectorKey>{{0.0, closed},       {ticks(2.0), closed},  {ticks(5.0), open},
                                  {ticks(14.0), open}, {ticks(17.0), closed}, {end, closed}};
  };
  mb.animate(set, "HangarDoorLeft", {}, {}, door_keys(left_closed, left_open));
  mb.animate(set, "HangarDoorRight", {}, {}, door_keys(right_closed, right_open));
  // Dome A: 5 turns in 20 s (+45° every 0.5 s); dome B: 4 turns the other way (−45° / 0.625 s).
  mb.animate(set, "RadarDomeA", {}, steady_turn(0.0, 20.0, 40, kAxisY), held_at({0, 24, 0}, end));
  mb.animate(set, "RadarDomeB", {}, steady_turn(0.0, 20.0, -32, kAxisY), held_at({0, 18, 0}, end));
  return std::move(mb).build();
}

xanim::Expected<anim::xfile::Model> blending() {
  ModelBuilder mb;
  const std::size_t rail = mb.material("Rail", {0.4, 0.4, 0.42});
  const std::size_t mark = mb.material("Marker", {0.85, 0.85, 0.85});
  const std::size_t zero = mb.material("ZeroMarker", {0.95, 0.8, 0.1});
  const std::size_t cube = mb.material("CubeRed", {0.8, 0.12, 0.12}, 30.0, {0.4, 0.4, 0.4});
  const std::size_t bar_a = mb.material("BarBlue", {0.15, 0.35, 0.8}, 20.0, {0.3, 0.3, 0.3});
  const std::size_t bar_b = mb.material("BarWhite", {0.9, 0.9, 0.9}, 20.0, {0.3, 0.3, 0.3});

  const std::size_t r = mb.frame(kNoFrame, "Rail", {0, 0, 0});
  const Marker markers[] = {{-100, mark}, {-50, mark}, {0, zero}, {50, mark}, {100, mark}};
  mb.attach(r, rail_mesh(rail, markers));
  const std::size_t c = mb.frame(kNoFrame, "Cube", {0, 0, 0});
  {
    MeshBuilder m("CubeMesh");
    m.add_box({-10, -10, -10}, {10, 10, 10}, cube);
    mb.attach(c, std::move(m).finish());
  }
  // The bar: 60 long along its X, its +X half white so its heading reads.
  const Vec3 bar_at{0.0, 45.0, 0.0};
  const std::size_t b = mb.frame(kNoFrame, "Bar", bar_at);
  {
    MeshBuilder m("BarMesh");
    m.add_box({-30, -2, -6}, {0, 2, 6}, bar_a);
    m.add_box({0, -2, -6}, {30, 2, 6}, bar_b);
    mb.attach(b, std::move(m).finish());
  }
  // Four 10 s sets: the cube 0 → +100 or 0 → −100 along X (the chapter's two opposite
  // translations); the bar held at identity or turned 90° about +Y.
  const double end = ticks(10.0);
  auto& right = mb.add_set("Right", kTps, 1);
  mb.animate(right, "Cube", {}, {}, {{0.0, {0, 0, 0}}, {end, {100, 0, 0}}});
  auto& left = mb.add_set("Left", kTps, 1);
  mb.animate(left, "Cube", {}, {}, {{0.0, {0, 0, 0}}, {end, {-100, 0, 0}}});
  auto& rest = mb.add_set("Rest", kTps, 1);
  mb.animate(rest, "Bar", {}, {turn_key(0.0, 0, kAxisY), turn_key(end, 0, kAxisY)},
             held_at(bar_at, end));
  auto& quarter = mb.add_set("Quarter", kTps, 1);
  mb.animate(quarter, "Bar", {}, {turn_key(0.0, 2, kAxisY), turn_key(end, 2, kAxisY)},
             held_at(bar_at, end));
  return std::move(mb).build();
}

xanim::Expected<anim::xfile::Model> priority() {
  ModelBuilder mb;
  const std::size_t rail = mb.material("Rail", {0.4, 0.4, 0.42});
  const std::size_t mark = mb.material("Marker", {0.85, 0.85, 0.85});
  const std::size_t high = mb.material("HighMarker", {0.85, 0.2, 0.15});
  const std::size_t low = mb.material("LowMarker", {0.15, 0.35, 0.85});
  const std::size_t cube = mb.material("CubeYellow", {0.92, 0.75, 0.1}, 30.0, {0.4, 0.4, 0.4});
  const std::size_t r = mb.frame(kNoFrame, "Rail", {0, 0, 0});
  // Red post at +100 (where the high track alone puts the cube), blue at −100 (the low one).
  const Marker markers[] = {{-100, low}, {-50, mark}, {0, mark}, {50, mark}, {100, high}};
  mb.attach(r, rail_mesh(rail, markers));
  const std::size_t c = mb.frame(kNoFrame, "Cube", {0, 0, 0});
  {
    MeshBuilder m("CubeMesh");
    m.add_box({-10, -10, -10}, {10, 10, 10}, cube);
    mb.attach(c, std::move(m).finish());
  }
  // Two 16 s sets holding the cube at +100 and −100 (the chapter's 10.8.2 example).
  const double end = ticks(16.0);
  auto& h = mb.add_set("High", kTps, 1);
  mb.animate(h, "Cube", {}, {}, held_at({100, 0, 0}, end));
  auto& l = mb.add_set("Low", kTps, 1);
  mb.animate(l, "Cube", {}, {}, held_at({-100, 0, 0}, end));
  return std::move(mb).build();
}

xanim::Expected<anim::xfile::Model> pingpong() {
  ModelBuilder mb;
  const std::size_t beam = mb.material("Beam", {0.45, 0.4, 0.35});
  const std::size_t rod = mb.material("Rod", {0.3, 0.3, 0.32}, 20.0, {0.3, 0.3, 0.3});
  const std::size_t colours[3] = {
      mb.material("LoopGreen", {0.15, 0.7, 0.25}, 30.0, {0.4, 0.4, 0.4}),
      mb.material("OnceRed", {0.8, 0.15, 0.12}, 30.0, {0.4, 0.4, 0.4}),
      mb.material("PingpongBlue", {0.15, 0.35, 0.85}, 30.0, {0.4, 0.4, 0.4})};
  const char* names[3] = {"Loop", "Once", "Pingpong"};
  const double pivot_x[3] = {-40.0, 0.0, 40.0};
  constexpr double kPivotY = 40.0, kLength = 30.0;

  const std::size_t f = mb.frame(kNoFrame, "Beam", {0, 0, 0});
  {
    MeshBuilder m("BeamMesh");
    m.add_box({-60, kPivotY, -3}, {60, kPivotY + 4, 3}, beam);
    // A cap above each pivot in the pendulum's colour says which playback it is.
    for (int i = 0; i < 3; ++i) {
      m.add_box({pivot_x[i] - 4, kPivotY + 4, -3}, {pivot_x[i] + 4, kPivotY + 7, 3}, colours[i]);
    }
    mb.attach(f, std::move(m).finish());
  }
  // Three identical sets (the .X file has no playback type; the scene makes them LOOP, ONCE
  // and PINGPONG): the pendulum swings from −45° to +45° about +Z in 2 s.
  const double end = ticks(2.0);
  for (int i = 0; i < 3; ++i) {
    const std::string name = names[i];
    const Vec3 pivot{pivot_x[i], kPivotY, 0.0};
    const std::size_t p = mb.frame(kNoFrame, "Pendulum" + name, pivot);
    {
      MeshBuilder m("Rod" + name + "Mesh");
      m.add_box({-0.75, -kLength, -0.75}, {0.75, 0.0, 0.75}, rod);
      mb.attach(p, std::move(m).finish());
    }
    const std::size_t bob = mb.frame(p, "Bob" + name, {0.0, -kLength, 0.0});
    {
      MeshBuilder m("Bob" + name + "Mesh");
      m.add_sphere({0, 0, 0}, 5.0, colours[i]);
      mb.attach(bob, std::move(m).finish());
    }
    auto& set = mb.add_set("Swing" + name, kTps, 1);
    mb.animate(set, "Pendulum" + name, {}, {turn_key(0.0, -1, kAxisZ), turn_key(end, 1, kAxisZ)},
               held_at(pivot, end));
  }
  return std::move(mb).build();
}

xanim::Expected<anim::xfile::Model> sequencer() {
  ModelBuilder mb;
  const std::size_t hub = mb.material("StationHub", {0.7, 0.72, 0.75}, 30.0, {0.4, 0.4, 0.4});
  const std::size_t spoke = mb.material("StationSpoke", {0.35, 0.37, 0.4});
  const std::size_t pod = mb.material("StationPod", {0.55, 0.6, 0.7}, 20.0, {0.3, 0.3, 0.3});
  const std::size_t beacon =
      mb.material("StationBeacon", {0.95, 0.5, 0.1}, 20.0, {0.3, 0.3, 0.3}, {0.2, 0.08, 0.0});
  const std::size_t probe = mb.material("Probe", {0.2, 0.75, 0.4}, 30.0, {0.4, 0.4, 0.4});
  const std::size_t antenna = mb.material("ProbeAntenna", {0.85, 0.85, 0.85});

  // The station: a hub with two crossed spokes and four pods (the +X pod orange, so its turn
  // reads), centred on its origin.
  const std::size_t st = mb.frame(kNoFrame, "Station", {0, 0, 0});
  {
    MeshBuilder m("StationMesh");
    m.add_cylinder_y({0, -6, 0}, 8.0, 12.0, hub);
    m.add_box({-25, -1, -1}, {25, 1, 1}, spoke);
    m.add_box({-1, -1, -25}, {1, 1, 25}, spoke);
    const Vec3 pods[4] = {{25, 0, 0}, {-25, 0, 0}, {0, 0, 25}, {0, 0, -25}};
    for (int i = 0; i < 4; ++i) {
      m.add_box(pods[i] - Vec3(4, 3, 4), pods[i] + Vec3(4, 3, 4), i == 0 ? beacon : pod);
    }
    mb.attach(st, std::move(m).finish());
  }
  const std::size_t ship = mb.frame(kNoFrame, "Ship", {0, 0, 0});
  mb.attach(ship, ship_mesh(mb, true, 1.0));
  const Vec3 drift_from{-60, -30, -40}, drift_to{60, -30, -40}, lift{0, 30, -40};
  const std::size_t pr = mb.frame(kNoFrame, "Probe", drift_from);
  {
    MeshBuilder m("ProbeMesh");
    m.add_sphere({0, 0, 0}, 4.0, probe);
    m.add_box({-0.4, -7, -0.4}, {0.4, 7, 0.4}, antenna);
    mb.attach(pr, std::move(m).finish());
  }
  // Track 0: the station turns once about +Y in 40 s.
  auto& spin = mb.add_set("StationSpin", kTps, 1);
  mb.animate(spin, "Station", {}, steady_turn(0.0, 40.0, 8, kAxisY), {});
  // Track 1: the chapter's 20 s flight: docked for 2 s, out to (160, 40, 80) by 18 s, holding
  // there to 20 s (so a track disabled on a 20 s boundary leaves the ship far away).
  auto& flight = mb.add_set("ShipFlight", kTps, 1);
  mb.animate(flight, "Ship", {}, {},
             {{0.0, {0, 0, 0}},
              {ticks(2.0), {0, 0, 0}},
              {ticks(18.0), {160, 40, 80}},
              {ticks(20.0), {160, 40, 80}}});
  // Tracks 2 and 3: the probe drifts along X and back (12 per second, a 20 s loop with no jump
  // at the wrap) and is pulled up towards `lift` as much as track 3's weight says.
  auto& drift = mb.add_set("ProbeDrift", kTps, 1);
  mb.animate(drift, "Probe", {}, {},
             {{0.0, drift_from}, {ticks(10.0), drift_to}, {ticks(20.0), drift_from}});
  auto& up = mb.add_set("ProbeLift", kTps, 1);
  mb.animate(up, "Probe", {}, {}, held_at(lift, ticks(20.0)));
  return std::move(mb).build();
}

xanim::Expected<anim::xfile::Model> callbacks() {
  ModelBuilder mb;
  const std::size_t plate = mb.material("DialPlate", {0.2, 0.22, 0.26});
  const std::size_t twelve = mb.material("MarkTwelve", {0.9, 0.9, 0.9});
  const std::size_t explosion =
      mb.material("MarkExplosion", {0.95, 0.45, 0.05}, 0.0, {}, {0.25, 0.1, 0.0});
  const std::size_t splash = mb.material("MarkSplash", {0.1, 0.4, 0.95}, 0.0, {}, {0.0, 0.05, 0.2});
  const std::size_t door =
      mb.material("MarkDoorOpen", {0.15, 0.8, 0.25}, 0.0, {}, {0.0, 0.15, 0.04});
  const std::size_t hand = mb.material("Hand", {0.85, 0.85, 0.8}, 30.0, {0.4, 0.4, 0.4});
  const std::size_t tip = mb.material("HandTip", {0.9, 0.15, 0.15}, 30.0, {0.4, 0.4, 0.4});

  // The dial faces −Z; its marks sit at radius 48 where the hand points when each cue fires:
  // 12 o'clock (0 s), 3 (10 s: explosion), 6 (20 s: splash), 9 (30 s: door).
  const std::size_t d = mb.frame(kNoFrame, "Dial", {0, 0, 0});
  {
    MeshBuilder m("DialMesh");
    m.add_box({-55, -55, 3}, {55, 55, 5}, plate);
    m.add_box({-2, 44, 0}, {2, 52, 3}, twelve);
    m.add_box({44, -2, 0}, {52, 2, 3}, explosion);
    m.add_box({-2, -52, 0}, {2, -44, 3}, splash);
    m.add_box({-52, -2, 0}, {-44, 2, 3}, door);
    mb.attach(d, std::move(m).finish());
  }
  const Vec3 pivot{0, 0, -2};
  const std::size_t h = mb.frame(kNoFrame, "Hand", pivot);
  {
    MeshBuilder m("HandMesh");
    m.add_box({-1, 0, -1}, {1, 40, 1}, hand);
    mb.attach(h, std::move(m).finish());
  }
  const std::size_t t = mb.frame(h, "HandTip", {0, 40, 0});
  {
    MeshBuilder m("HandTipMesh");
    m.add_sphere({0, 0, 0}, 3.5, tip);
    mb.attach(t, std::move(m).finish());
  }
  // A 40 s loop: the hand turns once clockwise as seen from the front (−45° about +Z every 5 s).
  // The scene file adds the three callback keys (the writer has no place for them).
  auto& set = mb.add_set("Cues", kTps, 1);
  mb.animate(set, "Hand", {}, steady_turn(0.0, 40.0, -8, kAxisZ), held_at(pivot, ticks(40.0)));
  return std::move(mb).build();
}

// The clips scene: a rigged arm (a skinned mesh on two bones) whose animations live in separate
// files, as many exporters write them. The model's own set "Rest" holds the bind pose; wave.x
// and reach.x hold one set each and no frames (their animations name the model's bones).
const Vec3 kShoulderAt{0.0, 40.0, 0.0};  // in Rig
const Vec3 kElbowAt{30.0, 0.0, 0.0};     // in Shoulder
constexpr double kReachTps = 30.0;       // reach.x's key times are frame numbers at 30 fps

xanim::Expected<anim::xfile::Model> clips() {
  ModelBuilder mb;
  const std::size_t upper = mb.material("UpperArm", {0.8, 0.35, 0.15}, 30.0, {0.4, 0.4, 0.4});
  const std::size_t fore = mb.material("Forearm", {0.2, 0.45, 0.8}, 30.0, {0.4, 0.4, 0.4});
  const std::size_t base = mb.material("Base", {0.4, 0.4, 0.42});
  const std::size_t rig = mb.frame(kNoFrame, "Rig", {0, 0, 0});
  mb.frame(mb.frame(rig, "Shoulder", kShoulderAt), "Elbow", kElbowAt);
  {
    // The arm along +X from the shoulder, 60 long and 8 thick: the upper half follows Shoulder,
    // the lower half Elbow (rigid skinning, one bone per vertex), so a pose's vertices are the
    // bones' world matrices applied to the bind positions. A base post below stays on Rig.
    MeshBuilder m("ArmMesh");
    m.add_box({0, 36, -4}, {30, 44, 4}, upper);
    const std::size_t upper_vertices = std::move(m).finish().positions.size();
    MeshBuilder arm("ArmMesh");
    arm.add_box({0, 36, -4}, {30, 44, 4}, upper);
    arm.add_box({30, 36, -4}, {60, 44, 4}, fore);
    arm.add_box({-6, 0, -6}, {6, 36, 6}, base);
    anim::xfile::Mesh mesh = std::move(arm).finish();
    const std::size_t lower_end = 2 * upper_vertices;
    anim::xfile::SkinWeights shoulder, elbow, post;
    shoulder.bone_name = "Shoulder";
    shoulder.bone_from_mesh = glm::translate(anim::Mat4(1.0), -kShoulderAt);
    elbow.bone_name = "Elbow";
    elbow.bone_from_mesh = glm::translate(anim::Mat4(1.0), -(kShoulderAt + kElbowAt));
    post.bone_name = "Rig";
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      anim::xfile::SkinWeights& w = v < upper_vertices ? shoulder : v < lower_end ? elbow : post;
      w.vertices.push_back(static_cast<std::uint32_t>(v));
      w.weights.push_back(1.0);
    }
    mesh.skin_header = anim::xfile::SkinHeader{1, 1, 3};
    mesh.skin = {std::move(shoulder), std::move(elbow), std::move(post)};
    mb.attach(rig, std::move(mesh));
  }
  // Rest: the bind pose held for 1 s.
  const double end = ticks(1.0);
  auto& rest = mb.add_set("Rest", kTps, 2);
  mb.animate(rest, "Shoulder", {}, {turn_key(0.0, 0, kAxisZ), turn_key(end, 0, kAxisZ)},
             held_at(kShoulderAt, end));
  mb.animate(rest, "Elbow", {}, {turn_key(0.0, 0, kAxisZ), turn_key(end, 0, kAxisZ)},
             held_at(kElbowAt, end));
  return std::move(mb).build();
}

// A model holding nothing but `set` (what a clip file holds).
anim::xfile::Model clip_model(std::shared_ptr<anim::KeyframedAnimationSet> set) {
  anim::xfile::Model model;
  model.animation_sets.push_back(std::move(set));
  model.animation_set_sources.emplace_back();
  return model;
}

std::shared_ptr<anim::KeyframedAnimationSet> clip_set(std::string name, double tps) {
  auto created = anim::KeyframedAnimationSet::create(std::move(name), tps, anim::Playback::loop, 2);
  if (!created) std::abort();  // a bad constant above: a programming error
  return std::move(*created);
}

void clip_animation(anim::KeyframedAnimationSet& set, std::string_view frame,
                    std::vector<QuaternionKey> rotation, std::vector<VectorKey> translation) {
  if (set.register_animation_srt_keys(frame, {}, rotation, translation) != anim::D3dxStatus::ok) {
    std::abort();  // a bad constant above: a programming error
  }
}

// wave.x, 2 s at 4800 ticks/s: the shoulder lifts 45° about +Z and back, the elbow bends 90°
// and back (keys at 0, 1 and 2 s).
anim::xfile::Model wave() {
  auto set = clip_set("Wave", kTps);
  const double mid = ticks(1.0), end = ticks(2.0);
  clip_animation(*set, "Shoulder",
                 {turn_key(0.0, 0, kAxisZ), turn_key(mid, 1, kAxisZ), turn_key(end, 0, kAxisZ)},
                 held_at(kShoulderAt, end));
  clip_animation(*set, "Elbow",
                 {turn_key(0.0, 0, kAxisZ), turn_key(mid, 2, kAxisZ), turn_key(end, 0, kAxisZ)},
                 held_at(kElbowAt, end));
  return clip_model(std::move(set));
}

// reach.x, 90 ticks (frames at 30 fps: 3 s): the shoulder lowers 45° and the elbow straightens
// the other way, −90°, from frame 0 to frame 90. Written without AnimTicksPerSecond (many
// exporters' clip files lack it): loaded alone it plays at D3DX's 4800 ticks/s, 18.75 ms.
anim::xfile::Model reach() {
  auto set = clip_set("Reach", kReachTps);
  const double end = 90.0;
  clip_animation(*set, "Shoulder", {turn_key(0.0, 0, kAxisZ), turn_key(end, -1, kAxisZ)},
                 held_at(kShoulderAt, end));
  clip_animation(*set, "Elbow", {turn_key(0.0, 0, kAxisZ), turn_key(end, -2, kAxisZ)},
                 held_at(kElbowAt, end));
  return clip_model(std::move(set));
}

}  // namespace

const std::vector<std::string>& bundled_model_names() {
  static const std::vector<std::string> kNames = {"spaceport", "blending",  "priority", "pingpong",
                                                  "sequencer", "callbacks", "clips"};
  return kNames;
}

xanim::Expected<anim::xfile::Model> make_model(std::string_view name) {
  if (name == "spaceport") return spaceport();
  if (name == "blending") return blending();
  if (name == "priority") return priority();
  if (name == "pingpong") return pingpong();
  if (name == "sequencer") return sequencer();
  if (name == "callbacks") return callbacks();
  if (name == "clips") return clips();
  std::string message("no bundled scene named \"");
  message.append(name).append("\"");
  return xanim::unexpected(message);
}

xanim::Expected<std::vector<AnimationFileText>> make_animation_files(std::string_view name) {
  std::vector<AnimationFileText> files;
  if (name != "clips") return files;
  auto wave_text = anim::xfile::write_text(wave());
  if (!wave_text) return xanim::unexpected(wave_text.error());
  files.push_back({"wave.x", std::move(*wave_text)});
  auto reach_text = anim::xfile::write_text(reach());
  if (!reach_text) return xanim::unexpected(reach_text.error());
  // The writer always states the rate; this clip is meant to lack it.
  const std::string block = "AnimTicksPerSecond {\n 30;\n}\n\n";
  const std::size_t at = reach_text->find(block);
  if (at == std::string::npos) return xanim::unexpected(std::string("reach.x: no rate block"));
  reach_text->erase(at, block.size());
  files.push_back({"reach.x", std::move(*reach_text)});
  return files;
}

}  // namespace xanim::scenes::bundled::generator
