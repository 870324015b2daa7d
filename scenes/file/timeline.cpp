// SPDX-License-Identifier: MIT
#include "scenes/file/timeline.h"

#include "anim/names.h"
#include "base/json_text.h"
#include "base/markup_text.h"
#include "base/number_text.h"
#include "base/version.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace xanim::scenes::file {

std::string_view to_string(anim::EventType type) {
  return anim::name_of(anim::kEventTypeNames, type);
}

std::string_view to_string(anim::EventState state) {
  return anim::name_of(anim::kEventStateNames, state);
}

void CallbackCollector::handle_callback(const anim::CallbackEvent& e) {
  CallbackRecord r;
  r.track = e.track;
  r.set = e.set != nullptr ? std::string(e.set->name()) : std::string();
  for (const CallbackLabel& l : bindings_->labels) {
    if (&l == e.payload) r.label = l.label;
  }
  r.global_time_s = e.global_time_s;
  r.position_s = e.position_s;
  records_.push_back(std::move(r));
}

FrameRecord capture_frame(const PreparedScene& scene, long frame, double time_s,
                          std::vector<CallbackRecord> callbacks, bool with_outputs) {
  return capture_frame(*scene.model.controller, scene, frame, time_s, std::move(callbacks),
                       with_outputs);
}

FrameRecord capture_frame(const anim::AnimationController& c, const SceneBindings& bindings,
                          long frame, double time_s, std::vector<CallbackRecord> callbacks,
                          bool with_outputs) {
  FrameRecord r;
  r.frame = frame;
  r.time_s = time_s;
  r.global_time_s = c.time_s();
  r.priority_blend = c.priority_blend();
  for (std::size_t t = 0; t < c.maxima().tracks; ++t) {
    TrackState s;
    s.track = t;
    anim::TrackDesc d;
    c.get_track_desc(t, &d);
    s.enable = d.enable;
    s.weight = d.weight;
    s.speed = d.speed;
    s.priority = d.priority;
    s.position_s = d.position_s;
    if (auto set = c.track_animation_set(t)) {
      s.set = std::string(set->name());
      s.periodic_position_s = set->periodic_position_s(d.position_s);
    }
    r.tracks.push_back(std::move(s));
  }
  r.callbacks = std::move(callbacks);
  for (std::size_t i = 0; i < c.event_count(); ++i) {
    EventRecord e;
    e.handle = c.event_handle(i);
    c.get_event_desc(e.handle, &e.desc);
    r.events.push_back(e);
  }
  if (with_outputs) r.outputs.assign(bindings.outputs.begin(), bindings.outputs.end());
  return r;
}

xanim::Expected<Timeline> record_timeline(PreparedScene& scene, bool with_outputs) {
  Timeline tl;
  tl.fps = scene.loop.fps;
  tl.start_s = scene.loop.start_s;
  playback::FrameLoop loop(scene.controller(), scene.loop);
  if (scene.first_frame > 0) {
    if (auto advanced = loop.skip_to(scene.first_frame - 1); !advanced) {
      return xanim::unexpected(std::move(advanced).error().with_context(scene.spec.file.string()));
    }
  }
  for (long k = scene.first_frame; k <= scene.last_frame; ++k) {
    CallbackCollector collector(scene);
    if (auto advanced = loop.next(&collector); !advanced) {
      return xanim::unexpected(std::move(advanced).error().with_context(
          scene.spec.file.string() + ": frame " + std::to_string(k)));
    }
    FrameRecord r = capture_frame(scene, k, loop.time_s(), collector.take(), with_outputs);
    r.reset_before = loop.reset_before_current();
    tl.frames.push_back(std::move(r));
  }
  return tl;
}

