// SPDX-License-Identifier: MIT
#define XANIM_XFILE_INTERNAL  // anim/xfile/internal/ is private to anim/xfile/
#include "anim/xfile/internal/loader_builder.h"

namespace xanim::anim::xfile::internal {

void Builder::resolve_skin_bones() {
  std::map<std::string, bool> reported;
  for (Mesh& mesh : model_.meshes) {
    for (SkinWeights& w : mesh.skin) {
      w.bone_frame = model_.hierarchy.find(w.bone_name);
      if (w.bone_frame == kNoFrame && !reported[w.bone_name]) {
        reported[w.bone_name] = true;
        warn(WarningKind::missing_skin_bone, src_.display_name() +
                                                 std::string(": SkinWeights bone '") + w.bone_name +
                                                 "' names no frame; its weights follow no bone");
      }
    }
  }
}

}  // namespace xanim::anim::xfile::internal
