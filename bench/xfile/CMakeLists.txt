# .X loading speed: xanim against Assimp (a benchmark-only dependency, Debian libassimp-dev).
# Without Assimp the bench is still built and says so when run, so the build never depends on it.
find_package(assimp CONFIG QUIET)

add_executable(xanim_xfile_bench xfile_load_bench.cpp)
target_link_libraries(xanim_xfile_bench PRIVATE xanim_xfile xanim_warnings)
# The shared corpus lives beside the repository (never copied into it).
target_compile_definitions(xanim_xfile_bench PRIVATE
  XANIM_XFILE_BENCH_CORPUS="${PROJECT_SOURCE_DIR}/../shared/xfiles")
if(TARGET assimp::assimp)
  message(STATUS "xanim: xanim_xfile_bench compares against Assimp ${assimp_VERSION}")
  target_link_libraries(xanim_xfile_bench PRIVATE assimp::assimp)
  target_compile_definitions(xanim_xfile_bench PRIVATE XANIM_BENCH_HAVE_ASSIMP=1)
else()
  message(STATUS "xanim: Assimp not found (libassimp-dev); xanim_xfile_bench will only say so")
  target_compile_definitions(xanim_xfile_bench PRIVATE XANIM_BENCH_HAVE_ASSIMP=0)
endif()

# What compression does to the corpus's sets (issue 28): bytes, ratio and world error per set.
add_executable(xanim_compress_report compress_report.cpp)
target_link_libraries(xanim_compress_report PRIVATE xanim_xfile xanim_warnings)
target_compile_definitions(xanim_compress_report PRIVATE
  XANIM_XFILE_BENCH_CORPUS="${PROJECT_SOURCE_DIR}/../shared/xfiles")
