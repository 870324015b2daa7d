// SPDX-License-Identifier: MIT
//
// The files made from a rendered range rather than from one frame: the range's timeline.json
// and its contact sheet. Both read only what is on disk (the EXRs under an output pattern) and a
// timeline, so any verb can rebuild them after the fact (e.g. from a resumed or farmed render).
#pragma once

#include <filesystem>
#include <string>

#include "base/expected.h"
#include "scenes/file/timeline.h"
#include "scenes/pipeline/render_job.h"

namespace xanim::scenes {

// The timeline JSON (SCENE-AND-TIMELINE.md) of `timeline` as `timeline.json` in the folder of
// the pattern's frames, written under a temporary name and renamed into place. Returns its path;
// fails with an output error naming the pattern.
xanim::Expected<std::filesystem::path> write_timeline_file(const OutputPattern& pattern,
                                                           const Timeline& timeline);

// A PNG grid of up to 24 of the timeline's frames spread evenly over it, read from the pattern's
// EXRs, each labelled with its frame number, time and the callbacks fired since the previous
// tile (so none is lost between tiles). Tiles are min(320, image_width) pixels wide. Fails with
// an output error (an EXR that cannot be read, a sheet that cannot be written).
xanim::Expected<void> write_job_contact_sheet(const std::string& png_path,
                                              const OutputPattern& pattern,
                                              const Timeline& timeline, int image_width);

}  // namespace xanim::scenes
