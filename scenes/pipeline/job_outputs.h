// SPDX-License-Identifier: MIT
//
// The files made from a rendered range rather than from one frame: the range's timeline.json
// and its contact sheet. Both read only what is on disk (the EXRs under an output pattern) and a
// timeline, so any verb can rebuild them after the fact (e.g. from a resumed or farmed render).
#pragma once

#include <filesystem>
#include <string>

#include "base/expected.h"
#include "render/contact_sheet.h"
#include "scenes/file/timeline.h"
#include "scenes/pipeline/render_job.h"

namespace xanim::scenes::pipeline {

// The timeline JSON (SCENE-AND-TIMELINE.md) of `timeline` as `timeline.json` in the folder of
// the pattern's frames, written under a temporary name and renamed into place. Returns its path;
// fails with an output error naming the pattern.
xanim::Expected<std::filesystem::path> write_timeline_file(const playback::OutputPattern& pattern,
                                                           const file::Timeline& timeline);

struct JobSheetOptions {
  int tiles = 12;  // at most this many frames, [1, kMaxSheetTiles]
  // Pixels, [16, render::kMaxSheetTileWidth]; 0: min(320, frame width), at least 16.
  int tile_width = 0;
};
inline constexpr int kMaxSheetTiles = 1000;

// A PNG grid of up to `options.tiles` of the timeline's frames spread evenly over it (first and
// last included), read from the pattern's EXRs. Each tile is labelled in a small band: one line
// with its frame number and time, and a second line naming the callbacks fired since the
// previous tile (so none is lost between tiles) only on sheets where some fired. Fails with a
// usage error for options out of range, an output error for an EXR that cannot be read or a
// sheet that cannot be written. Returns the sheet's layout.
xanim::Expected<render::ContactSheetLayout> write_job_contact_sheet(
    const std::string& png_path, const playback::OutputPattern& pattern,
    const file::Timeline& timeline, const JobSheetOptions& options = {});

}  // namespace xanim::scenes::pipeline
