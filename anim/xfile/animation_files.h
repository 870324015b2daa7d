// SPDX-License-Identifier: MIT
//
// A model plus separate animation files ("clips"), as D3DX applications load them: the rigged
// model once, every clip on its own (`walk.x`, `attack.x` holding only an AnimationSet whose
// animations name the model's frames), each clip's sets registered on the model's controller.
// And the inverse of `xanim split`: the model and every clip's sets saved as one text .X.
//
// What add_animation_files decides:
// - Order: the clips' sets follow the model's own, file by file in the order given and in file
//   order within a file, so SEMANTICS 5.2's "last set on track 0" is the last clip's last set
//   and scene files name sets as usual. The controller is rebuilt (rebuild_controller), so its
//   set capacity is the total.
// - Binding (D3DX): an animation drives the model frame of its name. Animations that name no
//   frame of the model are kept, listed in AnimationSetSource::missing_targets and reported
//   (WarningKind::missing_animation_target, naming the clip file, its line and the model), never
//   an error; likewise an animation lacking a channel the model frame's matrix has.
// - A clip that also carries frames or meshes contributes only its sets (WarningKind::
//   ignored_object says so, naming the file; its loader's warnings about its meshes and
//   materials are dropped, as they concern nothing that plays).
// - A clip none of whose animations names a frame of the model (one without animations
//   included) is another rig's: an input error naming the file, what its animations name and
//   the model's frames, unless AnimationFile::allow_unbound (the CLI's --allow-unbound), which
//   adds it with a WarningKind::unbound_animation_file warning.
// - Model::animation_files receives one AnimationFileSummary per file (summary_line: "walk.x:
//   54 of 56 animations bind to tiny.x's frames; 12 of 3400 keys drive nothing (…)"), which
//   `render` prints before any warning and `info` lists.
// - Ticks per second, per set: the entry's `ticks_per_second`, else LoadOptions::ticks_per_second
//   (the command line's override of every set), else the clip's AnimTicksPerSecond, else
//   LoadOptions::default_ticks_per_second (a scene file's "ticks_per_second"), else D3DX's 4800,
//   which clip files often rely on by accident (a 90-tick clip then lasts 19 ms):
//   WarningKind::ticks_per_second names the file, the set, what it lasts and every way to give
//   the rate (--anim FILE@T, --ticks-per-second T, a scene file's field, merge's FILE=T).
// - Errors (the model is unchanged): a clip that cannot be loaded (missing, unreadable, not an
//   .X file: the loader's message, which names the file; for "walk.x@30" when a file of that
//   very name exists, how to name it), a set whose name is already taken by the model's or an
//   earlier clip's set (naming both files), a clip that binds nothing (above), an invalid
//   override.
// Every warning is appended to Model::warnings, after the model's own.
#pragma once

#include "anim/xfile/loader.h"
#include "anim/xfile/model.h"
#include "base/expected.h"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace xanim::anim::xfile {

struct AnimationFile {
  std::filesystem::path path;
  // Replaces the ticks per second of every set of this file (finite, > 0).
  std::optional<double> ticks_per_second;
  // Where the file was named, put before its error messages (a scene file's
  // "scene.json:4:7: animation_files[0]"); empty: nothing is put before them.
  std::string named_at;
  // A file none of whose animations names a frame of the model is an input error unless this is
  // set (the CLI's --allow-unbound); then it is added with a WarningKind::unbound_animation_file
  // warning and its sets drive nothing.
  bool allow_unbound = false;
  // The command-line text it was parsed from ("walk.x@30"), for messages; empty otherwise.
  std::string argument{};
};

// `--anim FILE[@TPS]`: "walk.x@30" is walk.x at 30 ticks per second (as `ticks_per_second`).
// Only a trailing '@' followed by a rate — digits with an optional fraction ("30", "29.97") — is
// read so; any other '@' is part of the name ("a@b.x", "clip@2x.x"), and a trailing '@' ends the
// name and gives no rate, which names a file whose own name ends in "@30": "walk@30@" is the
// file "walk@30" at its own rate. Errors (ErrorKind::usage): a rate of 0, nothing before the '@'.
Expected<AnimationFile> parse_animation_file_argument(std::string_view text);

// Loads every file of `files` as a clip of `model` and registers its sets after the model's own
// (see above). `options` are the load options of every clip (ticks_per_second and
// default_ticks_per_second as above; animation_target is set here). Returns the number of sets
// added.
Expected<std::size_t> add_animation_files(Model& model, std::span<const AnimationFile> files,
                                          const LoadOptions& options = {});

// The command line's `--anim FILE[@TPS]` arguments as AnimationFile entries
// (parse_animation_file_argument; an argument it refuses is taken as a plain path, whose load
// then fails naming it), each with `allow_unbound`.
std::vector<AnimationFile> animation_files(std::span<const std::string> arguments,
                                           bool allow_unbound = false);

// One line on how an animation file fits the model (Model::animation_files): "walk.x: 54 of 56
// animations bind to tiny.x's frames; 12 of 3400 keys drive nothing (Foo, Bar name no frame)".
// `model` names the model (its Model::source_name).
std::string summary_line(const AnimationFileSummary& summary, const std::string& model);

// `xanim merge`: loads the model with `options` (its texture_paths; the model entry's
// `ticks_per_second` replacing every one of its own sets'), adds `files` (add_animation_files)
// and saves the result as one text .X (save_text_file): the model's frames, meshes and materials
// with every object the loader carried (writer.h), texture paths rewritten for `out`'s folder,
// then every set with its AnimTicksPerSecond, so loading the written file gives the same
// hierarchy, meshes and sets (names, ticks per second, keys) as loading the model with the
// clips. `merged` receives the merged model: its warnings, then the writer's
// WarningKind::not_written ones (what `out` lacks). Returns the bytes written. Errors: as
// load_file and add_animation_files (ErrorKind::input), or the writer's (ErrorKind::output, also
// for a ticks per second that is not a whole number).
Expected<std::size_t> merge_and_save(const AnimationFile& model,
                                     std::span<const AnimationFile> files,
                                     const std::filesystem::path& out, Model& merged,
                                     const LoadOptions& options = {});

}  // namespace xanim::anim::xfile
