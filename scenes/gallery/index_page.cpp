// SPDX-License-Identifier: MIT
#include "scenes/gallery/index_page.h"

#include <cctype>

#include "base/json_text.h"
#include "base/markup_text.h"
#include "base/number_text.h"

namespace xanim::scenes::gallery {
namespace {

// Text of a file for the page: valid UTF-8, escaped for content and attributes.
std::string text(std::string_view raw) {
  return markup_escape(valid_utf8(raw));
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string plural(long n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

constexpr const char* kStyle = R"(
:root { color-scheme: light dark; --bg: #f4f4f2; --card: #fff; --ink: #1d1d1f; --dim: #666;
  --warn: #a66300; --fail: #b3261e; --line: #ddd; }
@media (prefers-color-scheme: dark) { :root { --bg: #1b1b1d; --card: #2a2a2d; --ink: #eee;
  --dim: #aaa; --warn: #f0a640; --fail: #ff7b72; --line: #444; } }
* { box-sizing: border-box; }
body { margin: 0; font: 14px/1.4 system-ui, sans-serif; background: var(--bg); color: var(--ink); }
header { position: sticky; top: 0; z-index: 1; background: var(--bg); padding: 12px 16px;
  border-bottom: 1px solid var(--line); display: flex; flex-wrap: wrap; gap: 8px 16px;
  align-items: center; }
header h1 { font-size: 18px; margin: 0; }
header .summary { color: var(--dim); }
header input, header select { font: inherit; padding: 4px 8px; }
header input { width: 18em; }
main { display: grid; grid-template-columns: repeat(auto-fill, minmax(260px, 1fr)); gap: 12px;
  padding: 16px; }
.card { background: var(--card); border: 1px solid var(--line); border-radius: 6px;
  overflow: hidden; display: flex; flex-direction: column; }
.card[hidden] { display: none; }
.card.warnings { border-color: var(--warn); }
.card.failed { border-color: var(--fail); }
.media { position: relative; background: #8a8a8a; aspect-ratio: 16 / 9; cursor: pointer; }
.media img, .media video { position: absolute; inset: 0; width: 100%; height: 100%;
  object-fit: contain; display: block; }
.media.none { cursor: default; display: flex; align-items: center; justify-content: center;
  color: #fff; font-weight: 600; }
.media.playing img { visibility: hidden; }
.media:focus-visible { outline: 3px solid #4a90d9; outline-offset: -3px; }
.body { padding: 8px 10px 10px; display: flex; flex-direction: column; gap: 2px; }
.name { font-weight: 600; overflow-wrap: anywhere; margin: 0; font-size: 14px; }
.meta { color: var(--dim); margin: 0; }
.error { color: var(--fail); white-space: pre-wrap; overflow-wrap: anywhere; margin: 4px 0 0;
  font-size: 12px; max-height: 9em; overflow: auto; }
details { font-size: 12px; color: var(--warn); }
details ul { margin: 4px 0; padding-left: 18px; overflow-wrap: anywhere; }
.links { margin: 4px 0 0; font-size: 12px; }
.links a { margin-right: 10px; }
footer { color: var(--dim); padding: 0 16px 16px; font-size: 12px; }
)";

constexpr const char* kScript = R"(
(function () {
  'use strict';
  const cards = Array.from(document.querySelectorAll('.card'));
  const filter = document.getElementById('filter');
  const show = document.getElementById('show');
  const count = document.getElementById('count');
  function apply() {
    const q = filter.value.trim().toLowerCase();
    const mode = show.value;
    let shown = 0;
    for (const card of cards) {
      const outcome = card.dataset.outcome;
      const byName = q === '' || card.dataset.name.includes(q);
      const byOutcome = mode === 'all' ||
          (mode === 'problems' && outcome !== 'ok') || (mode === 'failed' && outcome === 'failed');
      card.hidden = !(byName && byOutcome);
      if (!card.hidden) shown++;
    }
    count.textContent = shown + ' of ' + cards.length + (cards.length === 1 ? ' card' : ' cards');
  }
  filter.addEventListener('input', apply);
  show.addEventListener('change', apply);
  function start(media) {
    let video = media.querySelector('video');
    if (!video) {
      video = document.createElement('video');
      video.muted = true;
      video.loop = true;
      video.playsInline = true;
      video.src = media.dataset.movie;
      media.appendChild(video);
    }
    media.classList.add('playing');
    const playing = video.play();
    if (playing) playing.catch(function () {});
  }
  function stop(media) {
    const video = media.querySelector('video');
    if (video) video.pause();
    media.classList.remove('playing');
  }
  for (const media of document.querySelectorAll('.media[data-movie]')) {
    media.addEventListener('mouseenter', function () { start(media); });
    media.addEventListener('mouseleave', function () { if (!media.dataset.pinned) stop(media); });
    function toggle() {
      if (media.dataset.pinned) { delete media.dataset.pinned; stop(media); }
      else { media.dataset.pinned = '1'; start(media); }
    }
    media.addEventListener('click', toggle);
    media.addEventListener('keydown', function (e) {
      if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); toggle(); }
    });
  }
  apply();
})();
)";

std::string card(const FileEntry& f, const SetEntry* set) {
  const bool failed = set ? set->failure.has_value() : f.outcome == Outcome::failed;
  const std::string outcome = failed                     ? "failed"
                              : f.outcome == Outcome::ok ? "ok"
                                                         : to_string(f.outcome);
  const std::string label = set ? set->label : "";
  std::string html = "<article class=\"card " + outcome + "\" data-outcome=\"" + outcome +
                     "\" data-name=\"" + text(lower(f.name + " " + label)) + "\">\n";
  if (set && !set->movie.empty()) {
    html += "<div class=\"media\" tabindex=\"0\" role=\"button\" aria-label=\"play " +
            text(f.name + " " + label) + "\" data-movie=\"" + text(set->movie) + "\"><img src=\"" +
            text(set->poster) + "\" alt=\"\" loading=\"lazy\"></div>\n";
  } else {
    html += std::string("<div class=\"media none\">") +
            (f.outcome == Outcome::skipped ? "skipped" : "failed") + "</div>\n";
  }
  html += "<div class=\"body\">\n<h2 class=\"name\" title=\"" + text(f.source) + "\">" +
          text(f.name) + "</h2>\n";
  if (set) {
    std::string meta = text(set->label);
    if (!set->failure) {
      meta += " · " + plural(set->frames, "frame", "frames") + " · " + format_g(set->duration_s) +
              " s at " + format_g(set->fps) + " fps";
    }
    html += "<p class=\"meta set\">" + meta + "</p>\n";
  }
  if (f.triangles >= 0) {
    html += "<p class=\"meta stats\">" + plural(f.triangles, "triangle", "triangles") + " · " +
            plural(f.bones, "bone", "bones") + " · " +
            plural(static_cast<long>(f.warnings.size()), "warning", "warnings") + "</p>\n";
  }
  if (!f.warnings.empty()) {
    html += "<details class=\"warnings\"><summary>" +
            plural(static_cast<long>(f.warnings.size()), "warning", "warnings") +
            "</summary><ul>\n";
    for (const std::string& w : f.warnings) html += "<li>" + text(w) + "</li>\n";
    html += "</ul></details>\n";
  }
  const std::optional<Failure>& failure = set ? set->failure : f.failure;
  if (failure) {
    html += "<p class=\"error\" data-kind=\"" + text(failure->kind) + "\">" + text(failure->kind) +
            ": " + text(failure->message) + "</p>\n";
  }
  if (set && !set->movie.empty()) {
    html += "<p class=\"links\"><a href=\"" + text(set->movie) + "\">movie</a><a href=\"" +
            text(set->contact_sheet) + "\">contact sheet</a>";
    if (!set->page.empty()) {
      html += "<a class=\"page\" href=\"" + text(set->page) + "\">behaviour page</a>";
    }
    html += "</p>\n";
  }
  html += "</div>\n</article>\n";
  return html;
}

}  // namespace

const char* index_style() {
  return kStyle;
}

std::string index_html(const std::vector<FileEntry>& files, const IndexOptions& options) {
  const GallerySummary summary = summarize(files);
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + text(options.title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n";
  html += "<body>\n<header>\n<h1>" + text(options.title) + "</h1>\n";
  std::string counts = plural(static_cast<long>(summary.files), "file", "files") + ": " +
                       std::to_string(summary.ok) + " ok";
  if (summary.warnings) counts += ", " + std::to_string(summary.warnings) + " with warnings";
  if (summary.skipped) counts += ", " + std::to_string(summary.skipped) + " skipped";
  if (summary.failed) counts += ", " + std::to_string(summary.failed) + " failed";
  html += "<span class=\"summary\" id=\"summary\">" + text(counts) + "</span>\n";
  html +=
      "<input id=\"filter\" type=\"search\" placeholder=\"filter by name\" "
      "aria-label=\"filter by name\">\n";
  html +=
      "<select id=\"show\" aria-label=\"show\"><option value=\"all\">all files</option>"
      "<option value=\"problems\">has warnings or failed</option>"
      "<option value=\"failed\">failed</option></select>\n";
  html += "<span class=\"summary\" id=\"count\"></span>\n</header>\n<main id=\"grid\">\n";
  for (const FileEntry& f : files) {
    if (f.sets.empty()) {
      html += card(f, nullptr);
    } else {
      for (const SetEntry& set : f.sets) html += card(f, &set);
    }
  }
  html += "</main>\n<footer>";
  std::string flags;
  for (const std::string& s : options.settings) flags += (flags.empty() ? "" : " ") + s;
  if (!flags.empty()) html += "render flags: <code>" + text(flags) + "</code> · ";
  html += "details of every file: <a href=\"gallery.json\">gallery.json</a>";
  if (!options.generator.empty()) html += " · made by " + text(options.generator);
  html += "</footer>\n<script>" + std::string(kScript) + "</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace xanim::scenes::gallery
