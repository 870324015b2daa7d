# xanim_render: the Embree ray tracer, image writers and their helpers. Knows nothing of .X
# files or the animation system.
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PkgConfig REQUIRED)
# OpenImageIO's own CMake config on Debian 12 references /usr/include/opencv4 and fails at
# generate time unless OpenCV is installed, so use its pkg-config file.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

add_library(xanim_render STATIC
  camera.cpp
  camera.h
  contact_sheet.cpp
  contact_sheet.h
  cryptomatte.cpp
  cryptomatte.h
  device.cpp
  device.h
  framebuffer.h
  framing.cpp
  framing.h
  image_compare.cpp
  image_compare.h
  image_io.cpp
  image_io.h
  image_module.cpp
  internal/camera_rays.h
  internal/image_module.h
  internal/lane_shading.h
  internal/light_rays.h
  internal/sample_lanes.h
  internal/tile_loop.h
  mesh.cpp
  mesh.h
  overlay.cpp
  overlay.h
  renderer.cpp
  renderer.h
  sampling.h
  scene.cpp
  scene.h
  internal/scene_internal.h
  skinning.cpp
  skinning.h
  texture.cpp
  texture.h
  tile_loop.cpp
  versions.cpp
  versions.h
  writer_queue.cpp
  writer_queue.h
)
add_library(xanim::render ALIAS xanim_render)
# The same values, but loops GCC can vectorise across a packet's lanes: sqrt without errno (with
# errno it guards every sqrtss with a branch to the library call), and no floating-point traps
# (which nothing here enables; assuming them, GCC keeps a branch for every comparison or divide
# that only some lanes need, and gives up vectorising the loop). On both of the renderer's files,
# so that the frame set-up computes with the options of the tile loop it feeds.
set_source_files_properties(renderer.cpp tile_loop.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
# Headers are included as "render/<file>.h".
target_include_directories(xanim_render PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(xanim_render PUBLIC cxx_std_20)
target_link_libraries(xanim_render
  PUBLIC xanim::base xanim::exr_check embree glm::glm Threads::Threads
  PRIVATE xanim::movie TBB::tbb OpenEXR::OpenEXR OpenEXR::OpenEXRCore ${CMAKE_DL_LIBS} xanim_warnings)

# Whether a frame's EXR on disk is whole and a given job's (exr_check.h): a target of its own,
# on base and OpenEXR alone, so that the farm (scenes/farm) trusts frames by the same rule as a
# resumed render without linking Embree.
add_library(xanim_exr_check STATIC exr_check.cpp exr_check.h)
add_library(xanim::exr_check ALIAS xanim_exr_check)
target_include_directories(xanim_exr_check PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(xanim_exr_check PUBLIC cxx_std_20)
target_link_libraries(xanim_exr_check PUBLIC xanim::base PRIVATE OpenEXR::OpenEXR xanim_warnings)

# Everything render/ does with OpenImageIO, as a module the first such call loads with dlopen
# (render/internal/image_module.h says why): no xanim program links OpenImageIO's ~260 libraries.
add_library(xanim_oiio MODULE oiio_module.cpp internal/image_module.h)
target_include_directories(xanim_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_features(xanim_oiio PRIVATE cxx_std_20)
target_link_libraries(xanim_oiio PRIVATE PkgConfig::OIIO glm::glm xanim_warnings)
# Only the one entry point is exported.
set_target_properties(xanim_oiio PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Where the loader looks (render/internal/image_module.h): relative to the program in the
# installed layout (bin/ and lib/xanim/modules/, the top-level install rules), and where the build
# puts it for the build folder's own programs.
target_compile_definitions(xanim_render PRIVATE
  XANIM_IMAGE_MODULE_PATH="$<TARGET_FILE:xanim_oiio>" XANIM_BUILD_DIR="${PROJECT_BINARY_DIR}"
  XANIM_IMAGE_MODULE_FROM_BIN="${XANIM_MODULE_FROM_BIN}")
add_dependencies(xanim_render xanim_oiio)

# Preview movies (display transform, burn-in labels, GIF through giflib, MP4 through the ffmpeg
# program). A target of its own, independent of Embree and OpenImageIO, so only the processes that
# write previews link giflib; the MP4 encoder is a child process, so no FFmpeg library is linked.
find_package(GIF 5 REQUIRED)
add_library(xanim_movie STATIC
  burn_in.cpp
  burn_in.h
  display.cpp
  display.h
  frame_rate.cpp
  frame_rate.h
  gif_encoder.cpp
  gif_encoder.h
  mp4_writer.cpp
  mp4_writer.h
  preview_writer.cpp
  preview_writer.h
)
add_library(xanim::movie ALIAS xanim_movie)
target_include_directories(xanim_movie PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(xanim_movie PUBLIC cxx_std_20)
target_link_libraries(xanim_movie PUBLIC xanim::base glm::glm PRIVATE GIF::GIF xanim_warnings)
