// SPDX-License-Identifier: MIT
//
// The HTML report of an image check, in the manner of Blender's render_report: one row per
// case and frame (Reference | Result | |difference| × 16 | Flicker | numbers), failures first,
// each labelled, and a banner with the number of failures and the command that updates the
// references. `xanim check` writes it, and so do the project's golden-image tests.
#pragma once

#include <string>
#include <vector>

namespace xanim::check {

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
  long frame = 0;
  double time_s = 0.0;
  Outcome outcome = Outcome::ok;
  // PNG paths relative to the report's folder; "" when there is none.
  std::string new_png, ref_png, diff_png;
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
};

// Writes the HTML to `path` (its folder must exist). An error message, or "" on success.
std::string write_report(const std::string& path, std::vector<ReportRow> rows, double seconds,
                         const ReportText& text);

}  // namespace xanim::check
