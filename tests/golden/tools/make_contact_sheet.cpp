// SPDX-License-Identifier: MIT
//
// xanim_make_contact_sheet SCENE.json OUT.png [COUNT [WIDTH HEIGHT SPP [TILE_WIDTH]]]
//
// Renders COUNT frames (default 12) spread evenly over the scene's frame range (first and last
// included) and writes the contact sheet `xanim render --contact-sheet --tiles COUNT` would
// write for a full render (scenes/pipeline/job_outputs.h), labels from record_timeline (the
// same controller state the renders show), rendering only the frames on the sheet. Made for
// docs/spaceport-contact-sheet.png:
//   xanim_make_contact_sheet scenes/bundled/spaceport/scene.json docs/spaceport-contact-sheet.png
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "scenes/file/scene_file.h"
#include "scenes/file/scene_setup.h"
#include "scenes/file/timeline.h"
#include "scenes/pipeline/job_outputs.h"
#include "scenes/pipeline/scene_render.h"

namespace fs = std::filesystem;
using namespace xanim::scenes::file;
using namespace xanim::scenes::pipeline;
using namespace xanim::scenes::playback;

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
  const OutputPattern pattern = *OutputPattern::parse((tmp / "frame.####.exr").string());
  // Only the frames the sheet shows are rendered: write_job_contact_sheet picks frame
  // first + i·(last − first)/(count − 1), as below, so its tiles and labels are exactly those
  // of `xanim render --contact-sheet` on a full render.
  const long n = std::min<long>(count, static_cast<long>(records.size()));
  for (long i = 0; i < n; ++i) {
    const long k = n == 1 ? first : first + (last - first) * i / (n - 1);
    auto sr = SceneRender::create(*spec);
    if (!sr) return fail(sr.error().message);
    RenderJob& job = (*sr)->job();
    job.frames = FrameRange{k, k};  // framed on the shot by default: a full render's camera
    job.settings.width = width;
    job.settings.height = height;
    job.settings.spp = spp;
    job.settings.aov_depth = job.settings.aov_normal = job.settings.aov_id = false;
    job.output.png = false;
    job.output.previews.clear();
    job.output.pattern = pattern.pattern();
    auto done = run_render_job(job);
    if (!done) return fail(done.error().message);
    std::cout << "frame " << k << "\n";
  }
  JobSheetOptions options;
  options.tiles = static_cast<int>(n);
  options.tile_width = tile_width;
  auto sheet = write_job_contact_sheet(out_png, pattern, *timeline, options);
  fs::remove_all(tmp);
  if (!sheet) return fail(sheet.error().message);
  std::cout << "wrote " << out_png << " (" << sheet->width << "x" << sheet->height << ", "
            << sheet->columns << " x " << sheet->rows << " tiles)\n";
  return 0;
}
