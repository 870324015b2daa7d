// SPDX-License-Identifier: MIT
#include "scenes/check/report.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "scenes/file/json.h"

namespace xanim::check {

const char* label(Outcome o) {
  switch (o) {
    case Outcome::crash:
      return "CRASH";
    case Outcome::no_output:
      return "NO OUTPUT";
    case Outcome::unreadable:
      return "UNREADABLE";
    case Outcome::mismatch:
      return "MISMATCH";
    case Outcome::verify:
      return "VERIFY";
    case Outcome::failed:
      return "FAILED";
    case Outcome::state:
      return "STATE";
    case Outcome::no_reference:
      return "NO REFERENCE";
    case Outcome::extra_reference:
      return "EXTRA REFERENCE";
    case Outcome::updated:
      return "UPDATED";
    case Outcome::warned:
      return "WARNING";
    case Outcome::skipped:
      return "SKIPPED";
    case Outcome::ok:
      return "OK";
  }
  return "?";
}

bool is_failure(Outcome o) {
  return o < Outcome::updated;
}

namespace {

using scenes::markup_escape;

// An image cell; hovering over one image shows the other, to flip between them by hand.
std::string image_cell(const std::string& src, const std::string& flip) {
  if (src.empty()) return "<td class=none>none</td>";
  std::string cell = "<td><img src=\"";
  cell.append(markup_escape(src)).append("\"");
  if (!flip.empty()) {
    cell.append(" onmouseover=\"this.src='").append(markup_escape(flip));
    cell.append("'\" onmouseout=\"this.src='").append(markup_escape(src)).append("'\"");
  }
  cell.append("></td>");
  return cell;
}

// The two images stacked, the upper one blinking: a difference of a pixel jumps out.
std::string flicker_cell(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return "<td class=none>none</td>";
  return "<td><div class=flicker><img src=\"" + markup_escape(a) + "\"><img class=top src=\"" +
         markup_escape(b) + "\"></div></td>";
}

}  // namespace

std::string write_report(const std::string& path, std::vector<ReportRow> rows, double seconds,
                         const ReportText& text) {
  std::stable_sort(rows.begin(), rows.end(), [](const ReportRow& a, const ReportRow& b) {
    return static_cast<int>(a.outcome) < static_cast<int>(b.outcome);
  });
  const long failures = std::count_if(rows.begin(), rows.end(),
                                      [](const ReportRow& r) { return is_failure(r.outcome); });
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << markup_escape(text.title)
    << "</title>\n"
       "<style>\n"
       "body { font-family: sans-serif; background: #202124; color: #ddd; margin: 1em; }\n"
       "table { border-collapse: collapse; }\n"
       "td, th { border: 1px solid #444; padding: 4px 8px; vertical-align: top; }\n"
       "img { width: 320px; image-rendering: pixelated; display: block; }\n"
       ".flicker { position: relative; }\n"
       ".flicker img.top { position: absolute; left: 0; top: 0; animation: flick 1s steps(1) "
       "infinite; }\n"
       "@keyframes flick { 50% { opacity: 0; } }\n"
       ".banner { padding: 0.6em 1em; margin-bottom: 1em; border-radius: 4px; }\n"
       ".bad { background: #7a1f1f; } .good { background: #1f5a2a; }\n"
       ".label { font-weight: bold; } .fail .label { color: #ff7b72; } .ok .label { color: "
       "#7ee787; }\n"
       ".none { color: #777; text-align: center; width: 320px; }\n"
       "code { background: #333; padding: 1px 4px; } .notes { font-size: 85%; white-space: "
       "pre-wrap; }\n"
       "</style></head><body>\n<h1>"
    << markup_escape(text.title) << "</h1>\n";
  h << "<div class=\"banner " << (failures ? "bad" : "good") << "\" id=summary>" << rows.size()
    << " frames, " << failures << " failing, " << static_cast<int>(seconds * 10 + 0.5) / 10.0
    << " s.";
  if (!text.update_command.empty()) {
    h << " Regenerate references (then review and commit them in a commit of their own): <code>"
      << markup_escape(text.update_command) << "</code>";
  }
  h << "</div>\n";
  h << "<p>Reference | Result (hover over either to flip) | |result &minus; reference| &times; 16 "
       "(alpha included; magenta: a value finite on one side only) | the two flickering. "
    << markup_escape(text.compared) << "</p>\n";
  h << "<table>\n<tr><th>case</th><th>Reference</th><th>Result</th><th>|diff| &times; "
       "16</th><th>Flicker</th><th>result</th></tr>\n";
  for (const ReportRow& r : rows) {
    h << "<tr class=\"" << (is_failure(r.outcome) ? "fail" : "ok") << "\"><td><b>"
      << markup_escape(r.case_name) << "</b><br>frame " << r.frame << "<br>t = " << r.time_s
      << " s</td>";
    h << image_cell(r.ref_png, r.new_png) << image_cell(r.new_png, r.ref_png)
      << image_cell(r.diff_png, "") << flicker_cell(r.ref_png, r.new_png);
    h << "<td><span class=label>" << label(r.outcome) << "</span><br>";
    if (r.compared) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "max error %.5f at (%d, %d)%s%s<br>%.4f %% of pixels over threshold",
                    r.max_error, r.max_x, r.max_y, r.max_channel.empty() ? "" : " in ",
                    markup_escape(r.max_channel).c_str(), r.failed_percent);
      h << buf;
      if (r.nonfinite_mismatches > 0) {
        h << "<br>" << r.nonfinite_mismatches << " pixels finite on one side only";
      }
      h << "<br><small>" << markup_escape(r.thresholds) << "</small>";
    }
    if (!r.notes.empty()) {
      h << "<div class=notes>";
      for (const std::string& n : r.notes) h << markup_escape(n) << "\n";
      h << "</div>";
    }
    h << "</td></tr>\n";
  }
  h << "</table>\n</body></html>\n";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << h.str();
  out.close();
  if (!out) return "cannot write " + path;
  return "";
}

}  // namespace xanim::check
