# The Debian package (`cpack -G DEB` in the build folder, or scripts/package.sh BUILD):
# xanim_<version>_amd64.deb with the install rules' files under /usr. The version is the
# project()'s, the one `xanim --version` prints; the runtime libraries come from dpkg-shlibdeps
# (Embree, TBB, OpenEXR, OpenImageIO, giflib, zlib, libstdc++); ffmpeg, which writes the MP4
# previews, is a dependency; Slurm (farm) and Chromium (the tests' page checks, viewing pages)
# are suggestions.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME xanim)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_VENDOR "The xanim authors")
set(CPACK_PACKAGE_CONTACT "xanim maintainers <xanim@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "offline renderer for DirectX .X animation files")
set(CPACK_PACKAGE_DESCRIPTION
    "xanim plays DirectX .X animation files through a re-implementation of\n"
    "the D3DX9 animation system (keyframed sets, the mixer, priority\n"
    "blending, the sequencer and callback keys), ray-traces each frame with\n"
    "Embree and writes OpenEXR sequences, preview movies, contact sheets and\n"
    "behaviour pages. xanim check compares renders and the controller's\n"
    "state with references for visual regression tests in CI (an HTML\n"
    "report, JUnit XML), and xanim farm renders a shot in chunks on Slurm.")
string(REPLACE ";" "" CPACK_PACKAGE_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # xanim_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "ffmpeg")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "slurm-client, chromium")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_COMPRESSION_TYPE xz)
# What Debian policy asks of the staged files before they are packed: the man page and the
# changelog gzipped (cmake/deb_prebuild.cmake).
set(CPACK_PRE_BUILD_SCRIPTS "${PROJECT_SOURCE_DIR}/cmake/deb_prebuild.cmake")
set(CPACK_XANIM_REVISION_FILE "${PROJECT_BINARY_DIR}/base/build_revision.cpp")
set(CPACK_PACKAGE_DIRECTORY "${PROJECT_BINARY_DIR}")  # its staging folder, wherever cpack runs
set(CPACK_OUTPUT_FILE_PREFIX "${PROJECT_BINARY_DIR}/package")
include(CPack)
