// SPDX-License-Identifier: MIT
//
// PRIVATE to anim/xfile/: how values are spelled in the text .X files the project writes, shared
// by the writer and by the loader's carried objects (model.h, CarriedObject), so that an object
// carried over verbatim is spelled like everything else in the file.
#pragma once

#ifndef XANIM_XFILE_INTERNAL
#error "anim/xfile/internal/ headers are private to anim/xfile/: include anim/xfile/writer.h"
#endif

#include "anim/xfile/templates.h"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

namespace xanim::anim::xfile::internal {

inline bool float_exact(double v) {
  return static_cast<double>(static_cast<float>(v)) == v;
}

// Fixed notation with the fewest digits that read back exactly (as a float when `as_float`),
// always with a decimal point. Other readers decide the form: D3DX's text reader takes a float
// only as [-]digits[.digits] (no exponent, no '+': Wine's d3dxof, which follows it, rejects
// anything else), and Assimp reads "1,0" as the decimal-comma number 1.0, so an integral value in
// a list ("1,0,0,") shifts every field after it: it must be "1.0,0.0,0.0,". (Assimp reads 15
// decimals, so a magnitude below 1e-15 comes out as 0 there; ours reads every digit.)
inline std::string format_float(double v, bool as_float) {
  if (v == 0) v = 0;  // no "-0": both read back as 0, and "-0" confuses some readers
  char buf[512];      // the longest fixed double, 5e-324, is 327 characters
  std::to_chars_result r =
      as_float
          ? std::to_chars(buf, buf + sizeof buf, static_cast<float>(v), std::chars_format::fixed)
          : std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  std::string text(buf, r.ptr);
  // Non-finite values stay "nan"/"inf" (the Visual C++ spellings every reader takes); "nan.0" is
  // no number at all.
  if (std::isfinite(v) && text.find('.') == std::string::npos) text += ".0";
  return text;
}

// A name the text encoding can carry: not empty, no whitespace or control character, none of
// `{}[]();,<>"`, no leading '#' and no "//" (both start comments).
inline bool writable_name(std::string_view name) {
  bool ok = !name.empty() && name[0] != '#' && name.find("//") == std::string_view::npos;
  for (char c : name) {
    auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u == 0x7f ||
        std::string_view("{}[]();,<>\"").find(c) != std::string_view::npos) {
      ok = false;
    }
  }
  return ok;
}

// Appends `s` as a quoted .X string ('\' doubled: the loader collapses "\\" to "\"); false, and
// nothing appended, when `s` holds a '"', which .X strings cannot.
inline bool append_quoted(std::string& out, std::string_view s) {
  if (s.find('"') != std::string_view::npos) return false;
  out += '"';
  for (char c : s) {
    out += c;
    if (c == '\\') out += '\\';
  }
  out += '"';
  return true;
}

// The standard template `name`'s declaration as Microsoft writes it ("template Name {" … "}\n"),
// or "" when `name` is no standard template.
inline std::string_view standard_declaration(std::string_view name) {
  std::string_view all = standard_template_text();
  std::string head = std::string("template ") + std::string(name) + " {";
  std::size_t at = all.find(head);
  if (at == std::string_view::npos) return {};
  std::size_t end = all.find("\n}\n", at);
  if (end == std::string_view::npos) return {};
  return all.substr(at, end + 3 - at);
}

}  // namespace xanim::anim::xfile::internal
