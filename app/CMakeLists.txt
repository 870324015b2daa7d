find_package(CLI11 REQUIRED)

add_executable(xanim
  main.cpp
  demo_command.cpp demo_command.h
)
target_link_libraries(xanim PRIVATE xanim_anim CLI11::CLI11 xanim_warnings)
