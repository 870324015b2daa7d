// SPDX-License-Identifier: MIT
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scenes/file/scene_compress.h"

namespace xanim::app {

// `xanim timeline SCENE|MODEL [--set NAME] [--frames A-B] [--fps N] [--json | --csv] [--outputs]
// [--plot F.svg]`: the frame-by-frame state of the controller (SCENE-AND-TIMELINE.md). A file
// ending in .json is a scene file; anything else is a model played with its own controller, or
// with --set that set alone on track 0 (what `render --set` plays; the default range is then
// one period of that set). Without --json or --csv it prints a table for people.
struct TimelineOptions {
  std::string input;
  std::optional<std::string> frames;  // "A-B" or "A"
  std::optional<double> fps;
  std::optional<double> ticks_per_second;
  // --set: this set played alone on track 0 after the set-up (scenes::file::select_set; "(unnamed)"
  // as info prints an unnamed set). Refused with a scene file that has "tracks" (the rule of
  // render: scenes/file/scene_setup.h's check_scene_overrides).
  std::optional<std::string> set;
  bool json = false;
  bool csv = false;
  bool outputs = false;
  std::optional<std::string> plot;      // an SVG file to write
  std::vector<std::string> anim_files;  // --anim, after the scene file's animation_files
  bool allow_unbound = false;           // --allow-unbound
  // --compress SET=LOSSINESS (scenes/file/scene_compress.h), over the scene's "compress".
  std::vector<scenes::file::CompressRequest> compress;
};

void setup_timeline(CLI::App& app, TimelineOptions& options);
int run_timeline(const TimelineOptions& options);  // an exit code (app/exit_codes.h)

}  // namespace xanim::app
