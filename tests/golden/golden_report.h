// SPDX-License-Identifier: MIT
//
// tests/golden/report.html, in the manner of Blender's render_report: one row per case and
// frame (New | Reference | |difference| × 16 | numbers), failures first, each failure labelled
// (CRASH, NO OUTPUT, VERIFY, FAILED, NO REFERENCE, UPDATED), a banner with the update command.
#pragma once

#include <string>
#include <vector>

namespace xanim::golden {

// Worst first: the order rows are listed in.
enum class Outcome { crash, no_output, verify, failed, no_reference, updated, skipped, ok };
const char* label(Outcome o);
bool is_failure(Outcome o);

struct ReportRow {
  std::string case_name;
  long frame = 0;
  double time_s = 0.0;
  Outcome outcome = Outcome::ok;
  // PNG paths relative to the report's folder; "" when there is none.
  std::string new_png, ref_png, diff_png;
  bool compared = false;
  double max_error = 0.0;
  int max_x = 0, max_y = 0;
  double failed_percent = 0.0;
  std::string thresholds;          // "fail 0.004, fail-percent 0.02 %, hard-fail 0.012"
  std::vector<std::string> notes;  // verification results, errors, the child's log tail
};

// Writes the HTML to `path` (its folder must exist). An error message or "".
std::string write_report(const std::string& path, std::vector<ReportRow> rows, double seconds);

}  // namespace xanim::golden
