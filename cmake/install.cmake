# `cmake --install BUILD --prefix P` (and the Debian package, cmake/package.cmake, which installs
# the same files under /usr):
#   P/bin/xanim
#   P/lib/xanim/modules/libxanim_oiio.so         the OpenImageIO module, found relative to xanim
#   P/share/xanim/scenes/<name>/                 the bundled scenes (xanim render spaceport)
#   P/share/doc/xanim/{README.md,LICENSE,copyright}
#   P/share/man/man1/xanim.1                     generated from the program's --help text
#   P/share/bash-completion/completions/xanim    generated from the program's CLI11 set-up
# The sanitizer build (no renderer) installs what it builds.
include(GNUInstallDirs)

install(TARGETS xanim RUNTIME DESTINATION ${XANIM_INSTALL_BINDIR})
if(TARGET xanim_oiio)
  install(TARGETS xanim_oiio LIBRARY DESTINATION ${XANIM_INSTALL_MODULEDIR})
endif()

# Every bundled scene but tiny, whose model is the shared corpus beside the checkout; the
# generator is a build tool.
install(DIRECTORY scenes/bundled/ DESTINATION ${XANIM_INSTALL_DATADIR}/scenes
        FILES_MATCHING PATTERN "*.json" PATTERN "*.x" PATTERN "README.md"
        PATTERN "generator" EXCLUDE PATTERN "tiny" EXCLUDE)

install(FILES README.md LICENSE cmake/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The man page and the completion, written by the built program itself (app/cli_docs.h) at build
# time, so neither can drift from --help.
set(xanim_man "${PROJECT_BINARY_DIR}/xanim.1")
set(xanim_completion "${PROJECT_BINARY_DIR}/xanim.bash-completion")
add_custom_command(OUTPUT "${xanim_man}"
  COMMAND "${CMAKE_COMMAND}" -DPROGRAM=$<TARGET_FILE:xanim> -DFLAG=--man-page
          -DOUT=${xanim_man} -P ${PROJECT_SOURCE_DIR}/cmake/run_to_file.cmake
  DEPENDS xanim ${PROJECT_SOURCE_DIR}/cmake/run_to_file.cmake
  COMMENT "xanim: the man page from --help"
  VERBATIM)
add_custom_command(OUTPUT "${xanim_completion}"
  COMMAND "${CMAKE_COMMAND}" -DPROGRAM=$<TARGET_FILE:xanim> -DFLAG=--bash-completion
          -DOUT=${xanim_completion} -P ${PROJECT_SOURCE_DIR}/cmake/run_to_file.cmake
  DEPENDS xanim ${PROJECT_SOURCE_DIR}/cmake/run_to_file.cmake
  COMMENT "xanim: the bash completion from the CLI set-up"
  VERBATIM)
add_custom_target(xanim_cli_docs ALL DEPENDS "${xanim_man}" "${xanim_completion}")
install(FILES "${xanim_man}" DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES "${xanim_completion}" DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME xanim)

include(${PROJECT_SOURCE_DIR}/cmake/package.cmake)
