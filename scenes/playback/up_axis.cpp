// SPDX-License-Identifier: MIT
#include "scenes/playback/up_axis.h"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

namespace xanim::scenes::playback {
namespace {

struct Entry {
  UpAxis axis;
  std::string_view name;
  // Where the model's x, y and z axes go (the matrix's columns), exact integers.
  std::array<anim::Vec3, 3> columns;
};

constexpr std::array<Entry, 6> kAxes{{
    {UpAxis::pos_y, "+Y", {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}},
    {UpAxis::neg_y, "-Y", {{{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}}}},
    {UpAxis::pos_z, "+Z", {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}}},
    {UpAxis::neg_z, "-Z", {{{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}}},
    {UpAxis::pos_x, "+X", {{{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}}}},
    {UpAxis::neg_x, "-X", {{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}}},
}};

const Entry& entry(UpAxis axis) {
  for (const Entry& e : kAxes) {
    if (e.axis == axis) return e;
  }
  return kAxes[0];
}

}  // namespace

std::optional<UpAxis> parse_up_axis(std::string_view text) {
  if (text.size() != 2) return std::nullopt;
  for (const Entry& e : kAxes) {
    if (text[0] == e.name[0] &&
        std::toupper(static_cast<unsigned char>(text[1])) == static_cast<unsigned char>(e.name[1]))
      return e.axis;
  }
  return std::nullopt;
}

std::string_view up_axis_name(UpAxis axis) {
  return entry(axis).name;
}

std::optional<LyingAxis> lying_axis(const anim::Vec3& extent, UpAxis in_use) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(extent[i]) || extent[i] < 0.0) return std::nullopt;
  }
  // The up axis's index (x 0, y 1, z 2) from its name's letter.
  const int up = up_axis_name(in_use)[1] - 'X';
  int longest = -1, count = 0;
  for (int i = 0; i < 3; ++i) {
    if (i == up || extent[i] <= kLyingRatio * extent[up]) continue;
    ++count;
    if (longest < 0 || extent[i] > extent[longest]) longest = i;
  }
  // None long (an empty extent, all 0, among them), or both: flat, lying as it should.
  if (count != 1) return std::nullopt;
  static constexpr std::array<UpAxis, 3> kPositive{UpAxis::pos_x, UpAxis::pos_y, UpAxis::pos_z};
  LyingAxis out;
  out.suggested = kPositive[static_cast<std::size_t>(longest)];
  out.ratio =
      extent[up] > 0.0 ? extent[longest] / extent[up] : std::numeric_limits<double>::infinity();
  return out;
}

std::string lying_axis_hint(const LyingAxis& lying, UpAxis in_use) {
  const std::string axis(up_axis_name(lying.suggested));
  const std::string letter = axis.substr(1);
  const std::string used(up_axis_name(in_use));
  std::string shape;
  if (std::isfinite(lying.ratio)) {
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.3g", lying.ratio);
    shape =
        std::string(ratio) + "x longer along " + letter + " than along the up axis in use, " + used;
  } else {
    shape = "flat along the up axis in use, " + used + ", and extends along " + letter;
  }
  return "the bind pose is " + shape +
         ": if the model lies on its side, turn it upright with --up-axis " + axis +
         " (a scene file: \"up_axis\": \"" + axis + "\"; -" + letter +
         " if it then stands on its head)";
}

anim::Mat4 world_from_model(UpAxis axis) {
  const Entry& e = entry(axis);
  anim::Mat4 m(1.0);
  for (int c = 0; c < 3; ++c) m[c] = glm::dvec4(e.columns[c], 0.0);
  return m;
}

}  // namespace xanim::scenes::playback
