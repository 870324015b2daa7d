// SPDX-License-Identifier: MIT
#include "scenes/file/scene_file.h"

#include "anim/names.h"
#include "base/json_text.h"
#include "base/limits.h"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>

namespace xanim::scenes::file {

xanim::Error scene_error(const SceneSpec& spec, SourcePos pos, std::string_view field,
                         std::string_view what) {
  std::string message;
  if (!field.empty()) message = std::string(field) + ": ";
  message += what;
  return xanim::Error(std::move(message),
                      xanim::FileLocation{spec.file.string(), static_cast<long>(pos.line),
                                          static_cast<long>(pos.column)});
}

std::optional<SourcePos> SceneSpec::pos_of(std::string_view field) const {
  const auto it = field_pos.find(field);
  if (it == field_pos.end()) return std::nullopt;
  return it->second;
}

namespace {

using Kind = JsonValue::Kind;

// Reads typed fields out of the JSON tree, stopping at the first error.
class Reader {
 public:
  explicit Reader(SceneSpec& spec) : spec_(spec) {}

  bool ok() const { return !error_; }
  const xanim::Error& error() const { return *error_; }

  bool fail(SourcePos pos, std::string_view field, std::string_view what) {
    if (!error_) error_ = scene_error(spec_, pos, field, what);
    return false;
  }

  // Every member must be one of `known`; the error points at the offending key.
  // Every member must be one of `known`; the error points at the offending key. Records where
  // each member's key is (SceneSpec::field_pos), for messages about a field given correctly.
  bool only_fields(const JsonValue& obj, std::string_view field,
                   std::initializer_list<std::string_view> known) {
    for (const auto& m : obj.members()) {
      bool found = false;
      for (std::string_view k : known) found = found || k == m.key;
      if (!found) {
        std::string list;
        for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        return fail(m.key_pos, join(field, m.key), "unknown field (expected one of: " + list + ")");
      }
      spec_.field_pos[join(field, m.key)] = m.key_pos;
    }
    return true;
  }

  bool expect(const JsonValue& v, std::string_view field, Kind kind) {
    if (v.is(kind)) return true;
    return fail(v.pos(), field,
                "expected " + std::string(JsonValue::kind_name(kind)) + ", found " +
                    std::string(JsonValue::kind_name(v.kind())));
  }

  bool number(const JsonValue& v, std::string_view field, double& out, double min,
              bool min_inclusive, double max = std::numeric_limits<double>::infinity()) {
    if (!expect(v, field, Kind::number)) return false;
    const double x = v.number();
    const bool low_ok = min_inclusive ? x >= min : x > min;
    if (!low_ok || x > max) {
      std::string range = std::string(min_inclusive ? "≥ " : "> ") + json_number(min);
      if (std::isfinite(max)) range += " and ≤ " + json_number(max);
      return fail(v.pos(), field, "expected a number " + range + ", found " + json_number(x));
    }
    out = x;
    return true;
  }

  bool any_number(const JsonValue& v, std::string_view field, double& out) {
    if (!expect(v, field, Kind::number)) return false;
    out = v.number();
    return true;
  }

  static std::string whole(double x) {
    return std::abs(x) < 1e15 ? std::to_string(static_cast<long long>(x)) : json_number(x);
  }

  template <class Int>
  bool integer(const JsonValue& v, std::string_view field, Int& out, double min, double max) {
    if (!expect(v, field, Kind::number)) return false;
    const double x = v.number();
    if (x != std::floor(x) || x < min || x > max) {
      return fail(v.pos(), field,
                  "expected a whole number from " + whole(min) + " to " + whole(max) + ", found " +
                      json_number(x));
    }
    out = static_cast<Int>(x);
    return true;
  }

  bool boolean(const JsonValue& v, std::string_view field, bool& out) {
    if (!expect(v, field, Kind::boolean)) return false;
    out = v.boolean();
    return true;
  }

  bool string(const JsonValue& v, std::string_view field, std::string& out) {
    if (!expect(v, field, Kind::string)) return false;
    out = v.string();
    return true;
  }

