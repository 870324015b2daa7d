// SPDX-License-Identifier: MIT
#include "scenes/page/split_editor.h"

#include "base/json_text.h"

namespace xanim::scenes::page {

namespace {

std::string strings_json(const std::vector<std::string>& list) {
  std::string out = "[";
  for (std::size_t i = 0; i < list.size(); ++i) {
    out += (i ? ", " : "") + json_string(valid_utf8(list[i]));
  }
  return out + "]";
}

}  // namespace

std::string split_editor_json(const SplitEditor& e) {
  std::string keys = "[";
  for (std::size_t i = 0; i < e.key_ticks.size(); ++i) {
    keys += (i ? ", " : "") + json_number(e.key_ticks[i]);
  }
  keys += "]";
  return "{\"model\": " + json_string(valid_utf8(e.model)) +
         ", \"set\": " + json_string(valid_utf8(e.set)) +
         ", \"set_flag\": " + (e.set_flag ? "true" : "false") +
         ", \"ticks_per_second\": " + json_number(e.ticks_per_second) +
         ", \"ticks_per_second_flag\": " +
         (e.ticks_per_second_flag ? json_number(*e.ticks_per_second_flag) : "null") +
         ", \"texture_paths\": " + strings_json(e.texture_paths) +
         ", \"period_ticks\": " + json_number(e.period_ticks) +
         ", \"kept_names\": " + strings_json(e.kept_names) +
         ", \"out\": " + json_string(valid_utf8(e.out)) + ",\n  \"key_ticks\": " + keys + "}";
}

}  // namespace xanim::scenes::page
