// SPDX-License-Identifier: MIT
// Small parsers for command-line values, shared by the subcommands, each with a CLI11 validator
// so bad values are rejected before any work starts.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

namespace xanim::app {

// "1.5,-2,3" → N finite floats (no spaces needed; surrounding spaces allowed).
template <std::size_t N>
std::optional<std::array<float, N>> parse_floats(std::string_view text);

// "640x360" → {width, height}, each in [1, render::kMaxImageSide].
std::optional<std::array<int, 2>> parse_size(std::string_view text);

// "12,34" → {x, y}, each >= 0.
std::optional<std::array<int, 2>> parse_pixel(std::string_view text);

// Validators naming what was expected.
CLI::Validator floats_validator(std::size_t count, std::string what);
CLI::Validator size_validator();
CLI::Validator pixel_validator();
// A finite number > 0 (CLI11's PositiveNumber accepts inf).
CLI::Validator positive_finite_validator();
CLI::Validator finite_validator();

}  // namespace xanim::app
