// SPDX-License-Identifier: MIT
// Scene tests write their own small models and scene files into a fresh temporary folder.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace xanim::scenes::testing {

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("xanim-scenes-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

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
