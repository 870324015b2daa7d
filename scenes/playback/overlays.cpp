// SPDX-License-Identifier: MIT
#include "scenes/playback/overlays.h"

#include <utility>

namespace xanim::scenes::playback {

Expected<void> add_overlays(std::string_view list, Overlays& into) {
  if (list == "none") {
    into = Overlays{};
    return ok();
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    const std::string_view word = list.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (word == "skeleton") {
      into.skeleton = true;
    } else if (word == "skeleton-xray") {
      into.skeleton_xray = true;
    } else if (word == "wireframe") {
      into.wireframe = true;
    } else {
      std::string message("'");
      message.append(word).append("' is not an overlay: expected ").append(kOverlayNames);
      if (word == "none") message.append(" (none only alone)");
      return unexpected(Error(std::move(message), ErrorKind::usage));
    }
    if (comma == std::string_view::npos) return ok();
    start = comma + 1;
  }
}

Expected<Overlays> parse_overlays(std::string_view list) {
  Overlays overlays;
  if (auto added = add_overlays(list, overlays); !added) return unexpected(added.error());
  return overlays;
}

std::string overlays_text(const Overlays& overlays) {
  std::string text;
  auto add = [&text](const char* name) {
    // Appends only: g++ 12 warns falsely (-Wrestrict) on `"," + std::string(…)`.
    if (!text.empty()) text.append(",");
    text.append(name);
  };
  if (overlays.skeleton_xray) {
    add("skeleton-xray");
  } else if (overlays.skeleton) {
    add("skeleton");
  }
  if (overlays.wireframe) add("wireframe");
  return text.empty() ? "none" : text;
}

}  // namespace xanim::scenes::playback
