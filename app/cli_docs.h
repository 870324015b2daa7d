// SPDX-License-Identifier: MIT
// The man page and the bash completion of `xanim`, generated from the CLI11 set-up itself (every
// verb, flag, value type, default and help text as `--help` prints them), so neither can drift
// from the program. The build writes both with the hidden `--man-page` and `--bash-completion`
// flags (the top-level CMakeLists.txt's install rules); they are not documented in --help.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace xanim::app {

// What `xanim --version` prints: "xanim 0.1.0 (git 7c05a88d1e2f)", then (when the renderer is
// built) one line per library as it reports itself at run time: Embree, OpenEXR, OpenImageIO
// (which loads the image module) and TBB (render/versions.h).
std::string version_text();

// A man(7) page: NAME, SYNOPSIS, DESCRIPTION, one subsection per command (nested ones such as
// `farm slurm` included; hidden commands and options left out) with its positionals and options,
// EXIT STATUS, FILES, SEE ALSO. `version` goes in the title line.
std::string man_page(const CLI::App& app, const std::string& version);

// A bash completion script defining `_xanim` and registering it for `xanim`: commands after
// `xanim` (and after `farm`), every flag of the command being typed after `-`, and file names
// for positionals and flag values (bash's default completion).
std::string bash_completion(const CLI::App& app);

// Adds the hidden flags `--man-page` and `--bash-completion` to `app`: each prints its text on
// stdout (from the fully set-up app, so call this last) and ends the parse like --help does
// (CLI::Success, exit 0).
void add_doc_flags(CLI::App& app, const std::string& version);

}  // namespace xanim::app
