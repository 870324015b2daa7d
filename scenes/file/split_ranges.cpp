// SPDX-License-Identifier: MIT
#include "scenes/file/split_ranges.h"

#include "base/json_text.h"
#include "base/number_text.h"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <iterator>

namespace xanim::scenes::file {
namespace {

using Kind = JsonValue::Kind;

constexpr std::string_view kSchema = "xanim-split/1";
// Whole numbers of ticks are exact in a double up to 2^53; .X key times are 32-bit anyway.
constexpr double kMaxTicks = 9007199254740992.0;

class Reader {
 public:
  explicit Reader(std::string_view file) : file_(file) {}

  Error error(SourcePos pos, std::string_view field, std::string_view what) const {
    std::string message = field.empty() ? std::string() : std::string(field) + ": ";
    message += what;
    return Error(std::move(message),
                 FileLocation{file_, static_cast<long>(pos.line), static_cast<long>(pos.column)});
  }

  Expected<void> only_fields(const JsonValue& obj, std::string_view field,
                             std::initializer_list<std::string_view> known) const {
    for (const auto& m : obj.members()) {
      bool found = false;
      for (std::string_view k : known) found = found || k == m.key;
      if (!found) {
        std::string list;
        for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        return unexpected(error(m.key_pos, join(field, m.key),
                                "unknown field (" + std::string(kSchema) + " has: " + list + ")"));
      }
    }
    return ok();
  }

  Expected<const JsonValue*> member(const JsonValue& obj, std::string_view field,
                                    std::string_view key, Kind kind, bool required) const {
    const JsonValue::Member* m = obj.find(key);
    if (m == nullptr) {
      if (!required) return static_cast<const JsonValue*>(nullptr);
      return unexpected(error(obj.pos(), field, "missing field '" + std::string(key) + "'"));
    }
    if (!m->value.is(kind)) {
      return unexpected(error(m->value.pos(), join(field, key),
                              "expected " + std::string(JsonValue::kind_name(kind)) + ", found " +
                                  std::string(JsonValue::kind_name(m->value.kind()))));
    }
    return &m->value;
  }

  Expected<double> whole(const JsonValue& v, std::string_view field) const {
    const double x = v.number();
    if (x != std::floor(x) || std::fabs(x) > kMaxTicks) {
      return unexpected(
          error(v.pos(), field, "expected a whole number of ticks, found " + json_number(x)));
    }
    return x;
  }

  static std::string join(std::string_view field, std::string_view key) {
    return field.empty() ? std::string(key) : std::string(field) + "." + std::string(key);
  }

 private:
  std::string file_;
};

// The error whose place is the first problem's, with the others as further lines.
Error problems_error(const std::vector<Error>& errors) {
  Error first = errors.front();
  // Appended piecewise: g++ 12 warns falsely (-Wrestrict) on "\n" + std::string.
  for (std::size_t i = 1; i < errors.size(); ++i)
    first.message.append("\n").append(to_string(errors[i]));
  return first;
}

}  // namespace

Expected<SplitRangesFile> parse_split_ranges(std::string_view text, std::string_view name) {
  auto root = parse_json(text, name);
  if (!root) return unexpected(std::move(root).error());
  const Reader r(name);
  SplitRangesFile out;
  out.file = std::string(name);
  if (!root->is(Kind::object)) {
    return unexpected(r.error(
        root->pos(), "", "expected an object (" + std::string(kSchema) + ", see SPLIT-JSON.md)"));
  }
  if (auto known = r.only_fields(
          *root, "",
          {"schema", "model", "set", "ticks_per_second", "period_ticks", "fps", "ranges"});
      !known) {
    return unexpected(std::move(known).error());
  }
  auto schema = r.member(*root, "", "schema", Kind::string, true);
  if (!schema) return unexpected(std::move(schema).error());
  if ((*schema)->string() != kSchema) {
    return unexpected(r.error(
        (*schema)->pos(), "schema",
        "expected \"" + std::string(kSchema) + "\", found \"" + (*schema)->string() + "\""));
  }
  if (auto model = r.member(*root, "", "model", Kind::string, false); !model) {
    return unexpected(std::move(model).error());
  }
  auto set = r.member(*root, "", "set", Kind::string, true);
  if (!set) return unexpected(std::move(set).error());
  out.set = (*set)->string();
  out.set_pos = (*set)->pos();
  auto tps = r.member(*root, "", "ticks_per_second", Kind::number, true);
  if (!tps) return unexpected(std::move(tps).error());
  out.ticks_per_second = (*tps)->number();
  out.ticks_per_second_pos = (*tps)->pos();
  if (!(out.ticks_per_second > 0) || !std::isfinite(out.ticks_per_second)) {
    return unexpected(r.error((*tps)->pos(), "ticks_per_second",
                              "expected a number > 0, found " + json_number(out.ticks_per_second)));
  }
  auto period = r.member(*root, "", "period_ticks", Kind::number, false);
  if (!period) return unexpected(std::move(period).error());
  if (*period != nullptr) {
    auto p = r.whole(**period, "period_ticks");
    if (!p) return unexpected(std::move(p).error());
    out.period_ticks = *p;
    out.period_ticks_pos = (*period)->pos();
  }
  auto fps = r.member(*root, "", "fps", Kind::number, false);
  if (!fps) return unexpected(std::move(fps).error());
  if (*fps != nullptr && !((*fps)->number() > 0)) {
    return unexpected(r.error((*fps)->pos(), "fps",
                              "expected a number > 0, found " + json_number((*fps)->number())));
  }
  auto ranges = r.member(*root, "", "ranges", Kind::array, true);
  if (!ranges) return unexpected(std::move(ranges).error());
  out.ranges_pos = (*ranges)->pos();
  const std::vector<JsonValue>& list = (*ranges)->array();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = "ranges[" + std::to_string(i) + "]";
    const JsonValue& v = list[i];
    if (!v.is(Kind::object)) {
      return unexpected(
          r.error(v.pos(), field,
                  "expected an object, found " + std::string(JsonValue::kind_name(v.kind()))));
    }
    if (auto known = r.only_fields(
            v, field,
            {"name", "start_ticks", "end_ticks", "start_s", "end_s", "first_frame", "last_frame"});
        !known) {
      return unexpected(std::move(known).error());
    }
    SplitRangeEntry e;
    auto range_name = r.member(v, field, "name", Kind::string, true);
    if (!range_name) return unexpected(std::move(range_name).error());
    e.ticks.name = (*range_name)->string();
    e.name_pos = (*range_name)->pos();
    // Ticks first (the truth), then the seconds, which must say the same.
    for (const bool start : {true, false}) {
      const char* ticks_key = start ? "start_ticks" : "end_ticks";
      const char* seconds_key = start ? "start_s" : "end_s";
      auto ticks = r.member(v, field, ticks_key, Kind::number, true);
      if (!ticks) return unexpected(std::move(ticks).error());
      auto whole = r.whole(**ticks, Reader::join(field, ticks_key));
      if (!whole) return unexpected(std::move(whole).error());
      auto seconds = r.member(v, field, seconds_key, Kind::number, true);
      if (!seconds) return unexpected(std::move(seconds).error());
      const double s = (*seconds)->number();
      const double want = *whole / out.ticks_per_second;
      if (!(std::fabs(s - want) <= 1e-9 * std::max(1.0, std::fabs(want)))) {
        return unexpected(r.error((*seconds)->pos(), Reader::join(field, seconds_key),
                                  json_number(s) + " s is not " + std::string(ticks_key) + " " +
                                      json_number(*whole) + " at " +
                                      json_number(out.ticks_per_second) + " ticks per second (" +
                                      format_g(want) + " s): the two must give the same time"));
      }
      (start ? e.ticks.start_ticks : e.ticks.end_ticks) = *whole;
      (start ? e.start_pos : e.end_pos) = (*ticks)->pos();
    }
    for (const char* frame_key : {"first_frame", "last_frame"}) {
      auto frame = r.member(v, field, frame_key, Kind::number, false);
      if (!frame) return unexpected(std::move(frame).error());
      if (*frame != nullptr && (*frame)->number() != std::floor((*frame)->number())) {
        return unexpected(
            r.error((*frame)->pos(), Reader::join(field, frame_key),
                    "expected a whole frame number, found " + json_number((*frame)->number())));
      }
    }
    out.ranges.push_back(std::move(e));
  }
  return out;
}

