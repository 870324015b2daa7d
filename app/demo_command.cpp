// SPDX-License-Identifier: MIT
#include "app/demo_command.h"

#include "anim/controller.h"
#include "anim/keyframed_set.h"
#include "app/error_report.h"

#include <cstdio>
#include <string>
#include <vector>

namespace xanim::app {

namespace {

struct Printer final : anim::CallbackHandler {
  std::vector<std::string> fired;
  void handle_callback(const anim::CallbackEvent& e) override {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s@%.3fs", static_cast<const char*>(e.payload),
                  e.global_time_s);
    fired.emplace_back(buf);
  }
};

}  // namespace

void setup_demo(CLI::App& app, DemoOptions& options) {
  CLI::App* demo = app.add_subcommand(
      "demo", "Play the chapter's bouncing ball (a built-in set) and print each frame");
  demo->add_option("--fps", options.fps, "Frames per second")
      ->check(CLI::Range(0.001, 1000.0))
      ->capture_default_str();
  demo->add_option("--duration", options.duration_s, "Seconds to play")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
}

int run_demo(const DemoOptions& options) {
  using namespace anim;
  // The chapter's figure 9.6 ball (10.2), 30 ticks per second, looping, with two sound cues.
  static const char kBounce[] = "bounce";
  static const char kLand[] = "land";
  const CallbackKey cues[] = {{6.0 * 30, const_cast<char*>(kBounce)},
                              {10.0 * 30, const_cast<char*>(kLand)}};
  auto created = KeyframedAnimationSet::create("BallRoll", 30.0, Playback::loop, 1, cues);
  if (!created) {
    // The set above is the program's own: failing to make it is a bug, not bad input.
    Error e = std::move(created).error();
    e.kind = ErrorKind::runtime;
    return report_error("demo", e);
  }
  auto set = std::move(*created);
  const VectorKey keys[] = {{0.0, Vec3(0, 0, 0)},
                            {6.0 * 30, Vec3(40, 0, 0)},
                            {10.0 * 30, Vec3(50, 20, 0)},
                            {20.0 * 30, Vec3(100, 0, 0)}};
  set->register_animation_srt_keys("Ball_Frame", {}, {}, keys);

  auto controller = std::move(*AnimationController::create({1, 1, 1, 4}));
  Vec3 position(0.0);
  controller->register_output("Ball_Frame", {nullptr, nullptr, nullptr, &position});
  controller->register_animation_set(set);
  controller->set_track_animation_set(0, set);
  controller->set_track_enable(0, true);
  // Half speed from 4 s to 6 s, then back: the sequencer at work.
  controller->key_track_speed(0, 0.5, 4.0, 0.0, Transition::linear);
  controller->key_track_speed(0, 1.0, 6.0, 2.0, Transition::ease_in_ease_out);

  std::printf(
      "xanim demo: set '%s', period %.1f s, looping; speed 0.5 at 4 s, eased back to 1 "
      "over 6-8 s\n",
      std::string(set->name()).c_str(), set->period_s());
  std::printf("%5s %8s %8s %8s %9s %9s %9s  %s\n", "frame", "time_s", "global", "speed", "track_s",
              "periodic", "x, y", "callbacks");
  const auto frames = static_cast<long>(options.duration_s * options.fps) + 1;
  double previous_s = 0.0;
  for (long k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / options.fps;
    Printer printer;
    controller->advance_time(t - previous_s, &printer);
    previous_s = t;
    TrackDesc desc;
    controller->get_track_desc(0, &desc);
    std::string fired;
    for (const auto& f : printer.fired) fired += f + " ";
    std::printf("%5ld %8.3f %8.3f %8.3f %9.3f %9.3f %4.1f,%4.1f  %s\n", k, t, controller->time_s(),
                desc.speed, desc.position_s, set->periodic_position_s(desc.position_s), position.x,
                position.y, fired.c_str());
  }
  return 0;
}

}  // namespace xanim::app
