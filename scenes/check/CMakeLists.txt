# xanim::check: image checks against references, as `xanim check` and the golden-image tests
# run them: OIIO-style comparison per frame (render/image_compare.h), the controller state
# against a reference timeline, the HTML report, JUnit XML and the references' settings
# (check.json, CHECK-JSON.md), written by the atomic rule of base/output_file.h; and the check as
# a whole (check_run.h: a command job of xanim::pipeline rendered, compared or made the
# references).
find_package(nlohmann_json REQUIRED)
add_library(xanim_check STATIC
  check_json.cpp check_json.h
  check_run.cpp check_run.h
  frame_check.cpp frame_check.h
  junit.cpp junit.h
  report.cpp report.h
  state_compare.cpp state_compare.h
)
add_library(xanim::check ALIAS xanim_check)
target_link_libraries(xanim_check
  PUBLIC xanim::base xanim::render xanim::pipeline
  PRIVATE xanim::movie xanim::playback xanim::scene_file nlohmann_json::nlohmann_json xanim_warnings)
