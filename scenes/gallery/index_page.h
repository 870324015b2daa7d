// SPDX-License-Identifier: MIT
//
// OUT/index.html, the gallery's page: one card per animation set of every file (one card for a
// file that has no set to show: its error, or why it was skipped), each with the set's poster,
// which plays the movie while the pointer is over it and toggles playing on a click (or Enter /
// space), and the file's name, set, frames, duration, triangles, bones, warnings and error; a
// filter by name and one by outcome (all / has warnings or failed / failed); links to the
// contact sheet, the movie and the behaviour page (--pages). Self-contained: one file of HTML,
// CSS and script, referring to the movies and images by relative paths, so it works from
// file:// and any static server. Every name and message is markup-escaped (base/markup_text.h):
// a file called `<img src=x onerror=…>.x` is shown as that text.
#pragma once

#include <string>
#include <vector>

#include "scenes/gallery/gallery_entry.h"

namespace xanim::scenes::gallery {

struct IndexOptions {
  std::string title = "xanim gallery";
  std::string generator;              // "xanim 0.9.0", shown in the footer
  std::vector<std::string> settings;  // the render flags, shown in the header
};

std::string index_html(const std::vector<FileEntry>& files, const IndexOptions& options);

// The page's style sheet, which the compare page (gallery_compare.h) shares.
const char* index_style();

}  // namespace xanim::scenes::gallery
