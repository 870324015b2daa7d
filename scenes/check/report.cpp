// SPDX-License-Identifier: MIT
#include "scenes/check/report.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "base/json_text.h"
#include "base/markup_text.h"

namespace xanim::scenes::check {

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

// Text from anywhere (a file name, a note, a warning) as HTML text or a double-quoted attribute.
std::string text(std::string_view raw) {
  return markup_escape(valid_utf8(raw));
}

// An image cell; hovering over one image shows the other (the page's script swaps `src` and
// `data-flip`), to flip between them by hand.
std::string image_cell(const std::string& src, const std::string& flip, const std::string& alt) {
  if (src.empty()) return "<td class=none>none</td>";
  std::string cell = "<td><img src=\"" + text(src) + "\" alt=\"" + text(alt) + "\"";
  if (!flip.empty()) cell += " data-flip=\"" + text(flip) + "\"";
  return cell + "></td>";
}

// The two images stacked, the upper one blinking: a difference of a pixel jumps out.
std::string flicker_cell(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return "<td class=none>none</td>";
  return "<td><div class=flicker><img src=\"" + text(a) +
         "\" alt=\"reference\"><img class=top src=\"" + text(b) + "\" alt=\"result\"></div></td>";
}

std::string numbers(const ReportRow& r) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "max error %.5f at (%d, %d)%s%s<br>%.4f %% of pixels over threshold", r.max_error,
                r.max_x, r.max_y, r.max_channel.empty() ? "" : " in ", text(r.max_channel).c_str(),
                r.failed_percent);
  std::string out = buf;
  if (r.nonfinite_mismatches > 0) {
    out += "<br>" + std::to_string(r.nonfinite_mismatches) + " pixels finite on one side only";
  }
  return out;
}

std::string notes_block(const std::vector<std::string>& notes) {
  if (notes.empty()) return "";
  std::string out = "<div class=notes>";
  for (const std::string& n : notes) out += text(n) + "\n";
  return out + "</div>";
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", s);
  return buf;
}

// A failing or warning frame: every picture and the numbers.
std::string full_row(const ReportRow& r) {
  std::string h = "<tr class=\"" + std::string(is_failure(r.outcome) ? "fail" : "warn") +
                  "\"><td><b>" + text(r.case_name) + "</b><br>" +
                  (r.frame < 0 ? std::string("the whole shot")
                               : "frame " + std::to_string(r.frame) +
                                     "<br>t = " + seconds_text(r.time_s) + " s") +
                  "</td>";
  h += image_cell(r.ref_png, r.new_png, "reference") + image_cell(r.new_png, r.ref_png, "result") +
       image_cell(r.diff_png, "", "difference") + flicker_cell(r.ref_png, r.new_png);
  h += "<td><span class=label>" + std::string(label(r.outcome)) + "</span><br>";
  if (r.compared) h += numbers(r) + "<br><small>" + text(r.thresholds) + "</small>";
  h += notes_block(r.notes);
  return h + "</td></tr>\n";
}

// Any other frame: a thumbnail with its label, the numbers in its notes.
std::string thumbnail(const ReportRow& r, bool name_cases) {
  const std::string& src = !r.thumb_png.empty() ? r.thumb_png
                           : !r.ref_png.empty() ? r.ref_png
                                                : r.new_png;
  const char* kind = r.outcome == Outcome::ok        ? "ok"
                     : r.outcome == Outcome::updated ? "new"
                                                     : "other";
  std::string h = "<figure class=\"thumb " + std::string(kind) + "\">";
  const std::string alt = "frame " + std::to_string(r.frame);
  h += src.empty() ? "<div class=noimage>no image</div>"
                   : "<img src=\"" + text(src) + "\" alt=\"" + alt + "\">";
  h += "<figcaption>";
  if (name_cases) h += "<b>" + text(r.case_name) + "</b> ";
  h += "frame " + std::to_string(r.frame) + " <span class=label>" + std::string(label(r.outcome)) +
       "</span> <span class=dim>t " + seconds_text(r.time_s) + " s</span>";
  std::vector<std::string> notes = r.notes;
  if (r.compared) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "max error %.3g, %.4f %% over", r.max_error, r.failed_percent);
    notes.insert(notes.begin(), buf);
  }
  if (!notes.empty()) {
    h += "<details><summary>details</summary>" + notes_block(notes) + "</details>";
  }
  return h + "</figcaption></figure>\n";
}

// The page's behaviour, constant text: flipping an image with its `data-flip` on hover.
constexpr const char* kScript = R"(<script>
for (const img of document.querySelectorAll('img[data-flip]')) {
  const own = img.getAttribute('src'), other = img.getAttribute('data-flip');
  img.addEventListener('mouseenter', () => { img.src = other; });
  img.addEventListener('mouseleave', () => { img.src = own; });
}
</script>
)";

