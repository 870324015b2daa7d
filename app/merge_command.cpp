// SPDX-License-Identifier: MIT
#include "app/merge_command.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "anim/xfile/animation_files.h"
#include "anim/xfile/loader.h"
#include "app/cli_parse.h"
#include "app/error_report.h"
#include "app/exit_codes.h"

namespace xanim::app {
namespace {

using namespace anim::xfile;

struct FileTicks {
  std::string file;
  double ticks_per_second = 0;
};

// FILE=T with T a finite number > 0. The last '=' splits, so a file name may contain one.
std::optional<FileTicks> parse_file_ticks(const std::string& text, std::string* why) {
  const std::size_t eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    *why = "expected FILE=TICKS_PER_SECOND, got '" + text + "'";
    return std::nullopt;
  }
  FileTicks ft{text.substr(0, eq), 0};
  const std::string value = text.substr(eq + 1);
  char* end = nullptr;
  ft.ticks_per_second = std::strtod(value.c_str(), &end);
  if (end != value.c_str() + value.size() || !std::isfinite(ft.ticks_per_second) ||
      ft.ticks_per_second <= 0) {
    *why = "'" + text + "': the ticks per second must be a number > 0";
    return std::nullopt;
  }
  return ft;
}

}  // namespace

void setup_merge(CLI::App& app, MergeOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "merge",
      "Write a model and the animation sets of separate animation files as one text .X (the "
      "inverse of split)");
  sub->add_option("model", o.model, "the .X model (frames, meshes, its own sets if any)")
      ->required();
  sub->add_option("clips", o.clips,
                  "animation files whose sets follow the model's, in order (bound by frame name); "
                  "CLIP.x@TPS plays that file's sets at TPS ticks per second")
      ->required()
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            auto parsed = parse_animation_file_argument(v);
            return parsed ? std::string() : parsed.error().message;
          },
          "CLIP[@TPS]"));
  sub->add_option("--ticks-per-second", o.ticks,
                  "FILE=T: every set of FILE (the model or a clip, as given) plays at T ticks per "
                  "second (repeatable; for clips without AnimTicksPerSecond)")
      ->type_name("FILE=T")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            std::string why;
            return parse_file_ticks(v, &why) ? std::string() : why;
          },
          "FILE=T"));
  sub->add_option("-o,--out", o.out, "the .X file to write")->required();
  sub->add_flag("--allow-unbound", o.allow_unbound, kAllowUnboundHelp);
  add_texture_path_option(sub, o.texture_paths, kWrittenTexturePathHelp);
}

int run_merge(const MergeOptions& o) {
  AnimationFile model{o.model, std::nullopt, {}};
  std::vector<AnimationFile> clips = animation_files(o.clips, o.allow_unbound);
  for (const std::string& text : o.ticks) {
    std::string why;
    const std::optional<FileTicks> ft = parse_file_ticks(text, &why);  // validated
    std::optional<double>* target = ft->file == o.model ? &model.ticks_per_second : nullptr;
    for (AnimationFile& clip : clips) {
      if (clip.path.string() == ft->file || clip.argument == ft->file) {
        target = &clip.ticks_per_second;
      }
    }
    if (target == nullptr) {
      return report_error("merge", Error("--ticks-per-second " + text + ": " + ft->file +
                                             " is neither the model nor one of the animation "
                                             "files as given",
                                         ErrorKind::usage));
    }
    *target = ft->ticks_per_second;
  }
  Model merged;
  LoadOptions load;
  load.texture_paths.assign(o.texture_paths.begin(), o.texture_paths.end());
  auto bytes = merge_and_save(model, clips, o.out, merged, load);
  for (const AnimationFileSummary& summary : merged.animation_files) {
    std::fprintf(stderr, "xanim merge: %s\n", summary_line(summary, merged.source_name).c_str());
  }
  for (const Warning& w : merged.warnings) print_warning("merge", w.message);
  if (!bytes) return report_error("merge", bytes.error());
  std::printf("%s + %zu animation files: %zu animation sets -> %s (%zu bytes)\n", o.model.c_str(),
              clips.size(), merged.animation_sets.size(), o.out.c_str(), *bytes);
  for (std::size_t s = 0; s < merged.animation_sets.size(); ++s) {
    const auto& set = *merged.animation_sets[s];
    const std::string& file = merged.animation_set_sources[s].file;
    std::printf("  %s: %.6g s at %.6g ticks/s (%s)\n",
                set.name().empty() ? "(unnamed)" : std::string(set.name()).c_str(), set.period_s(),
                set.ticks_per_second(), file.empty() ? o.model.c_str() : file.c_str());
  }
  return kExitOk;
}

}  // namespace xanim::app
