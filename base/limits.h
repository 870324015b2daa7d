// SPDX-License-Identifier: MIT
// The ranges render::RenderSettings accepts (render/renderer.h, validate_settings). In base/ so
// that every front end (the command line, the scene file's parser, the render job) checks
// against these constants instead of repeating numbers, and names them in its own messages.
#pragma once

namespace xanim {

// Width and height of an image, pixels: [1, kMaxImageSide]. Also the GIF writer's limit.
inline constexpr int kMaxImageSide = 16384;
// Stratified samples per pixel: [1, kMaxSpp].
inline constexpr int kMaxSpp = 4096;
// Ambient-occlusion rays per camera sample: [0, kMaxAoSamples].
inline constexpr int kMaxAoSamples = 64;
// Partly transparent surfaces a camera ray passes: [0, kMaxTransparentLayers].
inline constexpr int kMaxTransparentLayers = 64;
// The key light's full angular diameter, degrees: [0, kMaxKeyAngularDiameterDeg].
inline constexpr float kMaxKeyAngularDiameterDeg = 30.0f;
// Motion-blur time steps per frame (render::Scene's set_motion_* calls, one camera per step):
// [1, kMaxMotionSteps]. Embree's RTC_MAX_TIME_STEP_COUNT.
inline constexpr int kMaxMotionSteps = 129;

}  // namespace xanim
