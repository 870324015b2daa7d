// SPDX-License-Identifier: MIT
// Small parsers for command-line values, shared by the subcommands, each with a CLI11 validator
// so bad values are rejected before any work starts.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

namespace xanim::scenes::file {
struct CompressRequest;
}

namespace xanim::app {

// "1.5,-2,3" → N finite floats (no spaces needed; surrounding spaces allowed).
template <std::size_t N>
std::optional<std::array<float, N>> parse_floats(std::string_view text);

// "640x360" → {width, height}, each in [1, kMaxImageSide].
std::optional<std::array<int, 2>> parse_size(std::string_view text);

// "12,34" → {x, y}, each >= 0.
std::optional<std::array<int, 2>> parse_pixel(std::string_view text);

// A frame rate: a finite number > 0 ("30", "23.976") or a fraction of two whole numbers > 0
// ("30000/1001", NTSC's 29.97), whose exact value the preview movies recover
// (render/frame_rate.h).
std::optional<double> parse_fps(std::string_view text);

// Validators naming what was expected.
CLI::Validator floats_validator(std::size_t count, std::string what);
CLI::Validator size_validator();
CLI::Validator pixel_validator();
// A finite number > 0 (CLI11's PositiveNumber accepts inf).
CLI::Validator positive_finite_validator();
CLI::Validator finite_validator();
CLI::Validator fps_validator();

// `--anim FILE[@TPS]` (repeatable) on `sub`: animation files whose sets are registered on the
// model after its own, in the order given (anim/xfile/animation_files.h; the verb turns `files`
// into AnimationFile entries with anim::xfile::animation_files(files, allow_unbound)); a trailing
// "@TPS" gives that file TPS ticks per second (parse_animation_file_argument: a bad rate is a
// usage error here). And `--allow-unbound` into `allow_unbound`: an animation file none of whose
// animations names a model frame is then added with a warning instead of being an input error.
// Not checked here: a missing or unreadable file is an input error of the load, naming the file.
// Every verb that loads a model (render, page, timeline, info, check, chunks, farm slurm) adds
// them with this one call.
CLI::Option* add_anim_option(CLI::App* sub, std::vector<std::string>& files, bool& allow_unbound);

// `--compress SET=LOSSINESS` (repeatable, one per set) on `sub`: each appended to `requests`
// (scenes/file/scene_compress.h's parse_compress_flag; a malformed value, a lossiness outside
// [0, 1] or a set named twice is a usage error here). Not checked here: an unknown set is an
// input error of the set-up, naming the model. On render, page, check, chunks, farm slurm (the
// render flags) and timeline.
CLI::Option* add_compress_option(CLI::App* sub,
                                 std::vector<scenes::file::CompressRequest>& requests);

// `--texture-path DIR` (repeatable) on `sub`: folders searched for textures after the model's
// own, in the order given. One folder per occurrence, so it never swallows the model argument; a
// missing folder is a usage error naming it. `help` is the verb's text (merge and split also say
// how the written file names the textures).
CLI::Option* add_texture_path_option(CLI::App* sub, std::vector<std::string>& folders,
                                     const char* help);
inline constexpr const char* kTexturePathHelp =
    "a folder to search for textures after the model's own; repeatable, searched in the order "
    "given";
inline constexpr const char* kWrittenTexturePathHelp =
    "a folder to search for textures after the model's own (repeatable, in order); the written "
    "file names the textures found relative to its own folder";

// The model or scene argument of render, page, check, chunks, farm slurm and timeline: a plain
// name that is no file is a bundled scene's scene.json (scenes/file/bundled_scenes.h), so
// `xanim render spaceport` works wherever xanim is installed.
CLI::Option* add_model_argument(CLI::App* sub, std::string& model, const char* name,
                                const char* help);
inline constexpr const char* kModelHelp =
    "the .X file, or a scene file (.json), or the name of a bundled scene (spaceport, blending, "
    "priority, pingpong, sequencer, callbacks, clips)";

// The help text of --allow-unbound (add_anim_option's; `xanim merge` has its own flag).
inline constexpr const char* kAllowUnboundHelp =
    "accept an animation file none of whose animations names a frame of the model (its sets then "
    "drive nothing); without it that is an input error";

// The candidate nearest to `word` by edit distance (insertions, deletions, substitutions and
// swaps of neighbours each cost 1), if it is within max(2, |word| / 3) edits; "" otherwise.
// For "did you mean" hints on unknown commands and flags.
std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates);

// The hint for an argument CLI11 did not expect in `command` (a subcommand, or the app itself):
// "; did you mean 'render'?" for a near command name or "--frames" for a near flag, else "".
std::string did_you_mean(const CLI::App& command, std::string_view argument);

}  // namespace xanim::app
