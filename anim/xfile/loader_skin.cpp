// SPDX-License-Identifier: MIT
#define XANIM_XFILE_INTERNAL  // anim/xfile/internal/ is private to anim/xfile/
#include "anim/xfile/internal/loader_builder.h"

namespace xanim::anim::xfile::internal {

void Builder::read_skin_header(const DataObject& c, Mesh& mesh) {
  Values hv(c);
  SkinHeader h;
  // XSkinMeshHeader is kept only to be reported and written back: its counts are informational and
  // are never trusted to size anything (xfile-format.md §7).
  h.max_weights_per_vertex = hv.next_u32();
  h.max_weights_per_face = hv.next_u32();
  h.bones = hv.next_u32();
  mesh.skin_header = h;
}

bool Builder::read_skin_weights(const DataObject& c, Mesh& mesh, std::uint32_t nv,
                                const std::string& what) {
  Values sv(c);
  SkinWeights w;
  w.bone_name = c.strings.empty() ? std::string() : c.strings[0];
  std::uint32_t n = sv.next_u32();
  w.vertices.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t idx = sv.next_u32();
    // An out-of-range vertex index is an error, not a clamp: a weight for a vertex the mesh does
    // not have cannot be applied, and assimp had to add this very check
    // (malformed_skinweights_oob.x, index 1000000: xfile-format.md §10).
    if (idx >= nv) {
      return fail_at(sv.offset_of_last(),
                     std::string("SkinWeights '") + w.bone_name + std::string("' of ") + what +
                         ": vertex index " + std::to_string(idx) +
                         std::string(" is out of range (") + std::to_string(nv) + " vertices)");
    }
    w.vertices.push_back(idx);
  }
  w.weights.reserve(n);
  std::size_t bad = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    w.weights.push_back(sv.next());
    // Bad weights are kept as written (the writer gives them back) and only reported; skinning
    // counts them as 0.
    if (!std::isfinite(w.weights.back()) || w.weights.back() < 0.0) ++bad;
  }
  if (bad > 0) {
    warn_at(WarningKind::mesh, c.offset,
            std::string("SkinWeights '") + w.bone_name + "' of " + what + ": " +
                std::to_string(bad) + " weights are negative or not finite; they count as 0");
  }
  w.bone_from_mesh = sv.mat4();
  mesh.skin.push_back(std::move(w));
  return true;
}

void Builder::resolve_skin_bones() {
  std::map<std::string, bool> reported;
  for (Mesh& mesh : model_.meshes) {
    for (SkinWeights& w : mesh.skin) {
      w.bone_frame = model_.hierarchy.find(w.bone_name);
      // Bones may name frames that do not exist (anim_test.x: joint3, joint4). Those vertices stay
      // at the bind pose rather than failing the model, and each name is said once, however many
      // meshes use it.
      if (w.bone_frame == kNoFrame && !reported[w.bone_name]) {
        reported[w.bone_name] = true;
        warn(WarningKind::missing_skin_bone,
             src_.display_name() + std::string(": SkinWeights bone '") + w.bone_name +
                 "' names no frame; its vertices keep the bind pose (they follow "
                 "the mesh's frame)");
      }
    }
  }
}

}  // namespace xanim::anim::xfile::internal
