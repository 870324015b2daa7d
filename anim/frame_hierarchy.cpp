// SPDX-License-Identifier: MIT
#include "anim/frame_hierarchy.h"

#include "anim/controller.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace xanim::anim {

std::size_t FrameHierarchy::find(std::string_view name) const {
  // The empty name never matches: unnamed frames are common (bat.x has 45 bone tips) and are not
  // one frame (xfile-format.md §3).
  if (name.empty()) return kNoFrame;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (frames_[i].name == name) return i;
  }
  return kNoFrame;
}

std::size_t FrameHierarchy::named_count() const {
  std::size_t n = 0;
  for (const Frame& f : frames_) n += f.name.empty() ? 0 : 1;
  return n;
}

Expected<void> FrameHierarchy::register_named_outputs(AnimationController& controller,
                                                      std::size_t* skipped) {
  std::size_t skip_count = 0;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (frames_[i].name.empty()) continue;
    // Only the first frame of a name becomes an output: outputs are bound by name (SEMANTICS 5.2),
    // so a second frame of that name could never be told apart; it keeps its file matrix.
    if (find(frames_[i].name) != i) {
      ++skip_count;
      continue;
    }
    OutputTargets targets;
    targets.parent_from_local = &matrices_[i];
    const D3dxStatus s = controller.register_output(frames_[i].name, targets);
    if (s == D3dxStatus::invalid_call && controller.output_count() >= controller.maxima().outputs) {
      if (skipped != nullptr) *skipped = skip_count;
      return unexpected("invalid_call: the controller's " +
                        std::to_string(controller.maxima().outputs) +
                        " outputs are used up at frame \"" + frames_[i].name + "\"");
    }
    // Any other refusal means the name was registered already (by the caller): skip it.
    if (s != D3dxStatus::ok) ++skip_count;
  }
  if (skipped != nullptr) *skipped = skip_count;
  return ok();
}

Expected<void> FrameHierarchy::compute_world_from_local(std::span<Mat4> out,
                                                        const Mat4& world_from_root) const {
  if (out.size() < frames_.size()) {
    return unexpected("invalid_call: the world pass needs " + std::to_string(frames_.size()) +
                      " matrices, got " + std::to_string(out.size()));
  }
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const std::size_t p = frames_[i].parent;
    // One forward pass: build() stores frames in pre-order, so a parent's world matrix is always
    // computed before its children read it (the order ozz's skeleton keeps for the same reason).
    out[i] = (p == kNoFrame ? world_from_root : out[p]) * matrices_[i];
  }
  return ok();
}

Expected<void> FrameHierarchy::compute_world_from_local(std::span<const Mat4> parent_from_local,
                                                        std::span<Mat4> out,
                                                        const Mat4& world_from_root) const {
  if (parent_from_local.size() < frames_.size() || out.size() < frames_.size()) {
    return unexpected("invalid_call: the world pass needs " + std::to_string(frames_.size()) +
                      " matrices in and out, got " + std::to_string(parent_from_local.size()) +
                      " and " + std::to_string(out.size()));
  }
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const std::size_t p = frames_[i].parent;
    out[i] = (p == kNoFrame ? world_from_root : out[p]) * parent_from_local[i];
  }
  return ok();
}

FramePose::FramePose(const FrameHierarchy& hierarchy, const AnimationController& controller)
    : parent_from_local_(hierarchy.parent_from_local_all().begin(),
                         hierarchy.parent_from_local_all().end()) {
  const std::size_t n = controller.output_count();
  output_pose_.assign(n, Mat4(1.0));
  frame_of_output_.assign(n, kNoFrame);
  for (std::size_t o = 0; o < n; ++o) {
    const std::size_t frame = hierarchy.find(controller.output_name(o));
    frame_of_output_[o] = frame;
    // pose_outputs leaves an undriven output as it finds it: start each from its frame, so
    // the scatter below hands an undriven frame its own matrix back.
    if (frame != kNoFrame) output_pose_[o] = parent_from_local_[frame];
  }
}

