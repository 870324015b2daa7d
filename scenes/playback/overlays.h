// SPDX-License-Identifier: MIT
// Which overlays a render draws over its frames (`--overlay`, a scene file's "render.overlay"):
// the skeleton (each bone a line from its joint to its parent's, with joint dots), depth-tested
// against the surfaces or drawn over everything (x-ray), and the wireframe (the posed triangles'
// edges). What they look like is the render job's (scenes/pipeline/render_job.h); this is the
// vocabulary front ends parse and records keep.
#pragma once

#include <string>
#include <string_view>

#include "base/expected.h"

namespace xanim::scenes::playback {

struct Overlays {
  bool skeleton = false;       // depth-tested
  bool skeleton_xray = false;  // drawn over everything (wins over `skeleton`)
  bool wireframe = false;

  bool any() const { return skeleton || skeleton_xray || wireframe; }
  friend bool operator==(const Overlays&, const Overlays&) = default;
};

// The names, for messages and help.
inline constexpr std::string_view kOverlayNames = "skeleton, skeleton-xray, wireframe or none";

// A comma-separated list of overlay names ("skeleton,wireframe"; each once or more, in any
// order), or "none" alone for no overlay. Errors (usage) name the word that is no overlay.
Expected<Overlays> parse_overlays(std::string_view list);
// Adds the overlays of `list` to `into` (for a flag given several times); "none" clears it.
Expected<void> add_overlays(std::string_view list, Overlays& into);

// The overlays as a list parse_overlays reads back, in a fixed order: "skeleton",
// "skeleton-xray", "wireframe" (only the x-ray of the two skeletons, since it wins); "none"
// for none.
std::string overlays_text(const Overlays& overlays);

}  // namespace xanim::scenes::playback
