// SPDX-License-Identifier: MIT
#include "scenes/gallery/gallery_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <numbers>
#include <system_error>
#include <thread>

#include <nlohmann/json.hpp>

#include "base/json_text.h"
#include "base/markup_text.h"
#include "base/number_text.h"
#include "base/output_file.h"
#include "scenes/farm/process.h"
#include "scenes/gallery/index_page.h"

namespace xanim::scenes::gallery {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string text(std::string_view raw) {
  return markup_escape(valid_utf8(raw));
}

std::string coordinates(const double v[3]) {
  return format_g(v[0]) + "," + format_g(v[1]) + "," + format_g(v[2]);
}

// The bind-pose bound `xanim info --json` reports, or nullopt (no vertex, or info failed: the
// side's own work then reports why).
std::optional<Bound> bound_of(const GalleryFile& file, const GallerySettings& s) {
  std::vector<std::string> argv = {s.xanim, "info", file.source.string(), "--json"};
  argv.insert(argv.end(), s.info_flags.begin(), s.info_flags.end());
  farm::ProcessOptions options;
  options.timeout_s = s.file_timeout_s;
  options.stop = s.stop;
  auto run = farm::run_process(argv, options);
  if (!run || !run->succeeded()) return std::nullopt;
  try {
    const Json info = Json::parse(run->out);
    const Json& b = info.at("bound");
    if (b.is_null()) return std::nullopt;
    Bound bound;
    for (int i = 0; i < 3; ++i) {
      bound.min[i] = b.at("min").at(i).get<double>();
      bound.max[i] = b.at("max").at(i).get<double>();
    }
    return bound;
  } catch (const Json::exception&) {
    return std::nullopt;
  }
}

std::optional<double> flag_value(const std::vector<std::string>& flags, const std::string& name) {
  for (std::size_t i = 0; i + 1 < flags.size(); ++i) {
    if (flags[i] == name) return std::strtod(flags[i + 1].c_str(), nullptr);
  }
  return std::nullopt;
}

bool has_flag(const std::vector<std::string>& flags, const std::string& name) {
  return std::find(flags.begin(), flags.end(), name) != flags.end();
}

const SetEntry* set_labelled(const std::optional<FileEntry>& e, const std::string& label) {
  if (!e) return nullptr;
  for (const SetEntry& s : e->sets) {
    if (s.label == label) return &s;
  }
  return nullptr;
}

std::string side_html(const char* which, const std::optional<FileEntry>& e, const SetEntry* set) {
  std::string html = std::string("<p class=\"meta side\"><b>") + which + "</b> ";
  if (!e) return html + "not in this folder</p>\n";
  html += text(e->name);
  if (e->triangles >= 0) {
    html += " · " + std::to_string(e->triangles) + " triangles · " + std::to_string(e->bones) +
            " bones · " + std::to_string(e->warnings.size()) + " warnings";
  }
  if (set && !set->failure) {
    html += " · " + std::to_string(set->frames) + " frames · " + format_g(set->duration_s) + " s";
  }
  html += "</p>\n";
  const std::optional<Failure>& f = set ? set->failure : e->failure;
  if (f) html += "<p class=\"error\">" + text(f->kind) + ": " + text(f->message) + "</p>\n";
  return html;
}

constexpr const char* kCompareStyle = R"(
.compare .layer-a, .compare .layer-b { position: absolute; inset: 0; }
.compare .media img, .compare .media video { pointer-events: none; }
.compare .layer-b { clip-path: inset(0 0 0 var(--split, 50%)); }
.compare .media.flipped .layer-b { clip-path: none; }
.compare .media.flipped .layer-a { visibility: hidden; }
.compare .divider { position: absolute; top: 0; bottom: 0; left: var(--split, 50%); width: 2px;
  background: #fff8; pointer-events: none; }
.compare .media.flipped .divider { display: none; }
.compare .tag { position: absolute; top: 4px; font: 600 11px system-ui; color: #fff;
  background: #0008; padding: 1px 4px; border-radius: 3px; }
.compare .tag.a { left: 4px; } .compare .tag.b { right: 4px; }
.controls { display: flex; gap: 8px; align-items: center; font-size: 12px; }
.controls input { flex: 1; }
)";

constexpr const char* kCompareScript = R"(
(function () {
  'use strict';
  const cards = Array.from(document.querySelectorAll('.card'));
  const filter = document.getElementById('filter');
  const show = document.getElementById('show');
  const count = document.getElementById('count');
  function apply() {
    const q = filter.value.trim().toLowerCase();
    let shown = 0;
    for (const card of cards) {
      const o = card.dataset.outcome;
      const byOutcome = show.value === 'all' || (show.value === 'problems' && o !== 'ok') ||
          (show.value === 'failed' && o === 'failed');
      card.hidden = !((q === '' || card.dataset.name.includes(q)) && byOutcome);
      if (!card.hidden) shown++;
    }
    count.textContent = shown + ' of ' + cards.length + (cards.length === 1 ? ' pair' : ' pairs');
  }
  filter.addEventListener('input', apply);
  show.addEventListener('change', apply);
  for (const card of cards) {
    const media = card.querySelector('.media');
    const slider = card.querySelector('input[type=range]');
    const flip = card.querySelector('button.flip');
    if (!media || !slider) continue;
    slider.addEventListener('input', function () { media.style.setProperty('--split', slider.value + '%'); });
    flip.addEventListener('click', function () { media.classList.toggle('flipped'); });
    const movies = Array.from(media.querySelectorAll('[data-movie]'));
    function start() {
      for (const layer of movies) {
        let v = layer.querySelector('video');
        if (!v) {
          v = document.createElement('video');
          v.muted = true; v.loop = true; v.playsInline = true; v.src = layer.dataset.movie;
          layer.appendChild(v);
        }
        v.currentTime = 0;
        const p = v.play();
        if (p) p.catch(function () {});
      }
    }
    function stop() { for (const v of media.querySelectorAll('video')) v.pause(); }
    media.addEventListener('mouseenter', start);
    media.addEventListener('mouseleave', stop);
  }
  apply();
})();
)";

std::string layer(const char* which, const std::string& prefix, const SetEntry* set) {
  std::string html = std::string("<div class=\"layer-") + which + "\"";
  if (set && !set->movie.empty()) {
    html += " data-movie=\"" + text(prefix + set->movie) + "\"><img src=\"" +
            text(prefix + set->poster) + "\" alt=\"\">";
  } else {
    html += ">";
  }
  return html + "</div>";
}

std::string compare_html(const std::vector<CompareEntry>& pairs, const GalleryRequest& request,
                         const std::string& other) {
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<title>xanim gallery: compare</title>\n<style>" + std::string(index_style()) +
          kCompareStyle + "</style>\n</head>\n<body>\n<header>\n<h1>xanim gallery: compare</h1>\n";
  std::string inputs;
  for (const std::string& i : request.inputs) inputs += (inputs.empty() ? "" : ", ") + i;
  html += "<span class=\"summary\">A " + text(inputs) + " · B " + text(other) + "</span>\n";
  html +=
      "<input id=\"filter\" type=\"search\" placeholder=\"filter by name\" "
      "aria-label=\"filter by name\">\n<select id=\"show\" aria-label=\"show\">"
      "<option value=\"all\">all pairs</option><option value=\"problems\">has warnings or "
      "failed</option><option value=\"failed\">failed</option></select>\n"
      "<span class=\"summary\" id=\"count\"></span>\n</header>\n<main id=\"grid\">\n";
  for (const CompareEntry& p : pairs) {
    std::vector<std::string> labels;
    for (const auto* side : {&p.a, &p.b}) {
      if (!*side) continue;
      for (const SetEntry& s : (*side)->sets) {
        if (std::find(labels.begin(), labels.end(), s.label) == labels.end())
          labels.push_back(s.label);
      }
    }
    if (labels.empty()) labels.push_back("");
    for (const std::string& label : labels) {
      const SetEntry* sa = set_labelled(p.a, label);
      const SetEntry* sb = set_labelled(p.b, label);
      const bool failed = !p.a || !p.b || p.a->outcome == Outcome::failed ||
                          p.b->outcome == Outcome::failed || !sa || !sb;
      const bool warned = (p.a && !p.a->warnings.empty()) || (p.b && !p.b->warnings.empty());
      const std::string outcome = failed ? "failed" : warned ? "warnings" : "ok";
      html += "<article class=\"card compare " + outcome + "\" data-outcome=\"" + outcome +
              "\" data-name=\"" + text(p.name + " " + label) + "\">\n";
      html += "<div class=\"media\">" + layer("a", "a/", sa) + layer("b", "b/", sb) +
              "<div class=\"divider\"></div><span class=\"tag a\">A</span>"
              "<span class=\"tag b\">B</span></div>\n";
      html += "<div class=\"body\">\n<h2 class=\"name\">" + text(p.name) + "</h2>\n";
      if (!label.empty()) html += "<p class=\"meta set\">" + text(label) + "</p>\n";
      html +=
          "<p class=\"controls\"><input type=\"range\" min=\"0\" max=\"100\" value=\"50\" "
          "aria-label=\"split between A and B\"><button class=\"flip\" type=\"button\">flip "
          "A/B</button></p>\n";
      html += side_html("A", p.a, sa) + side_html("B", p.b, sb) + "</div>\n</article>\n";
    }
  }
  html +=
      "</main>\n<footer>one camera per pair, from both bounds · details: <a "
      "href=\"gallery.json\">gallery.json</a> · made by " +
      text(request.generator) + "</footer>\n<script>" + kCompareScript +
      "</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace

Expected<std::vector<ComparePair>> compare_pairs(const std::string& a, const std::string& b,
                                                 const std::vector<std::string>& globs) {
  std::error_code ec;
  const bool a_dir = fs::is_directory(a, ec), b_dir = fs::is_directory(b, ec);
  for (const std::string& input : {a, b}) {
    if (!fs::exists(input, ec))
      return unexpected(input + ": no such file or folder", ErrorKind::input);
  }
  if (a_dir != b_dir) {
    return unexpected(Error(
        "--compare pairs two folders or two files; " + a + " and " + b + " are a folder and a file",
        ErrorKind::usage));
  }
  std::vector<ComparePair> pairs;
  if (!a_dir) {
    ComparePair p;
    p.name = fs::path(a).filename().string() + " | " + fs::path(b).filename().string();
    auto fa = find_models({a}), fb = find_models({b});
    if (!fa) return unexpected(fa.error());
    if (!fb) return unexpected(fb.error());
    p.a = fa->front();
    p.b = fb->front();
    pairs.push_back(std::move(p));
    return pairs;
  }
  std::map<std::string, ComparePair> by_path;
  FindOptions find;
  find.globs = globs;
  for (const auto& [root, side] : {std::pair{a, 0}, std::pair{b, 1}}) {
    auto files = find_models({root}, find);
    if (!files) continue;  // a folder without files: every pair has that side missing
    for (const GalleryFile& f : *files) {
      const std::string relative = f.source.lexically_relative(root).generic_string();
      ComparePair& p = by_path[relative];
      p.name = relative;
      (side == 0 ? p.a : p.b) = f;
    }
  }
  if (by_path.empty()) {
    return unexpected("found no .x file under " + a + " or " + b, ErrorKind::input);
  }
  for (auto& [name, p] : by_path) pairs.push_back(std::move(p));
  return pairs;
}

std::vector<std::string> shared_camera_flags(const std::optional<Bound>& a,
                                             const std::optional<Bound>& b, double fov_deg,
                                             double elevation_deg) {
  if (!a && !b) return {};
  Bound u = a ? *a : *b;
  if (a && b) {
    for (int i = 0; i < 3; ++i) {
      u.min[i] = std::min(a->min[i], b->min[i]);
      u.max[i] = std::max(a->max[i], b->max[i]);
    }
  }
  double centre[3], radius2 = 0;
  for (int i = 0; i < 3; ++i) {
    centre[i] = 0.5 * (u.min[i] + u.max[i]);
    radius2 += 0.25 * (u.max[i] - u.min[i]) * (u.max[i] - u.min[i]);
  }
  const double radius = std::max(std::sqrt(radius2), 1e-6);
  const double half_fov = 0.5 * fov_deg * std::numbers::pi / 180.0;
  const double distance = 1.1 * radius / std::sin(half_fov);
  const double elevation = elevation_deg * std::numbers::pi / 180.0;
  const double from[3] = {centre[0], centre[1] + distance * std::sin(elevation),
                          centre[2] - distance * std::cos(elevation)};
  return {"--camera-from", coordinates(from), "--camera-to", coordinates(centre)};
}

Expected<CompareResult> run_compare(GalleryRequest request, const std::string& other) {
  const std::vector<std::string>& flags = request.settings.render_flags;
  if (request.inputs.size() != 1) {
    return unexpected(Error("--compare takes one folder or file on each side", ErrorKind::usage));
  }
  for (const char* refused : {"--turntable", "--azimuth", "--elevation", "--margin", "--up-axis"}) {
    if (has_flag(flags, refused) && !has_flag(flags, "--camera-from")) {
      return unexpected(Error(std::string("--compare renders both sides with one fixed camera made "
                                          "from both bounds; ") +
                                  refused +
                                  " needs the automatic camera: give --camera-from "
                                  "(and --camera-to) instead",
                              ErrorKind::usage));
    }
  }
  auto pairs = compare_pairs(request.inputs[0], other, request.globs);
  if (!pairs) return unexpected(pairs.error());
  std::error_code ec;
  fs::create_directories(request.out / "a" / "files", ec);
  fs::create_directories(request.out / "b" / "files", ec);
  if (ec) {
    return unexpected(
        request.out.string() + ": cannot create the gallery's folder: " + ec.message(),
        ErrorKind::output);
  }
  if (request.settings.threads < 0) {
    request.settings.threads = threads_per_job(request.jobs, std::thread::hardware_concurrency());
  }
  const double fov = flag_value(flags, "--fov").value_or(40.0);
  CompareResult result;
  result.pairs.resize(pairs->size());
  std::mutex lock;
  std::size_t next = 0;
  auto worker = [&]() {
    for (;;) {
      std::size_t i;
      {
        std::lock_guard<std::mutex> guard(lock);
        if (next >= pairs->size()) return;
        i = next++;
      }
      const ComparePair& p = (*pairs)[i];
      CompareEntry entry;
      entry.name = p.name;
      GallerySettings side = request.settings;
      if (!has_flag(flags, "--camera-from")) {
        const std::optional<Bound> ba = p.a ? bound_of(*p.a, side) : std::nullopt;
        const std::optional<Bound> bb = p.b ? bound_of(*p.b, side) : std::nullopt;
        entry.camera = shared_camera_flags(ba, bb, fov);
        side.render_flags.insert(side.render_flags.end(), entry.camera.begin(), entry.camera.end());
      }
      for (const auto& [file, out, slot] : {std::tuple{&p.a, request.out / "a", &entry.a},
                                            std::tuple{&p.b, request.out / "b", &entry.b}}) {
        if (!*file) continue;
        if (side.stop && side.stop->load()) break;
        auto reused = reusable_entry(**file, out, side);
        *slot = reused ? std::move(*reused) : process_file(**file, out, side);
      }
      std::lock_guard<std::mutex> guard(lock);
      result.pairs[i] = std::move(entry);
    }
  };
  const int jobs = std::clamp(request.jobs, 1, static_cast<int>(pairs->size()));
  std::vector<std::thread> workers;
  for (int j = 1; j < jobs; ++j) workers.emplace_back(worker);
  worker();
  for (std::thread& t : workers) t.join();
  result.interrupted = request.settings.stop && request.settings.stop->load();

  Json list = Json::array();
  for (const CompareEntry& p : result.pairs) {
    const bool failed =
        !p.a || !p.b || p.a->outcome == Outcome::failed || p.b->outcome == Outcome::failed;
    result.failed += failed ? 1 : 0;
    list.push_back(Json{{"name", valid_utf8(p.name)},
                        {"outcome", failed ? "failed" : "ok"},
                        {"camera", p.camera},
                        {"a", p.a ? entry_json(*p.a) : Json(nullptr)},
                        {"b", p.b ? entry_json(*p.b) : Json(nullptr)}});
  }
  const Json doc = {{"schema", "xanim-gallery/1"},
                    {"mode", "compare"},
                    {"generator", request.generator},
                    {"inputs", {valid_utf8(request.inputs[0]), valid_utf8(other)}},
                    {"globs", request.globs},
                    {"settings", {{"render_flags", flags}}},
                    {"summary", {{"pairs", result.pairs.size()}, {"failed", result.failed}}},
                    {"pairs", list}};
  if (auto w = write_text_file((request.out / "gallery.json").string(), doc.dump(2) + "\n"); !w) {
    return unexpected(Error(w.error().message, ErrorKind::output));
  }
  if (auto w = write_text_file((request.out / "index.html").string(),
                               compare_html(result.pairs, request, other));
      !w) {
    return unexpected(Error(w.error().message, ErrorKind::output));
  }
  return result;
}

}  // namespace xanim::scenes::gallery
