// SPDX-License-Identifier: MIT
// The libraries the renderer runs with, each as it reports itself at run time (not the headers
// xanim was compiled against: a package may run with a newer library than it was built with).
// For `xanim --version` and bug reports.
#pragma once

#include <string>
#include <vector>

namespace xanim::render {

struct LibraryVersion {
  std::string name;     // "Embree", "OpenEXR", "OpenImageIO", "TBB"
  std::string version;  // "3.13.5"; when the library cannot say: "unavailable (<why>)"
};

// Embree (rtcGetDeviceProperty on a fresh device), OpenEXR (exr_get_library_version), OpenImageIO
// (openimageio_version() through libxanim_oiio.so: loading the module costs about 0.4 s, so this
// is for --version, never for a render) and TBB (TBB_runtime_version), in that order. Never fails:
// a library that cannot be asked (no usable CPU for Embree, the module missing) says why.
std::vector<LibraryVersion> library_versions();

}  // namespace xanim::render
