// SPDX-License-Identifier: MIT
//
// The behaviour page (issue 9): one folder, `DIR/index.html` plus its assets, that documents how
// a scene's animation behaves frame by frame — the rendered frames (or a movie) with a scrubber,
// the controller's state at each frame exactly as `xanim timeline --json` has it, an interactive
// plot of every track over time with the sequencer's events, the callbacks and the reset rule,
// tables of the model, the events and the callbacks, and, on request, per-output S/R/T curves.
//
// The folder is self-contained: no network, no CDN, no fetch() (Chromium refuses fetch() of
// local files on file://), so it works when opened from disk and from any static web server.
// Everything the page shows is in `data.js` as JSON; the page's script, style and markup are
// the files of scenes/page/assets/, embedded into the library at build time. The layout is
// described in scenes/page/README.md, with the test-only query string (`?frame=N`).
//
//   DIR/index.html   the page (refers to the files below by relative paths)
//   DIR/page.css     DIR/page.js     DIR/split.css    DIR/split.js
//   DIR/data.js      `window.xanimPage = {…}`: the timeline JSON verbatim, the info report, …
//   DIR/frames/NNNN.png   copies of the given images (NNNN: the frame number, ≥ 4 digits),
//                         unless an image already lies inside DIR (then it is referred to)
//   DIR/movie.<ext>  a copy of the movie, when one is given
//
// Files are written under temporary names and renamed into place, index.html last, so a page
// that exists is complete. Files of an earlier page in DIR that this page does not use are left
// alone (they are simply not referred to).
#pragma once

#include "anim/xfile/info.h"
#include "base/expected.h"
#include "scenes/file/scene_compress.h"
#include "scenes/file/timeline.h"
#include "scenes/page/split_editor.h"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace xanim::scenes::page {

// A rendered image of one frame of the timeline.
struct PageImage {
  long frame = 0;             // a frame number present in the timeline
  std::filesystem::path png;  // an existing PNG file (its signature and size are read)
};

// What the page is about. The pointed-to objects are not owned and must outlive write_page.
struct PageInput {
  std::string title;   // the page's heading; "" → the source's file name
  std::string source;  // the scene file or model as the user named it, shown in the header
  std::string model;   // the model file, shown in the header; "" when it is the source
  // The recorded timeline (record_timeline or the render's TimelineHook); required, with at
  // least one frame. It must have been recorded with outputs when `outputs` is not empty.
  const file::Timeline* timeline = nullptr;
  // The scene's reset rule (FrameLoopSpec::reset_time_at_s), drawn as a rule on the plot.
  std::optional<double> reset_time_at_s;
  // The model's `info` report (make_info); optional: without it the model tables are omitted.
  const anim::xfile::InfoReport* info = nullptr;
  // Images of any subset of the timeline's frames, each frame at most once. Frames without an
  // image show a placeholder naming the nearest rendered frames.
  std::vector<PageImage> images;
  // A movie of the timeline's frames in order, one movie frame per timeline frame at the
  // timeline's fps starting with its first frame (e.g. an MP4); copied as DIR/movie.<ext>. The
  // page shows it where a frame has no PNG, and offers it for playback.
  std::optional<std::filesystem::path> movie;
  // Outputs (animated frame names) whose S, R (as Euler angles and as the quaternion) and T the
  // page plots over time. Each must be an output of the timeline.
  std::vector<std::string> outputs;
  // Sets the scene compressed ("compress", --compress; scenes/file/scene_compress.h), not owned:
  // the page reports each one's bound, bytes before and after and largest error, and plots its
  // error against the original per output over the set's time (the record's error series), with
  // a cursor at the periodic position of the track that plays it. page_input_for fills them.
  std::vector<const file::CompressedSetRecord*> compressed;
  // The range editor (split_editor.h, `xanim page --split`): the set of track 0 cut into named
  // sets. Unset: the page has no editor (data.js "split": null).
  std::optional<SplitEditor> split;
};

// The header facts and the reset rule of a prepared scene (source = the scene file, model = its
// model, reset_time_at_s from its frame loop) and its compressed sets, with `timeline` and `info`
// (not owned; may be null) filled in. The caller adds images, the movie and the outputs.
PageInput page_input_for(const file::PreparedScene& scene, const file::Timeline& timeline,
                         const anim::xfile::InfoReport* info);

struct PageSummary {
  std::filesystem::path index_html;  // DIR/index.html
  std::size_t frames = 0;            // timeline frames on the page
  std::size_t images = 0;            // frames with an image
  std::size_t bytes = 0;             // bytes written (copies included)
};

// Writes the page into `dir` (created with its parents if missing). Errors (nothing is renamed
// into place then, though copied images may remain): no timeline or an empty one; an image of
// a frame the timeline lacks or given twice, missing, unreadable or not a PNG; a missing
// movie; an output the timeline does not hold (the message lists those it holds); `dir` not
// creatable or not writable. Each message names the file or frame.
Expected<PageSummary> write_page(const PageInput& input, const std::filesystem::path& dir);

// The page's data (the text of data.js) for `input`, with images referred to by `image_src`
// (parallel to input.images, paths relative to the page). Exposed for tests; write_page uses it.
// Strings are valid UTF-8 (invalid bytes become U+FFFD) and safe inside a <script>: every '<',
// '>', '&', U+2028 and U+2029 is a \u escape, so no name can end the script or open a comment.
Expected<std::string> page_data_js(const PageInput& input,
                                   const std::vector<std::string>& image_src,
                                   const std::vector<std::pair<int, int>>& image_size,
                                   const std::optional<std::string>& movie_src);

// Width and height from a PNG's IHDR; an error naming the file when it is no PNG.
Expected<std::pair<int, int>> read_png_size(const std::filesystem::path& png);

}  // namespace xanim::scenes::page
