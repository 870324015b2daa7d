# The .X loader under libFuzzer, and the replay of every crash it found; the same for compressed
# animation buffers (compressed_set_fuzz_target.cpp, below each .X part).
#
# - xanim_xfile_fuzz_replay (g++, the main build): runs inputs through the fuzz target's contract
#   checks without libFuzzer. Test `xfile_fuzz_regressions` replays regressions/ with it, so the
#   regressions are checked wherever the project builds (and under ASan/UBSan with
#   XANIM_SANITIZE=ON); `xfile_fuzz_seeds_load` checks that every seed still loads.
# - xanim_xfile_fuzzer (clang++, custom commands): libFuzzer needs clang, the project builds with
#   g++, so the target and the anim/ + anim/xfile/ sources are compiled again by clang++ with
#   -fsanitize=fuzzer,address,undefined into this build directory, leaving the g++ build alone.
#   Test `xfile_fuzz` (label `fuzz`) fuzzes for XANIM_FUZZ_SECONDS; `xfile_fuzz_regressions_asan`
#   replays regressions/ through the clang/ASan/UBSan binary. Without a clang++ that can link
#   libFuzzer both are reported as skipped (a configure warning and a skipped test), never dropped.
#
# A crash the fuzzer finds lands in <build>/tests/anim/xfile/fuzz/artifacts/; minimise it
# (xanim_xfile_fuzzer -minimize_crash=1 -runs=10000 <file>) and commit it to regressions/.
# The clang compile needs these targets' include paths; imported targets are directory-scoped, so
# find them here rather than rely on where the libraries found them.
find_package(ZLIB REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
include(GoogleTest)

set(XANIM_FUZZ_SECONDS 20 CACHE STRING "Seconds the xfile_fuzz test fuzzes the .X loader")
set(XANIM_FUZZ_CXX "" CACHE FILEPATH "clang++ used for the libFuzzer target (empty: search)")

set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(regressions_dir ${fuzz_dir}/regressions)
set(fixtures_dir ${PROJECT_SOURCE_DIR}/tests/anim/xfile/fixtures)
set(seeds_dir ${CMAKE_CURRENT_BINARY_DIR}/seeds)

# --- g++ side: seeds, replay ----------------------------------------------------------------------

add_executable(xanim_xfile_fuzz_seeds make_seeds.cpp)
target_link_libraries(xanim_xfile_fuzz_seeds PRIVATE xanim::test_support_xfile xanim_warnings)
target_compile_features(xanim_xfile_fuzz_seeds PRIVATE cxx_std_20)
add_custom_command(
  OUTPUT ${seeds_dir}/.stamp
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${seeds_dir}
  COMMAND xanim_xfile_fuzz_seeds ${seeds_dir}
  COMMAND ${CMAKE_COMMAND} -E touch ${seeds_dir}/.stamp
  DEPENDS xanim_xfile_fuzz_seeds
  COMMENT "Writing the .X fuzz seed corpus"
  VERBATIM)
add_custom_target(xanim_xfile_fuzz_seed_corpus ALL DEPENDS ${seeds_dir}/.stamp)

add_executable(xanim_xfile_fuzz_replay replay_main.cpp xfile_fuzz_target.cpp)
target_link_libraries(xanim_xfile_fuzz_replay PRIVATE xanim_xfile xanim_warnings)

add_test(NAME xfile_fuzz_regressions COMMAND xanim_xfile_fuzz_replay ${regressions_dir})
set_tests_properties(xfile_fuzz_regressions PROPERTIES LABELS "anim;fuzz-regression" TIMEOUT 300)

# The seeds are only worth mutating while they load: a loader change that rejects one fails here.
# (.stamp is skipped by the driver's --must-load, being no .X file.)
add_test(NAME xfile_fuzz_seeds_load
         COMMAND xanim_xfile_fuzz_replay --must-load ${seeds_dir} ${fixtures_dir})
set_tests_properties(xfile_fuzz_seeds_load PROPERTIES LABELS "anim;fuzz-regression" TIMEOUT 120)

# Compressed animation buffers (create_compressed_set, issue 28), the same way: seeds written at
# build time from seeded random clips, replayed with the committed regressions by g++ here and
# fuzzed by the clang binary below (test `compressed_fuzz`, XANIM_COMPRESSED_FUZZ_SECONDS).
set(compressed_regressions_dir ${fuzz_dir}/compressed-regressions)
set(compressed_seeds_dir ${CMAKE_CURRENT_BINARY_DIR}/compressed-seeds)
add_executable(xanim_compressed_fuzz_seeds make_compressed_seeds.cpp)
target_link_libraries(xanim_compressed_fuzz_seeds PRIVATE xanim_anim xanim_warnings)
add_custom_command(
  OUTPUT ${compressed_seeds_dir}/.stamp
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${compressed_seeds_dir}
  COMMAND xanim_compressed_fuzz_seeds ${compressed_seeds_dir}
  COMMAND ${CMAKE_COMMAND} -E touch ${compressed_seeds_dir}/.stamp
  DEPENDS xanim_compressed_fuzz_seeds
  COMMENT "Writing the compressed-buffer fuzz seeds"
  VERBATIM)
add_custom_target(xanim_compressed_fuzz_seed_corpus ALL DEPENDS ${compressed_seeds_dir}/.stamp)
add_executable(xanim_compressed_fuzz_replay replay_main.cpp compressed_set_fuzz_target.cpp)
target_link_libraries(xanim_compressed_fuzz_replay PRIVATE xanim_xfile xanim_warnings)
add_test(NAME compressed_fuzz_regressions
         COMMAND xanim_compressed_fuzz_replay ${compressed_regressions_dir} ${compressed_seeds_dir})
set_tests_properties(compressed_fuzz_regressions PROPERTIES LABELS "anim;fuzz-regression"
                     TIMEOUT 120)

# --- clang side: the libFuzzer binary -------------------------------------------------------------

if(NOT XANIM_FUZZ_CXX)
  find_program(XANIM_FUZZ_CXX_FOUND NAMES clang++-14 clang++)
  set(fuzz_cxx ${XANIM_FUZZ_CXX_FOUND})
else()
  set(fuzz_cxx ${XANIM_FUZZ_CXX})
endif()

# Can this clang++ link a libFuzzer + ASan + UBSan program? (Debian: clang-14 and
# libclang-rt-14-dev.) Probed once per compiler; the result is cached.
set(fuzz_ok FALSE)
set(fuzz_why "no clang++ found (install clang-14 and libclang-rt-14-dev)")
if(fuzz_cxx)
  if(NOT DEFINED XANIM_FUZZ_PROBE_RESULT OR NOT XANIM_FUZZ_PROBE_CXX STREQUAL fuzz_cxx)
    set(probe_dir ${CMAKE_CURRENT_BINARY_DIR}/probe)
    file(MAKE_DIRECTORY ${probe_dir})
    file(WRITE ${probe_dir}/probe.cpp
         "#include <cstddef>\n#include <cstdint>\n"
         "extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
    execute_process(
      COMMAND ${fuzz_cxx} -std=c++20 -fsanitize=fuzzer,address,undefined ${probe_dir}/probe.cpp
              -o ${probe_dir}/probe
      RESULT_VARIABLE probe_rc OUTPUT_VARIABLE probe_out ERROR_VARIABLE probe_out)
    set(XANIM_FUZZ_PROBE_CXX ${fuzz_cxx} CACHE INTERNAL "")
    if(probe_rc EQUAL 0)
      set(XANIM_FUZZ_PROBE_RESULT TRUE CACHE INTERNAL "")
    else()
      set(XANIM_FUZZ_PROBE_RESULT FALSE CACHE INTERNAL "")
      string(STRIP "${probe_out}" probe_out)
      set(XANIM_FUZZ_PROBE_OUTPUT "${probe_out}" CACHE INTERNAL "")
    endif()
  endif()
  if(XANIM_FUZZ_PROBE_RESULT)
    set(fuzz_ok TRUE)
  else()
    set(fuzz_why "${fuzz_cxx} cannot link -fsanitize=fuzzer,address,undefined "
                 "(Debian: clang-14 and libclang-rt-14-dev): ${XANIM_FUZZ_PROBE_OUTPUT}")
  endif()
endif()

if(NOT fuzz_ok)
  string(JOIN "" fuzz_why ${fuzz_why})
  message(WARNING "xanim: the .X loader fuzz tests are SKIPPED: ${fuzz_why}")
  foreach(t xfile_fuzz xfile_fuzz_regressions_asan compressed_fuzz)
    add_test(NAME ${t} COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: ${fuzz_why}")
    set_tests_properties(${t} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  endforeach()
  set_tests_properties(xfile_fuzz compressed_fuzz PROPERTIES LABELS "fuzz")
  set_tests_properties(xfile_fuzz_regressions_asan PROPERTIES LABELS "anim;fuzz-regression")
  return()
endif()
message(STATUS "xanim: .X loader fuzzer built with ${fuzz_cxx}; xfile_fuzz runs ${XANIM_FUZZ_SECONDS} s")

# Every .cpp of the libraries the loader lives in (and base/, below them), so a source added there
# is fuzzed too.
set(fuzz_sources ${fuzz_dir}/xfile_fuzz_target.cpp)
foreach(lib xanim_base xanim_anim xanim_xfile)
  get_target_property(lib_dir ${lib} SOURCE_DIR)
  get_target_property(lib_sources ${lib} SOURCES)
  foreach(s IN LISTS lib_sources)
    # base's version (a definition and a file generated at build time) is not the loader's: the
    # loader never names it, and the fuzzer's objects must not wait for the generated file.
    if(s MATCHES "(version|build_revision)\\.cpp$")
      continue()
    endif()
    if(s MATCHES "\\.cpp$")
      if(NOT IS_ABSOLUTE ${s})
        set(s ${lib_dir}/${s})
      endif()
      list(APPEND fuzz_sources ${s})
    endif()
  endforeach()
endforeach()

# Header search paths and definitions the g++ build gets from these imported targets.
set(fuzz_includes)
set(fuzz_defines)
foreach(dep glm::glm ZLIB::ZLIB nlohmann_json::nlohmann_json)
  set(inc "$<TARGET_PROPERTY:${dep},INTERFACE_INCLUDE_DIRECTORIES>")
  set(def "$<TARGET_PROPERTY:${dep},INTERFACE_COMPILE_DEFINITIONS>")
  list(APPEND fuzz_includes "$<$<BOOL:${inc}>:-I$<JOIN:${inc},$<SEMICOLON>-I>>")
  list(APPEND fuzz_defines "$<$<BOOL:${def}>:-D$<JOIN:${def},$<SEMICOLON>-D>>")
endforeach()

# -O1 -g: fast enough to fuzz, still readable stacks. -ffp-contract=off as in the main build.
set(fuzz_cflags -std=c++20 -O1 -g -fno-omit-frame-pointer -ffp-contract=off
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -I${PROJECT_SOURCE_DIR} ${fuzz_includes} ${fuzz_defines})

# The custom commands below write into these folders; Ninja creates an output's folder itself,
# Make does not.
set(fuzz_objects_dir ${CMAKE_CURRENT_BINARY_DIR}/clang-objects)
file(MAKE_DIRECTORY ${fuzz_objects_dir} ${CMAKE_CURRENT_BINARY_DIR}/bin)

set(fuzz_objects)
foreach(src IN LISTS fuzz_sources)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${src})
  string(REPLACE "/" "_" obj_name ${rel})
  set(obj ${fuzz_objects_dir}/${obj_name}.o)
  add_custom_command(
    OUTPUT ${obj}
    COMMAND ${fuzz_cxx} ${fuzz_cflags} -MD -MF ${obj}.d -c ${src} -o ${obj}
    DEPENDS ${src}
    DEPFILE ${obj}.d
    COMMENT "clang++ (libFuzzer) ${rel}"
    COMMAND_EXPAND_LISTS VERBATIM)
  list(APPEND fuzz_objects ${obj})
endforeach()

set(fuzzer ${CMAKE_CURRENT_BINARY_DIR}/bin/xanim_xfile_fuzzer)
add_custom_command(
  OUTPUT ${fuzzer}
  COMMAND ${fuzz_cxx} -fsanitize=fuzzer,address,undefined ${fuzz_objects} ${ZLIB_LIBRARIES}
          -o ${fuzzer}
  DEPENDS ${fuzz_objects}
  COMMENT "Linking the .X loader fuzzer"
  VERBATIM)
add_custom_target(xanim_xfile_fuzzer ALL DEPENDS ${fuzzer})

# The fuzzer writes what it learns to corpus/ (kept between runs, so each run starts where the
# last one stopped) and crashes to artifacts/; seeds, fixtures and regressions are read only.
set(work_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
file(MAKE_DIRECTORY ${work_corpus} ${artifacts})
add_test(NAME xfile_fuzz
         COMMAND ${fuzzer} -max_total_time=${XANIM_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10
                 -dict=${fuzz_dir}/xfile.dict -artifact_prefix=${artifacts}/
                 -print_final_stats=1 ${work_corpus} ${seeds_dir} ${fixtures_dir}
                 ${regressions_dir})
math(EXPR fuzz_timeout "${XANIM_FUZZ_SECONDS} + 120")
set_tests_properties(xfile_fuzz PROPERTIES LABELS "fuzz" TIMEOUT ${fuzz_timeout})

# -runs=0: execute every input of the folder once, mutate nothing.
add_test(NAME xfile_fuzz_regressions_asan
         COMMAND ${fuzzer} -runs=0 -rss_limit_mb=2048 -timeout=10 ${regressions_dir})
set_tests_properties(xfile_fuzz_regressions_asan PROPERTIES LABELS "anim;fuzz-regression"
                     TIMEOUT 300)

# The compressed-buffer fuzzer: its own target, linked with the same library objects (the .X
# target's object left out).
set(XANIM_COMPRESSED_FUZZ_SECONDS 10 CACHE STRING
    "Seconds the compressed_fuzz test fuzzes create_compressed_set")
set(compressed_target_obj ${fuzz_objects_dir}/compressed_set_fuzz_target.o)
add_custom_command(
  OUTPUT ${compressed_target_obj}
  COMMAND ${fuzz_cxx} ${fuzz_cflags} -MD -MF ${compressed_target_obj}.d
          -c ${fuzz_dir}/compressed_set_fuzz_target.cpp -o ${compressed_target_obj}
  DEPENDS ${fuzz_dir}/compressed_set_fuzz_target.cpp
  DEPFILE ${compressed_target_obj}.d
  COMMENT "clang++ (libFuzzer) compressed_set_fuzz_target.cpp"
  COMMAND_EXPAND_LISTS VERBATIM)
set(library_objects ${fuzz_objects})
list(REMOVE_AT library_objects 0)  # xfile_fuzz_target.cpp's
set(compressed_fuzzer ${CMAKE_CURRENT_BINARY_DIR}/bin/xanim_compressed_fuzzer)
add_custom_command(
  OUTPUT ${compressed_fuzzer}
  COMMAND ${fuzz_cxx} -fsanitize=fuzzer,address,undefined ${compressed_target_obj}
          ${library_objects} ${ZLIB_LIBRARIES} -o ${compressed_fuzzer}
  DEPENDS ${compressed_target_obj} ${library_objects}
  COMMENT "Linking the compressed-buffer fuzzer"
  VERBATIM)
add_custom_target(xanim_compressed_fuzzer ALL DEPENDS ${compressed_fuzzer})
set(compressed_work_corpus ${CMAKE_CURRENT_BINARY_DIR}/compressed-corpus)
file(MAKE_DIRECTORY ${compressed_work_corpus})
add_test(NAME compressed_fuzz
         COMMAND ${compressed_fuzzer} -max_total_time=${XANIM_COMPRESSED_FUZZ_SECONDS}
                 -rss_limit_mb=2048 -timeout=10 -max_len=8192 -artifact_prefix=${artifacts}/
                 -print_final_stats=1 ${compressed_work_corpus} ${compressed_seeds_dir}
                 ${compressed_regressions_dir})
math(EXPR compressed_fuzz_timeout "${XANIM_COMPRESSED_FUZZ_SECONDS} + 120")
set_tests_properties(compressed_fuzz PROPERTIES LABELS "fuzz" TIMEOUT ${compressed_fuzz_timeout})
