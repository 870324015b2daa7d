find_package(CLI11 REQUIRED)

# `xanim`: demo always; info, split and timeline when the .X loader is built; render when the
# renderer is built too (the sanitizer build turns the renderer off).
add_executable(xanim
  main.cpp
  exit_codes.h
  error_report.cpp error_report.h
  cli_parse.cpp cli_parse.h
  cli_docs.cpp cli_docs.h
  demo_command.cpp demo_command.h
)
target_link_libraries(xanim PRIVATE xanim::anim CLI11::CLI11 xanim_warnings)
if(TARGET xanim_xfile)
  target_sources(xanim PRIVATE animation_files.cpp animation_files.h
                               info_command.cpp info_command.h split_command.cpp split_command.h
                               merge_command.cpp merge_command.h
                               compress_command.cpp compress_command.h
                               timeline_command.cpp timeline_command.h)
  target_link_libraries(xanim PRIVATE xanim::xfile xanim::scene_file)
  target_compile_definitions(xanim PRIVATE XANIM_HAVE_XFILE=1)
endif()
if(TARGET xanim_pipeline)
  target_sources(xanim PRIVATE render_flags.cpp render_flags.h
                               progress.cpp progress.h
                               render_command.cpp render_command.h
                               farm_command.cpp farm_command.h
                               check_command.cpp check_command.h
                               gallery_command.cpp gallery_command.h)
  target_link_libraries(xanim PRIVATE xanim::pipeline xanim::page xanim::movie xanim::farm
                                      xanim::check xanim::gallery)
  target_compile_definitions(xanim PRIVATE XANIM_HAVE_RENDER=1)
endif()
