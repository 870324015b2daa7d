// SPDX-License-Identifier: MIT
#include "app/split_command.h"

#include "anim/names.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "anim/xfile/loader.h"
#include "anim/xfile/split.h"
#include "anim/xfile/writer.h"
#include "app/cli_parse.h"
#include "app/error_report.h"
#include "app/exit_codes.h"
#include "scenes/file/split_ranges.h"

namespace xanim::app {
namespace {

using namespace anim::xfile;

bool parse_seconds(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*out) && *out >= 0.0;
}

// NAME=START:END with seconds START <= END.
std::optional<SplitRange> parse_range(const std::string& text, std::string* why) {
  const std::size_t eq = text.rfind('=');
  const std::size_t colon = text.rfind(':');
  if (eq == std::string::npos || eq == 0 || colon == std::string::npos || colon < eq) {
    *why = "expected NAME=START:END (seconds), got '" + text + "'";
    return std::nullopt;
  }
  SplitRange r;
  r.name = text.substr(0, eq);
  if (!parse_seconds(text.substr(eq + 1, colon - eq - 1), &r.start_s) ||
      !parse_seconds(text.substr(colon + 1), &r.end_s)) {
    *why = "range '" + text + "': START and END must be numbers of seconds >= 0";
    return std::nullopt;
  }
  if (r.end_s < r.start_s) {
    *why = "range '" + text + "': END is before START";
    return std::nullopt;
  }
  return r;
}

std::string set_list(const Model& m) {
  std::string list;
  for (const auto& s : m.animation_sets) {
    list += (list.empty() ? "" : ", ") +
            (s->name().empty() ? std::string("(unnamed)") : "'" + std::string(s->name()) + "'");
  }
  return list;
}

}  // namespace

void setup_split(CLI::App& app, SplitOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "split", "Split an animation set into named sets by time range and save a text .X");
  sub->add_option("file", o.file, "the .X file")->required();
  CLI::Option* range =
      sub->add_option("--range", o.ranges,
                      "a new set NAME=START:END, in seconds of the source set (repeatable; or "
                      "--ranges)")
          ->check(CLI::Validator(
              [](std::string& v) -> std::string {
                std::string why;
                return parse_range(v, &why) ? std::string() : why;
              },
              "NAME=START:END"));
  sub->add_option("--ranges", o.ranges_file,
                  "the ranges as the behaviour page's range editor downloads them (ranges.json, "
                  "schema xanim-split/1); its set is the one split unless --set says otherwise")
      ->excludes(range);
  sub->add_option_function<std::string>(
      "--set", [&o](const std::string& v) { o.set = v; },
      "the set to split, by name (needed when the file has several)");
  sub->add_option("-o,--out", o.out, "the .X file to write")->required();
  sub->add_flag("--keep-source", o.keep_source, "keep the source set after the new ones");
  sub->add_option_function<double>(
         "--ticks-per-second", [&o](double v) { o.ticks_per_second = v; },
         "override every set's ticks per second")
      ->check(positive_finite_validator());
  add_texture_path_option(sub, o.texture_paths, kWrittenTexturePathHelp);
}

int run_split(const SplitOptions& o) {
  if (o.ranges.empty() && o.ranges_file.empty()) {
    return report_error("split", Error("give the ranges: --range NAME=START:END (repeatable) or "
                                       "--ranges ranges.json",
                                       ErrorKind::usage));
  }
  std::optional<scenes::file::SplitRangesFile> ranges_file;
  if (!o.ranges_file.empty()) {
    auto read = scenes::file::read_split_ranges(o.ranges_file);
    if (!read) return report_error("split", read.error());
    ranges_file = std::move(*read);
  }
  std::vector<SplitRange> ranges;
  for (const std::string& text : o.ranges) {
    std::string why;
    auto r = parse_range(text, &why);
    if (!r) return report_error("split", Error(why, ErrorKind::usage));
    ranges.push_back(*r);
  }
  LoadOptions load;
  load.ticks_per_second = o.ticks_per_second;
  load.texture_paths.assign(o.texture_paths.begin(), o.texture_paths.end());
  auto model = load_file(o.file, load);
  if (!model) return report_error("split", model.error());
  Model& m = *model;
  const FileLocation file{o.file};
  if (m.animation_sets.empty()) {
    return report_error("split", Error("the file has no animation sets", file));
  }
  std::size_t index = 0;
  if (o.set) {
    index = m.animation_sets.size();
    for (std::size_t i = 0; i < m.animation_sets.size(); ++i) {
      if (m.animation_sets[i]->name() == *o.set) {
        index = i;
        break;
      }
    }
    if (index == m.animation_sets.size()) {
      return report_error("split", Error(anim::no_set_named(*o.set, m.animation_sets), file));
    }
  } else if (m.animation_sets.size() > 1 && ranges_file) {
    // The set the ranges were marked on.
    index = m.animation_sets.size();
    for (std::size_t i = 0; i < m.animation_sets.size(); ++i) {
      if (m.animation_sets[i]->name() == ranges_file->set) {
        index = i;
        break;
      }
    }
    if (index == m.animation_sets.size()) {
      return report_error(
          "split",
          Error("the ranges were marked on set '" + ranges_file->set + "', which " + o.file +
                    " does not have (it has " + set_list(m) + ")",
                FileLocation{ranges_file->file, static_cast<long>(ranges_file->set_pos.line),
                             static_cast<long>(ranges_file->set_pos.column)}));
    }
  } else if (m.animation_sets.size() > 1) {
    return report_error("split",
                        Error(o.file + " has " + std::to_string(m.animation_sets.size()) +
                                  " animation sets (" + set_list(m) + "): choose one with --set",
                              ErrorKind::usage));
  }
  const double period_s = m.animation_sets[index]->period_s();
  if (ranges_file) {
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < m.animation_sets.size(); ++i) {
      if (i != index || o.keep_source) kept.emplace_back(m.animation_sets[i]->name());
    }
    auto from_file = scenes::file::ranges_for_set(
        *ranges_file, *m.animation_sets[index],
        o.file + "'s set '" + std::string(m.animation_sets[index]->name()) + "'", kept);
    if (!from_file) return report_error("split", from_file.error());
    ranges = std::move(*from_file);
  }
  auto added = split_model_set(m, index, ranges, o.keep_source);
  if (!added) {
    return report_error("split", Error(to_string(added.error()), file, ErrorKind::input));
  }
  std::vector<Warning> lacks;
  auto bytes = save_text_file(m, o.out, &lacks);
  if (!bytes) {
    Error e = std::move(bytes).error();
    e.kind = ErrorKind::output;
    return report_error("split", e);
  }
  for (const Warning& w : lacks) print_warning("split", w.message);
  std::printf("%s: split a %.6g s set into %zu sets -> %s (%zu bytes)\n", o.file.c_str(), period_s,
              *added, o.out.c_str(), *bytes);
  for (const SplitRange& r : ranges) {
    std::printf("  %s: %.6g-%.6g s (%.6g s)\n", r.name.c_str(), r.start_s, r.end_s,
                r.end_s - r.start_s);
  }
  return kExitOk;
}

}  // namespace xanim::app
