// SPDX-License-Identifier: MIT
//
// check.json: the settings a folder of references was made with (schema xanim-check/1,
// CHECK-JSON.md beside this file). `xanim check --update` writes it beside timeline.json;
// `xanim check` reads it first and takes its flags as defaults, so the references and the
// command that checks them cannot drift apart, and the update command a report prints can be
// pasted as it is. Flags are kept as the command line spells them (names without the dashes,
// values as typed), so a stored value is parsed and validated by exactly the code that parses
// the flag; this file knows no flag's meaning beyond the few rules FlagRules passes in.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.h"

namespace xanim::scenes::check {

inline constexpr std::string_view kCheckJsonSchema = "xanim-check/1";
inline constexpr std::string_view kCheckJsonName = "check.json";
// The sampler of references whose check.json does not record one: every xanim before the Sobol
// sampler rendered stratified.
inline constexpr std::string_view kUnrecordedSampler = "stratified";

// One flag of a command line: its long name without the dashes ("size", "key-dir") and its
// values as typed, one per occurrence (a flag that takes a list in one word keeps it as one
// text: "R,G,B,A"); no values for a switch (--aovs).
struct Flag {
  std::string name;
  std::vector<std::string> values;
  FileLocation where;  // where check.json gives it (its value); empty for the command line
};

struct CheckJson {
  // The version of xanim that wrote the references (base/version.h's version_string(), as
  // `xanim --version` prints it); "" for files written before it was recorded. `check` notes a
  // version other than its own; it is never a contradiction.
  std::string xanim;
  std::string command;  // the update command that wrote the file, for a reader (never run)
  std::string input;    // the model or scene file the references were made from, as given
  // What the folder holds (written by --update from what it wrote; "" / 0 / empty: unknown).
  std::string files;          // the references' file names, an output pattern: "walk.####.exr"
  std::vector<long> frames;   // the frames it holds, sorted
  int width = 0, height = 0;  // their image size
  int spp = 0;                // their samples per pixel
  // Their sampler, "sobol" or "stratified" (--sampler's values); "" in a file written before
  // the field existed, whose references the stratified sampler made (kUnrecordedSampler).
  std::string sampler;
  FileLocation size_where, spp_where, sampler_where;  // of references.size, .spp, .sampler
  // The flags the references were made with, in command-line order: every render flag given
  // (or taken from an earlier check.json) and every comparison setting.
  std::vector<Flag> flags;
};

// Parses the text of a check.json named `file` (for messages). Errors (ErrorKind::input) name
// the file, line and column: invalid JSON, another schema, an unknown field, a value of the
// wrong type or form.
Expected<CheckJson> parse_check_json(std::string_view text, const std::string& file);

// `path`'s check.json, or nullopt when there is no such file (references made before
// check.json existed). Errors as parse_check_json, or naming the file when it cannot be read.
Expected<std::optional<CheckJson>> read_check_json(const std::filesystem::path& path);

// The file's text (two-space indented JSON, fields in the order CHECK-JSON.md lists them).
// parse_check_json(check_json_text(c)) gives `c` back, locations aside.
std::string check_json_text(const CheckJson& check);

// Writes check_json_text(check) to `path` under a temporary name renamed into place.
Expected<void> write_check_json(const std::filesystem::path& path, const CheckJson& check);

// What the command line's parser knows of its flags, by name (no dashes).
struct FlagRules {
  // Flags that choose which frames a run checks (frames, duration): a choice, never a
  // contradiction of what the references hold.
  std::set<std::string> selections;
  // Flags that cannot be given together (both directions listed).
  std::map<std::string, std::set<std::string>> excludes;
  // Flags that need another (camera-to needs camera-from).
  std::map<std::string, std::set<std::string>> needs;
};

// Whether two flags' values read the same: the same texts, or texts that are the same numbers
// between the same separators ("0.004" and "4e-3", "32x18" and "32x18.0").
bool same_values(const Flag& a, const Flag& b);

// The stored flags a run takes as defaults: those the command line (`given`) does not give,
// less those a given flag excludes and those whose needs are then missing. Without `update`, a
// stored flag that a given one contradicts — given with other values, or excluded by a given
// flag — is an error (ErrorKind::usage) naming `file`, the stored value's place and both
// values ("size is 160x90, --size gives 640x360; run with --update to make new references");
// references.size and .spp count as stored size and spp flags for this. The references' sampler
// (references.sampler, kUnrecordedSampler when the file has none) is a stored sampler flag
// that is also taken when not given, so old references are rendered with the sampler that made
// them: a contradicting --sampler is an error as above. With `update` the given flags win.
// Selections are never contradictions and never taken when one is given.
Expected<std::vector<Flag>> flags_to_take(const CheckJson& stored, const std::string& file,
                                          const std::vector<Flag>& given, const FlagRules& rules,
                                          bool update);

// The frame-choosing flag the check.json an update writes keeps (CHECK-JSON.md, "frames"):
// `chosen` is the update's frames or duration flag (from the command line when `given`, else
// from the folder's check.json, `stored`), or null for the shot's default range. Kept as it is,
// except when given on the command line for a folder that already held references: then a
// refresh of some frames of a default-range folder (`updated` ⊆ `before`, nothing stored)
// keeps the default range, and anything else records the frames the folder holds now
// (`after`) as a list.
std::optional<Flag> frames_after_update(const Flag* chosen, bool given, const Flag* stored,
                                        const std::set<long>& before,
                                        const std::vector<long>& updated,
                                        const std::set<long>& after);

// A frame list in the syntax --frames reads ("0-59", "0-40x8", "1,5,9-12"; "" for none):
// parse_frame_list of it gives `frames` (sorted, unique) back.
std::string frame_list_text(const std::vector<long>& frames);

// One word for a POSIX shell: as it is when it holds only characters no shell treats
// specially, else in single quotes ('it'\''s').
std::string shell_word(std::string_view word);

// The words of `flag` on a command line: "--name" and each value ("--name=value" when the value
// starts with '-', so no parser takes it for a flag), every occurrence repeated.
std::vector<std::string> flag_words(const Flag& flag);

// The words joined by spaces, each through shell_word: a line a user can paste.
std::string command_line(const std::vector<std::string>& words);

}  // namespace xanim::scenes::check
