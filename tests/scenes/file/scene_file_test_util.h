// SPDX-License-Identifier: MIT
// Scene tests write their own small models and scene files into a fresh temporary folder.
#pragma once

#include "tests/support/files.h"

namespace xanim::scenes::testing {

using test_support::TempDir;  // tests/support/files.h

// Frames Root > Box and Root > Lid; two sets at 10 ticks per second:
//   Slide: Box translates (0,0,0)@0 → (100,0,0)@100 ticks (10 s)
//   Back:  Box translates (0,0,0)@0 → (−100,0,0)@100 ticks, Lid scales 1 → 3
// "Back" is the file's last set, so it starts on track 0 (SEMANTICS 5.2).
inline constexpr const char* kTwoSetModel = R"(xof 0303txt 0032
AnimTicksPerSecond { 10; }
Frame Root {
  FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0;; }
  Frame Box {
    FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,0.0,0.0,1.0;; }
  }
  Frame Lid {
    FrameTransformMatrix { 1.0,0.0,0.0,0.0, 0.0,1.0,0.0,0.0, 0.0,0.0,1.0,0.0, 0.0,5.0,0.0,1.0;; }
  }
}
AnimationSet Slide {
  Animation {
    { Box }
    AnimationKey { 2; 2; 0; 3; 0.0, 0.0, 0.0;;, 100; 3; 100.0, 0.0, 0.0;;; }
  }
}
AnimationSet Back {
  Animation {
    { Box }
    AnimationKey { 2; 2; 0; 3; 0.0, 0.0, 0.0;;, 100; 3; -100.0, 0.0, 0.0;;; }
  }
  Animation {
    { Lid }
    AnimationKey { 1; 2; 0; 3; 1.0, 1.0, 1.0;;, 100; 3; 3.0, 3.0, 3.0;;; }
  }
}
)";

}  // namespace xanim::scenes::testing