  bool vec3(const JsonValue& v, std::string_view field, anim::Vec3& out) {
    if (!expect(v, field, Kind::array)) return false;
    if (v.array().size() != 3) return fail(v.pos(), field, "expected an array of 3 numbers");
    for (int i = 0; i < 3; ++i) {
      if (!any_number(v.array()[i], join_index(field, i), out[i])) return false;
    }
    return true;
  }

  // One of the names of `table` (anim/names.h).
  template <class Enum, std::size_t N>
  bool choice(const JsonValue& v, std::string_view field, Enum& out,
              const std::array<anim::EnumName<Enum>, N>& table) {
    std::string s;
    if (!string(v, field, s)) return false;
    if (anim::value_of(table, s, out)) return true;
    return fail(v.pos(), field, "\"" + s + "\" is not one of: " + anim::name_list(table));
  }

  static std::string join(std::string_view parent, std::string_view child) {
    return parent.empty() ? std::string(child) : std::string(parent) + "." + std::string(child);
  }
  static std::string join_index(std::string_view parent, std::size_t i) {
    return std::string(parent) + "[" + std::to_string(i) + "]";
  }

 private:
  SceneSpec& spec_;
  std::optional<xanim::Error> error_;  // the first failure
};

constexpr double kMaxCount = 1e9;

bool read_controller(Reader& r, const JsonValue& v, SceneSpec& spec) {
  const char* f = "controller";
  if (!r.expect(v, f, Kind::object)) return false;
  if (!r.only_fields(v, f,
                     {"max_tracks", "max_events", "max_sets", "max_outputs", "priority_blend"})) {
    return false;
  }
  spec.has_controller = true;
  spec.controller.pos = v.pos();
  auto count = [&](const char* key, std::optional<std::size_t>& out) {
    if (const auto* m = v.find(key)) {
      std::size_t n = 0;
      if (!r.integer(m->value, Reader::join(f, key), n, 1, kMaxCount)) return false;
      out = n;
    }
    return true;
  };
  if (!count("max_tracks", spec.controller.max_tracks) ||
      !count("max_events", spec.controller.max_events) ||
      !count("max_sets", spec.controller.max_sets) ||
      !count("max_outputs", spec.controller.max_outputs)) {
    return false;
  }
  if (const auto* m = v.find("priority_blend")) {
    double b = 0.0;
    if (!r.number(m->value, "controller.priority_blend", b, 0.0, true, 1.0)) return false;
    spec.controller.priority_blend = b;
  }
  return true;
}

bool read_playback(Reader& r, const JsonValue& v, const std::string& field, anim::Playback& out) {
  return r.choice(v, field, out, anim::kPlaybackNames);
}

bool read_sets(Reader& r, const JsonValue& v, SceneSpec& spec) {
  if (!r.expect(v, "sets", Kind::object)) return false;
  for (const auto& m : v.members()) {
    const std::string f = Reader::join("sets", m.key);
    if (!r.expect(m.value, f, Kind::object)) return false;
    if (!r.only_fields(m.value, f, {"playback", "from", "start_s", "end_s"})) return false;
    SetSpec s;
    s.name = m.key;
    s.pos = m.key_pos;
    s.field = f;
    if (const auto* p = m.value.find("playback")) {
      anim::Playback pb = anim::Playback::loop;
      if (!read_playback(r, p->value, f + ".playback", pb)) return false;
      s.playback = pb;
    }
    const auto* from = m.value.find("from");
    const auto* start = m.value.find("start_s");
    const auto* end = m.value.find("end_s");
    if (from != nullptr) {
      std::string source;
      if (!r.string(from->value, f + ".from", source)) return false;
      s.from = source;
      if (start == nullptr || end == nullptr) {
        return r.fail(m.value.pos(), f, "a split (\"from\") needs \"start_s\" and \"end_s\"");
      }
      if (!r.number(start->value, f + ".start_s", s.start_s, 0.0, true)) return false;
      if (!r.number(end->value, f + ".end_s", s.end_s, 0.0, true)) return false;
      if (s.end_s <= s.start_s) {
        return r.fail(end->value.pos(), f + ".end_s", "must be greater than start_s");
      }
    } else if (start != nullptr || end != nullptr) {
      const auto* which = start != nullptr ? start : end;
      return r.fail(which->key_pos, f, "\"start_s\"/\"end_s\" only go with \"from\" (a split)");
    }
    spec.sets.push_back(std::move(s));
  }
  return true;
}

bool read_animation_files(Reader& r, const JsonValue& v, SceneSpec& spec) {
  if (!r.expect(v, "animation_files", Kind::array)) return false;
  for (std::size_t i = 0; i < v.array().size(); ++i) {
    const JsonValue& e = v.array()[i];
    AnimationFileSpec a;
    a.field = Reader::join_index("animation_files", i);
    a.pos = e.pos();
    if (!r.expect(e, a.field, Kind::object)) return false;
    if (!r.only_fields(e, a.field, {"file", "ticks_per_second"})) return false;
    const auto* f = e.find("file");
    if (f == nullptr) {
      return r.fail(e.pos(), a.field + ".file",
                    "missing: the .X file to add (relative to the scene file)");
    }
    std::string path;
    if (!r.string(f->value, a.field + ".file", path)) return false;
    if (path.empty()) return r.fail(f->value.pos(), a.field + ".file", "empty path");
    const std::filesystem::path p(path);
    a.file = (p.is_absolute() ? p : spec.base_dir / p).lexically_normal();
    if (const auto* t = e.find("ticks_per_second")) {
      double tps = 0.0;
      if (!r.number(t->value, a.field + ".ticks_per_second", tps, 0.0, false)) return false;
      a.ticks_per_second = tps;
    }
    spec.animation_files.push_back(std::move(a));
  }
  return true;
}

bool read_callbacks(Reader& r, const JsonValue& v, SceneSpec& spec) {
  if (!r.expect(v, "callbacks", Kind::object)) return false;
  for (const auto& m : v.members()) {
    const std::string f = Reader::join("callbacks", m.key);
    if (!r.expect(m.value, f, Kind::array)) return false;
    for (std::size_t i = 0; i < m.value.array().size(); ++i) {
      const JsonValue& e = m.value.array()[i];
      const std::string ef = Reader::join_index(f, i);
      if (!r.expect(e, ef, Kind::object)) return false;
      if (!r.only_fields(e, ef, {"time_s", "ticks", "label"})) return false;
      CallbackSpec c;
      c.set = m.key;
      c.pos = e.pos();
      c.field = ef;
      const auto* t = e.find("time_s");
      const auto* k = e.find("ticks");
      if ((t == nullptr) == (k == nullptr)) {
        return r.fail(e.pos(), ef, "give exactly one of \"time_s\" and \"ticks\"");
      }
      if (t != nullptr && !r.number(t->value, ef + ".time_s", c.time, 0.0, true)) return false;
      if (k != nullptr) {
        if (!r.number(k->value, ef + ".ticks", c.time, 0.0, true)) return false;
        c.in_ticks = true;
      }
      if (const auto* l = e.find("label")) {
        if (!r.string(l->value, ef + ".label", c.label)) return false;
      }
      spec.callbacks.push_back(std::move(c));
    }
  }
  return true;
}

bool read_tracks(Reader& r, const JsonValue& v, SceneSpec& spec) {
  if (!r.expect(v, "tracks", Kind::array)) return false;
  std::vector<TrackSpec> tracks;
  for (std::size_t i = 0; i < v.array().size(); ++i) {
    const JsonValue& e = v.array()[i];
    const std::string f = Reader::join_index("tracks", i);
    if (!r.expect(e, f, Kind::object)) return false;
    if (!r.only_fields(e, f,
                       {"track", "set", "enable", "weight", "speed", "position", "priority"})) {
      return false;
    }
    TrackSpec t;
    t.pos = e.pos();
    t.field = f;
    const auto* track = e.find("track");
    if (track == nullptr) return r.fail(e.pos(), f, "missing \"track\" (the track index)");
    if (!r.integer(track->value, f + ".track", t.track, 0, kMaxCount)) return false;
    if (const auto* s = e.find("set")) {
      t.set_given = true;
      if (!s->value.is(Kind::null)) {
        std::string name;
        if (!r.string(s->value, f + ".set", name)) return false;
        t.set = name;
      }
    }
    if (const auto* m = e.find("enable")) {
      bool b = false;
      if (!r.boolean(m->value, f + ".enable", b)) return false;
      t.enable = b;
    }
    auto num = [&](const char* key, std::optional<double>& out) {
      if (const auto* m = e.find(key)) {
        double x = 0.0;
        if (!r.any_number(m->value, f + "." + key, x)) return false;
        out = x;
      }
      return true;
    };
    if (!num("weight", t.weight) || !num("speed", t.speed) || !num("position", t.position_s)) {
      return false;
    }
    if (const auto* m = e.find("priority")) {
      anim::Priority p = anim::Priority::low;
      if (!r.choice(m->value, f + ".priority", p, anim::kPriorityNames)) {
        return false;
      }
      t.priority = p;
    }
    for (const TrackSpec& other : tracks) {
      if (other.track == t.track) {
        return r.fail(track->value.pos(), f + ".track",
                      "track " + std::to_string(t.track) + " is already set up by " + other.field);
      }
    }
    tracks.push_back(std::move(t));
  }
  spec.tracks = std::move(tracks);
  return true;
}

bool read_events(Reader& r, const JsonValue& v, SceneSpec& spec) {
  if (!r.expect(v, "events", Kind::array)) return false;
  for (std::size_t i = 0; i < v.array().size(); ++i) {
    const JsonValue& e = v.array()[i];
    const std::string f = Reader::join_index("events", i);
    if (!r.expect(e, f, Kind::object)) return false;
    const auto* type = e.find("type");
    if (type == nullptr) {
      return r.fail(e.pos(), f,
                    "missing \"type\" (enable, position, speed, weight or priority_blend)");
    }
    EventSpec ev;
    ev.pos = e.pos();
    ev.field = f;
    if (!r.choice(type->value, f + ".type", ev.type, anim::kEventTypeNames)) {
      return false;
    }
    const char* value_key = nullptr;
    bool ramp = false;
    switch (ev.type) {
      case anim::EventType::track_enable:
        if (!r.only_fields(e, f, {"type", "track", "enable", "start"})) return false;
        value_key = "enable";
        break;
      case anim::EventType::track_position:
        if (!r.only_fields(e, f, {"type", "track", "position", "start"})) return false;
        value_key = "position";
        break;
      case anim::EventType::track_speed:
        if (!r.only_fields(e, f, {"type", "track", "speed", "start", "duration", "transition"})) {
          return false;
        }
        value_key = "speed";
        ramp = true;
        break;
      case anim::EventType::track_weight:
        if (!r.only_fields(e, f, {"type", "track", "weight", "start", "duration", "transition"})) {
          return false;
        }
        value_key = "weight";
        ramp = true;
        break;
      case anim::EventType::priority_blend:
        if (!r.only_fields(e, f, {"type", "blend", "start", "duration", "transition"})) {
          return false;
        }
        value_key = "blend";
        ramp = true;
        break;
    }
    if (ev.type != anim::EventType::priority_blend) {
      const auto* track = e.find("track");
      if (track == nullptr) return r.fail(e.pos(), f, "missing \"track\"");
      if (!r.integer(track->value, f + ".track", ev.track, 0, kMaxCount)) return false;
    }
    const auto* value = e.find(value_key);
    if (value == nullptr) return r.fail(e.pos(), f, std::string("missing \"") + value_key + "\"");
    const std::string vf = f + "." + value_key;
    if (ev.type == anim::EventType::track_enable) {
      if (!r.boolean(value->value, vf, ev.enable)) return false;
    } else if (ev.type == anim::EventType::priority_blend) {
      if (!r.number(value->value, vf, ev.value, 0.0, true, 1.0)) return false;
    } else {
      if (!r.any_number(value->value, vf, ev.value)) return false;
    }
    const auto* start = e.find("start");
    if (start == nullptr) return r.fail(e.pos(), f, "missing \"start\" (global time in seconds)");
    if (!r.any_number(start->value, f + ".start", ev.start_s)) return false;
    if (ramp) {
      if (const auto* d = e.find("duration")) {
        if (!r.number(d->value, f + ".duration", ev.duration_s, 0.0, true)) return false;
      }
      if (const auto* t = e.find("transition")) {
        if (!r.choice(t->value, f + ".transition", ev.transition, anim::kTransitionNames)) {
          return false;
        }
      }
    }
    spec.events.push_back(ev);
  }
  return true;
}

bool read_compress(Reader& r, const JsonValue& v, SceneSpec& spec) {
  if (!r.expect(v, "compress", Kind::array)) return false;
  for (std::size_t i = 0; i < v.array().size(); ++i) {
    const JsonValue& e = v.array()[i];
    CompressSpec c;
    c.field = Reader::join_index("compress", i);
    c.pos = e.pos();
    if (!r.expect(e, c.field, Kind::object)) return false;
    if (!r.only_fields(e, c.field, {"set", "lossiness", "error"})) return false;
    const auto* set = e.find("set");
    if (set == nullptr) return r.fail(e.pos(), c.field + ".set", "missing: the set to compress");
    if (!r.string(set->value, c.field + ".set", c.set)) return false;
    c.set_pos = set->value.pos();
    const auto* lossiness = e.find("lossiness");
    const auto* error = e.find("error");
    if ((lossiness == nullptr) == (error == nullptr)) {
      return r.fail(e.pos(), c.field,
                    "give exactly one of \"lossiness\" (0 to 1) and \"error\" (the bound in "
                    "model units)");
    }
    double x = 0.0;
    if (lossiness != nullptr) {
      if (!r.number(lossiness->value, c.field + ".lossiness", x, 0.0, true, 1.0)) return false;
      c.lossiness = x;
    } else {
      if (!r.number(error->value, c.field + ".error", x, 0.0, false)) return false;
      c.error = x;
    }
    for (const CompressSpec& other : spec.compress) {
      if (other.set == c.set) {
        return r.fail(set->value.pos(), c.field + ".set",
                      "set \"" + c.set + "\" is already compressed by " + other.field);
      }
    }
    spec.compress.push_back(std::move(c));
  }
  return true;
}

bool read_frames(Reader& r, const JsonValue& v, TimelineSpec& t) {
  const char* f = "timeline.frames";
  if (v.is(Kind::number)) {
    long n = 0;
    if (!r.integer(v, f, n, 1, kMaxCount)) return false;
    t.first_frame = 0;
    t.last_frame = n - 1;
    return true;
  }
  std::string s;
  if (!r.expect(v, f, Kind::string)) {
    return false;
  }
  s = v.string();
  const auto dash = s.find('-');
  auto parse = [](std::string_view text, long& out) {
    if (text.empty() || text.size() > 9) return false;
    out = 0;
    for (const char c : text) {
      if (c < '0' || c > '9') return false;
      out = out * 10 + (c - '0');
    }
    return true;
  };
  long a = 0, b = 0;
  if (dash == std::string::npos || !parse(std::string_view(s).substr(0, dash), a) ||
      !parse(std::string_view(s).substr(dash + 1), b)) {
    return r.fail(v.pos(), f, "expected \"A-B\" (first and last frame, inclusive) or a count");
  }
  if (b < a) return r.fail(v.pos(), f, "the last frame comes before the first");
  t.first_frame = a;
  t.last_frame = b;
  return true;
}

bool read_timeline(Reader& r, const JsonValue& v, SceneSpec& spec) {
  if (!r.expect(v, "timeline", Kind::object)) return false;
  if (!r.only_fields(v, "timeline", {"fps", "start", "frames"})) return false;
  if (const auto* m = v.find("fps")) {
    if (!r.number(m->value, "timeline.fps", spec.timeline.fps, 0.0, false, 10000.0)) return false;
  }
  if (const auto* m = v.find("start")) {
    if (!r.number(m->value, "timeline.start", spec.timeline.start_s, 0.0, true)) return false;
  }
  if (const auto* m = v.find("frames")) {
    if (!read_frames(r, m->value, spec.timeline)) return false;
  }
  return true;
}

bool read_camera(Reader& r, const JsonValue& v, SceneSpec& spec) {
  if (!r.expect(v, "camera", Kind::object)) return false;
  if (!r.only_fields(v, "camera",
                     {"turntable", "azimuth", "elevation", "fov", "from", "to", "up"})) {
    return false;
  }
  CameraSpec& c = spec.camera;
  auto num = [&](const char* key, std::optional<double>& out, double lo, double hi) {
    if (const auto* m = v.find(key)) {
      double x = 0.0;
      if (!r.number(m->value, std::string("camera.") + key, x, lo, true, hi)) return false;
      out = x;
    }
    return true;
  };
  if (!num("turntable", c.turntable_deg, -36000.0, 36000.0) ||
      !num("azimuth", c.azimuth_deg, -360.0, 360.0) ||
      !num("elevation", c.elevation_deg, -89.0, 89.0) || !num("fov", c.fov_deg, 1.0, 170.0)) {
    return false;
  }
  auto vec = [&](const char* key, std::optional<anim::Vec3>& out) {
    if (const auto* m = v.find(key)) {
      anim::Vec3 x;
      if (!r.vec3(m->value, std::string("camera.") + key, x)) return false;
      out = x;
    }
    return true;
  };
  if (!vec("from", c.from) || !vec("to", c.to) || !vec("up", c.up)) return false;
  if (c.from.has_value() != c.to.has_value()) {
    return r.fail(v.pos(), "camera", "\"from\" and \"to\" go together");
  }
  // The automatic camera's fields would be ignored by an explicit one (a value that changes
  // nothing, 0, is no conflict, as for the flags).
  if (c.from) {
    for (const char* key : {"turntable", "azimuth", "elevation"}) {
      const auto* m = v.find(key);
      if (m != nullptr && m->value.number() != 0.0) {
        return r.fail(m->key_pos, std::string("camera.") + key,
                      "applies to the automatic camera, not to an explicit one (\"from\"/\"to\"): "
                      "drop one of them");
      }
    }
  }
  return true;
}

bool read_render(Reader& r, const JsonValue& v, SceneSpec& spec) {
  if (!r.expect(v, "render", Kind::object)) return false;
  if (!r.only_fields(v, "render",
                     {"size", "spp", "sampler", "noise_threshold", "threads", "out", "aovs", "png",
                      "preview", "ground", "alpha_blend", "shutter", "shutter_position",
                      "motion_steps", "camera_blur", "overlay", "burn_in"})) {
    return false;
  }
  RenderSpec& rs = spec.render;
  if (const auto* m = v.find("size")) {
    const JsonValue& s = m->value;
    int w = 0, h = 0;
    if (s.is(Kind::array) && s.array().size() == 2) {
      if (!r.integer(s.array()[0], "render.size[0]", w, 1, kMaxImageSide) ||
          !r.integer(s.array()[1], "render.size[1]", h, 1, kMaxImageSide)) {
        return false;
      }
    } else if (s.is(Kind::string)) {
      const std::string& text = s.string();
      const auto x = text.find('x');
      auto whole = [](std::string_view part, int& out) {
        const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), out);
        return ec == std::errc() && ptr == part.data() + part.size() && !part.empty();
      };
      if (x == std::string::npos || !whole(std::string_view(text).substr(0, x), w) ||
          !whole(std::string_view(text).substr(x + 1), h)) {
        return r.fail(s.pos(), "render.size", "expected \"WxH\", e.g. \"640x360\"");
      }
      if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide) {
        return r.fail(s.pos(), "render.size",
                      "width and height must be 1 to " + std::to_string(kMaxImageSide));
      }
    } else {
      return r.fail(s.pos(), "render.size", "expected \"WxH\" or [width, height]");
    }
    rs.width = w;
    rs.height = h;
  }
  auto count = [&](const char* key, std::optional<int>& out, double lo, double hi) {
    if (const auto* m = v.find(key)) {
      int n = 0;
      if (!r.integer(m->value, std::string("render.") + key, n, lo, hi)) return false;
      out = n;
    }
    return true;
  };
  if (!count("spp", rs.spp, 1, kMaxSpp) || !count("threads", rs.threads, 0, 1024) ||
      !count("motion_steps", rs.motion_steps, 2, kMaxMotionSteps)) {
    return false;
  }
  if (const auto* m = v.find("sampler")) {
    std::string s;
    if (!r.string(m->value, "render.sampler", s)) return false;
    if (s != "sobol" && s != "stratified") {
      return r.fail(m->value.pos(), "render.sampler",
                    "expected one of sobol, stratified, found \"" + s + "\"");
    }
    rs.sampler = s;
  }
  if (const auto* m = v.find("shutter")) {
    double s = 0.0;
    if (!r.number(m->value, "render.shutter", s, 0.0, true, 1.0)) return false;
    rs.shutter = s;
  }
  if (const auto* m = v.find("noise_threshold")) {
    double t = 0.0;
    // The upper bound only keeps the value a finite float; anything above ~1 stops every pixel
    // at the first pass.
    if (!r.number(m->value, "render.noise_threshold", t, 0.0, true, 1000.0)) return false;
    rs.noise_threshold = static_cast<float>(t);
  }
  if (const auto* m = v.find("shutter_position")) {
    std::string s;
    if (!r.string(m->value, "render.shutter_position", s)) return false;
    const auto position = playback::parse_shutter_position(s);
    if (!position) {
      return r.fail(m->value.pos(), "render.shutter_position",
                    "expected one of " + std::string(playback::kShutterPositionValues) +
                        ", found \"" + s + "\"");
    }
    rs.shutter_position = position;
  }
  auto path = [&](const char* key, std::optional<std::string>& out) {
    if (const auto* m = v.find(key)) {
      std::string s;
      if (!r.string(m->value, std::string("render.") + key, s)) return false;
      if (s.empty()) return r.fail(m->value.pos(), std::string("render.") + key, "empty path");
      const std::filesystem::path p(s);
      out = (p.is_absolute() ? p : spec.base_dir / p).lexically_normal().string();
    }
    return true;
  };
  if (!path("out", rs.out)) return false;
  if (const auto* m = v.find("preview")) {
    // One movie or a list of them.
    std::vector<const JsonValue*> items;
    if (m->value.is(Kind::array)) {
      for (const JsonValue& item : m->value.array()) items.push_back(&item);
      if (items.empty()) return r.fail(m->value.pos(), "render.preview", "empty list");
    } else {
      items.push_back(&m->value);
    }
    std::vector<std::string> movies;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string field = m->value.is(Kind::array)
                                    ? "render.preview[" + std::to_string(i) + "]"
                                    : std::string("render.preview");
      std::string s;
      if (!r.string(*items[i], field, s)) return false;
      if (s.empty()) return r.fail(items[i]->pos(), field, "empty path");
      const std::filesystem::path p(s);
      movies.push_back((p.is_absolute() ? p : spec.base_dir / p).lexically_normal().string());
    }
    rs.previews = std::move(movies);
  }
  auto flag = [&](const char* key, std::optional<bool>& out) {
    if (const auto* m = v.find(key)) {
      bool b = false;
      if (!r.boolean(m->value, std::string("render.") + key, b)) return false;
      out = b;
    }
    return true;
  };
  if (const auto* m = v.find("overlay")) {
    // One list ("skeleton,wireframe") or an array of lists, as --overlay given once or more.
    std::vector<const JsonValue*> items;
    if (m->value.is(Kind::array)) {
      for (const JsonValue& item : m->value.array()) items.push_back(&item);
    } else {
      items.push_back(&m->value);
    }
    playback::Overlays overlays;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string field = m->value.is(Kind::array)
                                    ? "render.overlay[" + std::to_string(i) + "]"
                                    : std::string("render.overlay");
      std::string s;
      if (!r.string(*items[i], field, s)) return false;
      if (auto added = playback::add_overlays(s, overlays); !added) {
        return r.fail(items[i]->pos(), field, added.error().message);
      }
    }
    rs.overlays = overlays;
  }
  return flag("aovs", rs.aovs) && flag("png", rs.png) && flag("ground", rs.ground) &&
         flag("alpha_blend", rs.alpha_blend) && flag("camera_blur", rs.camera_blur) &&
         flag("burn_in", rs.burn_in);
}

}  // namespace

