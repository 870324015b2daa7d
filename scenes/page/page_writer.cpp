// SPDX-License-Identifier: MIT
#include "scenes/page/page_writer.h"

#include "base/json_text.h"
#include "base/markup_text.h"
#include "base/number_text.h"
#include "base/version.h"
#include "scenes/page/page_assets.h"

#include <unistd.h>
#include <algorithm>
#include <array>
#include <cassert>
#include <cctype>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

namespace xanim::scenes::page {

namespace {

namespace fs = std::filesystem;

std::string str(std::string_view s) {
  return json_string(valid_utf8(s));
}

// The JSON text `json` (valid UTF-8) with '<', '>' and '&' written as \u003c, \u003e, \u0026 and
// U+2028, U+2029 as \u2028, \u2029: the same value, but no string in it can end a <script>
// ("</script>"), open an HTML comment ("<!--") or, in JavaScript before ES2019, end a line. JSON
// holds these characters only inside strings, where a \u escape means the character itself.
std::string script_safe(std::string_view json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (c == '<') {
      out += "\\u003c";
    } else if (c == '>') {
      out += "\\u003e";
    } else if (c == '&') {
      out += "\\u0026";
    } else if (c == '\xE2' && i + 2 < json.size() && json[i + 1] == '\x80' &&
               (json[i + 2] == '\xA8' || json[i + 2] == '\xA9')) {
      out += json[i + 2] == '\xA8' ? "\\u2028" : "\\u2029";  // UTF-8 E2 80 A8 / A9
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

// A relative URL for a relative path: '/' separators, every byte outside the unreserved set
// percent-encoded (a '#' or '?' or space in a file name must not end the path).
std::string url_for(const fs::path& relative) {
  std::string out;
  static const char* const kHex = "0123456789ABCDEF";
  for (const unsigned char c : relative.generic_string()) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

std::string frame_file_name(long frame) {
  std::string digits = std::to_string(frame);
  if (digits.size() < 4) digits.insert(0, 4 - digits.size(), '0');
  return digits + ".png";
}

// A hidden name beside `path`, unique to this process. (Built by appending: g++ 12 warns
// falsely (-Wrestrict) on "." + std::string.)
fs::path temporary_for(const fs::path& path) {
  std::string name(".");
  name.append(path.filename().string()).append(".tmp-").append(std::to_string(getpid()));
  return path.parent_path() / name;
}

// Writes under a temporary name in the same folder, then renames: a file that exists under its
// final name is complete.
Expected<void> write_file(const fs::path& path, std::string_view bytes) {
  const fs::path temporary = temporary_for(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) return xanim::unexpected(Error("cannot create the file", {temporary.string()}));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      return xanim::unexpected(Error("cannot write the file", {temporary.string()}));
    }
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    return xanim::unexpected(Error("cannot rename into place: " + ec.message(), {path.string()}));
  }
  return ok();
}

Expected<void> copy_into_place(const fs::path& from, const fs::path& to) {
  const fs::path temporary = temporary_for(to);
  std::error_code ec;
  fs::copy_file(from, temporary, fs::copy_options::overwrite_existing, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    return xanim::unexpected(
        Error("cannot copy to " + to.string() + ": " + ec.message(), {from.string()}));
  }
  fs::rename(temporary, to, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    return xanim::unexpected(Error("cannot rename into place: " + ec.message(), {to.string()}));
  }
  return ok();
}

// `path` inside `dir` (after resolving . and .. and symlinks of the existing part): the relative
// path, else nullopt.
std::optional<fs::path> inside(const fs::path& path, const fs::path& dir) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) return std::nullopt;
  const fs::path d = fs::weakly_canonical(fs::absolute(dir), ec);
  if (ec) return std::nullopt;
  const fs::path rel = p.lexically_relative(d);
  if (rel.empty() || *rel.begin() == "..") return std::nullopt;
  return rel;
}

std::string default_title(const PageInput& input) {
  if (!input.title.empty()) return input.title;
  const fs::path source(input.source);
  // Scene files are all called scene.json; their folder names the scene.
  if (source.filename() == "scene.json" && source.has_parent_path()) {
    return source.parent_path().filename().string();
  }
  const std::string stem = source.stem().string();
  return stem.empty() ? std::string("xanim page") : stem;
}

std::string_view transition_name(anim::Transition t) {
  return t == anim::Transition::linear ? "linear" : "ease_in_ease_out";
}

std::string vec_json(std::initializer_list<double> values) {
  std::string out = "[";
  bool first = true;
  for (const double v : values) {
    if (!first) out += ", ";
    first = false;
    out += json_number(v);
  }
  return out + "]";
}

// Fills in the template's placeholders: the page's title, and the version of xanim that wrote it
// (base/version.h: the string --version prints and every output records).
std::string render_index(std::string_view tmpl, const std::string& title) {
  const std::pair<std::string_view, std::string> fills[] = {
      {"{{title}}", markup_escape(valid_utf8(title))},
      {"{{version}}", markup_escape(version_string())}};
  std::string out;
  std::size_t from = 0;
  for (;;) {
    std::size_t at = std::string_view::npos;
    const std::pair<std::string_view, std::string>* fill = nullptr;
    for (const auto& f : fills) {
      const std::size_t found = tmpl.find(f.first, from);
      if (found < at) {
        at = found;
        fill = &f;
      }
    }
    if (fill == nullptr) break;
    out.append(tmpl.substr(from, at - from));
    out.append(fill->second);
    from = at + fill->first.size();
  }
  out.append(tmpl.substr(from));
  return out;
}

const PageAsset* find_asset(std::string_view name) {
  for (const PageAsset& a : page_assets()) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

}  // namespace

Expected<std::pair<int, int>> read_png_size(const fs::path& png) {
  std::ifstream in(png, std::ios::binary);
  if (!in) return xanim::unexpected(Error("cannot open the image", {png.string()}));
  std::array<unsigned char, 24> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  static constexpr std::array<unsigned char, 8> kSignature = {0x89, 'P',  'N',  'G',
                                                              '\r', '\n', 0x1A, '\n'};
  // PNG (ISO 15948) 5.2 and 11.2.2: the signature, then IHDR first, width and height
  // big-endian.
  if (in.gcount() != static_cast<std::streamsize>(head.size()) ||
      !std::equal(kSignature.begin(), kSignature.end(), head.begin()) ||
      std::string_view(reinterpret_cast<const char*>(head.data() + 12), 4) != "IHDR") {
    return xanim::unexpected(Error("not a PNG file", {png.string()}));
  }
  auto be32 = [&](std::size_t at) {
    return (static_cast<std::uint32_t>(head[at]) << 24) |
           (static_cast<std::uint32_t>(head[at + 1]) << 16) |
           (static_cast<std::uint32_t>(head[at + 2]) << 8) |
           static_cast<std::uint32_t>(head[at + 3]);
  };
  const std::uint32_t width = be32(16), height = be32(20);
  if (width == 0 || height == 0 || width > (1u << 30) || height > (1u << 30)) {
    return xanim::unexpected(Error("PNG with an impossible size", {png.string()}));
  }
  return std::pair<int, int>(static_cast<int>(width), static_cast<int>(height));
}

Expected<std::string> page_data_js(const PageInput& input,
                                   const std::vector<std::string>& image_src,
                                   const std::vector<std::pair<int, int>>& image_size,
                                   const std::optional<std::string>& movie_src) {
  assert(image_src.size() == input.images.size() && image_size.size() == input.images.size());
  if (input.timeline == nullptr || input.timeline->frames.empty()) {
    return xanim::unexpected("the page needs a timeline with at least one frame");
  }
  const file::Timeline& timeline = *input.timeline;

  std::ostringstream o;
  o << "{\n";
  o << "\"schema\": \"xanim-page/1\",\n";
  o << "\"title\": " << str(default_title(input)) << ",\n";
  o << "\"source\": " << str(input.source) << ",\n";
  o << "\"model\": " << str(input.model) << ",\n";
  o << "\"reset_time_at\": "
    << (input.reset_time_at_s ? json_number(*input.reset_time_at_s) : std::string("null")) << ",\n";

  o << "\"images\": [";
  for (std::size_t i = 0; i < input.images.size(); ++i) {
    o << (i ? ",\n  " : "\n  ") << "{\"frame\": " << input.images[i].frame
      << ", \"src\": " << str(image_src[i]) << ", \"width\": " << image_size[i].first
      << ", \"height\": " << image_size[i].second << "}";
  }
  o << "],\n";
  o << "\"movie\": ";
  if (movie_src) {
    o << "{\"src\": " << str(*movie_src) << ", \"first_frame\": " << timeline.frames.front().frame
      << "}";
  } else {
    o << "null";
  }
  o << ",\n";

  // What the timeline JSON leaves out of its events: the transition. One entry per handle, in
  // the order the events were first seen.
  o << "\"events\": [";
  std::set<anim::EventHandle> seen;
  bool first_event = true;
  for (const file::FrameRecord& f : timeline.frames) {
    for (const file::EventRecord& e : f.events) {
      if (!seen.insert(e.handle).second) continue;
      o << (first_event ? "\n  " : ",\n  ") << "{\"handle\": " << e.handle << ", \"transition\": \""
        << transition_name(e.desc.transition) << "\"}";
      first_event = false;
    }
  }
  o << "],\n";

  // Per-output curves: for each requested output, per frame (in timeline order) S, R (x, y, z,
  // w as the mixer wrote it) and T, with the digits of `timeline --json --outputs`.
  o << "\"outputs\": [";
  for (std::size_t n = 0; n < input.outputs.size(); ++n) {
    const std::string& name = input.outputs[n];
    std::string scale, rotation, translation;
    for (std::size_t i = 0; i < timeline.frames.size(); ++i) {
      const file::FrameRecord& f = timeline.frames[i];
      const auto it = std::find_if(f.outputs.begin(), f.outputs.end(),
                                   [&](const file::OutputSrt& s) { return s.name == name; });
      if (it == f.outputs.end()) {
        std::string held;
        for (const file::OutputSrt& s : f.outputs) {
          if (!held.empty()) held.append(", ");
          held.append(s.name);
        }
        return xanim::unexpected(
            f.outputs.empty()
                ? Error("--outputs " + name + ": the timeline was recorded without outputs")
                : Error("--outputs " + name + ": frame " + std::to_string(f.frame) +
                        " has no output of that name (the timeline has: " + held + ")"));
      }
      const anim::Srt& srt = it->srt;
      if (i > 0) {
        scale.append(", ");
        rotation.append(", ");
        translation.append(", ");
      }
      scale.append(vec_json({srt.scale.x, srt.scale.y, srt.scale.z}));
      rotation.append(vec_json({srt.rotation.x, srt.rotation.y, srt.rotation.z, srt.rotation.w}));
      translation.append(vec_json({srt.translation.x, srt.translation.y, srt.translation.z}));
    }
    o << (n ? ",\n  " : "\n  ") << "{\"name\": " << str(name) << ",\n   \"scale\": [" << scale
      << "],\n   \"rotation\": [" << rotation << "],\n   \"translation\": [" << translation << "]}";
  }
  o << "],\n";

  // Per compressed set: the report and the error series (6 significant digits: a chart's worth,
  // and a set of 35 frames over 1000 grid times stays a few hundred kB). Only when a set was
  // compressed, so every other page's data is as it was.
  if (!input.compressed.empty()) o << "\"compression\": [";
  for (std::size_t n = 0; n < input.compressed.size(); ++n) {
    const file::CompressedSetRecord& c = *input.compressed[n];
    const anim::ErrorReport& e = c.error;
    const bool lossiness = c.target.kind == anim::CompressTarget::Kind::lossiness;
    o << (n ? ",\n  " : "\n  ") << "{\"set\": " << str(c.set) << ", \"field\": " << str(c.field)
      << ", \"lossiness\": " << (lossiness ? json_number(c.target.value) : std::string("null"))
      << ", \"bound\": " << json_number(c.resolved.bound)
      << ", \"shell_distance\": " << json_number(c.resolved.shell_distance)
      << ", \"model_size\": " << json_number(c.resolved.model_size)
      << ", \"bytes_before\": " << c.bytes_before << ", \"bytes_after\": " << c.bytes_after
      << ", \"period\": " << json_number(c.original ? c.original->period_s() : 0.0)
      << ", \"max\": " << json_number(e.max) << ", \"p99\": " << json_number(e.p99)
      << ", \"max_time\": " << json_number(e.max_time_s) << ", \"max_output\": "
      << (e.max_output < e.outputs.size() ? str(e.outputs[e.max_output].name) : std::string("null"))
      << ",\n   \"times\": [";
    for (std::size_t i = 0; i < e.times_s.size(); ++i) {
      o << (i ? ", " : "") << format_g(e.times_s[i]);
    }
    o << "],\n   \"outputs\": [";
    bool first_output = true;
    for (std::size_t k = 0; k < e.outputs.size(); ++k) {
      const anim::OutputError& out = e.outputs[k];
      o << (first_output ? "\n    " : ",\n    ") << "{\"name\": " << str(out.name)
        << ", \"animated\": " << (out.animated ? "true" : "false")
        << ", \"max\": " << json_number(out.max) << ", \"p99\": " << json_number(out.p99)
        << ", \"max_time\": " << json_number(out.max_time_s) << ", \"errors\": [";
      first_output = false;
      if (k < e.errors.size()) {
        for (std::size_t i = 0; i < e.errors[k].size(); ++i) {
          o << (i ? ", " : "") << format_g(e.errors[k][i]);
        }
      }
      o << "]}";
    }
    o << "]}";
  }
  if (!input.compressed.empty()) o << "],\n";

  o << "\"split\": " << (input.split ? split_editor_json(*input.split) : std::string("null"))
    << ",\n";
  o << "\"info\": ";
  if (input.info != nullptr) {
    auto info = anim::xfile::info_to_json(*input.info, 1);
    if (!info) return xanim::unexpected(info.error().message);
    o << *info;
  } else {
    o << "null";
  }
  o << ",\n";
  // As `xanim timeline --json` prints it (script_safe changes no value), so the page shows that.
  o << "\"timeline\": " << file::timeline_json(timeline, false);
  o << "}";
  return "// The data of an xanim behaviour page (schema xanim-page/1); written by xanim, read by\n"
         "// page.js. \"timeline\" is what `xanim timeline --json` prints for the scene, but for\n"
         "// the characters HTML treats specially, written as \\u escapes here as everywhere.\n"
         "window.xanimPage = " +
         script_safe(valid_utf8(o.str())) + ";\n";
}

PageInput page_input_for(const file::PreparedScene& scene, const file::Timeline& timeline,
                         const anim::xfile::InfoReport* info) {
  PageInput input;
  // A bare model (prepare_model) is its own "scene file": then the header names it once.
  input.source = scene.spec.file.empty() ? scene.spec.model.string() : scene.spec.file.string();
  if (scene.spec.model != scene.spec.file) input.model = scene.spec.model.string();
  input.timeline = &timeline;
  input.reset_time_at_s = scene.loop.reset_time_at_s;
  input.info = info;
  for (const file::CompressedSetRecord& r : scene.compressed) input.compressed.push_back(&r);
  return input;
}

Expected<PageSummary> write_page(const PageInput& input, const fs::path& dir) {
  if (input.timeline == nullptr || input.timeline->frames.empty()) {
    return xanim::unexpected("the page needs a timeline with at least one frame");
  }
  const file::Timeline& timeline = *input.timeline;
  std::map<long, std::size_t> frame_index;
  for (std::size_t i = 0; i < timeline.frames.size(); ++i) {
    frame_index.emplace(timeline.frames[i].frame, i);
  }

  // Everything about the inputs is checked before anything is written.
  std::set<long> imaged;
  std::vector<std::pair<int, int>> sizes;
  for (const PageImage& image : input.images) {
    if (!frame_index.contains(image.frame)) {
      return xanim::unexpected(Error("an image of frame " + std::to_string(image.frame) +
                                         ", which the timeline does not hold (frames " +
                                         std::to_string(timeline.frames.front().frame) + "-" +
                                         std::to_string(timeline.frames.back().frame) + ")",
                                     {image.png.string()}));
    }
    if (!imaged.insert(image.frame).second) {
      return xanim::unexpected(
          Error("a second image of frame " + std::to_string(image.frame), {image.png.string()}));
    }
    auto size = read_png_size(image.png);
    if (!size) return xanim::unexpected(size.error());
    sizes.push_back(*size);
  }
  // The outputs: page_data_js checks every frame; the first frame's names catch a typo here,
  // before anything is written.
  for (const std::string& name : input.outputs) {
    const auto& held = timeline.frames.front().outputs;
    if (std::none_of(held.begin(), held.end(),
                     [&](const file::OutputSrt& o) { return o.name == name; })) {
      file::Timeline first;
      first.frames.push_back(timeline.frames.front());
      PageInput probe;
      probe.timeline = &first;
      probe.outputs = {name};
      auto message = page_data_js(probe, {}, {}, std::nullopt);
      assert(!message);
      return xanim::unexpected(message.error());
    }
  }
  if (input.movie) {
    std::error_code ec;
    if (!fs::is_regular_file(*input.movie, ec)) {
      return xanim::unexpected(Error("no such movie file", {input.movie->string()}));
    }
  }
  const PageAsset* index = find_asset("index.html");
  assert(index != nullptr && "index.html is one of the embedded assets (CMakeLists.txt)");

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    return xanim::unexpected(
        Error("cannot create the page's folder" + (ec ? ": " + ec.message() : std::string()),
              {dir.string()}));
  }