Expected<void> FramePose::update(const AnimationController& controller) {
  if (controller.output_count() != output_pose_.size()) {
    return unexpected("invalid_call: the pose was made for " + std::to_string(output_pose_.size()) +
                      " outputs, the controller has " + std::to_string(controller.output_count()));
  }
  // Through the span, not the registered pointers: a controller playing ahead of the one that
  // drives the hierarchy (a clone in a framing pass) poses without writing into the hierarchy.
  if (controller.pose_outputs(output_pose_) != D3dxStatus::ok) {
    return unexpected("invalid_call: the controller refused to pose its outputs");
  }
  for (std::size_t o = 0; o < output_pose_.size(); ++o) {
    if (frame_of_output_[o] != kNoFrame) parent_from_local_[frame_of_output_[o]] = output_pose_[o];
  }
  return ok();
}

Expected<void> FramePose::restart(std::span<const Mat4> parent_from_local) {
  if (parent_from_local.size() != parent_from_local_.size()) {
    return unexpected("invalid_call: the pose has " + std::to_string(parent_from_local_.size()) +
                      " frames, " + std::to_string(parent_from_local.size()) + " matrices given");
  }
  std::copy(parent_from_local.begin(), parent_from_local.end(), parent_from_local_.begin());
  for (std::size_t o = 0; o < output_pose_.size(); ++o) {
    if (frame_of_output_[o] != kNoFrame) output_pose_[o] = parent_from_local_[frame_of_output_[o]];
  }
  return ok();
}

std::size_t FrameHierarchyBuilder::add_frame(std::size_t parent, std::string name,
                                             const Mat4& parent_from_local) {
  assert(parent == kNoFrame || parent < frames_.size());
  const std::size_t id = frames_.size();
  frames_.push_back({std::move(name), parent, parent_from_local, {}, {}});
  if (parent == kNoFrame) {
    roots_.push_back(id);
  } else {
    frames_[parent].children.push_back(id);
  }
  return id;
}

void FrameHierarchyBuilder::attach_mesh(std::size_t frame, MeshHandle mesh) {
  assert(frame < frames_.size());
  frames_[frame].meshes.push_back(mesh);
}

Expected<FrameHierarchy> FrameHierarchyBuilder::build(
    std::vector<std::size_t>* builder_to_frame) const {
  for (const Node& n : frames_) {
    const double* m = &n.parent_from_local[0][0];
    for (int i = 0; i < 16; ++i) {
      // A non-finite matrix would spread NaN to every frame below it and every vertex they move;
      // the builder refuses it here, where the frame can still be named.
      if (!std::isfinite(m[i])) {
        return unexpected("invalid_call: frame \"" + n.name + "\" has a non-finite matrix element");
      }
    }
  }
  FrameHierarchy h;
  h.frames_.reserve(frames_.size());
  h.matrices_.reserve(frames_.size());
  std::vector<std::size_t> index_of(frames_.size(), kNoFrame);
  // Depth-first pre-order with an explicit stack: hierarchies from files can be deep enough to
  // overflow the call stack.
  std::vector<std::size_t> stack(roots_.rbegin(), roots_.rend());
  while (!stack.empty()) {
    const std::size_t id = stack.back();
    stack.pop_back();
    const Node& n = frames_[id];
    const std::size_t index = h.frames_.size();
    index_of[id] = index;
    FrameHierarchy::Frame f;
    f.name = n.name;
    f.parent = n.parent == kNoFrame ? kNoFrame : index_of[n.parent];
    f.meshes = n.meshes;
    if (f.parent == kNoFrame) {
      h.roots_.push_back(index);
    }
    h.frames_.push_back(std::move(f));
    h.matrices_.push_back(n.parent_from_local);
    // Pushed in reverse so they are popped in file order: frame indices follow the file, the order
    // info and the writer show.
    for (auto it = n.children.rbegin(); it != n.children.rend(); ++it) stack.push_back(*it);
  }
  // Sibling links, now that every frame has its final index.
  std::vector<std::size_t> last_child(h.frames_.size(), kNoFrame);
  std::size_t last_root = kNoFrame;
  for (std::size_t i = 0; i < h.frames_.size(); ++i) {
    const std::size_t p = h.frames_[i].parent;
    std::size_t& prev = p == kNoFrame ? last_root : last_child[p];
    if (prev == kNoFrame) {
      if (p != kNoFrame) h.frames_[p].first_child = i;
    } else {
      h.frames_[prev].next_sibling = i;
    }
    prev = i;
  }
  if (builder_to_frame != nullptr) *builder_to_frame = std::move(index_of);
  return h;
}

}  // namespace xanim::anim
