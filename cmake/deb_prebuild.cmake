# Run by CPack on the staged files (CPACK_PRE_BUILD_SCRIPTS, cmake/package.cmake): Debian wants the
# man page gzipped and a changelog, gzipped with no timestamp (gzip -9n).
find_program(GZIP gzip REQUIRED)
file(GLOB_RECURSE staged_man "${CPACK_TEMPORARY_INSTALL_DIRECTORY}/*/share/man/man1/xanim.1")
file(GLOB_RECURSE staged_doc LIST_DIRECTORIES true "${CPACK_TEMPORARY_INSTALL_DIRECTORY}/*/share/doc/xanim")
foreach(man IN LISTS staged_man)
  execute_process(COMMAND "${GZIP}" -9nf "${man}" COMMAND_ERROR_IS_FATAL ANY)
endforeach()
set(revision "")
if(EXISTS "${CPACK_XANIM_REVISION_FILE}")
  file(STRINGS "${CPACK_XANIM_REVISION_FILE}" line REGEX "kBuildRevision = ")
  string(REGEX REPLACE ".*= \"([^\"]*)\".*" " (git \\1)" revision "${line}")
endif()
string(TIMESTAMP date "%a, %d %b %Y %H:%M:%S +0000" UTC)  # SOURCE_DATE_EPOCH when set
foreach(doc IN LISTS staged_doc)
  if(IS_DIRECTORY "${doc}")
    file(WRITE "${doc}/changelog"
         "xanim (${CPACK_PACKAGE_VERSION}) unstable; urgency=medium\n\n"
         "  * xanim ${CPACK_PACKAGE_VERSION}${revision}; see README.md for what it does.\n\n"
         " -- ${CPACK_PACKAGE_CONTACT}  ${date}\n")
    execute_process(COMMAND "${GZIP}" -9nf "${doc}/changelog" COMMAND_ERROR_IS_FATAL ANY)
  endif()
endforeach()
