// SPDX-License-Identifier: MIT
#include "app/timeline_command.h"

#include "app/animation_files.h"
#include "app/cli_parse.h"
#include "app/error_report.h"
#include "app/exit_codes.h"
#include "scenes/file/scene_file.h"
#include "scenes/file/scene_setup.h"
#include "scenes/file/timeline.h"
#include "scenes/playback/frame_loop.h"

#include <cstdio>
#include <fstream>
#include <iostream>

namespace xanim::app {

namespace {

void print_table(const scenes::file::Timeline& tl) {
  std::printf("%6s %9s %9s %6s  %s\n", "frame", "time_s", "global_s", "blend",
              "track: set enable weight speed position periodic");
  for (const scenes::file::FrameRecord& f : tl.frames) {
    std::printf("%6ld %9.4f %9.4f %6.3f ", f.frame, f.time_s, f.global_time_s, f.priority_blend);
    for (const scenes::file::TrackState& t : f.tracks) {
      if (!t.set) {
        std::printf(" [%zu: -]", t.track);
        continue;
      }
      std::printf(" [%zu: %s %s w%.3g s%.3g x%.4f p%.4f]", t.track,
                  t.set->empty() ? scenes::file::kUnnamedSetName : t.set->c_str(),
                  t.enable ? "on" : "off", t.weight, t.speed, t.position_s,
                  t.periodic_position_s.value_or(0.0));
    }
    for (const scenes::file::CallbackRecord& c : f.callbacks) {
      std::printf("  <%s @%.4fs>", c.label ? c.label->c_str() : c.set.c_str(), c.global_time_s);
    }
    std::printf("%s\n", f.reset_before ? "  (ResetTime)" : "");
  }
}

}  // namespace

void setup_timeline(CLI::App& app, TimelineOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "timeline", "Print the controller's state frame by frame for a scene file or a model");
  add_model_argument(sub, o.input, "input",
                     "a scene file (.json) or an .X model, or the name of a bundled scene "
                     "(spaceport, blending, priority, pingpong, sequencer, callbacks, clips)");
  sub->add_option("--frames", o.frames, "frames to print, \"A-B\" (inclusive) or \"A\"")
      ->check(CLI::Validator(
          [](std::string& s) {
            auto r = scenes::playback::parse_frame_range(s);
            return r ? std::string() : r.error().message;
          },
          "A-B"));
  sub->add_option_function<std::string>(
         "--fps", [&o](const std::string& v) { o.fps = *parse_fps(v); },
         "frames per second, a number or a fraction such as 30000/1001 (default: the scene's, "
         "else 30)")
      ->check(fps_validator());
  sub->add_option_function<std::string>(
      "--set", [&o](const std::string& v) { o.set = v; },
      "play this animation set alone on track 0, as `render --set` does (refused with a scene "
      "file that has \"tracks\"); \"(unnamed)\" selects a set without a name, as `info` prints "
      "it (default: the file's controller as loaded)");
  sub->add_option("--ticks-per-second", o.ticks_per_second,
                  "replace every animation set's ticks per second")
      ->check(positive_finite_validator());
  auto* json = sub->add_flag("--json", o.json, "print the documented JSON");
  auto* csv = sub->add_flag("--csv", o.csv, "print CSV, one row per frame and track");
  json->excludes(csv);
  sub->add_flag("--outputs", o.outputs, "include each output's mixed scale, rotation, translation");
  sub->add_option("--plot", o.plot, "also write an SVG plot of weight, speed and position");
  add_anim_option(sub, o.anim_files, o.allow_unbound);
  add_compress_option(sub, o.compress);
}

int run_timeline(const TimelineOptions& o) {
  scenes::file::SceneOverrides overrides;
  overrides.fps = o.fps;
  overrides.ticks_per_second = o.ticks_per_second;
  overrides.animation_files = anim::xfile::animation_files(o.anim_files, o.allow_unbound);
  overrides.allow_unbound = o.allow_unbound;
  if (o.frames) {
    const scenes::playback::FrameRange range =
        *scenes::playback::parse_frame_range(*o.frames);  // validated
    overrides.first_frame = range.first;
    overrides.last_frame = range.last;
  }
  // After the scene's (or the model's own) set-up, and refused with a scene that has "tracks"
  // (scene_setup.h's check_scene_overrides): the rule render follows.
  overrides.set = o.set;
  overrides.compress = o.compress;
  // A flag the scene refuses (scene_setup.h's check_scene_overrides) is a usage error.
  auto prepared = scenes::file::prepare_input(o.input, overrides);
  if (!prepared) return report_error("timeline", prepared.error());
  // One line per animation file, as render prints it, then what their binding found (unbound
  // animations, a defaulted rate, ignored frames): on stderr, so the table, JSON and CSV on
  // stdout stay as they are.
  print_animation_files(prepared->model);
  const auto& warnings = prepared->model.warnings;
  for (std::size_t i = prepared->animation_file_warnings_begin; i < warnings.size(); ++i) {
    print_warning("timeline", warnings[i].message);
  }
  auto timeline = scenes::file::record_timeline(*prepared, o.outputs);
  if (!timeline) {
    Error e = std::move(timeline).error();
    e.kind = ErrorKind::runtime;  // the scene was good: playing it failed
    return report_error("timeline", e);
  }
  if (o.plot) {
    std::ofstream svg(*o.plot, std::ios::binary);
    svg << scenes::file::timeline_svg(*timeline);
    svg.close();
    if (!svg) {
      return report_error("timeline",
                          Error("cannot write the plot", FileLocation{*o.plot}, ErrorKind::output));
    }
  }
  if (o.json) {
    std::cout << scenes::file::timeline_json(*timeline, o.outputs);
  } else if (o.csv) {
    std::cout << scenes::file::timeline_csv(*timeline);
  } else {
    print_table(*timeline);
  }
  std::cout.flush();
  if (!std::cout) {
    return report_error("timeline",
                        Error("cannot write to the standard output", ErrorKind::output));
  }
  return kExitOk;
}

}  // namespace xanim::app
