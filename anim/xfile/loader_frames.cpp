// SPDX-License-Identifier: MIT
#define XANIM_XFILE_INTERNAL  // anim/xfile/internal/ is private to anim/xfile/
#include "anim/xfile/internal/loader_builder.h"

namespace xanim::anim::xfile::internal {

bool Builder::build_frame(const DataObject& o, std::size_t parent) {
  const DataObject* matrix = nullptr;
  for (const DataObject& c : o.children) {
    if (c.is_reference || c.type_template != std_.frame_transform) continue;
    if (matrix) {
      warn_at(WarningKind::ignored_object, c.offset,
              std::string("a second FrameTransformMatrix in frame '") + o.name + "' is ignored");
      not_kept(c.offset, "a second FrameTransformMatrix in frame '" + o.name + "'");
      continue;
    }
    matrix = &c;
  }
  // No FrameTransformMatrix means identity (heli.x, Cube.x: xfile-format.md §7).
  Mat4 parent_from_local(1.0);
  if (matrix) {
    Values v(*matrix);
    parent_from_local = v.mat4();
  }
  // Added before its children are built, so the children can name it as their parent; a frame keeps
  // the file's name, unnamed included (bat.x has 45), and lookups never match the empty name.
  std::size_t id = frames_.add_frame(parent, o.name, parent_from_local);
  for (const DataObject& c : o.children) {
    if (c.is_reference) {
      warn_at(WarningKind::ignored_object, c.offset,
              std::string("a data reference inside frame '") + o.name + "' is ignored");
      not_kept(c.offset, "a data reference inside frame '" + o.name + "'");
      continue;
    }
    if (c.type_template == std_.frame) {
      if (!build_frame(c, id)) return false;
    } else if (c.type_template == std_.mesh) {
      if (!build_mesh(c, id, false)) return false;
      frames_.attach_mesh(id, static_cast<MeshHandle>(model_.meshes.size() - 1));
    } else if (c.type_template != std_.frame_transform) {
      std::vector<CarriedObject> carried;
      carry(c, carried, "frame " + label(o));
      for (CarriedObject& k : carried) frame_carried_.emplace_back(id, std::move(k));
    }
  }
  return true;
}

}  // namespace xanim::anim::xfile::internal
