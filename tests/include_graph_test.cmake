# The include-graph check (include_graph.cmake) on tiny planted trees (cmake -P; test
# IncludeGraphCheckFails): a tree that follows its Layout table passes, and each way of breaking
# the table fails with the file, the line and the rule. Without this, a check that passes
# everything would pass IncludeGraph too.
#
#   cmake -DCHECK=<tests/include_graph.cmake> -DWORK=<scratch folder> -P tests/include_graph_test.cmake
cmake_minimum_required(VERSION 3.25)

foreach(v CHECK WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "include_graph_test: pass -D${v}=...")
  endif()
endforeach()

# The planted tree: low/ below high/ below top/; top may include high's api.h alone.
set(readme_good [=[# tiny

## Layout

| folder | owns | may include |
| --- | --- | --- |
| `low/` | the base | the standard library |
| `high/` | the middle (`internal/` is private) | low, GLM |
| `top/` | the front | high's `api` (the one header), low |

## Next
]=])

function(plant)
  file(REMOVE_RECURSE "${WORK}")
  file(WRITE "${WORK}/README.md" "${readme_good}")
  file(WRITE "${WORK}/low/a.h" "#pragma once\n#include <vector>\n")
  file(WRITE "${WORK}/low/a.cpp" "#include \"low/a.h\"\n")
  file(WRITE "${WORK}/high/api.h" "#pragma once\n#include \"low/a.h\"\n#include <glm/glm.hpp>\n")
  file(WRITE "${WORK}/high/other.h" "#pragma once\n")
  file(WRITE "${WORK}/high/internal/parts.h" "#pragma once\n")
  file(WRITE "${WORK}/high/api.cpp"
       "#include \"high/api.h\"\n#include \"high/internal/parts.h\"\n#include \"other.h\"\n")
  file(WRITE "${WORK}/top/c.h" "#pragma once\n")
  file(WRITE "${WORK}/top/c.cpp" "#include \"c.h\"\n#include \"high/api.h\"\n#include \"low/a.h\"\n")
endfunction()

set(failures "")

# Runs the check on the planted tree; `expect` is "pass" or a text the failure must contain.
function(expect_check what expect)
  execute_process(COMMAND "${CMAKE_COMMAND}" -DROOT=${WORK} -P "${CHECK}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  # CMake wraps a FATAL_ERROR's text: compare with runs of white space as one space.
  string(REGEX REPLACE "[ \t\n]+" " " all "${out}${err}")
  if(expect STREQUAL "pass")
    if(NOT rc EQUAL 0)
      set(failures "${failures}\n${what}: expected to pass, failed:\n${all}" PARENT_SCOPE)
    endif()
    return()
  endif()
  if(rc EQUAL 0)
    set(failures "${failures}\n${what}: expected to fail with \"${expect}\", passed:\n${all}"
        PARENT_SCOPE)
    return()
  endif()
  string(FIND "${all}" "${expect}" at)
  if(at EQUAL -1)
    set(failures "${failures}\n${what}: expected \"${expect}\" in:\n${all}" PARENT_SCOPE)
  endif()
endfunction()

plant()
expect_check("the planted tree" "pass")

plant()
file(APPEND "${WORK}/low/a.cpp" "\n#include \"high/api.h\"\n")
expect_check("an upward include"
             "low/a.cpp:3: #include \"high/api.h\": low/ may include: the standard library")

plant()
file(APPEND "${WORK}/top/c.cpp" "#include \"high/other.h\"\n")
expect_check("a header the row does not name"
             "top/c.cpp:4: #include \"high/other.h\": top/ may include: high's `api`")

plant()
file(APPEND "${WORK}/top/c.cpp" "#  include \"high/internal/parts.h\"\n")
expect_check("another room's internal/ header"
             "top/c.cpp:4: #include \"high/internal/parts.h\": high/internal/ is private to high/")

plant()
file(APPEND "${WORK}/high/api.cpp" "#include \"high/gone.h\"\n")
expect_check("an include of no file" "high/api.cpp:4: #include \"high/gone.h\": names no file")

plant()
file(WRITE "${WORK}/stray/d.cpp" "int d;\n")
expect_check("a source in no room" "stray/d.cpp: belongs to no room of the Layout table")

plant()
string(REPLACE "| low, GLM |" "| low, top |" readme "${readme_good}")
file(WRITE "${WORK}/README.md" "${readme}")
expect_check("a row naming a room below it" "names top, which is not above it in the table")

plant()
string(REPLACE "high's `api`" "high's `missing`" readme "${readme_good}")
file(WRITE "${WORK}/README.md" "${readme}")
expect_check("a row naming a header that does not exist" "there is no high/missing.h")

plant()
string(REPLACE "## Layout" "## Rooms" readme "${readme_good}")
file(WRITE "${WORK}/README.md" "${readme}")
expect_check("a README without the table" "has no \"## Layout\" section")

file(REMOVE_RECURSE "${WORK}")
if(failures)
  message(FATAL_ERROR "include_graph_test:${failures}")
endif()
message("include_graph_test: the check passes the planted tree and fails each of 8 bad ones")
