# xanim: an offline renderer for D3DX9-style animation sequences.
cmake_minimum_required(VERSION 3.25)
project(xanim VERSION 0.1.0 LANGUAGES CXX)

option(XANIM_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(XANIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(XANIM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(XANIM_BUILD_BENCH "Build the benchmarks" ON)
option(XANIM_BUILD_RENDER "Build the Embree renderer and everything that needs it" ON)
option(XANIM_BUILD_XFILE "Build the .X file loader and everything that needs it" ON)

message(STATUS "xanim: WERROR=${XANIM_WERROR} SANITIZE=${XANIM_SANITIZE} TESTS=${XANIM_BUILD_TESTS} "
               "BENCH=${XANIM_BUILD_BENCH} RENDER=${XANIM_BUILD_RENDER} XFILE=${XANIM_BUILD_XFILE}")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings are an INTERFACE target linked PRIVATE to each of our targets, so third-party
# headers and targets are never compiled with our flags.
add_library(xanim_warnings INTERFACE)
target_compile_options(xanim_warnings INTERFACE -Wall -Wextra -Wshadow)
if(XANIM_WERROR)
  target_compile_options(xanim_warnings INTERFACE -Werror)
endif()
# Results must not depend on the optimiser's choice to fuse multiply-adds (SEMANTICS 4.2 compares
# runs that cut time differently; golden images compare across builds).
add_compile_options(-ffp-contract=off)

if(XANIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The installed layout (cmake/install.cmake): P/bin/xanim, its OpenImageIO module in
# P/lib/xanim/modules/ and the bundled scenes in P/share/xanim/scenes/. The program finds both
# relative to itself, so a prefix can be moved and a package needs no path of the build machine.
# (The module is one folder deeper than lib/xanim/ because CPack gives a package with a shared
# object directly in a folder of /usr/lib ldconfig maintainer scripts, which a module loaded by
# path never needs, lintian flags, and a chroot without a shell cannot run.)
set(XANIM_INSTALL_BINDIR bin)
set(XANIM_INSTALL_MODULEDIR lib/xanim/modules)
set(XANIM_INSTALL_DATADIR share/xanim)
file(RELATIVE_PATH XANIM_MODULE_FROM_BIN "/p/${XANIM_INSTALL_BINDIR}" "/p/${XANIM_INSTALL_MODULEDIR}")
file(RELATIVE_PATH XANIM_DATA_FROM_BIN "/p/${XANIM_INSTALL_BINDIR}" "/p/${XANIM_INSTALL_DATADIR}")

find_package(glm REQUIRED)
find_package(Threads REQUIRED)

# base (vocabulary) <- anim (+ anim/xfile) and render <- scenes/{file,pipeline,bundled} <- app.
add_subdirectory(base)
add_subdirectory(anim)
if(XANIM_BUILD_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(scenes)
add_subdirectory(app)
add_subdirectory(docs)
# `cmake --install`, and the Debian package of the same files (`cpack -G DEB`).
include(cmake/install.cmake)

if(XANIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(XANIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