namespace {

std::string num(double v) {
  return json_number(v);
}

std::string vec3(const anim::Vec3& v) {
  std::string out("[");
  out.append(num(v.x)).append(", ").append(num(v.y)).append(", ").append(num(v.z)).append("]");
  return out;
}

// Ends a list: on its own line (indented) unless the list is empty.
void close_list(std::ostringstream& o, bool empty, const std::string& indent, const char* bracket) {
  if (!empty) o << "\n" << indent;
  o << bracket;
}

void write_frame(std::ostringstream& o, const FrameRecord& f, bool with_outputs,
                 const std::string& indent) {
  const std::string in2 = indent + "  ";
  const std::string in3 = in2 + "  ";
  o << indent << "{\n";
  o << in2 << "\"frame\": " << f.frame << ",\n";
  o << in2 << "\"time\": " << num(f.time_s) << ",\n";
  o << in2 << "\"global_time\": " << num(f.global_time_s) << ",\n";
  o << in2 << "\"priority_blend\": " << num(f.priority_blend) << ",\n";
  o << in2 << "\"reset_before\": " << (f.reset_before ? "true" : "false") << ",\n";
  o << in2 << "\"tracks\": [";
  for (std::size_t i = 0; i < f.tracks.size(); ++i) {
    const TrackState& t = f.tracks[i];
    o << (i ? "," : "") << "\n"
      << in3 << "{\"track\": " << t.track << ", \"set\": " << (t.set ? json_string(*t.set) : "null")
      << ", \"enable\": " << (t.enable ? "true" : "false") << ", \"weight\": " << num(t.weight)
      << ", \"speed\": " << num(t.speed) << ", \"priority\": \""
      << anim::name_of(anim::kPriorityNames, t.priority)
      << "\", \"position\": " << num(t.position_s) << ", \"periodic_position\": "
      << (t.periodic_position_s ? num(*t.periodic_position_s) : "null") << "}";
  }
  close_list(o, f.tracks.empty(), in2, "],\n");
  o << in2 << "\"callbacks\": [";
  for (std::size_t i = 0; i < f.callbacks.size(); ++i) {
    const CallbackRecord& c = f.callbacks[i];
    o << (i ? "," : "") << "\n"
      << in3 << "{\"track\": " << c.track << ", \"set\": " << json_string(c.set)
      << ", \"label\": " << (c.label ? json_string(*c.label) : "null")
      << ", \"global_time\": " << num(c.global_time_s) << ", \"position\": " << num(c.position_s)
      << "}";
  }
  close_list(o, f.callbacks.empty(), in2, "],\n");
  o << in2 << "\"events\": [";
  for (std::size_t i = 0; i < f.events.size(); ++i) {
    const EventRecord& e = f.events[i];
    const bool blend = e.desc.type == anim::EventType::priority_blend;
    o << (i ? "," : "") << "\n"
      << in3 << "{\"handle\": " << e.handle << ", \"type\": \"" << to_string(e.desc.type)
      << "\", \"track\": " << (blend ? std::string("null") : std::to_string(e.desc.track))
      << ", \"start\": " << num(e.desc.start_s) << ", \"duration\": " << num(e.desc.duration_s)
      << ", \"value\": "
      << (e.desc.type == anim::EventType::track_enable ? (e.desc.enable ? "true" : "false")
                                                       : num(e.desc.value))
      << ", \"state\": \"" << to_string(e.desc.state) << "\"}";
  }
  close_list(o, f.events.empty(), in2, "]");
  if (with_outputs) {
    o << ",\n" << in2 << "\"outputs\": {";
    for (std::size_t i = 0; i < f.outputs.size(); ++i) {
      const OutputSrt& out = f.outputs[i];
      const anim::Quat& q = out.srt.rotation;
      o << (i ? "," : "") << "\n"
        << in3 << json_string(out.name) << ": {\"scale\": " << vec3(out.srt.scale)
        << ", \"rotation\": [" << num(q.x) << ", " << num(q.y) << ", " << num(q.z) << ", "
        << num(q.w) << "], \"translation\": " << vec3(out.srt.translation) << "}";
    }
    close_list(o, f.outputs.empty(), in2, "}");
  }
  o << "\n" << indent << "}";
}

}  // namespace

std::string frame_json(const FrameRecord& frame, bool with_outputs) {
  std::ostringstream o;
  write_frame(o, frame, with_outputs, "");
  return o.str();
}

std::string timeline_json(const Timeline& timeline, bool with_outputs) {
  std::ostringstream o;
  o << "{\n  \"schema\": \"xanim-timeline/1\",\n  \"fps\": " << num(timeline.fps)
    << ",\n  \"start\": " << num(timeline.start_s)
    << ",\n  \"xanim\": " << json_string(version_string()) << ",\n  \"frames\": [";
  for (std::size_t i = 0; i < timeline.frames.size(); ++i) {
    o << (i ? "," : "") << "\n";
    write_frame(o, timeline.frames[i], with_outputs, "    ");
  }
  o << (timeline.frames.empty() ? "" : "\n  ") << "]\n}\n";
  return o.str();
}

