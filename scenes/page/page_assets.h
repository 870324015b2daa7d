// SPDX-License-Identifier: MIT
//
// The page's static files (scenes/page/assets/: index.html, page.css, page.js), embedded into
// the library at build time by embed_assets.cpp, so the xanim binary needs no install folder.
#pragma once

#include <span>
#include <string_view>

namespace xanim::scenes::page {

struct PageAsset {
  std::string_view name;   // the file's name in assets/ (and in the page's folder)
  std::string_view bytes;  // its exact contents
};

// Every embedded asset, in the order CMakeLists.txt lists them. The storage is static.
std::span<const PageAsset> page_assets();

}  // namespace xanim::scenes::page
