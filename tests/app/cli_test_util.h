// SPDX-License-Identifier: MIT
// What the CLI tests (xanim_cli_tests) build on, all of it tests/support's: .X files written as
// text from a small description (xfile_text.h), EXRs read back with OpenEXR (exr_image.h),
// temporary folders and whole files (files.h), the shared .X corpus (corpus.h). The tests name
// them xanim::test::, as the pipeline tests do (tests/scenes/pipeline/pipeline_test_util.h).
#pragma once

#include "tests/support/corpus.h"
#include "tests/support/exr_image.h"
#include "tests/support/files.h"
#include "tests/support/xfile_text.h"

namespace xanim {
namespace test = test_support;
}  // namespace xanim