namespace {

// CSV quoting: fields with a comma, quote or newline are quoted, quotes doubled.
std::string csv(std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string timeline_csv(const Timeline& timeline) {
  std::ostringstream o;
  o << "frame,time,global_time,priority_blend,track,set,enable,weight,speed,priority,position,"
       "periodic_position,callbacks\n";
  for (const FrameRecord& f : timeline.frames) {
    for (const TrackState& t : f.tracks) {
      std::string fired;
      for (const CallbackRecord& c : f.callbacks) {
        if (c.track != t.track) continue;
        if (!fired.empty()) fired.append(";");
        if (c.label) {
          fired.append(*c.label);
        } else {
          fired.append("@").append(num(c.position_s));
        }
      }
      o << f.frame << "," << num(f.time_s) << "," << num(f.global_time_s) << ","
        << num(f.priority_blend) << "," << t.track << "," << (t.set ? csv(*t.set) : "") << ","
        << (t.enable ? "true" : "false") << "," << num(t.weight) << "," << num(t.speed) << ","
        << anim::name_of(anim::kPriorityNames, t.priority) << "," << num(t.position_s) << ","
        << (t.periodic_position_s ? num(*t.periodic_position_s) : "") << "," << csv(fired) << "\n";
    }
  }
  return o.str();
}

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// A "nice" step for about `n` ticks over `span`.
double nice_step(double span, int n) {
  if (!(span > 0.0)) return 1.0;
  const double raw = span / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * mag) return m * mag;
  }
  return 10.0 * mag;
}

}  // namespace

