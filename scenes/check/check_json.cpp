// SPDX-License-Identifier: MIT
#include "scenes/check/check_json.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "base/json_text.h"
#include "base/output_file.h"
#include "scenes/file/json.h"
#include "scenes/playback/frame_loop.h"

namespace xanim::scenes::check {
namespace {

using scenes::file::JsonValue;
using Kind = JsonValue::Kind;

// Reads the tree, stopping at the first problem (each names the file, line and column).
class Reader {
 public:
  explicit Reader(const std::string& file) : file_(file) {}

  bool ok() const { return !error_; }
  Error error() const { return *error_; }

  bool fail(scenes::file::SourcePos pos, std::string_view field, std::string_view what) {
    if (!error_) {
      std::string message = field.empty() ? std::string() : std::string(field) + ": ";
      message += what;
      error_ = Error(std::move(message), where(pos), ErrorKind::input);
    }
    return false;
  }
  FileLocation where(scenes::file::SourcePos pos) const {
    return {file_, static_cast<long>(pos.line), static_cast<long>(pos.column)};
  }

  bool expect(const JsonValue& v, std::string_view field, Kind kind) {
    if (v.is(kind)) return true;
    return fail(v.pos(), field,
                "expected " + std::string(JsonValue::kind_name(kind)) + ", found " +
                    std::string(JsonValue::kind_name(v.kind())));
  }

  bool string(const JsonValue& v, std::string_view field, std::string& out) {
    if (!expect(v, field, Kind::string)) return false;
    out = v.string();
    return true;
  }

  bool unknown(const JsonValue::Member& m, std::string_view parent, std::string_view known) {
    const std::string field = parent.empty() ? m.key : std::string(parent) + "." + m.key;
    return fail(m.key_pos, field, "unknown field (expected one of: " + std::string(known) + ")");
  }

 private:
  std::string file_;
  std::optional<Error> error_;
};

// "WxH", both positive.
bool parse_size(const std::string& text, int& width, int& height) {
  const std::size_t x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 == text.size()) return false;
  char* end = nullptr;
  const long w = std::strtol(text.c_str(), &end, 10);
  if (end != text.c_str() + x) return false;
  const long h = std::strtol(text.c_str() + x + 1, &end, 10);
  if (*end != '\0' || w < 1 || h < 1 || w > (1L << 20) || h > (1L << 20)) return false;
  width = static_cast<int>(w);
  height = static_cast<int>(h);
  return true;
}

bool read_references(Reader& r, const JsonValue& v, CheckJson& out) {
  if (!r.expect(v, "references", Kind::object)) return false;
  for (const JsonValue::Member& m : v.members()) {
    const std::string field = "references." + m.key;
    if (m.key == "files") {
      if (!r.string(m.value, field, out.files)) return false;
    } else if (m.key == "frames") {
      std::string text;
      if (!r.string(m.value, field, text)) return false;
      if (text.empty()) continue;
      auto frames = scenes::playback::parse_frame_list(text);
      if (!frames) return r.fail(m.value.pos(), field, frames.error().message);
      out.frames = std::move(*frames);
    } else if (m.key == "size") {
      std::string text;
      if (!r.string(m.value, field, text)) return false;
      if (!parse_size(text, out.width, out.height)) {
        return r.fail(m.value.pos(), field, "expected WxH (\"160x90\"), found \"" + text + "\"");
      }
      out.size_where = r.where(m.value.pos());
    } else if (m.key == "spp") {
      if (!r.expect(m.value, field, Kind::number)) return false;
      const double spp = m.value.number();
      if (!(spp >= 1 && spp <= (1 << 20) && std::floor(spp) == spp)) {
        return r.fail(m.value.pos(), field, "expected a whole number of samples >= 1");
      }
      out.spp = static_cast<int>(spp);
      out.spp_where = r.where(m.value.pos());
    } else if (m.key == "sampler") {
      if (!r.string(m.value, field, out.sampler)) return false;
      // --sampler's values (render::sampling::parse_sampler; this library knows no renderer).
      if (out.sampler != "sobol" && out.sampler != "stratified") {
        return r.fail(m.value.pos(), field,
                      "expected \"sobol\" or \"stratified\", found \"" + out.sampler + "\"");
      }
      out.sampler_where = r.where(m.value.pos());
    } else {
      return r.unknown(m, "references", "files, frames, size, spp, sampler");
    }
  }
  return true;
}

// A flag's value: a string or a number is one value, `true` a switch, an array one value per
// occurrence.
bool read_flags(Reader& r, const JsonValue& v, CheckJson& out) {
  if (!r.expect(v, "flags", Kind::object)) return false;
  for (const JsonValue::Member& m : v.members()) {
    const std::string field = "flags." + m.key;
    if (m.key.empty() || m.key.front() == '-') {
      return r.fail(m.key_pos, field, "a flag is named without its dashes (\"size\" for --size)");
    }
    Flag flag;
    flag.name = m.key;
    flag.where = r.where(m.value.pos());
    auto one = [&](const JsonValue& item) {
      if (item.is(Kind::string)) {
        flag.values.push_back(item.string());
        return true;
      }
      if (item.is(Kind::number)) {
        flag.values.push_back(json_number(item.number()));
        return true;
      }
      return r.fail(
          item.pos(), field,
          "expected a string or a number, found " + std::string(JsonValue::kind_name(item.kind())));
    };
    if (m.value.is(Kind::boolean)) {
      if (!m.value.boolean()) {
        return r.fail(m.value.pos(), field, "a switch is stored as true (leave it out for off)");
      }
    } else if (m.value.is(Kind::array)) {
      if (m.value.array().empty()) return r.fail(m.value.pos(), field, "expected values, found []");
      for (const JsonValue& item : m.value.array()) {
        if (!one(item)) return false;
      }
    } else if (!one(m.value)) {
      return false;
    }
    out.flags.push_back(std::move(flag));
  }
  return true;
}

// A value written as a JSON number only when that number reads back as the very same text,
// so the value reaches the flag's parser as the user typed it.
std::string json_value(const std::string& text) {
  if (!text.empty()) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (*end == '\0' && std::isfinite(v) && json_number(v) == text) return text;
  }
  return json_string(text);
}

