// SPDX-License-Identifier: MIT
//
// A scene's "compress" entries and the command line's --compress SET=LOSSINESS (issue 28): what
// the DirectX SDK's MultiAnimation sample does once its sets are set up. Per entry, the keyframed
// set is compressed (anim::compress with the model's hierarchy, so the bound holds for the world
// pose of every frame), a compressed set is made from the buffer with the keyframed set's
// callback keys, name, tick rate and playback (anim::create_compressed_set), the keyframed set
// is unregistered from the controller and the compressed one registered in its place: every
// track that played the keyframed set plays the compressed one, with its own weight, speed,
// position and priority. Model::animation_sets keeps the keyframed originals (what the file
// holds, and what the error is measured against).
//
// Applied last, after the scene's set-up and after --set (prepare_scene; a render job after its
// configure step and its set: RenderJob::compress), so a split, a playback type or a callback
// key of the scene is on the set that is compressed.
#pragma once

#include "anim/compressed_set.h"
#include "anim/compression_error.h"
#include "anim/keyframed_set.h"
#include "anim/xfile/model.h"
#include "base/expected.h"
#include "scenes/file/scene_file.h"

#include <cstddef>
#include <deque>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace xanim::scenes::file {

// One set to compress: a scene's "compress[i]" or a --compress flag.
struct CompressRequest {
  std::string set;  // by name; "(unnamed)" (kUnnamedSetName) also names an unnamed set
  anim::CompressTarget target;
  // For messages: the scene's field ("compress[0]") and the place of its "set", or the flag as
  // typed ("--compress Walk=0.4") with no place.
  std::string field;
  xanim::FileLocation where;
};

// The requests of a scene's "compress" entries, in file order.
std::vector<CompressRequest> scene_compress_requests(const SceneSpec& spec);

// `base` with `flags` merged in by the flags-win rule (scene_render.h): a flag's request replaces
// the entry for the same set at its place; requests for other sets follow, in order.
std::vector<CompressRequest> merge_compress_requests(std::vector<CompressRequest> base,
                                                     std::span<const CompressRequest> flags);

// `--compress SET=LOSSINESS` as typed: the set is what comes before the last '=' (non-empty),
// the lossiness a number in [0, 1] after it. A usage error saying what is wrong otherwise.
xanim::Expected<CompressRequest> parse_compress_flag(const std::string& text);

// What one compression did, for the behaviour page and reports.
struct CompressedSetRecord {
  std::string set;
  std::string field;  // CompressRequest::field
  anim::CompressTarget target;
  anim::ResolvedTarget resolved;  // the bound and shell distance, model units
  std::shared_ptr<const anim::KeyframedAnimationSet> original;
  std::shared_ptr<const anim::CompressedAnimationSet> compressed;
  // The keyframed set's S/R/T keys × (4-byte time + 12/16/12-byte value): what D3DX's
  // D3DXKEY_VECTOR3 / D3DXKEY_QUATERNION arrays hold. The compressed buffer's size after.
  std::size_t bytes_before = 0;
  std::size_t bytes_after = 0;
  // The error of the compressed set against the original (anim::measure_error with the model's
  // bind-pose hierarchy and the resolved shell distance, series kept): per frame of the
  // hierarchy over the set's error grid, four times its key rate.
  anim::ErrorReport error;
};

// The raw bytes of a keyframed set's keys (CompressedSetRecord::bytes_before).
std::size_t keyframed_key_bytes(const anim::KeyframedAnimationSet& set);

// Compresses each requested set of `model` (see the top of this file), in order, appending one
// record per set to `records`. The hierarchy must still hold the bind pose (as loaded). Errors
// (input errors) name the request's field and place ("scene.json:9:5: compress[0].set: no
// animation set named "Wlk" (the model has: Walk, Run)"; a flag: "m.x: --compress Wlk=0.4: no
// animation set named ...") : an unknown set, a set the controller does not hold, a request for
// a set compressed by an earlier one, or what anim::compress refuses. The model is left as far
// as it got.
xanim::Expected<void> compress_sets(anim::xfile::Model& model,
                                    std::span<const CompressRequest> requests,
                                    std::deque<CompressedSetRecord>& records);

}  // namespace xanim::scenes::file
