// SPDX-License-Identifier: MIT
//
// `xanim gallery A --compare B -o OUT`: an exporter's before and after side by side. A and B are
// two folders (files paired by their path below each) or two files. Both files of a pair are
// rendered with one camera — fixed, looking at the union of both bind-pose bounds from the front
// and 20° up (or the --camera-from given) — so that a difference on screen is a difference of
// the files. Each side is an ordinary gallery entry (file_work.h) under OUT/a/ and OUT/b/; the
// page's cards show both with a slider (B over A from the slider's position) and a flip button,
// and play both movies together.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.h"
#include "scenes/gallery/gallery_entry.h"
#include "scenes/gallery/gallery_files.h"
#include "scenes/gallery/gallery_run.h"

namespace xanim::scenes::gallery {

struct ComparePair {
  std::string name;  // the path below both folders ("dxsdk/tiny.x"), or "A.x | B.x" for files
  std::optional<GalleryFile> a, b;  // a side missing: the file is in one folder only
};

// The pairs of two folders (by relative path, in name order) or of two files; a folder and a
// file is a usage error, a missing input an input error.
Expected<std::vector<ComparePair>> compare_pairs(const std::string& a, const std::string& b,
                                                 const std::vector<std::string>& globs);

// The fixed camera both sides get (render flags "--camera-from X,Y,Z --camera-to X,Y,Z") from
// two bind-pose bounds (min, max; nullopt for a side without one): the union's centre seen from
// the front (-Z towards +Z) and `elevation_deg` up, at the distance where its bounding sphere
// fills the vertical field of view with a 10 % margin. Empty when neither side has a bound.
struct Bound {
  double min[3], max[3];
};
std::vector<std::string> shared_camera_flags(const std::optional<Bound>& a,
                                             const std::optional<Bound>& b, double fov_deg = 40,
                                             double elevation_deg = 20);

struct CompareEntry {
  std::string name;
  std::vector<std::string> camera;  // the camera flags both sides were rendered with
  std::optional<FileEntry> a, b;
};

struct CompareResult {
  std::vector<CompareEntry> pairs;
  std::size_t failed = 0;  // pairs with a failed side
  bool interrupted = false;
};

// Renders every pair (both sides with the shared camera, resumable as a gallery is) and writes
// OUT/index.html and OUT/gallery.json ("mode": "compare"; GALLERY-JSON.md).
Expected<CompareResult> run_compare(GalleryRequest request, const std::string& other);

}  // namespace xanim::scenes::gallery
