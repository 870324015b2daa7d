# xanim::gallery: `xanim gallery`, previews of a whole folder of .X files: the files found, each
# file's work in child processes of the xanim program (info, then one render per set; so a file
# cannot crash, hang or bloat the batch), resumable entries, index.html and gallery.json.
# Runs the program through scenes/farm's process.h; links no loader and no renderer.
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
add_library(xanim_gallery
  file_work.cpp file_work.h
  gallery_compare.cpp gallery_compare.h
  gallery_entry.cpp gallery_entry.h
  gallery_farm.cpp gallery_farm.h
  gallery_files.cpp gallery_files.h
  gallery_run.cpp gallery_run.h
  index_page.cpp index_page.h
)
add_library(xanim::gallery ALIAS xanim_gallery)
target_link_libraries(xanim_gallery
  PUBLIC xanim::base xanim::farm nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads xanim_warnings)
