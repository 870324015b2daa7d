// SPDX-License-Identifier: MIT
#define XANIM_XFILE_INTERNAL  // anim/xfile/internal/ is private to anim/xfile/
#include "anim/xfile/internal/loader_builder.h"

#include "anim/xfile/file_checks.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <new>
#include <sstream>
#include <unordered_map>

#include <glm/gtc/type_ptr.hpp>

namespace xanim::anim::xfile {

bool is_texture_param(const EffectParam& param) {
  if (param.kind != EffectParam::Kind::string) return false;
  std::string lname;
  for (char c : param.name) lname += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lname.ends_with("@name") || lname.find("texture") != std::string::npos;
}

namespace internal {

Expected<Model> Builder::run() {
  model_.format = src_.format();
  model_.source_name = src_.display_name();
  // Wine rejects any version but 0302 and 0303; assimp and Irrlicht never check it (xfile-format.md
  // §1). The templates we read are the same in both, so another version is read as 3.3 and said,
  // not refused.
  if (!((model_.format.major_version == 3 && model_.format.minor_version == 2) ||
        (model_.format.major_version == 3 && model_.format.minor_version == 3))) {
    warn(WarningKind::syntax, src_.display_name() + ": byte 4: version " +
                                  std::to_string(model_.format.major_version) + "." +
                                  std::to_string(model_.format.minor_version) +
                                  " is neither 3.2 nor 3.3; read as 3.3");
  }
  for (const Warning& w : parsed_.warnings) model_.warnings.push_back(w);
  for (const SkippedObject& o : parsed_.skipped) {
    not_kept(o.offset,
             "an object of undeclared template '" + o.type + "'" +
                 (o.name.empty() ? std::string() : " named '" + o.name + "'") +
                 (o.parent.empty() ? std::string(" at the top level") : " in " + o.parent) +
                 " (its layout is unknown)",
             o.in_animation_set);
  }

  index_objects(parsed_.objects);
  for (const DataObject& o : parsed_.objects) collect_materials(o);
  // Top-level objects the loader does not interpret are carried over (a kW X-port KeyValuePair);
  // Header only describes the file's own encoding, which a written file replaces.
  for (const DataObject& o : parsed_.objects) {
    if (o.is_reference || !o.type_template) continue;
    const Template* t = o.type_template;
    if (t == std_.frame || t == std_.mesh || t == std_.material || t == std_.animation_set ||
        t == std_.ticks || t == std_.animation || iequals(t->name, "Header")) {
      continue;
    }
    carry(o, model_.top_level_carried, "the file's top level");
  }

  // Frames and the meshes inside them.
  for (const DataObject& o : parsed_.objects) {
    if (o.is_reference) continue;
    if (o.type_template == std_.frame) {
      if (!build_frame(o, kNoFrame)) return fail();
    }
  }
  std::vector<std::size_t> top_meshes;
  for (const DataObject& o : parsed_.objects) {
    if (!o.is_reference && o.type_template == std_.mesh) {
      if (!build_mesh(o, kNoFrame, true)) return fail();
      top_meshes.push_back(model_.meshes.size() - 1);
    }
  }
  std::size_t top_builder_id = kNoFrame;
  if (!top_meshes.empty()) {
    // Meshes outside any frame (tiger.x, teapot.x and eight more in the corpus) get one identity
    // frame of their own, a sibling of the real roots: assimp instead hangs them under the first
    // root frame and so moves them with it (xfile-format.md §9). The empty name keeps it out of
    // animation binding, which looks frames up by name.
    top_builder_id = frames_.add_frame(kNoFrame, "", Mat4(1.0));
    for (std::size_t m : top_meshes) {
      mesh_builder_frame_[m] = top_builder_id;
      frames_.attach_mesh(top_builder_id, static_cast<MeshHandle>(m));
    }
  }
  std::vector<std::size_t> builder_to_frame;
  auto built = frames_.build(&builder_to_frame);
  if (!built)
    return unexpected(
        src_.error("the frame hierarchy could not be built (" + built.error().message + ")"));
  model_.hierarchy = std::move(*built);
  model_.file_parent_from_local.assign(model_.hierarchy.parent_from_local_all().begin(),
                                       model_.hierarchy.parent_from_local_all().end());
  if (top_builder_id != kNoFrame) model_.top_level_frame = builder_to_frame[top_builder_id];
  for (std::size_t m = 0; m < model_.meshes.size(); ++m) {
    model_.meshes[m].frame = builder_to_frame[mesh_builder_frame_[m]];
  }
  model_.frame_carried.assign(model_.hierarchy.size(), {});
  for (auto& [builder_id, carried] : frame_carried_) {
    model_.frame_carried[builder_to_frame[builder_id]].push_back(std::move(carried));
  }
  // Bones are looked up only once the whole hierarchy exists: a SkinWeights names its bone frame by
  // name, and that frame may come later in the file or in another root.
  resolve_skin_bones();

  // Frames before animation: an Animation is named after a frame (a missing target is reported,
  // not fatal), and the missing-channel warnings read the frame's file matrix.
  // Animation: AnimTicksPerSecond and AnimationSet objects in file order, wherever they are.
  collect_animation(parsed_.objects);
  if (!build_sets()) return fail();
  if (!model_.animation_sets.empty()) {
    if (auto rebuilt = rebuild_controller(model_); !rebuilt) {
      return unexpected(src_.error("the animation controller could not be made (" +
                                   rebuilt.error().message + ")"));
    }
  }
  return std::move(model_);
}

bool Builder::fail_at(std::size_t offset, const std::string& message) {
  if (!error_) error_ = src_.error_at(offset, message);
  return false;
}

void Builder::warn(WarningKind kind, std::string message) {
  // A hostile or broken file can warn once per key or face; the cap bounds the memory and the
  // report (SEMANTICS 6: nothing allocates without bound on any input).
  if (model_.warnings.size() >= 2000) return;
  model_.warnings.push_back({kind, std::move(message)});
}

void Builder::warn_at(WarningKind kind, std::size_t offset, const std::string& message) {
  warn(kind, src_.display_name() + std::string(":") + src_.describe(offset) + std::string(": ") +
                 message);
}

// Named and GUID-carrying objects, for references (Wine searches every object, nested too).
void Builder::index_objects(const std::vector<DataObject>& objects) {
  for (const DataObject& o : objects) {
    if (o.is_reference) continue;
    if (o.guid) by_guid_.emplace(to_string(*o.guid), &o);
    index_objects(o.children);
  }
}

}  // namespace internal

namespace {

Expected<Model> load_source(const Source& src, const LoadOptions& options,
                            const std::optional<std::filesystem::path>& model_dir) {
  ParseOptions po;
  po.max_depth = options.max_depth;
  auto parsed = parse(src, po);
  if (!parsed) return unexpected(parsed.error());
  internal::Builder b(src, *parsed, options);
  auto model = b.run();
  // A clip's materials are not used (animation_files.h): its textures are not looked up.
  if (model && model_dir && !options.animation_target) {
    look_up_textures(*model, *model_dir, options.texture_paths);
  }
  if (model && !options.animation_target) check_transparent_materials(*model);
  return model;
}

Expected<Model> load_bytes(std::string bytes, std::string display_name, const LoadOptions& options,
                           const std::optional<std::filesystem::path>& model_dir) {
  try {
    SourceLimits limits;
    limits.max_decompressed_bytes = options.max_decompressed_bytes;
    auto src = open_source(std::move(bytes), std::move(display_name), limits);
    if (!src) return unexpected(src.error());
    return load_source(*src, options, model_dir);
  } catch (const std::bad_alloc&) {
    // Sizes come from the file and are checked against the source limits, but a model can still
    // be larger than memory: that is bad input (a clear error), never a crash.
    return unexpected(Error{"out of memory while loading"});
  } catch (const std::exception& e) {
    return unexpected(Error{std::string("internal error while loading: ") + e.what()});
  }
}

}  // namespace

Expected<void> rebuild_controller(Model& model) {
  model.controller.reset();
  for (std::size_t i = 0; i < model.file_parent_from_local.size() && i < model.hierarchy.size();
       ++i) {
    model.hierarchy.parent_from_local(i) = model.file_parent_from_local[i];
  }
  if (model.animation_sets.empty()) return ok();
  std::vector<std::shared_ptr<AnimationSet>> sets(model.animation_sets.begin(),
                                                  model.animation_sets.end());
  auto c = make_file_controller(model.hierarchy, sets);
  if (!c) return unexpected(std::move(c).error());
  model.controller = std::move(*c);
  return ok();
}

Expected<Model> load_memory(std::string bytes, std::string display_name,
                            const LoadOptions& options) {
  return load_bytes(std::move(bytes), std::move(display_name), options, options.texture_dir);
}

Expected<Model> load_file(const std::filesystem::path& path, const LoadOptions& options) {
  std::string name = path.string();
  try {
    std::error_code ec;
    auto size = std::filesystem::file_size(path, ec);
    if (ec) return unexpected(Error("cannot open: " + ec.message(), FileLocation{name}));
    if (size > options.max_file_bytes) {
      return unexpected(Error(std::to_string(size) + " bytes is more than the limit of " +
                                  std::to_string(options.max_file_bytes),
                              FileLocation{name}));
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return unexpected(Error("cannot open for reading", FileLocation{name}));
    std::string bytes(static_cast<std::size_t>(size), '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(size));
    if (static_cast<std::uint64_t>(in.gcount()) != size) {
      return unexpected(Error("read failed", FileLocation{name}));
    }
    const std::filesystem::path folder =
        path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    return load_bytes(std::move(bytes), std::move(name), options,
                      options.texture_dir ? options.texture_dir : folder);
  } catch (const std::exception& e) {
    return unexpected(Error(e.what(), FileLocation{name}));
  }
}

}  // namespace xanim::anim::xfile
