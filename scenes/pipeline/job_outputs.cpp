// SPDX-License-Identifier: MIT
#include "scenes/pipeline/job_outputs.h"

#include <algorithm>
#include <cstdio>
#include <system_error>
#include <vector>

#include "base/output_file.h"
#include "render/contact_sheet.h"

namespace xanim::scenes::pipeline {

namespace fs = std::filesystem;

xanim::Expected<fs::path> write_timeline_file(const playback::OutputPattern& pattern,
                                              const file::Timeline& timeline) {
  const fs::path dir = fs::path(pattern.pattern()).parent_path();
  const fs::path path = (dir.empty() ? "." : dir) / "timeline.json";
  // The frames' rule (base/output_file.h): a reader never sees a half-written file under the
  // final name, and the temporary's name is unique to this process and call, so two processes
  // writing the same folder's timeline (farm tasks, an assembly) never share a temporary.
  auto failed = [&](const std::string& why) {
    return unexpected(Error("cannot write timeline.json beside " + pattern.pattern() + ": " + why,
                            ErrorKind::output));
  };
  if (auto written = write_text_file(path.string(), file::timeline_json(timeline, false));
      !written) {
    return failed(written.error().message);
  }
  return path;
}

xanim::Expected<render::ContactSheetLayout> write_job_contact_sheet(
    const std::string& png_path, const playback::OutputPattern& pattern,
    const file::Timeline& timeline, const JobSheetOptions& options) {
  if (options.tiles < 1 || options.tiles > kMaxSheetTiles) {
    return unexpected(Error("contact sheet: tiles " + std::to_string(options.tiles) +
                                " is outside [1, " + std::to_string(kMaxSheetTiles) + "]",
                            ErrorKind::usage));
  }
  if (options.tile_width != 0 &&
      (options.tile_width < 16 || options.tile_width > render::kMaxSheetTileWidth)) {
    return unexpected(Error("contact sheet: tile size " + std::to_string(options.tile_width) +
                                " is outside [16, " + std::to_string(render::kMaxSheetTileWidth) +
                                "]",
                            ErrorKind::usage));
  }
  const auto& frames = timeline.frames;
  if (frames.empty()) {
    return unexpected(Error("no frames to put on the contact sheet", ErrorKind::output));
  }
  const std::size_t n = std::min(frames.size(), static_cast<std::size_t>(options.tiles));
  std::vector<render::SheetFrame> tiles;
  std::vector<std::string> fired_per_tile;
  std::size_t previous = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Evenly spread, first and last frame included.
    const std::size_t index = n == 1 ? 0 : i * (frames.size() - 1) / (n - 1);
    // The callbacks since the previous tile, so none is lost between tiles.
    std::string fired;
    for (std::size_t j = i == 0 ? 0 : previous + 1; j <= index; ++j) {
      for (const file::CallbackRecord& c : frames[j].callbacks) {
        if (!fired.empty()) fired.append(", ");
        fired.append(c.label ? *c.label : c.set);
      }
    }
    previous = index;
    char head[96];
    std::snprintf(head, sizeof head, "frame %ld  %.3f s", frames[index].frame,
                  frames[index].time_s);
    auto tile = render::read_sheet_frame(pattern.exr_path(frames[index].frame), {head});
    if (!tile) return unexpected(Error(tile.error().message, ErrorKind::output));
    tiles.push_back(std::move(*tile));
    fired_per_tile.push_back(std::move(fired));
  }
  // The callback line only where the sheet has callbacks to show: a band repeating "none"
  // under every tile spends the sheet's room on nothing.
  if (std::any_of(fired_per_tile.begin(), fired_per_tile.end(),
                  [](const std::string& f) { return !f.empty(); })) {
    for (std::size_t i = 0; i < tiles.size(); ++i) tiles[i].label.push_back(fired_per_tile[i]);
  }
  render::ContactSheetOptions sheet;
  // The default never goes below the smallest tile the sheet takes, so a thumbnail-sized render
  // still gets its sheet (its frames are scaled up).
  sheet.tile_width = options.tile_width > 0 ? options.tile_width
                                            : std::max(16, std::min(320, tiles.front().width));
  // A small label: the frame is the subject, the label only names it.
  sheet.font_size = std::max(9, sheet.tile_width / 28);
  auto written = render::write_contact_sheet(png_path, tiles, sheet);
  if (!written) return unexpected(Error(written.error().message, ErrorKind::output));
  return *written;
}

}  // namespace xanim::scenes::pipeline
