# xanim_render_bench: one run prints timings and the ratios between design alternatives.
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
add_executable(xanim_render_bench render_bench.cpp)
target_link_libraries(xanim_render_bench PRIVATE xanim_render embree TBB::tbb xanim_warnings)