xanim::Expected<SceneSpec> parse_scene(std::string_view text, std::string_view name,
                                       const std::filesystem::path& base_dir) {
  auto parsed = parse_json(text, name);
  if (!parsed) return xanim::unexpected(parsed.error());
  const JsonValue& root = *parsed;
  SceneSpec spec;
  spec.file = std::filesystem::path(name);
  spec.base_dir = base_dir;
  Reader r(spec);
  if (!r.expect(root, "", Kind::object)) return xanim::unexpected(r.error());
  if (!r.only_fields(root, "",
                     {"model", "ticks_per_second", "animation_files", "controller", "sets",
                      "callbacks", "tracks", "events", "compress", "reset_time_at", "up_axis",
                      "timeline", "camera", "render"})) {
    return xanim::unexpected(r.error());
  }
  const auto* model = root.find("model");
  if (model == nullptr) {
    r.fail(root.pos(), "model", "missing: the .X file to play (relative to the scene file)");
    return xanim::unexpected(r.error());
  }
  std::string model_path;
  if (!r.string(model->value, "model", model_path)) return xanim::unexpected(r.error());
  if (model_path.empty()) {
    r.fail(model->value.pos(), "model", "empty path");
    return xanim::unexpected(r.error());
  }
  const std::filesystem::path mp(model_path);
  spec.model = (mp.is_absolute() ? mp : base_dir / mp).lexically_normal();
  spec.model_pos = model->value.pos();

  bool good = true;
  if (const auto* m = root.find("ticks_per_second")) {
    double tps = 0.0;
    good = r.number(m->value, "ticks_per_second", tps, 0.0, false);
    spec.ticks_per_second = tps;
  }
  if (const auto* m = root.find("animation_files"); good && m) {
    good = read_animation_files(r, m->value, spec);
  }
  if (const auto* m = root.find("controller"); good && m) good = read_controller(r, m->value, spec);
  if (const auto* m = root.find("sets"); good && m) good = read_sets(r, m->value, spec);
  if (const auto* m = root.find("callbacks"); good && m) good = read_callbacks(r, m->value, spec);
  if (const auto* m = root.find("tracks"); good && m) good = read_tracks(r, m->value, spec);
  if (const auto* m = root.find("events"); good && m) good = read_events(r, m->value, spec);
  if (const auto* m = root.find("compress"); good && m) good = read_compress(r, m->value, spec);
  if (const auto* m = root.find("reset_time_at"); good && m) {
    double t = 0.0;
    good = r.number(m->value, "reset_time_at", t, 0.0, false);
    spec.reset_time_at_s = t;
  }
  if (const auto* m = root.find("up_axis"); good && m) {
    std::string axis;
    good = r.string(m->value, "up_axis", axis);
    if (good) {
      spec.up_axis = playback::parse_up_axis(axis);
      if (!spec.up_axis) {
        good = r.fail(m->value.pos(), "up_axis",
                      "\"" + axis + "\" is not an axis: expected one of " +
                          std::string(playback::kUpAxisValues));
      }
    }
  }
  if (const auto* m = root.find("timeline"); good && m) good = read_timeline(r, m->value, spec);
  if (const auto* m = root.find("camera"); good && m) good = read_camera(r, m->value, spec);
  if (const auto* m = root.find("render"); good && m) good = read_render(r, m->value, spec);
  if (!good) return xanim::unexpected(r.error());
  return spec;
}

xanim::Expected<SceneSpec> load_scene_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return xanim::unexpected(
        xanim::Error("cannot open the scene file", xanim::FileLocation{path.string()}));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
    return xanim::unexpected(xanim::Error("read error", xanim::FileLocation{path.string()}));
  return parse_scene(text.str(), path.string(), path.parent_path());
}

bool is_scene_file_name(const std::filesystem::path& input) {
  const std::string name = input.string();
  return name.size() >= 5 && name.compare(name.size() - 5, 5, ".json") == 0;
}

}  // namespace xanim::scenes::file
