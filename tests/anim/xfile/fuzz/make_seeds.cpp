// SPDX-License-Identifier: MIT
//
// Writes the fuzzer's generated seed inputs into a directory: tiny files in every encoding the
// loader reads (text, binary with 32- and 64-bit floats, tzip and bzip MSZIP with several chunks),
// covering the objects the fixtures in tests/anim/xfile/fixtures do not (DeclData, FVFData,
// VertexDuplicationIndices, every key type, template declarations). Mutating a valid file of each
// encoding reaches far more of the loader than random bytes, which the header check rejects.
//
// Usage: xanim_xfile_fuzz_seeds <output directory>
#include "tests/support/xfile_bytes.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace {

using xanim::test_support::BinaryWriter;
using xanim::test_support::mszip;

// Text bodies (after the 16-byte header line).
constexpr std::string_view kMeshExtras = R"(
Frame F {
  FrameTransformMatrix { 1,0,0,0, 0,1,0,0, 0,0,1,0, 1,2,3,1;; }
  Mesh M {
    4;
    0;0;0;, 1;0;0;, 1;1;0;, 0;1;0;;
    2;
    3;0,1,2;, 3;0,2,3;;
    VertexDuplicationIndices { 4; 3; 0, 1, 2, 0; }
    DeclData {
      2;
      2;0;3;0;, 1;0;5;0;;
      20;
      0,0,1065353216,0,0, 0,0,1065353216,1065353216,0,
      0,0,1065353216,1065353216,1065353216, 0,0,1065353216,0,1065353216;
    }
    FVFData { 256; 8; 0,0,1065353216,0,1065353216,1065353216,0,1065353216; }
    MeshMaterialList { 1; 1; 0;; { Mat } }
  }
}
Material Mat { 1;1;1;1;; 0; 0;0;0;; 0;0;0;; }
)";

constexpr std::string_view kAnimation = R"(
AnimTicksPerSecond { 30; }
Frame Root { <11111111-2222-3333-4444-555555555555> Frame Child { } }
AnimationSet Walk {
  Animation {
    { Root }
    AnimationKey { 0; 2; 0;4;1,0,0,0;;, 30;4;0.7071068,0,0.7071068,0;;; }
    AnimationKey { 1; 2; 30;3;2,2,2;;, 0;3;1,1,1;;; }
    AnimationKey { 2; 1; 15;3;1,2,3;;; }
    AnimationOptions { 1; 1; }
  }
  Animation {
    { <11111111-2222-3333-4444-555555555555> }
    AnimationKey { 3; 1; 5;16; 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1;;; }
  }
  Animation { { Child } AnimationKey { 4; 2; 0;16; -1,0,0,0, 0,1,0,0, 0,0,1,0, 4,5,6,1;;,
                                                  9;16; 2,0,0,0, 0,2,0,0, 0,0,2,0, 0,0,0,1;;; } }
}
AnimationSet { }
)";

constexpr std::string_view kTemplates = R"(
template Pair { <01020304-0506-0708-090a-0b0c0d0e0f10> DWORD n; array FLOAT v[n]; STRING s; }
template Holder { <a1a2a3a4-b1b2-c1c2-d1d2-e1e2e3e4e5e6> DWORD k; array Pair p[k]; [Pair <01020304-0506-0708-090a-0b0c0d0e0f10>] }
template Open { <aaaaaaaa-bbbb-cccc-dddd-eeeeeeeeeeee> WORD w; SWORD sw; SDWORD sd; UCHAR u; CHAR c; DOUBLE d; [...] }
template Header { <3D82AB43-62DA-11cf-AB39-0020AF71E433> WORD major; WORD minor; DWORD flags; }
Header { 1; 0; 1; }
Holder H { 2; 1; 0.5;; "a";, 2; 1.5, 2.5;; "b";; Pair { 0;; "c"; } }
Open O { 1; -2; -3; 4; 5; 6.25; Holder { 0;; } }
Unknown U { 1 2 3 { nested { } } }
Mesh Top { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;; }
)";

// A frame with a skinned, textured quad and an animation set, as binary tokens.
std::string binary_file(bool float64) {
  BinaryWriter b(float64);
  b.name("Frame").name("Root").open().guid(0x11111111, 0x2222, 0x3333, 0x4445464748494a4b);
  b.name("FrameTransformMatrix").open();
  b.floats({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}).close();
  b.name("Mesh").name("Quad").open();
  b.ints({4}).floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}).ints({1, 4, 0, 1, 2, 3});
  b.name("MeshNormals").open().ints({1}).floats({0, 0, 1}).ints({1, 4, 0, 0, 0, 0}).close();
  b.name("MeshTextureCoords").open().ints({4}).floats({0, 0, 1, 0, 1, 1, 0, 1}).close();
  b.name("MeshMaterialList").open().ints({1, 1, 0});
  b.name("Material").name("Red").open().floats({1, 0, 0, 1, 5, 1, 1, 1, 0, 0, 0});
  b.name("TextureFilename").open().string("red.png").close();
  b.close().close();
  b.name("XSkinMeshHeader").open().ints({1, 1, 1}).close();
  b.name("SkinWeights").open().string("Root").ints({2, 0, 3}).floats({0.5, 1.0});
  b.floats({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}).close();
  b.close();  // Mesh
  b.close();  // Frame
  b.name("AnimTicksPerSecond").open().ints({24}).close();
  b.name("AnimationSet").name("Spin").open();
  b.name("Animation").open().open().name("Root").close();
  b.name("AnimationKey").open().ints({0, 2, 0, 4}).floats({1, 0, 0, 0});
  b.ints({24, 4}).floats({0, 0, 1, 0}).close();
  b.name("AnimationKey").open().ints({2, 1, 12, 3}).floats({1, 2, 3}).close();
  b.close().close();
  return b.file();
}

bool write(const std::filesystem::path& dir, const char* name, const std::string& bytes) {
  if (bytes.empty()) {
    std::fprintf(stderr, "make_seeds: could not encode %s\n", name);
    return false;
  }
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "make_seeds: cannot write %s\n", (dir / name).c_str());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output directory>\n", argv[0]);
    return 2;
  }
  std::filesystem::path dir(argv[1]);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "make_seeds: cannot create %s: %s\n", argv[1], ec.message().c_str());
    return 1;
  }
  const std::string text32 = "xof 0303txt 0032\n";
  const std::string bin32 = binary_file(false);
  const std::string bin32_body = bin32.substr(16);
  bool ok = true;
  ok &= write(dir, "text_mesh_extras.x", text32 + std::string(kMeshExtras));
  ok &= write(dir, "text_animation.x", text32 + std::string(kAnimation));
  ok &= write(dir, "text_templates.x", "xof 0302txt 0064\n" + std::string(kTemplates));
  ok &= write(dir, "binary32.x", bin32);
  ok &= write(dir, "binary64.x", binary_file(true));
  // Small chunks so that even these tiny files have several chained by dictionary.
  ok &= write(dir, "tzip_animation.x", mszip("xof 0303tzip0032", kAnimation, 256));
  ok &= write(dir, "bzip_binary.x", mszip("xof 0303bzip0032", bin32_body, 200));
  return ok ? 0 : 1;
}
