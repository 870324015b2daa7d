// SPDX-License-Identifier: MIT
#include "scenes/pipeline/job_outputs.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <system_error>
#include <vector>

#include "render/contact_sheet.h"

namespace xanim::scenes {

namespace fs = std::filesystem;

xanim::Expected<fs::path> write_timeline_file(const OutputPattern& pattern,
                                              const Timeline& timeline) {
  const fs::path dir = fs::path(pattern.pattern()).parent_path();
  const fs::path path = (dir.empty() ? "." : dir) / "timeline.json";
  // Like the frames: a reader never sees a half-written file under the final name.
  const fs::path temporary = path.string() + ".tmp";
  bool written = false;
  {
    std::ofstream out(temporary, std::ios::binary);
    out << timeline_json(timeline, false);
    written = static_cast<bool>(out);
  }
  std::error_code ec;
  if (written) fs::rename(temporary, path, ec);
  if (!written || ec) {
    fs::remove(temporary, ec);
    return unexpected(
        Error("cannot write timeline.json beside " + pattern.pattern(), ErrorKind::output));
  }
  return path;
}

xanim::Expected<void> write_job_contact_sheet(const std::string& png_path,
                                              const OutputPattern& pattern,
                                              const Timeline& timeline, int image_width) {
  const auto& frames = timeline.frames;
  if (frames.empty()) {
    return unexpected(Error("no frames to put on the contact sheet", ErrorKind::output));
  }
  constexpr std::size_t kMaxTiles = 24;
  const std::size_t n = std::min(frames.size(), kMaxTiles);
  std::vector<render::SheetFrame> tiles;
  std::size_t previous = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Evenly spread, first and last frame included.
    const std::size_t index = n == 1 ? 0 : i * (frames.size() - 1) / (n - 1);
    // The callbacks since the previous tile, so none is lost between tiles.
    std::string fired;
    for (std::size_t j = i == 0 ? 0 : previous + 1; j <= index; ++j) {
      for (const CallbackRecord& c : frames[j].callbacks) {
        if (!fired.empty()) fired.append(", ");
        fired.append(c.label ? *c.label : c.set);
      }
    }
    previous = index;
    char head[96];
    std::snprintf(head, sizeof head, "frame %ld   t = %.3f s", frames[index].frame,
                  frames[index].time_s);
    auto tile = render::read_sheet_frame(
        pattern.exr_path(frames[index].frame),
        {head, std::string("callbacks: ").append(fired.empty() ? "none" : fired)});
    if (!tile) return unexpected(Error(tile.error().message, ErrorKind::output));
    tiles.push_back(std::move(*tile));
  }
  render::ContactSheetOptions options;
  options.tile_width = std::min(320, image_width);
  if (auto written = render::write_contact_sheet(png_path, tiles, options); !written) {
    return unexpected(Error(written.error().message, ErrorKind::output));
  }
  return ok();
}

}  // namespace xanim::scenes
