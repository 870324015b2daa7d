// SPDX-License-Identifier: MIT
// Numbers as short text for people: the one "%g" formatter of the tree (the timeline SVG's tick
// labels, the check's thresholds, the farm's time-outs, `xanim check --help`'s defaults).
// Header-only, std only.
#pragma once

#include <cstdio>
#include <string>

namespace xanim {

// `v` as printf's "%g" writes it, byte for byte: at most 6 significant digits, trailing zeros
// and a trailing decimal point dropped ("22.5", "360", "0.333333"); exponent form when the
// decimal exponent is below -4 or at least 6 ("1e-05", "1.23457e+06"); "inf", "-inf", "nan" or
// "-nan" for the values that are no number. The C locale's decimal point: the program never
// sets another.
inline std::string format_g(double v) {
  char text[32];  // %g's longest output, "-2.22507e-308", has 13 characters
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

}  // namespace xanim
