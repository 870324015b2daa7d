// SPDX-License-Identifier: MIT
//
// The HTML report of an image check, in the manner of Blender's render_report: a banner with
// the number of failures and the command that updates the references, then one row per failing
// or warning case and frame (Reference | Result | |difference| × 16 | Flicker | numbers), worst
// first, then every other frame as a labelled thumbnail (a pass shows its reference, an update
// the new reference), so a whole shot can be reviewed in a 1280-pixel window. Every text is
// escaped for HTML (invalid UTF-8 becomes U+FFFD); the page's one script holds no data. `xanim
// check` writes it, and so do the project's golden-image tests.
#pragma once

#include <string>
#include <vector>

namespace xanim::scenes::check {

// Worst first: the order rows are listed in. Everything before `updated` is a failure.
enum class Outcome {
  crash,            // the renderer died (golden tests: a case's child process)
  no_output,        // no image was made for the frame
  unreadable,       // an image that cannot be read
  mismatch,         // sizes or channels differ
  verify,           // an analytic check failed (golden tests)
  failed,           // over the thresholds
  state,            // the controller state differs from the reference timeline
  no_reference,     // the reference frame is missing
  extra_reference,  // a reference frame the check did not produce
  updated,          // the reference was (re)written
  warned,           // over the warn thresholds only
  skipped,
  ok,
};
const char* label(Outcome o);  // "FAILED", "NO REFERENCE", …
bool is_failure(Outcome o);

struct ReportRow {
  std::string case_name;
  long frame = 0;  // < 0: a row about the whole shot (the controller state's header)
  double time_s = 0.0;
  Outcome outcome = Outcome::ok;
  // PNG paths relative to the report's folder; "" when there is none.
  std::string new_png, ref_png, diff_png;
  // The thumbnail of a frame that is neither a failure nor a warning ("": ref_png, else
  // new_png, shown smaller).
  std::string thumb_png;
  bool compared = false;  // the numbers below are set
  double max_error = 0.0;
  int max_x = 0, max_y = 0;
  std::string max_channel;
  double failed_percent = 0.0;
  long nonfinite_mismatches = 0;
  std::string thresholds;          // "fail 0.004, fail-percent 0.02 %, hard-fail 0.012"
  std::vector<std::string> notes;  // errors, state differences, a child's log tail
};

struct ReportText {
  std::string title = "xanim check";
  std::string update_command;  // shown in the banner: how to regenerate the references
  std::string compared;        // one sentence: what was compared
  // Not empty: this run wrote the references into this folder (the banner asks for a review
  // before they are committed; no update command is shown).
  std::string updated_refs;
  std::vector<std::string> notes;     // under the banner: what the reader must know first
  std::vector<std::string> warnings;  // the render's warnings (loader, textures, ...)
};

// Writes the HTML to `path` (its folder must exist). An error message, or "" on success.
std::string write_report(const std::string& path, std::vector<ReportRow> rows, double seconds,
                         const ReportText& text);

}  // namespace xanim::scenes::check
