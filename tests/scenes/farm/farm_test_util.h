// SPDX-License-Identifier: MIT
// Helpers shared by the farm tests: temporary folders, files, small EXRs written with OpenEXR.
#pragma once

#include <filesystem>
#include <string>

#include "render/exr_check.h"
#include "tests/support/files.h"

namespace xanim::scenes::farm::test {

// Temporary folders come from the one test-support library.
using TempDir = xanim::test_support::TempDir;

void write_file(const std::filesystem::path& path, const std::string& text);
std::string read_file(const std::filesystem::path& path);
// Writes `text` and makes it executable (a fake program for a test).
void write_script(const std::filesystem::path& path, const std::string& text);

// A width x height RGBA half EXR (PIZ, like the renderer's) whose pixels depend on `seed`,
// with these attributes (string, double or int, as the renderer writes xanim:frame and co.).
void write_test_exr(const std::string& path, int width, int height, int seed,
                    const render::Metadata& attributes = {});

}  // namespace xanim::scenes::farm::test
