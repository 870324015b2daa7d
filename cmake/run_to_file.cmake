# Runs PROGRAM FLAG and writes its standard output to OUT (the build's man page and completion,
# cmake/install.cmake); a failing program fails the build instead of leaving a partial file.
execute_process(COMMAND "${PROGRAM}" "${FLAG}" OUTPUT_FILE "${OUT}.tmp" RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  file(REMOVE "${OUT}.tmp")
  message(FATAL_ERROR "${PROGRAM} ${FLAG} failed: ${status}")
endif()
file(RENAME "${OUT}.tmp" "${OUT}")
