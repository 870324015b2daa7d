// SPDX-License-Identifier: MIT
#include "app/compress_command.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "anim/xfile/loader.h"
#include "anim/xfile/reduce_keys.h"
#include "anim/xfile/writer.h"
#include "app/cli_parse.h"
#include "app/error_report.h"
#include "app/exit_codes.h"
#include "base/number_text.h"

namespace xanim::app {

void setup_compress(CLI::App& app, CompressOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "compress",
      "Save a text .X whose animation sets keep only the keys a world-space error bound needs");
  sub->add_option("file", o.file, "the .X file")->required();
  sub->add_option("-o,--out", o.out, "the .X file to write")->required();
  CLI::Option* lossiness =
      sub->add_option_function<double>(
             "--lossiness", [&o](double v) { o.lossiness = v; },
             "the bound as ID3DXKeyframedAnimationSet::Compress's lossiness, 0 (every key kept) "
             "to 1 (a vertex at the shell distance from a joint moves by at most 0.5 % of the "
             "model's size)")
          ->check(CLI::Range(0.0, 1.0));
  CLI::Option* error = sub->add_option_function<double>(
                              "--error", [&o](double v) { o.error = v; },
                              "the bound in model units (> 0), instead of --lossiness")
                           ->check(positive_finite_validator());
  lossiness->excludes(error);
  sub->add_option("--set", o.sets,
                  "a set to reduce (repeatable; default every set); \"(unnamed)\" names a set "
                  "without a name, as `info` prints it")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->expected(1)
      ->allow_extra_args(false);
  sub->add_option_function<double>(
         "--ticks-per-second", [&o](double v) { o.ticks_per_second = v; },
         "override every set's ticks per second")
      ->check(positive_finite_validator());
  add_texture_path_option(sub, o.texture_paths, kWrittenTexturePathHelp);
}

int run_compress(const CompressOptions& o) {
  if (!o.lossiness && !o.error) {
    return report_error("compress", Error("give the bound: --lossiness L (0 to 1) or --error E "
                                          "(model units)",
                                          ErrorKind::usage));
  }
  const anim::CompressTarget target = o.lossiness ? anim::CompressTarget::lossiness(*o.lossiness)
                                                  : anim::CompressTarget::error(*o.error);
  anim::xfile::LoadOptions load;
  load.ticks_per_second = o.ticks_per_second;
  load.texture_paths.assign(o.texture_paths.begin(), o.texture_paths.end());
  auto model = anim::xfile::load_file(o.file, load);
  if (!model) return report_error("compress", model.error());
  auto reduced = anim::xfile::reduce_model_keys(*model, target, o.sets);
  if (!reduced) return report_error("compress", reduced.error());
  std::vector<anim::xfile::Warning> lacks;
  auto bytes = anim::xfile::save_text_file(*model, o.out, &lacks);
  if (!bytes) {
    Error e = std::move(bytes).error();
    e.kind = ErrorKind::output;
    return report_error("compress", e);
  }
  for (const anim::xfile::Warning& w : lacks) print_warning("compress", w.message);
  std::error_code ec;
  const auto before = std::filesystem::file_size(o.file, ec);
  const std::string was = ec ? std::string() : ", was " + std::to_string(before);
  const bool world = !model->hierarchy.empty();
  std::printf("%s: %zu set%s reduced -> %s (%zu bytes%s)\n", o.file.c_str(), reduced->size(),
              reduced->size() == 1 ? "" : "s", o.out.c_str(), *bytes, was.c_str());
  for (const anim::xfile::ReducedModelSet& r : *reduced) {
    const anim::KeyReduction& k = r.reduction;
    const std::string name = r.name.empty() ? "(unnamed)" : r.name;
    const std::string at = k.error.outputs.empty()
                               ? std::string()
                               : " at " + format_g(k.error.max_time_s) + " s on " +
                                     k.error.outputs[k.error.max_output].name;
    std::printf(
        "  %s: keys %zu -> %zu, key bytes %zu -> %zu (%.3gx); bound %.6g (%s, shell "
        "distance %.6g, model size %.6g); max %s error %.6g%s, p99 %.6g\n",
        name.c_str(), k.keys_before, k.keys_after, k.bytes_before, k.bytes_after,
        k.bytes_after > 0 ? static_cast<double>(k.bytes_before) / static_cast<double>(k.bytes_after)
                          : 1.0,
        k.target.bound, world ? "world space" : "local transforms", k.target.shell_distance,
        k.target.model_size, world ? "world" : "local", k.error.max, at.c_str(), k.error.p99);
  }
  return kExitOk;
}

}  // namespace xanim::app
