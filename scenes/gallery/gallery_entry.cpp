// SPDX-License-Identifier: MIT
#include "scenes/gallery/gallery_entry.h"

#include <nlohmann/json.hpp>

#include "base/json_text.h"

namespace xanim::scenes::gallery {
namespace {

using Json = nlohmann::ordered_json;

Json failure_json(const std::optional<Failure>& f) {
  if (!f) return nullptr;
  // Messages quote file contents and names: make them valid UTF-8 so every reader takes them.
  return Json{{"kind", f->kind}, {"message", valid_utf8(f->message)}};
}

std::optional<Failure> failure_from(const Json& j) {
  if (j.is_null()) return std::nullopt;
  return Failure{j.at("kind").get<std::string>(), j.at("message").get<std::string>()};
}

std::optional<Outcome> outcome_named(const std::string& name) {
  for (Outcome o : {Outcome::ok, Outcome::warnings, Outcome::skipped, Outcome::failed}) {
    if (name == to_string(o)) return o;
  }
  return std::nullopt;
}

}  // namespace

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::ok:
      return "ok";
    case Outcome::warnings:
      return "warnings";
    case Outcome::skipped:
      return "skipped";
    case Outcome::failed:
      return "failed";
  }
  return "failed";
}

Json entry_json(const FileEntry& e) {
  Json sets = Json::array();
  for (const SetEntry& s : e.sets) {
    sets.push_back(
        Json{{"label", valid_utf8(s.label)},
             {"set", s.set ? Json(valid_utf8(*s.set)) : Json(nullptr)},
             {"outcome", s.failure ? "failed" : "ok"},
             {"frames", s.frames},
             {"fps", s.fps},
             {"duration_s", s.duration_s},
             {"movie", s.movie.empty() ? Json(nullptr) : Json(s.movie)},
             {"poster", s.poster.empty() ? Json(nullptr) : Json(s.poster)},
             {"contact_sheet", s.contact_sheet.empty() ? Json(nullptr) : Json(s.contact_sheet)},
             {"page", s.page.empty() ? Json(nullptr) : Json(s.page)},
             {"error", failure_json(s.failure)}});
  }
  Json warnings = Json::array();
  for (const std::string& w : e.warnings) warnings.push_back(valid_utf8(w));
  auto count = [](long v) { return v < 0 ? Json(nullptr) : Json(v); };
  return Json{{"name", valid_utf8(e.name)},
              {"id", e.id},
              {"source", valid_utf8(e.source)},
              {"bytes", e.bytes},
              {"hash", e.hash},
              {"settings", e.key},
              {"outcome", to_string(e.outcome)},
              {"error", failure_json(e.failure)},
              {"triangles", count(e.triangles)},
              {"meshes", count(e.meshes)},
              {"bones", count(e.bones)},
              {"animation_sets", count(e.animation_sets)},
              {"warnings", warnings},
              {"sets", sets},
              {"elapsed_s", e.elapsed_s}};
}

Expected<FileEntry> entry_from_json(const Json& j) {
  try {
    FileEntry e;
    e.name = j.at("name").get<std::string>();
    e.id = j.at("id").get<std::string>();
    e.source = j.at("source").get<std::string>();
    e.bytes = j.at("bytes").get<std::uintmax_t>();
    e.hash = j.at("hash").get<std::string>();
    e.key = j.at("settings").get<std::string>();
    const auto outcome = outcome_named(j.at("outcome").get<std::string>());
    if (!outcome) return unexpected("unknown outcome");
    e.outcome = *outcome;
    e.failure = failure_from(j.at("error"));
    auto count = [&](const char* key) { return j.at(key).is_null() ? -1L : j.at(key).get<long>(); };
    e.triangles = count("triangles");
    e.meshes = count("meshes");
    e.bones = count("bones");
    e.animation_sets = count("animation_sets");
    e.warnings = j.at("warnings").get<std::vector<std::string>>();
    auto text = [](const Json& v) { return v.is_null() ? std::string() : v.get<std::string>(); };
    for (const Json& s : j.at("sets")) {
      SetEntry set;
      set.label = s.at("label").get<std::string>();
      if (!s.at("set").is_null()) set.set = s.at("set").get<std::string>();
      set.frames = s.at("frames").get<long>();
      set.fps = s.at("fps").get<double>();
      set.duration_s = s.at("duration_s").get<double>();
      set.movie = text(s.at("movie"));
      set.poster = text(s.at("poster"));
      set.contact_sheet = text(s.at("contact_sheet"));
      set.page = text(s.at("page"));
      set.failure = failure_from(s.at("error"));
      e.sets.push_back(std::move(set));
    }
    e.elapsed_s = j.at("elapsed_s").get<double>();
    return e;
  } catch (const Json::exception& ex) {
    return unexpected(std::string("not a gallery entry: ") + ex.what());
  }
}

GallerySummary summarize(const std::vector<FileEntry>& files) {
  GallerySummary s;
  s.files = files.size();
  for (const FileEntry& f : files) {
    switch (f.outcome) {
      case Outcome::ok:
        ++s.ok;
        break;
      case Outcome::warnings:
        ++s.warnings;
        break;
      case Outcome::skipped:
        ++s.skipped;
        break;
      case Outcome::failed:
        ++s.failed;
        break;
    }
    for (const SetEntry& set : f.sets) s.movies += set.movie.empty() ? 0 : 1;
    (f.reused ? s.reused : s.rendered) += 1;
  }
  return s;
}

std::string summary_text(const GallerySummary& s) {
  auto plural = [](std::size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  std::string text = plural(s.files, "file", "files") + ": " + std::to_string(s.ok) + " ok";
  if (s.warnings) text += ", " + std::to_string(s.warnings) + " with warnings";
  if (s.skipped) text += ", " + std::to_string(s.skipped) + " skipped";
  if (s.failed) text += ", " + std::to_string(s.failed) + " failed";
  text += "; " + plural(s.movies, "movie", "movies") + " (" + plural(s.rendered, "file", "files") +
          " processed, " + std::to_string(s.reused) + " up to date)";
  return text;
}

}  // namespace xanim::scenes::gallery
