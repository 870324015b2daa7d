// SPDX-License-Identifier: MIT
// Helpers for the xfile tests: fixture paths and loading inline text; the corpus, whole-file
// reads and the binary .X and MSZIP encoders are tests/support's, named here for brevity.
#pragma once

#include "anim/xfile/loader.h"
#include "tests/support/corpus.h"
#include "tests/support/files.h"
#include "tests/support/xfile_bytes.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace xanim::anim::xfile::test {

inline std::filesystem::path fixture(std::string_view name) {
  return std::filesystem::path(XANIM_XFILE_FIXTURE_DIR) / name;
}

// The shared corpus, files and .X bytes come from tests/support (XANIM_REQUIRE_CORPUS too).
using test_support::BinaryWriter;
using test_support::corpus_dir;
using test_support::have_corpus;
using test_support::mszip;
using test_support::read_bytes;

// Loads text given inline (the header is added unless `text` starts with "xof ").
inline Expected<Model> load_text(std::string text, const LoadOptions& options = {}) {
  if (!text.starts_with("xof ")) text = "xof 0303txt 0032\n" + text;
  return load_memory(std::move(text), "test.x", options);
}

// Two meshes hold the same geometry, faces, normals, texture coordinates, colours, face
// materials and skin, compared exactly (names, frames and materials are the caller's to compare).
inline void expect_same_mesh_data(const Mesh& x, const Mesh& y) {
  EXPECT_EQ(x.positions, y.positions);
  EXPECT_EQ(x.faces, y.faces);
  EXPECT_EQ(x.triangles, y.triangles);
  EXPECT_EQ(x.normals, y.normals);
  EXPECT_EQ(x.normal_faces, y.normal_faces);
  EXPECT_EQ(x.texcoord_sets, y.texcoord_sets);
  EXPECT_EQ(x.vertex_colors, y.vertex_colors);
  EXPECT_EQ(x.face_materials, y.face_materials);
  EXPECT_EQ(x.skin, y.skin);
  EXPECT_EQ(x.skin_header, y.skin_header);
}

}  // namespace xanim::anim::xfile::test
