# The Debian package of this build, installed and used as a user would (package_test.sh says
# what it checks). It packs the build's own files (cpack), so it runs after everything is built;
# it needs dpkg-deb, lintian and the renderer.
find_program(XANIM_DPKG_DEB dpkg-deb)
if(TARGET xanim_pipeline AND XANIM_DPKG_DEB)
  add_test(NAME Package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(Package PROPERTIES LABELS "package" TIMEOUT 300)
endif()