std::string timeline_svg(const Timeline& timeline) {
  const double width = 960, panel_h = 150, left = 70, right = 20, top = 40, gap = 30;
  const char* names[3] = {"weight", "speed", "periodic position (s)"};
  const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  const double height = top + 3 * panel_h + 2 * gap + 50;
  const auto& frames = timeline.frames;
  double t0 = frames.empty() ? 0.0 : frames.front().time_s;
  double t1 = frames.empty() ? 1.0 : frames.back().time_s;
  if (!(t1 > t0)) t1 = t0 + 1.0;
  const std::size_t tracks = frames.empty() ? 0 : frames.front().tracks.size();

  // Per panel: the value of track k at frame f, and the panel's range.
  auto value = [](const TrackState& t, int panel) -> std::optional<double> {
    if (panel == 0) return t.weight;
    if (panel == 1) return t.speed;
    return t.periodic_position_s;
  };
  double lo[3], hi[3];
  for (int p = 0; p < 3; ++p) {
    lo[p] = p == 1 ? 0.0 : 0.0;
    hi[p] = p == 2 ? 0.0 : 1.0;
    for (const FrameRecord& f : frames) {
      for (const TrackState& t : f.tracks) {
        if (auto v = value(t, p)) {
          lo[p] = std::min(lo[p], *v);
          hi[p] = std::max(hi[p], *v);
        }
      }
    }
    if (!(hi[p] > lo[p])) hi[p] = lo[p] + 1.0;
  }
  const double plot_w = width - left - right;
  auto x_of = [&](double t) { return left + (t - t0) / (t1 - t0) * plot_w; };

  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"11\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << left << "\" y=\"20\" font-size=\"14\">xanim timeline: " << frames.size()
    << " frames at " << format_g(timeline.fps) << " fps</text>\n";
  for (int p = 0; p < 3; ++p) {
    const double y0 = top + p * (panel_h + gap);
    auto y_of = [&](double v) { return y0 + panel_h - (v - lo[p]) / (hi[p] - lo[p]) * panel_h; };
    o << "<rect x=\"" << left << "\" y=\"" << y0 << "\" width=\"" << plot_w << "\" height=\""
      << panel_h << "\" fill=\"none\" stroke=\"#888\"/>\n";
    o << "<text x=\"12\" y=\"" << fmt(y0 + panel_h / 2) << "\" transform=\"rotate(-90 12 "
      << fmt(y0 + panel_h / 2) << ")\" text-anchor=\"middle\">" << names[p] << "</text>\n";
    const double ystep = nice_step(hi[p] - lo[p], 4);
    for (double v = std::ceil(lo[p] / ystep) * ystep; v <= hi[p] + 1e-9; v += ystep) {
      o << "<line x1=\"" << left - 4 << "\" x2=\"" << left << "\" y1=\"" << fmt(y_of(v))
        << "\" y2=\"" << fmt(y_of(v)) << "\" stroke=\"#888\"/><text x=\"" << left - 6 << "\" y=\""
        << fmt(y_of(v) + 4) << "\" text-anchor=\"end\">" << format_g(v) << "</text>\n";
    }
    // Event marks: start (dashed) and end (dotted) of every event, once.
    if (!frames.empty()) {
      for (const EventRecord& e : frames.back().events) {
        for (double t : {e.desc.start_s, e.desc.start_s + e.desc.duration_s}) {
          if (t < t0 || t > t1) continue;
          o << "<line x1=\"" << fmt(x_of(t)) << "\" x2=\"" << fmt(x_of(t)) << "\" y1=\"" << y0
            << "\" y2=\"" << y0 + panel_h << "\" stroke=\"#bbb\" stroke-dasharray=\""
            << (t == e.desc.start_s ? "4 3" : "1 3") << "\"><title>" << to_string(e.desc.type)
            << " event " << e.handle << "</title></line>\n";
        }
      }
    }
    for (std::size_t k = 0; k < tracks; ++k) {
      std::string points;
      auto flush = [&] {
        if (!points.empty()) {
          o << "<polyline fill=\"none\" stroke-width=\"1.5\" stroke=\""
            << colors[k % std::size(colors)] << "\" points=\"" << points << "\"/>\n";
        }
        points.clear();
      };
      double prev = 0.0;
      for (const FrameRecord& f : frames) {
        const auto v = k < f.tracks.size() ? value(f.tracks[k], p) : std::nullopt;
        if (!v) {
          flush();
          continue;
        }
        // A periodic position that wraps is drawn as a break, not a line across the panel.
        if (p == 2 && !points.empty() && std::abs(*v - prev) > 0.5 * (hi[p] - lo[p])) flush();
        points += fmt(x_of(f.time_s)) + "," + fmt(y_of(*v)) + " ";
        prev = *v;
      }
      flush();
    }
  }
  // Callback ticks along the top of the first panel, in the firing track's colour.
  for (const FrameRecord& f : frames) {
    for (const CallbackRecord& c : f.callbacks) {
      const double x = x_of(c.global_time_s);
      o << "<line x1=\"" << fmt(x) << "\" x2=\"" << fmt(x) << "\" y1=\"" << top - 8 << "\" y2=\""
        << top << "\" stroke=\"" << colors[c.track % std::size(colors)]
        << "\" stroke-width=\"2\"><title>" << markup_escape(c.label ? *c.label : c.set) << " at "
        << format_g(c.global_time_s) << " s</title></line>\n";
    }
  }
  // Time axis under the last panel.
  const double axis_y = top + 3 * panel_h + 2 * gap;
  const double tstep = nice_step(t1 - t0, 10);
  for (double t = std::ceil(t0 / tstep) * tstep; t <= t1 + 1e-9; t += tstep) {
    o << "<line x1=\"" << fmt(x_of(t)) << "\" x2=\"" << fmt(x_of(t)) << "\" y1=\"" << axis_y - gap
      << "\" y2=\"" << axis_y - gap + 4 << "\" stroke=\"#888\"/><text x=\"" << fmt(x_of(t))
      << "\" y=\"" << axis_y - gap + 16 << "\" text-anchor=\"middle\">" << format_g(t)
      << "</text>\n";
  }
  o << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << axis_y + 10
    << "\" text-anchor=\"middle\">time (s)</text>\n";
  for (std::size_t k = 0; k < tracks; ++k) {
    o << "<text x=\"" << left + 120 * static_cast<double>(k) << "\" y=\"" << height - 8
      << "\" fill=\"" << colors[k % std::size(colors)] << "\">track " << k << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace xanim::scenes::file
