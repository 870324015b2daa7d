// SPDX-License-Identifier: MIT
// What the pipeline tests (xanim_pipeline_tests) build on, all of it tests/support's: .X files
// written as text from a small description (xfile_text.h), EXRs read back with OpenEXR
// (exr_image.h), temporary folders and whole files (files.h), the shared .X corpus (corpus.h),
// shell commands' output (cli_run.h).
// The tests name them test::, the namespace these helpers lived in when they were this folder's.
#pragma once

#include "tests/support/cli_run.h"
#include "tests/support/corpus.h"
#include "tests/support/exr_image.h"
#include "tests/support/files.h"
#include "tests/support/xfile_text.h"

namespace xanim {
namespace test = test_support;
}  // namespace xanim