  PageSummary summary;
  std::vector<std::string> sources;
  bool frames_dir = false;
  for (const PageImage& image : input.images) {
    if (auto rel = inside(image.png, dir)) {
      sources.push_back(url_for(*rel));
      continue;
    }
    if (!frames_dir) {
      fs::create_directories(dir / "frames", ec);
      if (ec) {
        return xanim::unexpected(
            Error("cannot create the folder: " + ec.message(), {(dir / "frames").string()}));
      }
      frames_dir = true;
    }
    const std::string name = frame_file_name(image.frame);
    if (auto copied = copy_into_place(image.png, dir / "frames" / name); !copied) {
      return xanim::unexpected(copied.error());
    }
    summary.bytes += static_cast<std::size_t>(fs::file_size(dir / "frames" / name, ec));
    sources.push_back("frames/" + name);
  }
  std::optional<std::string> movie_src;
  if (input.movie) {
    std::string ext = input.movie->extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext.empty()) ext = ".mp4";
    const std::string name = "movie" + ext;
    if (auto rel = inside(*input.movie, dir)) {
      movie_src = url_for(*rel);
    } else {
      if (auto copied = copy_into_place(*input.movie, dir / name); !copied) {
        return xanim::unexpected(copied.error());
      }
      summary.bytes += static_cast<std::size_t>(fs::file_size(dir / name, ec));
      movie_src = url_for(name);
    }
  }

  auto data = page_data_js(input, sources, sizes, movie_src);
  if (!data) return xanim::unexpected(data.error());
  if (auto written = write_file(dir / "data.js", *data); !written) {
    return xanim::unexpected(written.error());
  }
  summary.bytes += data->size();
  for (const PageAsset& asset : page_assets()) {
    if (asset.name == "index.html") continue;
    if (auto written = write_file(dir / asset.name, asset.bytes); !written) {
      return xanim::unexpected(written.error());
    }
    summary.bytes += asset.bytes.size();
  }
  // Last: index.html appears only when everything it refers to is in place.
  const std::string html = render_index(index->bytes, default_title(input));
  if (auto written = write_file(dir / "index.html", html); !written) {
    return xanim::unexpected(written.error());
  }
  summary.bytes += html.size();
  summary.index_html = dir / "index.html";
  summary.frames = timeline.frames.size();
  summary.images = input.images.size();
  return summary;
}

}  // namespace xanim::scenes::page
