// SPDX-License-Identifier: MIT
// The one way the `xanim` verbs report: an Error on stderr as compilers print theirs, prefixed
// with the verb ("xanim render: scene.json:12:5: events[3].duration: expected a number ≥ 0"),
// and the exit status of its kind (app/exit_codes.h). Warnings and notes are not errors: they
// have their own two lines here so every verb spells them alike.
#pragma once

#include <string>
#include <string_view>

#include "base/expected.h"

namespace xanim::app {

// "xanim VERB: " + to_string(error) (base/expected.h: "file:line:column: message", with what of
// the place is known), without a newline. `verb` may be several words ("farm slurm"); empty, for
// an error before any verb (an unknown command), the line starts "xanim: ".
std::string error_line(std::string_view verb, const Error& error);

// Prints error_line(verb, error) and a newline on stderr; returns exit_for(error.kind).
int report_error(std::string_view verb, const Error& error);

// "warning: MESSAGE" on stderr, with "xanim VERB: " first when `verb` is not empty.
void print_warning(std::string_view verb, std::string_view message);

// "note: MESSAGE" on stderr, with "xanim VERB: " first when `verb` is not empty: advice beside
// an error or a result, not a failure.
void print_note(std::string_view verb, std::string_view message);

}  // namespace xanim::app
