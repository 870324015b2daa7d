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
// Not written (the format has no place for them): playback types (sets load as LOOP), callback
// keys, the controller's state.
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
#include <string>

namespace xanim::anim::xfile {

// The file's text.
Expected<std::string> write_text(const Model& model);

// Writes write_text(model) to `path` (replacing it). Returns the number of bytes written.
Expected<std::size_t> save_text_file(const Model& model, const std::filesystem::path& path);

}  // namespace xanim::anim::xfile
