// SPDX-License-Identifier: MIT
// `xanim render` and `xanim page`: the render flags (app/render_flags.h) as a job
// (scenes/pipeline/command_job.h), run with a progress display (app/progress.h).
#pragma once

#include <CLI/CLI.hpp>

#include "app/render_flags.h"

namespace xanim::app {

// `xanim render …`.
void setup_render(CLI::App& app, RenderOptions& options);
// `xanim page MODEL|SCENE -o DIR [render flags]`: `render --page DIR` whose frames go to
// DIR/frames/ unless --out says otherwise.
void setup_page(CLI::App& app, RenderOptions& options);
// Returns an exit code (app/exit_codes.h).
int run_render(RenderOptions& options);

}  // namespace xanim::app