constexpr const char* kStyle = R"(<style>
* { box-sizing: border-box; }
body { font: 14px/1.35 sans-serif; background: #202124; color: #ddd; margin: 12px; }
h1 { font-size: 1.35em; margin: 0 0 0.4em; overflow-wrap: anywhere; }
h2 { font-size: 1.1em; margin: 1em 0 0.4em; }
.banner { padding: 0.5em 0.8em; margin-bottom: 0.6em; border-radius: 4px; overflow-wrap: anywhere; }
.bad { background: #7a1f1f; } .good { background: #1f5a2a; } .new { background: #1f3f6a; }
code { background: #333; padding: 1px 4px; white-space: pre-wrap; overflow-wrap: anywhere; }
ul.notes { margin: 0.3em 0; padding-left: 1.4em; overflow-wrap: anywhere; }
details.warnings { margin: 0.4em 0; overflow-wrap: anywhere; }
p.legend { margin: 0.4em 0; color: #aaa; font-size: 90%; overflow-wrap: anywhere; }
table.frames { border-collapse: collapse; width: 100%; table-layout: fixed; }
col.case { width: 10%; } col.pic { width: 17%; } col.result { width: 22%; }
td, th { border: 1px solid #444; padding: 3px 5px; vertical-align: top; overflow-wrap: anywhere; }
td img { width: 100%; height: auto; image-rendering: pixelated; display: block; }
.flicker { position: relative; }
.flicker img.top { position: absolute; left: 0; top: 0; animation: flick 1s steps(1) infinite; }
@keyframes flick { 50% { opacity: 0; } }
.label { font-weight: bold; } .fail .label { color: #ff7b72; } .warn .label { color: #e3b341; }
.ok .label { color: #7ee787; } .new .label { color: #79c0ff; }
.none { color: #777; text-align: center; }
.notes { font-size: 85%; white-space: pre-wrap; overflow-wrap: anywhere; }
.thumbs { display: flex; flex-wrap: wrap; gap: 6px; }
figure.thumb { margin: 0; width: 160px; padding: 3px; border: 1px solid #444; background: #2a2b2e;
  font-size: 12px; overflow-wrap: anywhere; }
figure.thumb img { width: 100%; height: auto; image-rendering: pixelated; display: block; }
figure.thumb.new { border-color: #1f6feb; }
.noimage { color: #777; text-align: center; padding: 2em 0; }
.dim { color: #999; }
details summary { cursor: pointer; color: #aaa; }
</style>
)";

}  // namespace

std::string write_report(const std::string& path, std::vector<ReportRow> rows, double seconds,
                         const ReportText& t) {
  std::stable_sort(rows.begin(), rows.end(), [](const ReportRow& a, const ReportRow& b) {
    return static_cast<int>(a.outcome) < static_cast<int>(b.outcome);
  });
  const auto full = [](const ReportRow& r) {
    return is_failure(r.outcome) || r.outcome == Outcome::warned;
  };
  const long failures = std::count_if(rows.begin(), rows.end(),
                                      [](const ReportRow& r) { return is_failure(r.outcome); });
  const long updated = std::count_if(
      rows.begin(), rows.end(), [](const ReportRow& r) { return r.outcome == Outcome::updated; });
  const long frames =
      std::count_if(rows.begin(), rows.end(), [](const ReportRow& r) { return r.frame >= 0; });
  bool name_cases = false;
  for (const ReportRow& r : rows) name_cases = name_cases || r.case_name != rows.front().case_name;

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>"
    << text(t.title) << "</title>\n"
    << kStyle << "</head><body>\n<h1>" << text(t.title) << "</h1>\n";
  const char* tone = failures ? "bad" : !t.updated_refs.empty() ? "new" : "good";
  h << "<div class=\"banner " << tone << "\" id=summary>" << frames << " frames, " << failures
    << " failing";
  if (updated) h << ", " << updated << " references written";
  h << ", " << static_cast<int>(seconds * 10 + 0.5) / 10.0 << " s.";
  if (!t.updated_refs.empty()) {
    h << " New references in <code>" << text(t.updated_refs)
      << "</code>: review them below, then commit the folder in a commit of its own.";
  } else if (!t.update_command.empty()) {
    h << " Regenerate references (then review and commit them in a commit of their own): <code>"
      << text(t.update_command) << "</code>";
  }
  h << "</div>\n";
  if (!t.notes.empty()) {
    h << "<ul class=notes id=notes>";
    for (const std::string& n : t.notes) h << "<li>" << text(n) << "</li>";
    h << "</ul>\n";
  }
  if (!t.warnings.empty()) {
    h << "<details class=warnings id=warnings><summary>" << t.warnings.size()
      << (t.warnings.size() == 1 ? " warning" : " warnings") << "</summary><ul>";
    for (const std::string& w : t.warnings) h << "<li>" << text(w) << "</li>";
    h << "</ul></details>\n";
  }
  h << "<p class=legend>" << text(t.compared)
    << " Failing and warning frames: Reference | Result (hover over either to flip) | "
       "|result &minus; reference| &times; 16 (alpha included; magenta: a value finite on one "
       "side only) | the two flickering. Every other frame: a thumbnail of its reference.</p>\n";

  if (std::any_of(rows.begin(), rows.end(), full)) {
    h << "<h2>Failing and warning frames</h2>\n<table class=frames id=failing>\n"
         "<colgroup><col class=case><col class=pic><col class=pic><col class=pic><col "
         "class=pic><col class=result></colgroup>\n"
         "<tr><th>case</th><th>Reference</th><th>Result</th><th>|diff| &times; "
         "16</th><th>Flicker</th><th>result</th></tr>\n";
    for (const ReportRow& r : rows) {
      if (full(r)) h << full_row(r);
    }
    h << "</table>\n";
  }
  if (!std::all_of(rows.begin(), rows.end(), full)) {
    h << "<h2>" << (updated ? "References" : "Passing frames")
      << "</h2>\n<div class=thumbs id=passing>\n";
    for (const ReportRow& r : rows) {
      if (!full(r)) h << thumbnail(r, name_cases);
    }
    h << "</div>\n";
  }
  h << kScript << "</body></html>\n";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << h.str();
  out.close();
  if (!out) return "cannot write " + path;
  return "";
}

}  // namespace xanim::scenes::check
