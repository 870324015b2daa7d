# xanim_render_bench: one run prints timings and the ratios between design alternatives.
# Both benches build their spheres with the tests' tests/support/uv_sphere.h: header-only and
# std + GLM only, so a bench includes it without linking any test code.
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
add_executable(xanim_render_bench render_bench.cpp)
target_link_libraries(xanim_render_bench PRIVATE xanim_render embree TBB::tbb xanim_warnings)

# xanim_pipeline_bench: the `xanim render` production path (scenes/pipeline/render_job.h) against the
# targets of the render issue: throughput vs bare Embree, scene update, thread scaling, end to end.
if(TARGET xanim_pipeline)
  add_executable(xanim_pipeline_bench pipeline_bench.cpp)
  target_link_libraries(xanim_pipeline_bench PRIVATE
    xanim::pipeline embree TBB::tbb xanim_warnings)
  # Case 6 times the real CLI process, and finds tiny.x beside the source tree.
  if(TARGET xanim)
    target_compile_definitions(xanim_pipeline_bench PRIVATE
      XANIM_CLI_PATH="$<TARGET_FILE:xanim>" XANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(xanim_pipeline_bench xanim)
  else()
    target_compile_definitions(xanim_pipeline_bench PRIVATE
      XANIM_CLI_PATH="" XANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()

# xanim_quality_bench (issue 25): error against converged references per sampler and sample
# count, and the time to reach the old default's error. References are cached in the build folder.
if(TARGET xanim_pipeline)
  add_executable(xanim_quality_bench quality_bench.cpp)
  target_link_libraries(xanim_quality_bench PRIVATE xanim::pipeline xanim_warnings)
  target_compile_definitions(xanim_quality_bench PRIVATE
    XANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" XANIM_BENCH_CACHE_DIR="${CMAKE_BINARY_DIR}/bench-cache")
  # --golden measures the golden frames: their list is the golden test's.
  if(TARGET xanim_test_support)
    target_sources(xanim_quality_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/golden/golden_cases.cpp)
    target_link_libraries(xanim_quality_bench PRIVATE xanim::test_support)
    target_compile_definitions(xanim_quality_bench PRIVATE XANIM_QUALITY_GOLDEN=1)
  endif()
endif()
