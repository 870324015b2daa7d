// SPDX-License-Identifier: MIT
//
// The `xanim info` report: what a loaded .X file holds, as a struct and as JSON. The JSON schema
// (stable; fields are only ever added) is documented in anim/xfile/INFO-JSON.md, with
// tiny.x as the example.
#pragma once

#include "anim/xfile/model.h"
#include "base/expected.h"

#include <cstddef>
#include <string>
#include <vector>

namespace xanim::anim::xfile {

struct ChannelKeyCounts {
  std::size_t scale = 0;
  std::size_t rotation = 0;
  std::size_t translation = 0;
};

struct SetInfo {
  std::string name;  // may be empty
  double ticks_per_second = 0;
  bool ticks_per_second_defaulted = false;   // none in the file: 4800
  bool ticks_per_second_overridden = false;  // LoadOptions::ticks_per_second
  double period_s = 0;
  double period_ticks = 0;
  std::size_t animations = 0;
  ChannelKeyCounts keys;        // summed over the set's animations, after loading
  std::size_t matrix_keys = 0;  // file keys of type 3/4 (each is one S, R and T key above)
  std::vector<int> key_types;   // AnimationKey types present in the file, ascending
  std::string playback;         // "loop", "once", "pingpong"
  std::vector<AnimationOptionsSeen> options;
  std::vector<std::string> missing_targets;
};

struct InfoReport {
  std::string file;
  FormatInfo format;
  // Frame objects of the file (the synthetic frame for top-level meshes is not counted).
  std::size_t frames = 0;
  std::size_t named_frames = 0;
  std::size_t unnamed_frames = 0;
  std::size_t meshes = 0;
  std::size_t meshes_outside_frames = 0;
  std::size_t skinned_meshes = 0;  // meshes with at least one SkinWeights
  std::size_t skin_weights = 0;    // SkinWeights objects
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t triangles = 0;
  std::size_t materials = 0;           // Material objects
  std::size_t texture_references = 0;  // TextureFilename objects + effect texture parameters
  std::vector<SetInfo> sets;
  std::vector<Warning> warnings;
};

InfoReport make_info(const Model& model);

// The report as JSON text (see INFO-JSON.md); `indent` < 0 gives one line.
Expected<std::string> info_to_json(const InfoReport& report, int indent = 2);

}  // namespace xanim::anim::xfile
