// SPDX-License-Identifier: MIT
#include "app/cli_parse.h"

#include <algorithm>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

#include "base/limits.h"

#if XANIM_HAVE_XFILE
#include "anim/xfile/animation_files.h"
#include "scenes/file/bundled_scenes.h"
#include "scenes/file/scene_compress.h"
#endif

namespace xanim::app {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

bool parse_float(std::string_view s, float* out) {
  s = trim(s);
  if (s.empty()) return false;
  // strtof accepts forms from_chars<float> on g++ 12 also accepts, and is locale-independent
  // enough for the C locale the tool runs in.
  const std::string copy(s);
  char* end = nullptr;
  const float v = std::strtof(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool parse_int(std::string_view s, int* out) {
  s = trim(s);
  if (s.empty()) return false;
  const auto [end, err] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return err == std::errc() && end == s.data() + s.size();
}

std::optional<std::array<int, 2>> parse_int_pair(std::string_view text, char separator) {
  const std::size_t at = text.find(separator);
  if (at == std::string_view::npos) return std::nullopt;
  std::array<int, 2> v{};
  if (!parse_int(text.substr(0, at), &v[0]) || !parse_int(text.substr(at + 1), &v[1])) {
    return std::nullopt;
  }
  return v;
}

}  // namespace

template <std::size_t N>
std::optional<std::array<float, N>> parse_floats(std::string_view text) {
  std::array<float, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    const std::size_t comma = text.find(',');
    const bool last = i + 1 == N;
    if (last != (comma == std::string_view::npos)) return std::nullopt;
    if (!parse_float(last ? text : text.substr(0, comma), &out[i])) return std::nullopt;
    if (!last) text.remove_prefix(comma + 1);
  }
  return out;
}
template std::optional<std::array<float, 3>> parse_floats<3>(std::string_view);
template std::optional<std::array<float, 4>> parse_floats<4>(std::string_view);

std::optional<std::array<int, 2>> parse_size(std::string_view text) {
  auto v = parse_int_pair(text, 'x');
  if (!v || (*v)[0] < 1 || (*v)[1] < 1 || (*v)[0] > kMaxImageSide || (*v)[1] > kMaxImageSide) {
    return std::nullopt;
  }
  return v;
}

std::optional<std::array<int, 2>> parse_pixel(std::string_view text) {
  auto v = parse_int_pair(text, ',');
  if (!v || (*v)[0] < 0 || (*v)[1] < 0) return std::nullopt;
  return v;
}

CLI::Validator floats_validator(std::size_t count, std::string what) {
  return CLI::Validator(
      [count, what](std::string& value) -> std::string {
        const bool ok =
            count == 3 ? parse_floats<3>(value).has_value() : parse_floats<4>(value).has_value();
        return ok ? std::string()
                  : "expected " + what + " (" + std::to_string(count) +
                        " comma-separated finite numbers), got '" + value + "'";
      },
      what);
}

CLI::Validator size_validator() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        return parse_size(value) ? std::string()
                                 : "expected WIDTHxHEIGHT, each in [1, " +
                                       std::to_string(kMaxImageSide) + "], got '" + value + "'";
      },
      "WxH");
}

CLI::Validator pixel_validator() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        return parse_pixel(value) ? std::string()
                                  : "expected X,Y pixel coordinates >= 0, got '" + value + "'";
      },
      "X,Y");
}

CLI::Validator positive_finite_validator() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        float v = 0;
        return parse_float(value, &v) && v > 0.0f
                   ? std::string()
                   : "expected a finite number > 0, got '" + value + "'";
      },
      "NUMBER>0");
}

std::optional<double> parse_fps(std::string_view text) {
  text = trim(text);
  if (const auto slash = text.find('/'); slash != std::string_view::npos) {
    long long numerator = 0, denominator = 0;
    auto whole = [](std::string_view part, long long& out) {
      const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), out);
      return ec == std::errc() && ptr == part.data() + part.size() && !part.empty() && out > 0;
    };
    if (!whole(text.substr(0, slash), numerator) || !whole(text.substr(slash + 1), denominator)) {
      return std::nullopt;
    }
    return static_cast<double>(numerator) / static_cast<double>(denominator);
  }
  float v = 0;
  if (!parse_float(text, &v) || !(v > 0.0f)) return std::nullopt;
  // The decimal as written, not the float nearest it: 23.976 must stay 23.976 exactly enough
  // for the movie writers to recover 2997/125.
  return std::strtod(std::string(text).c_str(), nullptr);
}

