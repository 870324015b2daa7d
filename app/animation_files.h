// SPDX-License-Identifier: MIT
// The loader's first report on the command line: how each animation file binds.
#pragma once

#include "anim/xfile/model.h"

namespace xanim::app {

// One line per animation file of `model` (Model::animation_files) on stderr, "animation file: "
// and anim::xfile::summary_line: what render (Progress::on_loaded) and timeline print first.
void print_animation_files(const anim::xfile::Model& model);

}  // namespace xanim::app
