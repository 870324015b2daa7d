# Tests of scenes/farm/. Two binaries:
#   xanim_farm_tests        the library alone (fake Slurm programs, bash, OpenEXR files; label "farm")
#   xanim_farm_slurm_tests  against a private real Slurm cluster that the tests start and stop
#                           (label "farm"; skipped with the reason when not root or when
#                           slurm-wlm, munge, slurmdbd or mariadb-server is missing)
find_package(OpenEXR REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(xanim_farm_test_util STATIC farm_test_util.cpp farm_test_util.h)
target_link_libraries(xanim_farm_test_util
  PUBLIC OpenEXR::OpenEXR xanim::test_support xanim::exr_check PRIVATE xanim_warnings)

add_executable(xanim_farm_tests
  chunks_test.cpp
  farm_job_test.cpp
  farm_status_test.cpp
  frame_state_test.cpp
  process_test.cpp
  shell_test.cpp
  slurm_test.cpp
)
target_link_libraries(xanim_farm_tests PRIVATE
  xanim::farm xanim_farm_test_util nlohmann_json::nlohmann_json GTest::gtest_main xanim_warnings)
# One label: gtest_discover_tests passes "a;b" on as two words, so only the first would stick
# (the same happens to tests/scenes/pipeline's "scenes;render").
gtest_discover_tests(xanim_farm_tests PROPERTIES LABELS "farm" DISCOVERY_TIMEOUT 60)

# One ctest test per suite (not per test case), so that a suite's tests share the time a
# cluster takes to start; the real-Slurm render needs the xanim binary.
add_executable(xanim_farm_slurm_tests
  farm_slurm_test.cpp
  slurm_behaviour_test.cpp
  slurm_cluster.cpp slurm_cluster.h
  slurm_test_main.cpp
)
target_link_libraries(xanim_farm_slurm_tests PRIVATE
  xanim::farm xanim_farm_test_util GTest::gtest xanim_warnings)
target_compile_definitions(xanim_farm_slurm_tests PRIVATE
  XANIM_BINARY="$<TARGET_FILE:xanim>" XANIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(xanim_farm_slurm_tests xanim)
foreach(suite IN ITEMS slurm_behaviour render_on_slurm)
  if(suite STREQUAL "slurm_behaviour")
    set(filter "SlurmBehaviour.*:SlurmWithoutAccounting.*")
  else()
    set(filter "FarmOnSlurm.*")
  endif()
  add_test(NAME farm.${suite} COMMAND xanim_farm_slurm_tests --gtest_filter=${filter})
  set_tests_properties(farm.${suite} PROPERTIES
    LABELS "farm"
    SKIP_REGULAR_EXPRESSION "xanim farm tests skipped: "
    TIMEOUT 300)
endforeach()