CLI::Validator fps_validator() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        return parse_fps(value) ? std::string()
                                : "expected frames per second: a number > 0 or a fraction such "
                                  "as 30000/1001, got '" +
                                      value + "'";
      },
      "FPS");
}

CLI::Validator finite_validator() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        float v = 0;
        return parse_float(value, &v) ? std::string()
                                      : "expected a finite number, got '" + value + "'";
      },
      "NUMBER");
}

#if XANIM_HAVE_XFILE  // the verbs that load models are built with the .X loader only
CLI::Option* add_texture_path_option(CLI::App* sub, std::vector<std::string>& folders,
                                     const char* help) {
  return sub->add_option("--texture-path", folders, help)
      ->check(CLI::ExistingDirectory)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

CLI::Option* add_model_argument(CLI::App* sub, std::string& model, const char* name,
                                const char* help) {
  return sub->add_option(name, model, help)
      ->required()
      ->transform(CLI::Validator(
          [](std::string& v) {
            v = scenes::file::resolve_bundled_scene(v);
            return std::string();
          },
          ""));
}

CLI::Option* add_anim_option(CLI::App* sub, std::vector<std::string>& files, bool& allow_unbound) {
  sub->add_flag("--allow-unbound", allow_unbound, kAllowUnboundHelp);
  return sub
      ->add_option("--anim", files,
                   "an animation file (.X) whose sets are added after the model's own, bound to "
                   "its frames by name (repeatable, in order); FILE@TPS plays that file's sets "
                   "at TPS ticks per second (only a trailing @NUMBER is a rate: for a file whose "
                   "own name ends in @NUMBER, add one more @)")
      ->type_name("FILE[@TPS]")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->expected(1)
      ->allow_extra_args(false)
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            auto parsed = anim::xfile::parse_animation_file_argument(v);
            return parsed ? std::string() : parsed.error().message;
          },
          "FILE[@TPS]"));
}

CLI::Option* add_compress_option(CLI::App* sub,
                                 std::vector<scenes::file::CompressRequest>& requests) {
  return sub
      ->add_option_function<std::vector<std::string>>(
          "--compress",
          [&requests](const std::vector<std::string>& texts) {
            for (const std::string& text : texts) {
              scenes::file::CompressRequest r = *scenes::file::parse_compress_flag(text);
              for (const scenes::file::CompressRequest& earlier : requests) {
                if (earlier.set == r.set) {
                  throw CLI::ValidationError(
                      "--compress", "set " + r.set + " is compressed twice (" + earlier.field +
                                        ", " + r.field + "): give one --compress per set");
                }
              }
              requests.push_back(std::move(r));
            }
          },
          "SET=LOSSINESS: compress set SET as the DirectX SDK's MultiAnimation sample does "
          "(ID3DXKeyframedAnimationSet::Compress, then a compressed set in its place on every "
          "track), with LOSSINESS from 0 (lossless) to 1 (a world-space error bound of 0.5 % of "
          "the model's size); repeatable, one per set; wins over a scene file's \"compress\" "
          "entry for the same set")
      // Not "SET=LOSSINESS" as the type: --help's "=X" after a type is a default (and the
      // README's flag table is checked against it); the description starts with the syntax.
      ->type_name("TEXT")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->expected(1)
      ->allow_extra_args(false)
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            auto parsed = scenes::file::parse_compress_flag(v);
            return parsed ? std::string() : parsed.error().message;
          },
          ""));
}
#endif

std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates) {
  // Optimal string alignment distance: a typo is usually one slip of one key or two swapped keys.
  auto distance = [](std::string_view a, std::string_view b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
          d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
      }
    }
    return d[a.size()][b.size()];
  };
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t dist = distance(word, candidate);
    if (dist < best_distance) {
      best_distance = dist;
      best = candidate;
    }
  }
  return best;
}

std::string did_you_mean(const CLI::App& command, std::string_view argument) {
  std::vector<std::string> names;
  if (argument.starts_with("-")) {
    const std::string_view flag = argument.substr(0, argument.find('='));
    for (const CLI::Option* option : command.get_options()) {
      for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    }
    const std::string near = nearest_name(flag, names);
    return near.empty() ? "" : "; did you mean '" + near + "'?";
  }
  for (const CLI::App* sub : command.get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(sub->get_name());
  }
  const std::string near = nearest_name(argument, names);
  return near.empty() ? "" : "; did you mean '" + near + "'?";
}

}  // namespace xanim::app
