# Contact sheets of rendered frames (a labelled PNG grid, scenes/contact_sheet.h). Needs
# OpenImageIO (pkg-config: its CMake config is broken on Debian 12, see render/CMakeLists.txt).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO IMPORTED_TARGET OpenImageIO)
if(OIIO_FOUND)
  add_library(xanim_contact_sheet
    ${CMAKE_CURRENT_LIST_DIR}/contact_sheet.cpp ${CMAKE_CURRENT_LIST_DIR}/contact_sheet.h)
  target_link_libraries(xanim_contact_sheet PUBLIC xanim_anim PRIVATE PkgConfig::OIIO
                        xanim_warnings)
endif()