std::string values_text(const Flag& flag) {
  if (flag.values.empty()) return "set";
  std::string s;
  for (const std::string& v : flag.values) s += (s.empty() ? "" : " ") + v;
  return s;
}

// A text as numbers between separators, for same_values; nullopt when some piece is not a
// number.
struct NumberText {
  std::vector<double> numbers;
  std::string separators;
};
std::optional<NumberText> as_numbers(const std::string& text) {
  NumberText out;
  std::size_t begin = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const bool separator = i < text.size() && (text[i] == ',' || text[i] == 'x' || text[i] == '/' ||
                                               text[i] == ':' || text[i] == ' ');
    if (i < text.size() && !separator) continue;
    const std::string piece = text.substr(begin, i - begin);
    char* end = nullptr;
    const double v = std::strtod(piece.c_str(), &end);
    if (piece.empty() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
    out.numbers.push_back(v);
    if (i < text.size()) out.separators += text[i];
    begin = i + 1;
  }
  return out;
}

bool same_text(const std::string& a, const std::string& b) {
  if (a == b) return true;
  const auto x = as_numbers(a), y = as_numbers(b);
  return x && y && x->numbers == y->numbers && x->separators == y->separators;
}

bool contains(const std::map<std::string, std::set<std::string>>& rule, const std::string& key,
              const std::string& value) {
  const auto it = rule.find(key);
  return it != rule.end() && it->second.contains(value);
}

}  // namespace

Expected<CheckJson> parse_check_json(std::string_view text, const std::string& file) {
  auto root = scenes::file::parse_json(text, file);
  if (!root) return unexpected(Error(root.error().message, root.error().where, ErrorKind::input));
  Reader r(file);
  CheckJson out;
  if (!r.expect(*root, "", Kind::object)) return unexpected(r.error());
  // The schema first: a file of another schema is named as such, not by its first odd field.
  const JsonValue::Member* schema = root->find("schema");
  if (!schema) {
    r.fail(
        root->pos(), "schema",
        "missing (a check.json starts with \"schema\": \"" + std::string(kCheckJsonSchema) + "\")");
    return unexpected(r.error());
  }
  std::string schema_text;
  if (!r.string(schema->value, "schema", schema_text)) return unexpected(r.error());
  if (schema_text != kCheckJsonSchema) {
    r.fail(schema->value.pos(), "schema",
           "is \"" + schema_text + "\"; this xanim reads " + std::string(kCheckJsonSchema) +
               " (write the file again with --update)");
    return unexpected(r.error());
  }
  for (const JsonValue::Member& m : root->members()) {
    bool read = true;
    if (m.key == "schema") {
      continue;
    } else if (m.key == "xanim") {
      read = r.string(m.value, "xanim", out.xanim);
    } else if (m.key == "command") {
      read = r.string(m.value, "command", out.command);
    } else if (m.key == "input") {
      read = r.string(m.value, "input", out.input);
    } else if (m.key == "references") {
      read = read_references(r, m.value, out);
    } else if (m.key == "flags") {
      read = read_flags(r, m.value, out);
    } else {
      read = r.unknown(m, "", "schema, xanim, command, input, references, flags");
    }
    if (!read) return unexpected(r.error());
  }
  return out;
}

