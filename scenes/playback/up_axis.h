// SPDX-License-Identifier: MIT
//
// The model's up axis (`--up-axis`, a scene file's "up_axis"): which model axis points up. The
// render job turns the model with one rotation, world_from_model, applied to every posed world
// matrix before framing, the ground and the turntable see them, so that axis becomes world +Y
// (D3DX's up; render/camera.h). The default +Y is the identity.
//
// The rotations (world is D3D's left-handed space; every one is a proper rotation, det +1, so
// nothing is mirrored), each the smallest turn about world X or Z that takes the axis to +Y:
//   +Y  identity                                   (x, y, z) -> ( x,  y,  z)
//   -Y  180° about Z                               (x, y, z) -> (-x, -y,  z)
//   +Z  D3DXMatrixRotationX(-90°), the SDK's own   (x, y, z) -> ( x,  z, -y)
//   -Z  D3DXMatrixRotationX(+90°)                  (x, y, z) -> ( x, -z,  y)
//   +X  90° about Z                                (x, y, z) -> (-y,  x,  z)
//   -X  -90° about Z                               (x, y, z) -> ( y, -x,  z)
// +Z is the turn the DirectX SDK's MultiAnimation sample gives its Z-up tiny_4anim.x. It takes
// the model's -Y (the front of a 3ds Max model, which faces Max's front view) to world +Z, away
// from the azimuth-0 camera at -Z: such a model shows its back at azimuth 0 and its front at
// `--azimuth 180`. The model's +X stays world +X for ±Z, ±Y keeps the model's z.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "anim/math.h"

namespace xanim::scenes::playback {

enum class UpAxis { pos_y, neg_y, pos_z, neg_z, pos_x, neg_x };

// "+Y", "-Y", "+Z", "-Z", "+X", "-X" (the letter in either case); nullopt for anything else.
std::optional<UpAxis> parse_up_axis(std::string_view text);

// "+Y", … as parse_up_axis reads it.
std::string_view up_axis_name(UpAxis axis);

// The accepted values for messages: "+Y, -Y, +Z, -Z, +X, -X".
inline constexpr std::string_view kUpAxisValues = "+Y, -Y, +Z, -Z, +X, -X";

// The rotation of the table above, as a column-vector matrix (world = M · model).
anim::Mat4 world_from_model(UpAxis axis);

// Does the model lie on its side? `.X` has no up axis, so the renderer is told (+Y by default)
// and can only guess from the shape. The criterion, one for `render` and `info`: the bind pose
// (the file's own frame matrices, no animation) is more than kLyingRatio times longer along one
// other model axis than along the up axis in use, and not along the third. A figure standing in
// a Z-up export read as Y-up meets it (the SDK's tiny_4anim.x: 506 along Z, 266 along Y, 163
// along X, 1.9x); a flat subject, long along both other axes (a floor, terrain, an aircraft, a
// room), lies as it should and does not. Long, narrow subjects standing as they should (a car, a
// quadruped, an arrow) meet it too, so it is only ever a hint, never a verdict.
inline constexpr double kLyingRatio = 1.5;

struct LyingAxis {
  UpAxis suggested = UpAxis::pos_y;  // the long axis, positive
  double ratio = 0.0;                // its length over the up axis's (> kLyingRatio; inf when 0)
};

// `extent`: the bind pose's lengths along the model's x, y, z (>= 0). nullopt when no other
// axis is more than kLyingRatio times the up axis's length, when both are (flat), or when the
// extent is empty (all 0) or not finite.
std::optional<LyingAxis> lying_axis(const anim::Vec3& extent, UpAxis in_use);

// "the bind pose is 4.21x longer along Z than along the up axis in use, +Y: if the model lies on
// its side, turn it upright with --up-axis +Z (a scene file: \"up_axis\": \"+Z\"; the opposite
// sign, -Z, if it then stands on its head)".
std::string lying_axis_hint(const LyingAxis& lying, UpAxis in_use);

}  // namespace xanim::scenes::playback
