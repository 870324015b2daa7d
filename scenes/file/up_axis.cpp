// SPDX-License-Identifier: MIT
#include "scenes/file/up_axis.h"

#include <array>
#include <cctype>

namespace xanim::scenes {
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

anim::Mat4 world_from_model(UpAxis axis) {
  const Entry& e = entry(axis);
  anim::Mat4 m(1.0);
  for (int c = 0; c < 3; ++c) m[c] = glm::dvec4(e.columns[c], 0.0);
  return m;
}

}  // namespace xanim::scenes
