# xanim::xfile: .X file loading, saving, reporting and splitting on top of the animation core.
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(xanim_xfile
  source.cpp source.h
  tokenizer.cpp tokenizer.h
  templates.cpp templates.h
  raw.h
  parser.cpp parser.h
  model.h
  loader.cpp loader.h
  loader_materials.cpp loader_frames.cpp loader_mesh.cpp loader_skin.cpp loader_animation.cpp
  loader_carried.cpp
  internal/loader_builder.h internal/text_form.h
  file_checks.cpp file_checks.h
  writer.cpp writer.h
  info.cpp info.h
  split.cpp split.h
  reduce_keys.cpp reduce_keys.h
  animation_files.cpp animation_files.h
)
add_library(xanim::xfile ALIAS xanim_xfile)
target_include_directories(xanim_xfile PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xanim_xfile PUBLIC xanim::anim PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json xanim_warnings)
target_compile_features(xanim_xfile PUBLIC cxx_std_20)
