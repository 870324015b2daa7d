# ctest's TestCorpus.FoundWhereConfigured (tests/support/CMakeLists.txt): the shared .X corpus
# is where, and as, the build was configured. A corpus that has gone since would let its tests
# skip where they were meant to run (they fail instead, corpus.h, and so does this); one that
# has appeared since means the build was configured without it (the configure step decides, for
# instance, whether docs/ writes the tiny scene's page).
#   cmake -DCORPUS_DIR=<folder> -DCORPUS_FOUND=0|1 -P corpus_check.cmake
if(IS_DIRECTORY "${CORPUS_DIR}")
  set(present 1)
else()
  set(present 0)
endif()
if(CORPUS_FOUND AND NOT present)
  message(FATAL_ERROR "the shared .X corpus was at ${CORPUS_DIR} when the build was configured "
                      "and is gone: its tests fail rather than skip; restore it, or configure "
                      "again to skip them")
elseif(present AND NOT CORPUS_FOUND)
  message(FATAL_ERROR "the shared .X corpus has appeared at ${CORPUS_DIR} since the build was "
                      "configured without it: configure again")
elseif(present)
  file(GLOB_RECURSE files LIST_DIRECTORIES false "${CORPUS_DIR}/*")
  list(LENGTH files count)
  message(STATUS "the shared .X corpus is at ${CORPUS_DIR} (${count} files), as configured")
else()
  message(STATUS "no shared .X corpus at ${CORPUS_DIR}, as configured: its tests skip")
endif()