Expected<std::optional<CheckJson>> read_check_json(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::optional<CheckJson>();
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (std::filesystem::is_regular_file(path, ec) && in) text << in.rdbuf();
  if (!in || !std::filesystem::is_regular_file(path, ec)) {
    return unexpected(Error("cannot read the file", FileLocation{path.string()}, ErrorKind::input));
  }
  auto parsed = parse_check_json(text.str(), path.string());
  if (!parsed) return unexpected(std::move(parsed).error());
  return std::optional<CheckJson>(std::move(*parsed));
}

std::string check_json_text(const CheckJson& c) {
  std::string out = "{\n  \"schema\": " + json_string(kCheckJsonSchema);
  if (!c.xanim.empty()) out += ",\n  \"xanim\": " + json_string(c.xanim);
  if (!c.command.empty()) out += ",\n  \"command\": " + json_string(c.command);
  if (!c.input.empty()) out += ",\n  \"input\": " + json_string(c.input);
  std::vector<std::string> refs;
  if (!c.files.empty()) refs.push_back("\"files\": " + json_string(c.files));
  if (!c.frames.empty()) refs.push_back("\"frames\": " + json_string(frame_list_text(c.frames)));
  if (c.width > 0 && c.height > 0) {
    refs.push_back("\"size\": " +
                   json_string(std::to_string(c.width) + "x" + std::to_string(c.height)));
  }
  if (c.spp > 0) refs.push_back("\"spp\": " + std::to_string(c.spp));
  if (!c.sampler.empty()) refs.push_back("\"sampler\": " + json_string(c.sampler));
  out += ",\n  \"references\": {";
  for (std::size_t i = 0; i < refs.size(); ++i) out += (i ? ",\n    " : "\n    ") + refs[i];
  out += refs.empty() ? "}" : "\n  }";
  out += ",\n  \"flags\": {";
  for (std::size_t i = 0; i < c.flags.size(); ++i) {
    const Flag& f = c.flags[i];
    out += (i ? ",\n    " : "\n    ") + json_string(f.name) + ": ";
    if (f.values.empty()) {
      out += "true";
    } else if (f.values.size() == 1) {
      out += json_value(f.values.front());
    } else {
      out += "[";
      for (std::size_t k = 0; k < f.values.size(); ++k) {
        out += (k ? ", " : "") + json_value(f.values[k]);
      }
      out += "]";
    }
  }
  out += c.flags.empty() ? "}" : "\n  }";
  return out + "\n}\n";
}

Expected<void> write_check_json(const std::filesystem::path& path, const CheckJson& check) {
  if (auto written = write_text_file(path.string(), check_json_text(check)); !written) {
    return unexpected(Error(written.error().message, ErrorKind::output));
  }
  return {};
}

bool same_values(const Flag& a, const Flag& b) {
  if (a.values.size() != b.values.size()) return false;
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    if (!same_text(a.values[i], b.values[i])) return false;
  }
  return true;
}

