# xanim::page: the behaviour page (page_writer.h). The page's markup, style and script are
# ordinary files in assets/, embedded into the library by a build step: xanim_embed_assets
# (a host tool built here) turns them into page_assets.cpp in the build tree, and reruns when
# any of them changes (Ninja and Make alike: a plain add_custom_command with DEPENDS).
add_executable(xanim_embed_assets embed_assets.cpp)
target_link_libraries(xanim_embed_assets PRIVATE xanim_warnings)

set(xanim_page_assets
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/page.css
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/page.js
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/split.css
  ${CMAKE_CURRENT_SOURCE_DIR}/assets/split.js
)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp
  COMMAND xanim_embed_assets ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp ${xanim_page_assets}
  DEPENDS xanim_embed_assets ${xanim_page_assets}
  COMMENT "Embedding the behaviour page's assets"
  VERBATIM)

find_package(nlohmann_json 3 REQUIRED)
add_library(xanim_page
  page_writer.cpp page_writer.h
  split_editor.cpp split_editor.h
  page_assets.h ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp
)
add_library(xanim::page ALIAS xanim_page)
target_link_libraries(xanim_page
  PUBLIC xanim::scene_file xanim::xfile xanim::base
  PRIVATE nlohmann_json::nlohmann_json xanim_warnings)
