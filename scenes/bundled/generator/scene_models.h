// SPDX-License-Identifier: MIT
//
// The models of the bundled scenes (scenes/bundled/<name>/<name>.x), built in code and saved with
// the project's own X writer. Each scene's README documents the numbers used here (positions, key
// times, angles), which the timeline tests (tests/scenes/bundled/bundled_scenes_test.cpp) assert by
// hand.
#pragma once

#include "anim/xfile/model.h"
#include "base/expected.h"

#include <string>
#include <string_view>
#include <vector>

namespace xanim::scenes::bundled::generator {

// Every model this generator writes, in a fixed order: spaceport, blending, priority, pingpong,
// sequencer, callbacks, clips. (The tiny scene plays the SDK's tiny.x from the shared folder.)
const std::vector<std::string>& bundled_model_names();

// The model of one bundled scene, or a message (an unknown name, or a bug in the builder).
xanim::Expected<anim::xfile::Model> make_model(std::string_view name);

// An animation file beside a bundled model: scenes/bundled/<name>/<file>, as text.
struct AnimationFileText {
  std::string file;
  std::string text;
};

// The animation files of one bundled scene (only "clips" has any: wave.x, reach.x, holding
// animation sets and no frames; reach.x without AnimTicksPerSecond), or a message.
xanim::Expected<std::vector<AnimationFileText>> make_animation_files(std::string_view name);

}  // namespace xanim::scenes::bundled::generator