Expected<SplitRangesFile> read_split_ranges(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return unexpected(Error("cannot open the ranges file", FileLocation{file.string()}));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
    return unexpected(Error("cannot read the ranges file", FileLocation{file.string()}));
  return parse_split_ranges(text, file.string());
}

Expected<std::vector<anim::xfile::SplitRange>> ranges_for_set(
    const SplitRangesFile& file, const anim::KeyframedAnimationSet& set, std::string_view set_label,
    const std::vector<std::string>& kept_names) {
  const Reader r(file.file);
  const std::string label(set_label);
  if (file.set != set.name()) {
    return unexpected(r.error(file.set_pos, "set",
                              "the ranges were marked on set '" + file.set + "', not on " + label));
  }
  if (file.ticks_per_second != set.ticks_per_second()) {
    return unexpected(r.error(
        file.ticks_per_second_pos, "ticks_per_second",
        "the ranges were marked at " + json_number(file.ticks_per_second) +
            " ticks per second, but " + label + " plays at " + json_number(set.ticks_per_second()) +
            " (give split the page's --ticks-per-second, or none if the page had none)"));
  }
  if (file.period_ticks && *file.period_ticks != set.period_ticks()) {
    return unexpected(r.error(
        file.period_ticks_pos, "period_ticks",
        "the ranges were marked on a set of " + json_number(*file.period_ticks) + " ticks, but " +
            label + " lasts " + json_number(set.period_ticks()) + " ticks: another take"));
  }
  std::vector<anim::xfile::SplitTicks> ticks;
  for (const SplitRangeEntry& e : file.ranges) ticks.push_back(e.ticks);
  anim::xfile::SplitRules rules;
  rules.ticks_per_second = set.ticks_per_second();
  rules.period_ticks = set.period_ticks();
  rules.kept_names = kept_names;
  const auto problems = anim::xfile::check_split_ranges(ticks, rules);
  if (!problems.empty()) {
    std::vector<Error> errors;
    for (const anim::xfile::SplitProblem& p : problems) {
      using K = anim::xfile::SplitProblemKind;
      SourcePos pos = file.ranges_pos;
      if (!file.ranges.empty()) {
        const SplitRangeEntry& e = file.ranges[p.range];
        switch (p.kind) {
          case K::no_ranges:
            break;
          case K::no_name:
          case K::bad_name:
          case K::name_clash:
          case K::name_taken:
            pos = e.name_pos;
            break;
          case K::reversed:
          case K::empty:
          case K::past_period:
            pos = e.end_pos;
            break;
          case K::before_zero:
          case K::overlap:
            pos = e.start_pos;
            break;
        }
      }
      errors.push_back(r.error(pos, "", p.message));
    }
    return unexpected(problems_error(errors));
  }
  std::vector<anim::xfile::SplitRange> out;
  for (const SplitRangeEntry& e : file.ranges) {
    out.push_back({e.ticks.name, e.ticks.start_ticks / rules.ticks_per_second,
                   e.ticks.end_ticks / rules.ticks_per_second});
  }
  return out;
}

}  // namespace xanim::scenes::file
