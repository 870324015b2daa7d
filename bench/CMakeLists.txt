add_executable(xanim_anim_bench advance_time_bench.cpp chapter_get_srt.cpp chapter_get_srt.h)
target_link_libraries(xanim_anim_bench PRIVATE xanim_anim benchmark::benchmark xanim_warnings)
# Compressed GetSRT against the keyframed set at the same keys (issue 28).
add_executable(xanim_compressed_srt_bench compressed_srt_bench.cpp)
target_link_libraries(xanim_compressed_srt_bench PRIVATE
  xanim_anim benchmark::benchmark glm::glm xanim_warnings)
if(XANIM_BUILD_RENDER)
  add_subdirectory(render)
endif()
if(TARGET xanim_xfile)
  add_subdirectory(xfile)
endif()
