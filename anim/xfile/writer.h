// SPDX-License-Identifier: MIT
//
// Saving a Model as a text .X file (`xof 0303txt 0032` or `0064`) that this loader and the
// format as documented read back.
//
// Written: the standard template declarations used; every named, uniquely named Material at the
// top level (meshes reference it as `{ name }`; other materials are written inline where used);
// the frame hierarchy with FrameTransformMatrix (the hierarchy's current parent_from_local);
// meshes with MeshNormals, MeshTextureCoords (the leading 2-component sets), FVFData (any further
// sets, as float bits), MeshVertexColors, MeshMaterialList, XSkinMeshHeader, SkinWeights,
// VertexDuplicationIndices; meshes of Model::top_level_frame at the top level; then per set an
// AnimTicksPerSecond (when it differs from the previous set's) and the AnimationSet with one
// Animation per animation: a `{ name }` reference (none for an empty name) and AnimationKeys of
// type 1 (scale), 0 (rotation, the stored quaternion as w, x, y, z) and 2 (translation) for each
// non-empty channel.
//
// Also written: AnimationOptions as the file had them (AnimationSetSource::options), and every
// object the loader carried without interpreting it (model.h, CarriedObject: a file's own
// templates such as BumpMapFilename, at the top level and inside Materials, Meshes and Frames),
// verbatim where it was, after the declarations of the templates it uses.
//
// Texture paths (TextureFilename, effect texture parameters, carried "…Filename" objects) are
// rewritten for the file's own folder (WriteOptions::out_dir; save_text_file's folder): relative
// to it and '/'-separated, naming the file Model::textures found, or, when none was found, the
// name as written resolved against the model's folder (an absolute name is kept as it is), so the
// written file finds the same textures the model did. A model whose textures were never looked
// up (Model::textures.done false) keeps its names as they are.
//
// Not written (the format has no place for them, WriteOptions::warnings says so when it applies):
// playback types (sets load as LOOP), callback keys, and whatever the loader kept nowhere
// (Model::not_kept: objects of undeclared templates, DeclData elements other than normals and
// texture coordinates, references it ignores); nor the controller's state.
//
// Floats are written in fixed notation with the fewest digits that read back exactly and always
// a decimal point ("1.0", "0.25", "-3.5"; never "1", "1e-05" or "-0"), the form D3DX and
// Assimp both read (writer.cpp says why). The float size is 32 when
// every floating value is exactly a float (so files from 32-bit sources stay 32-bit), else 64.
//
// Errors: a name the text encoding cannot carry (whitespace, `{}[]();,<>"`, a leading `#`, `//`),
// a string containing `"`, a key time or ticks-per-second value that is not a whole number in
// [0, 2^32), more than 8 texture coordinate sets beyond the leading 2-component ones.
#pragma once

#include "anim/xfile/model.h"
#include "base/expected.h"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace xanim::anim::xfile {

struct WriteOptions {
  // The folder the file will be read from: texture paths are rewritten for it (see above).
  // Unset: written as the model names them.
  std::optional<std::filesystem::path> out_dir;
  // Receives one WarningKind::not_written warning per thing the file lacks (see above); not
  // owned, may be null.
  std::vector<Warning>* warnings = nullptr;
  std::string out_name = "the written file";  // names the file in those warnings
};

// The file's text.
Expected<std::string> write_text(const Model& model, const WriteOptions& options);
Expected<std::string> write_text(const Model& model);  // default WriteOptions

// Writes write_text(model) to `path` (replacing it), texture paths rewritten for path's folder;
// what the file lacks is appended to `*warnings` (when non-null), naming `path`. Returns the
// number of bytes written.
Expected<std::size_t> save_text_file(const Model& model, const std::filesystem::path& path,
                                     std::vector<Warning>* warnings = nullptr);

}  // namespace xanim::anim::xfile
