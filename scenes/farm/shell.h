// SPDX-License-Identifier: MIT
//
// Quoting for the batch scripts the farm writes. Two readers with different rules read them:
// the shell (bash) reads the script body, and sbatch itself reads the `#SBATCH` lines before
// any shell runs. Both were checked against the real programs (tests/scenes/farm/).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "base/expected.h"

namespace xanim::scenes::farm {

// A word that bash (or any POSIX sh) reads back as exactly `text`: left bare when it holds only
// [A-Za-z0-9_@%+=:,./-] and is not empty, else in single quotes with each ' written '\''.
// Contract: no NUL byte (argv strings and paths cannot hold one).
std::string shell_quote(std::string_view text);

// The words quoted and joined by single spaces.
std::string shell_join(const std::vector<std::string>& words);

// A value for an `#SBATCH --option=VALUE` line, which sbatch parses without a shell: in double
// quotes, a '"' written as \". sbatch (22.05) drops every other backslash and a newline ends
// the line, so a value holding a backslash, a newline, a carriage return or a NUL is an Error
// that names it.
Expected<std::string> sbatch_directive_quote(std::string_view text);

// Slurm's output file names (--output, --error) replace %A, %a, %j, %x, %u, %N, %n, %s, %t;
// a literal '%' must be written "%%".
std::string slurm_filename_escape(std::string_view path);

}  // namespace xanim::scenes::farm
