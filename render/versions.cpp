// SPDX-License-Identifier: MIT
#include "render/versions.h"

#include <OpenEXR/openexr.h>
#include <embree3/rtcore.h>
#include <oneapi/tbb/version.h>

#define XANIM_RENDER_INTERNAL  // render/internal/ is private to render/
#include "render/internal/image_module.h"

namespace xanim::render {
namespace {

// Embree, OpenImageIO: major * 10000 + minor * 100 + patch.
std::string dotted(long packed) {
  return std::to_string(packed / 10000) + "." + std::to_string(packed / 100 % 100) + "." +
         std::to_string(packed % 100);
}

std::string embree_version() {
  RTCDevice device = rtcNewDevice(nullptr);
  if (device == nullptr) return "unavailable (no Embree device on this CPU)";
  const long packed = static_cast<long>(rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_VERSION));
  rtcReleaseDevice(device);
  return dotted(packed);
}

std::string openexr_version() {
  int major = 0, minor = 0, patch = 0;
  const char* extra = nullptr;
  exr_get_library_version(&major, &minor, &patch, &extra);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch) +
         (extra != nullptr ? extra : "");
}

std::string openimageio_version() {
  auto module = image_module::functions();
  if (!module) return "unavailable (" + module.error().message + ")";
  return dotted((*module)->openimageio_version());
}

}  // namespace

std::vector<LibraryVersion> library_versions() {
  return {{"Embree", embree_version()},
          {"OpenEXR", openexr_version()},
          {"OpenImageIO", openimageio_version()},
          {"TBB", TBB_runtime_version()}};
}

}  // namespace xanim::render
