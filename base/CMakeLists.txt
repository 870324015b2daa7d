# xanim::base: the vocabulary every library includes, on nothing but the standard library: the
# one failure vocabulary (expected.h), JSON, markup and number text (json_text.h, markup_text.h,
# number_text.h), the line and column of an offset in a text (text_location.h), the atomic
# output-file rule every writer follows (output_file.h) and the renderer's limits, which front
# ends check before anything is rendered (limits.h), and the program's version (version.h).
add_library(xanim_base STATIC
  expected.h
  json_text.h
  limits.h
  markup_text.h
  number_text.h
  output_file.cpp output_file.h
  text_location.h
  version.cpp version.h
  ${CMAKE_CURRENT_BINARY_DIR}/build_revision.cpp
)
add_library(xanim::base ALIAS xanim_base)
target_include_directories(xanim_base PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(xanim_base PUBLIC cxx_std_20)
target_link_libraries(xanim_base PRIVATE xanim_warnings)
# The version number from project(); the git revision from a file written at every build (only
# when it changes), so that --version and the outputs never name a stale commit.
target_compile_definitions(xanim_base PRIVATE XANIM_VERSION_NUMBER="${PROJECT_VERSION}")
add_custom_target(xanim_build_revision
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_revision.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/build_revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_revision.cpp
  COMMENT "xanim: the git revision"
  VERBATIM)
add_dependencies(xanim_base xanim_build_revision)
