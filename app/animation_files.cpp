// SPDX-License-Identifier: MIT
#include "app/animation_files.h"

#include <cstdio>

#include "anim/xfile/animation_files.h"

namespace xanim::app {

void print_animation_files(const anim::xfile::Model& model) {
  for (const anim::xfile::AnimationFileSummary& summary : model.animation_files) {
    std::fprintf(stderr, "animation file: %s\n",
                 anim::xfile::summary_line(summary, model.source_name).c_str());
  }
}

}  // namespace xanim::app