Expected<std::vector<Flag>> flags_to_take(const CheckJson& stored, const std::string& file,
                                          const std::vector<Flag>& given, const FlagRules& rules,
                                          bool update) {
  auto given_flag = [&](const std::string& name) -> const Flag* {
    for (const Flag& g : given) {
      if (g.name == name) return &g;
    }
    return nullptr;
  };
  const bool selection_given = std::any_of(
      given.begin(), given.end(), [&](const Flag& g) { return rules.selections.contains(g.name); });
  auto place = [&](const Flag& s) {
    FileLocation where = s.where;
    if (where.file.empty()) where.file = file;
    return where;
  };
  const std::string advice = "; run with --update to make new references";

  // What the references are, where no flag of theirs says it: compared, never taken.
  std::vector<Flag> implied;
  auto stored_flag = [&](const std::string& name) {
    return std::any_of(stored.flags.begin(), stored.flags.end(),
                       [&](const Flag& f) { return f.name == name; });
  };
  if (stored.width > 0 && !stored_flag("size")) {
    implied.push_back({"size",
                       {std::to_string(stored.width) + "x" + std::to_string(stored.height)},
                       stored.size_where});
  }
  if (stored.spp > 0 && !stored_flag("spp")) {
    implied.push_back({"spp", {std::to_string(stored.spp)}, stored.spp_where});
  }
  // The sampler: taken as well as compared, since the default changed (stratified before the
  // Sobol sampler, which a file without the field means).
  std::vector<Flag> take;
  if (!stored_flag("sampler")) {
    Flag sampler{"sampler",
                 {stored.sampler.empty() ? std::string(kUnrecordedSampler) : stored.sampler},
                 stored.sampler_where};
    implied.push_back(sampler);
    if (!given_flag("sampler")) take.push_back(sampler);
  }
  for (const Flag& s : implied) {
    const Flag* g = given_flag(s.name);
    if (g && !update && !same_values(s, *g)) {
      return unexpected(Error(s.name + " is " + values_text(s) + ", --" + g->name + " gives " +
                                  values_text(*g) + advice,
                              place(s), ErrorKind::usage));
    }
  }

  for (const Flag& s : stored.flags) {
    if (rules.selections.contains(s.name)) {
      if (!selection_given) take.push_back(s);
      continue;
    }
    if (const Flag* g = given_flag(s.name)) {
      if (!update && !same_values(s, *g)) {
        return unexpected(Error(s.name + " is " + values_text(s) + ", --" + g->name + " gives " +
                                    values_text(*g) + advice,
                                place(s), ErrorKind::usage));
      }
      continue;
    }
    const auto excluder = std::find_if(given.begin(), given.end(), [&](const Flag& g) {
      return contains(rules.excludes, s.name, g.name) || contains(rules.excludes, g.name, s.name);
    });
    if (excluder != given.end()) {
      if (!update) {
        return unexpected(Error(s.name + " is " + values_text(s) + ", which --" + excluder->name +
                                    " cannot be combined with" + advice,
                                place(s), ErrorKind::usage));
      }
      continue;
    }
    take.push_back(s);
  }
  // A taken flag whose need is neither given nor taken (it was excluded above, or the file was
  // edited by hand): dropped with --update, an error otherwise.
  for (bool changed = true; changed;) {
    changed = false;
    for (auto it = take.begin(); it != take.end(); ++it) {
      const auto needs = rules.needs.find(it->name);
      if (needs == rules.needs.end()) continue;
      for (const std::string& need : needs->second) {
        const bool present =
            given_flag(need) ||
            std::any_of(take.begin(), take.end(), [&](auto& t) { return t.name == need; });
        if (present) continue;
        if (!update) {
          return unexpected(Error(it->name + " is " + values_text(*it) + " but needs --" + need +
                                      ", which neither the command line nor the file gives" +
                                      advice,
                                  place(*it), ErrorKind::usage));
        }
        take.erase(it);
        changed = true;
        break;
      }
      if (changed) break;
    }
  }
  return take;
}

std::optional<Flag> frames_after_update(const Flag* chosen, bool given, const Flag* stored,
                                        const std::set<long>& before,
                                        const std::vector<long>& updated,
                                        const std::set<long>& after) {
  if (!chosen) return std::nullopt;
  if (!given || before.empty()) return Flag{chosen->name, chosen->values, {}};
  const bool refresh =
      std::all_of(updated.begin(), updated.end(), [&](long k) { return before.contains(k); });
  if (!stored && refresh) return std::nullopt;
  return Flag{"frames", {frame_list_text(std::vector<long>(after.begin(), after.end()))}, {}};
}

std::string frame_list_text(const std::vector<long>& f) {
  std::string out;
  for (std::size_t i = 0; i < f.size();) {
    if (!out.empty()) out += ",";
    std::size_t j = i;
    long step = 1;
    if (i + 1 < f.size()) {
      step = f[i + 1] - f[i];
      j = i + 1;
      while (j + 1 < f.size() && f[j + 1] - f[j] == step) ++j;
      // Two frames a step apart are two items ("4,9"), not a stepped range.
      if (step != 1 && j - i + 1 < 3) j = i;
    }
    out += std::to_string(f[i]);
    if (j > i) {
      out += '-';
      out += std::to_string(f[j]);
      if (step != 1) {
        out += 'x';
        out += std::to_string(step);
      }
    }
    i = j + 1;
  }
  return out;
}

std::string shell_word(std::string_view word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
  });
  if (plain) return std::string(word);
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::vector<std::string> flag_words(const Flag& flag) {
  const std::string name = "--" + flag.name;
  if (flag.values.empty()) return {name};
  std::vector<std::string> words;
  for (const std::string& v : flag.values) {
    if (!v.empty() && v.front() == '-') {
      words.push_back(name + "=" + v);
    } else {
      words.push_back(name);
      words.push_back(v);
    }
  }
  return words;
}

std::string command_line(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) {
    if (!out.empty()) out += ' ';
    out += shell_word(w);
  }
  return out;
}

}  // namespace xanim::scenes::check
