# The test suites mirror the source tree: tests/<folder>/ tests <folder>/.
add_subdirectory(support)  # shared helpers (tests/support/CMakeLists.txt)
add_subdirectory(base)
add_subdirectory(anim)
if(XANIM_BUILD_XFILE)
  add_subdirectory(anim/xfile)
  add_subdirectory(anim/xfile/fuzz)
endif()
if(XANIM_BUILD_RENDER)
  add_subdirectory(render)
endif()
if(XANIM_BUILD_XFILE)
  add_subdirectory(scenes)
endif()
add_subdirectory(app)
add_subdirectory(golden)
add_subdirectory(package)  # the Debian package, installed and used (tests/package/)

# The include graph against the README's Layout table, the one list of what each folder may
# include (include_graph.cmake's header says how the table is read); and the check itself on
# planted trees that break the table, so a check that passes everything fails here.
add_test(NAME IncludeGraph
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/include_graph.cmake)
add_test(NAME IncludeGraphCheckFails
         COMMAND ${CMAKE_COMMAND} -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/include_graph.cmake
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/include_graph_trees
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/include_graph_test.cmake)
set_tests_properties(IncludeGraph IncludeGraphCheckFails PROPERTIES LABELS "layout")
