// SPDX-License-Identifier: MIT
//
// A frame hierarchy (D3DXFRAME trees): named frames with parent-relative matrices, children in
// sibling order, and opaque mesh attachments. Stored flattened, parents first, so the world-matrix
// pass is one forward loop.
#pragma once

#include "anim/math.h"
#include "base/expected.h"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace xanim::anim {

class AnimationController;

// An opaque handle to a mesh owned by whoever built the hierarchy (e.g. an index into a model's
// mesh list). The hierarchy never interprets it.
using MeshHandle = std::uint32_t;

inline constexpr std::size_t kNoFrame = std::numeric_limits<std::size_t>::max();

class FrameHierarchy {
 public:
  FrameHierarchy() = default;

  std::size_t size() const { return frames_.size(); }
  bool empty() const { return frames_.empty(); }

  // Frame i's parent (kNoFrame for a root) is always < i: the storage order is parents first,
  // and children follow their parent in sibling order (a depth-first pre-order).
  std::size_t parent(std::size_t frame) const { return frames_[frame].parent; }
  std::string_view name(std::size_t frame) const { return frames_[frame].name; }
  std::span<const MeshHandle> meshes(std::size_t frame) const { return frames_[frame].meshes; }
  std::size_t first_child(std::size_t frame) const { return frames_[frame].first_child; }
  std::size_t next_sibling(std::size_t frame) const { return frames_[frame].next_sibling; }
  std::span<const std::size_t> roots() const { return roots_; }

  // The frame's transformation matrix (D3DXFRAME::TransformationMatrix). Its address is stable
  // for the hierarchy's life, so a controller can write to it (register_named_outputs).
  const Mat4& parent_from_local(std::size_t frame) const { return matrices_[frame]; }
  Mat4& parent_from_local(std::size_t frame) { return matrices_[frame]; }
  std::span<const Mat4> parent_from_local_all() const { return matrices_; }

  // D3DXFrameFind: the first frame (in storage order) with this name; kNoFrame when none or
  // when `name` is empty (unnamed frames cannot be found).
  std::size_t find(std::string_view name) const;

  // D3DXFrameNumNamedMatrices over the whole hierarchy (duplicates counted each time).
  std::size_t named_count() const;

  // D3DXFrameRegisterNamedMatrices: registers the matrix of every named frame as an output of
  // `controller` under the frame's name. A name already registered with the controller (for
  // instance a second frame with the same name) is skipped and counted in *skipped (optional):
  // the first frame of a name wins, as find() does. An error ("invalid_call: ...") when the
  // controller runs out of output capacity (the outputs registered so far stay registered).
  Expected<void> register_named_outputs(AnimationController& controller,
                                        std::size_t* skipped = nullptr);

  // The world pass: out[i] = world_from_root · … · parent_from_local(i), one forward loop.
  // `out` must hold size() matrices (extra entries are left untouched); an error
  // ("invalid_call: ...") otherwise.
  Expected<void> compute_world_from_local(std::span<Mat4> out,
                                          const Mat4& world_from_root = Mat4(1.0)) const;
  // The same pass over a pose of the caller's instead of the hierarchy's own matrices:
  // out[i] = world_from_root · … · parent_from_local[i]. Both spans must hold size() matrices;
  // an error ("invalid_call: ...") otherwise.
  Expected<void> compute_world_from_local(std::span<const Mat4> parent_from_local,
                                          std::span<Mat4> out,
                                          const Mat4& world_from_root = Mat4(1.0)) const;

 private:
  friend class FrameHierarchyBuilder;
  struct Frame {
    std::string name;
    std::size_t parent = kNoFrame;
    std::size_t first_child = kNoFrame;
    std::size_t next_sibling = kNoFrame;
    std::vector<MeshHandle> meshes;
  };
  std::vector<Frame> frames_;
  std::vector<Mat4> matrices_;  // sized once by the builder: addresses are stable
  std::vector<std::size_t> roots_;
};

// A pose of a hierarchy kept apart from it: one parent_from_local per frame, which a controller's
// mix fills by output name (AnimationController::pose_outputs) without writing into the
// hierarchy. For a controller that plays ahead of the one driving the hierarchy, as a clone does
// in a framing pass. Neither the hierarchy nor the controller is kept: pass the same controller
// (the same outputs) to every update.
class FramePose {
 public:
  // Starts from the hierarchy's current matrices. Output o of `controller` is bound to the frame
  // find(output_name(o)) names, the frame register_named_outputs would have given it; an output
  // that names no frame is mixed and dropped.
  FramePose(const FrameHierarchy& hierarchy, const AnimationController& controller);

  // Writes the controller's current mix into the bound frames; a frame that no enabled track
  // drives keeps its matrix (SEMANTICS 3.4). An error ("invalid_call: ...") when the controller
  // has not the outputs the pose was made for.
  Expected<void> update(const AnimationController& controller);

  // Starts again from `parent_from_local` (one matrix per frame, as the constructor takes them
  // from the hierarchy), for a pose that follows a controller brought back to an earlier state
  // (AnimationController::copy_state_from): an undriven frame then keeps that state's matrix.
  // Never allocates. An error ("invalid_call: ...") when the span's size is not the
  // hierarchy's.
  Expected<void> restart(std::span<const Mat4> parent_from_local);

  // Indexed by frame, as FrameHierarchy::compute_world_from_local takes it.
  std::span<const Mat4> parent_from_local() const { return parent_from_local_; }

 private:
  std::vector<Mat4> parent_from_local_;  // per frame
  std::vector<Mat4> output_pose_;        // per output, what pose_outputs last left there
  std::vector<std::size_t> frame_of_output_;
};

// Builds a FrameHierarchy in any order of insertion (a tree as read from a file); build()
// re-orders it parents first, in depth-first pre-order with siblings in insertion order.
class FrameHierarchyBuilder {
 public:
  // Adds a frame under `parent` (kNoFrame for a root) and returns its builder id. The parent
  // must be an id returned earlier (a broken contract otherwise).
  std::size_t add_frame(std::size_t parent, std::string name, const Mat4& parent_from_local);
  void attach_mesh(std::size_t frame, MeshHandle mesh);
  std::size_t size() const { return frames_.size(); }

  // The finished hierarchy; `builder_to_frame` (optional) receives, for each builder id, the
  // frame index in the hierarchy. An error ("invalid_call: ...", naming the frame) when a matrix
  // has a non-finite element.
  Expected<FrameHierarchy> build(std::vector<std::size_t>* builder_to_frame = nullptr) const;

 private:
  struct Node {
    std::string name;
    std::size_t parent;
    Mat4 parent_from_local;
    std::vector<std::size_t> children;
    std::vector<MeshHandle> meshes;
  };
  std::vector<Node> frames_;
  std::vector<std::size_t> roots_;
};

}  // namespace xanim::anim
