// SPDX-License-Identifier: MIT
//
// xanim_make_contact_sheet SCENE.json OUT.png [COUNT [WIDTH HEIGHT SPP [TILE_WIDTH]]]
//
// Renders COUNT frames (default 12) spread evenly over the scene's frame range (first and last
// included) and writes a contact sheet of them, each tile labelled with its frame number, time
// and the callbacks fired since the previous tile (from record_timeline, the same controller
// state the renders show). Made for docs/spaceport-contact-sheet.png:
//   xanim_make_contact_sheet scenes/bundled/spaceport/scene.json docs/spaceport-contact-sheet.png
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "render/contact_sheet.h"
#include "scenes/file/scene_file.h"
#include "scenes/file/scene_setup.h"
#include "scenes/file/timeline.h"
#include "scenes/pipeline/scene_render.h"

namespace fs = std::filesystem;
using namespace xanim::scenes;
using xanim::render::ContactSheetOptions;
using xanim::render::read_sheet_frame;
using xanim::render::SheetFrame;
using xanim::render::write_contact_sheet;

namespace {

int fail(const std::string& message) {
  std::cerr << "xanim_make_contact_sheet: " << message << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc == 5 || argc == 6 || argc > 8) {
    std::cerr << "usage: xanim_make_contact_sheet SCENE.json OUT.png [COUNT [WIDTH HEIGHT SPP "
                 "[TILE_WIDTH]]]\n";
    return 2;
  }
  const fs::path scene_path = argv[1];
  const std::string out_png = argv[2];
  const int count = argc > 3 ? std::atoi(argv[3]) : 12;
  const int width = argc > 4 ? std::atoi(argv[4]) : 240;
  const int height = argc > 5 ? std::atoi(argv[5]) : 135;
  const int spp = argc > 6 ? std::atoi(argv[6]) : 8;
  const int tile_width = argc > 7 ? std::atoi(argv[7]) : width;
  if (count < 1) return fail("COUNT must be at least 1");

  auto spec = load_scene_file(scene_path);
  if (!spec) return fail(spec.error().message);
  // The labels: the scene's timeline, frame by frame (callbacks included).
  auto prepared = prepare_scene(*spec);
  if (!prepared) return fail(prepared.error().message);
  auto timeline = record_timeline(*prepared, false);
  if (!timeline) return fail(timeline.error().message);
  const std::vector<FrameRecord>& records = timeline->frames;
  if (records.empty()) return fail("the scene's timeline has no frames");
  const long first = records.front().frame, last = records.back().frame;

  const fs::path tmp = fs::temp_directory_path() /
                       ("xanim-contact-sheet-" + std::to_string(static_cast<long>(::getpid())));
  fs::create_directories(tmp);
  std::vector<SheetFrame> frames;
  long previous = first - 1;
  for (int i = 0; i < count; ++i) {
    const long k = count == 1 ? first : first + (last - first) * i / (count - 1);
    auto sr = SceneRender::create(*spec);
    if (!sr) return fail(sr.error().message);
    RenderJob& job = (*sr)->job();
    job.frames = FrameRange{k, k};
    // Frame every tile over the whole shot, so the camera (a turntable for spaceport) is the
    // one a full render would use at frame k.
    job.framing = FrameRange{first, last};
    job.settings.width = width;
    job.settings.height = height;
    job.settings.spp = spp;
    job.settings.aov_depth = job.settings.aov_normal = job.settings.aov_id = false;
    job.output.png = false;
    job.output.previews.clear();
    job.output.pattern = (tmp / "frame.####.exr").string();
    auto done = run_render_job(job);
    if (!done) return fail(done.error().message);

    const FrameRecord& rec = records[static_cast<std::size_t>(k - first)];
    char line[96];
    std::snprintf(line, sizeof line, "frame %ld   t = %.2f s", k, rec.time_s);
    std::string fired;
    for (long j = previous + 1; j <= k; ++j) {
      for (const CallbackRecord& cb : records[static_cast<std::size_t>(j - first)].callbacks) {
        if (!fired.empty()) fired.append(", ");
        fired.append(cb.label.value_or("(model key)"));
      }
    }
    previous = k;
    std::string cb_line = "callbacks: ";
    cb_line.append(fired.empty() ? "none" : fired);
    OutputPattern pattern = *OutputPattern::parse(job.output.pattern);
    auto frame = read_sheet_frame(pattern.exr_path(k), {line, cb_line});
    if (!frame) return fail(frame.error().message);
    frames.push_back(std::move(*frame));
    std::cout << line << "  " << cb_line << "\n";
  }
  ContactSheetOptions options;
  options.tile_width = tile_width;
  auto sheet = write_contact_sheet(out_png, frames, options);
  fs::remove_all(tmp);
  if (!sheet) return fail(sheet.error().message);
  std::cout << "wrote " << out_png << " (" << sheet->width << "x" << sheet->height << ", "
            << sheet->columns << " x " << sheet->rows << " tiles)\n";
  return 0;
}
