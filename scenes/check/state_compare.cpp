// SPDX-License-Identifier: MIT
#include "scenes/check/state_compare.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/text_location.h"

namespace xanim::scenes::check {
namespace {

using nlohmann::json;

std::string shown(const json& v) {
  std::string s = v.dump(-1, ' ', false, json::error_handler_t::replace);
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

void compare(const json& a, const json& b, const std::string& where, double tolerance,
             std::vector<std::string>& out) {
  constexpr std::size_t kMaxDifferences = 20;
  if (out.size() >= kMaxDifferences) return;
  auto differ = [&] {
    out.push_back(where + ": " + shown(a) + " here, " + shown(b) + " in the reference");
  };
  if (a.is_number() && b.is_number()) {
    if (a.is_number_integer() && b.is_number_integer()) {
      if (a != b) differ();
      return;
    }
    const double x = a.get<double>(), y = b.get<double>();
    if (!(std::abs(x - y) <= tolerance * std::max({1.0, std::abs(x), std::abs(y)}))) differ();
    return;
  }
  if (a.type() != b.type()) {
    differ();
    return;
  }
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string key = where.empty() ? it.key() : where + "." + it.key();
      if (!b.contains(it.key())) {
        out.push_back(key + ": " + shown(it.value()) + " here, absent in the reference");
        continue;
      }
      compare(it.value(), b.at(it.key()), key, tolerance, out);
    }
    for (auto it = b.begin(); it != b.end(); ++it) {
      if (!a.contains(it.key())) {
        out.push_back((where.empty() ? it.key() : where + "." + it.key()) + ": absent here, " +
                      shown(it.value()) + " in the reference");
      }
    }
    return;
  }
  if (a.is_array()) {
    if (a.size() != b.size()) {
      out.push_back(where + ": " + std::to_string(a.size()) + " entries here, " +
                    std::to_string(b.size()) + " in the reference");
    }
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
      compare(a[i], b[i], where + "[" + std::to_string(i) + "]", tolerance, out);
    }
    return;
  }
  if (a != b) differ();
}

// `file` names the reference's file, the errors' place; empty for the fresh timeline, which the
// message names instead (it is no file of the user's).
Expected<json> parse_timeline(const std::string& text, const std::string& file) {
  auto fail = [&](const std::string& what, FileLocation where) {
    if (file.empty()) return unexpected(Error("the fresh timeline: " + what));
    return unexpected(Error(what, std::move(where)));
  };
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    return fail("not valid JSON", location_of_byte(text, e.byte, file));
  }
  if (!j.is_object() || !j.contains("frames") || !j["frames"].is_array()) {
    return fail("not a timeline (no \"frames\" array; SCENE-AND-TIMELINE.md)", {file});
  }
  for (const json& f : j["frames"]) {
    if (!f.is_object() || !f.contains("frame") || !f["frame"].is_number_integer()) {
      return fail("a frame without a \"frame\" number", {file});
    }
  }
  return j;
}

}  // namespace

Expected<StateComparison> compare_timelines(const std::string& fresh_json,
                                            const std::string& ref_json,
                                            const std::string& ref_name, double tolerance) {
  auto fresh = parse_timeline(fresh_json, "");
  if (!fresh) return unexpected(fresh.error());
  auto ref = parse_timeline(ref_json, ref_name);
  if (!ref) return unexpected(ref.error());
  StateComparison result;
  for (const char* key : {"schema", "fps", "start"}) {
    const bool in_fresh = fresh->contains(key), in_ref = ref->contains(key);
    if (in_fresh && in_ref) {
      compare((*fresh)[key], (*ref)[key], key, tolerance, result.global);
    } else if (in_fresh != in_ref) {
      result.global.push_back(std::string(key) +
                              (in_fresh ? ": absent in the reference" : ": absent here"));
    }
  }
  std::map<long, const json*> by_frame;
  for (const json& f : (*ref)["frames"]) by_frame[f["frame"].get<long>()] = &f;
  for (const json& f : (*fresh)["frames"]) {
    const long k = f["frame"].get<long>();
    std::vector<std::string>& differences = result.frames[k];
    const auto it = by_frame.find(k);
    if (it == by_frame.end()) {
      differences.push_back("frame " + std::to_string(k) + " is not in " + ref_name);
      continue;
    }
    compare(f, *it->second, "", tolerance, differences);
  }
  return result;
}

}  // namespace xanim::scenes::check
