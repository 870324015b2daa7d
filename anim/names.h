// SPDX-License-Identifier: MIT
//
// The names users read for the animation system's enums and sets: one table per enum, used by
// every reader and writer of text (scene files, timelines, `xanim info`), and the one message for
// a set name that does not exist. A name is the spelling in SCENE-AND-TIMELINE.md; tables list
// the values in the order an error message offers them.
#pragma once

#include "anim/animation_set.h"
#include "anim/controller.h"

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace xanim::anim {

template <class Enum>
struct EnumName {
  std::string_view name;
  Enum value;
};

inline constexpr std::array<EnumName<Playback>, 3> kPlaybackNames{{
    {"loop", Playback::loop},
    {"once", Playback::once},
    {"pingpong", Playback::pingpong},
}};

inline constexpr std::array<EnumName<Priority>, 2> kPriorityNames{{
    {"low", Priority::low},
    {"high", Priority::high},
}};

inline constexpr std::array<EnumName<EventType>, 5> kEventTypeNames{{
    {"enable", EventType::track_enable},
    {"position", EventType::track_position},
    {"speed", EventType::track_speed},
    {"weight", EventType::track_weight},
    {"priority_blend", EventType::priority_blend},
}};

inline constexpr std::array<EnumName<Transition>, 2> kTransitionNames{{
    {"linear", Transition::linear},
    {"ease", Transition::ease_in_ease_out},
}};

inline constexpr std::array<EnumName<EventState>, 3> kEventStateNames{{
    {"pending", EventState::pending},
    {"running", EventState::running},
    {"completed", EventState::completed},
}};

// The name of `value` in `table`; `fallback` for a value the table lacks (a cast out of range).
template <class Enum, std::size_t N>
constexpr std::string_view name_of(const std::array<EnumName<Enum>, N>& table, Enum value,
                                   std::string_view fallback = "?") {
  for (const EnumName<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return fallback;
}

// The value named `name` in `table`; false (and `out` untouched) when there is none.
template <class Enum, std::size_t N>
constexpr bool value_of(const std::array<EnumName<Enum>, N>& table, std::string_view name,
                        Enum& out) {
  for (const EnumName<Enum>& entry : table) {
    if (entry.name == name) {
      out = entry.value;
      return true;
    }
  }
  return false;
}

// "loop, once, pingpong": the names of `table`, for "is not one of: ..." messages.
template <class Enum, std::size_t N>
std::string name_list(const std::array<EnumName<Enum>, N>& table) {
  std::string out;
  for (const EnumName<Enum>& entry : table) {
    if (!out.empty()) out.append(", ");
    out.append(entry.name);
  }
  return out;
}

// `"Walk", (unnamed), "Run"`: the set names as messages show them; "no animation sets" for none.
// `sets` is any range of (smart) pointers to AnimationSet.
template <class Sets>
std::string set_name_list(const Sets& sets) {
  std::string out;
  // Appends only: g++ 12 warns falsely (-Wrestrict) on some `"literal" + std::string` forms.
  for (const auto& set : sets) {
    if (!out.empty()) out.append(", ");
    if (set->name().empty()) {
      out.append("(unnamed)");
    } else {
      out.append("\"").append(set->name()).append("\"");
    }
  }
  return out.empty() ? std::string("no animation sets") : out;
}

// The one message for a set name that is not there:
//   no animation set named "Run" (the model has: "Walk", "Jog")
template <class Sets>
std::string no_set_named(std::string_view name, const Sets& sets) {
  std::string out("no animation set named \"");
  out.append(name).append("\" (the model has: ").append(set_name_list(sets)).append(")");
  return out;
}

}  // namespace xanim::anim
