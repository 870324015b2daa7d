// SPDX-License-Identifier: MIT
//
// Writes the fuzzer's generated seed inputs into a directory: tiny files in every encoding the
// loader reads (text, binary with 32- and 64-bit floats, tzip and bzip MSZIP with several chunks),
// covering the objects the fixtures in tests/anim/xfile/fixtures do not (DeclData, FVFData,
// VertexDuplicationIndices, every key type, template declarations). Mutating a valid file of each
// encoding reaches far more of the loader than random bytes, which the header check rejects.
//
// Usage: xanim_xfile_fuzz_seeds <output directory>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <string_view>

namespace {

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

// Binary tokens (the format's ids).
constexpr std::uint16_t kName = 1, kString = 2, kGuid = 5, kIntList = 6, kFloatList = 7, kOpen = 10,
                        kClose = 11, kSemicolon = 20;

class Binary {
 public:
  explicit Binary(bool float64) : float64_(float64) {}
  Binary& name(std::string_view n) {
    u16(kName);
    u32(static_cast<std::uint32_t>(n.size()));
    out_ += n;
    return *this;
  }
  Binary& string(std::string_view s) {
    u16(kString);
    u32(static_cast<std::uint32_t>(s.size()));
    out_ += s;
    u16(kSemicolon);
    return *this;
  }
  Binary& guid_1234() {
    u16(kGuid);
    u32(0x11111111);
    u16(0x2222);
    u16(0x3333);
    for (int i = 0; i < 8; ++i) out_ += static_cast<char>(0x44 + i);
    return *this;
  }
  Binary& ints(std::initializer_list<std::uint32_t> v) {
    u16(kIntList);
    u32(static_cast<std::uint32_t>(v.size()));
    for (std::uint32_t x : v) u32(x);
    return *this;
  }
  Binary& floats(std::initializer_list<double> v) {
    u16(kFloatList);
    u32(static_cast<std::uint32_t>(v.size()));
    for (double x : v) {
      if (float64_) {
        std::uint64_t bits;
        std::memcpy(&bits, &x, 8);
        u32(static_cast<std::uint32_t>(bits));
        u32(static_cast<std::uint32_t>(bits >> 32));
      } else {
        float f = static_cast<float>(x);
        std::uint32_t bits;
        std::memcpy(&bits, &f, 4);
        u32(bits);
      }
    }
    return *this;
  }
  Binary& open() {
    u16(kOpen);
    return *this;
  }
  Binary& close() {
    u16(kClose);
    return *this;
  }
  std::string file() const {
    return std::string(float64_ ? "xof 0303bin 0064" : "xof 0303bin 0032") + out_;
  }

 private:
  void u16(std::uint32_t v) {
    out_ += static_cast<char>(v & 0xff);
    out_ += static_cast<char>((v >> 8) & 0xff);
  }
  void u32(std::uint32_t v) {
    u16(v & 0xffff);
    u16(v >> 16);
  }
  bool float64_;
  std::string out_;
};

// A frame with a skinned, textured quad and an animation set, as binary tokens.
std::string binary_file(bool float64) {
  Binary b(float64);
  b.name("Frame").name("Root").open().guid_1234();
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

// MSZIP: u32 total size (header included), then per chunk u16 uncompressed size, u16 compressed
// size counting 'CK', 'CK', raw deflate with the previous chunk's output as preset dictionary.
std::string mszip(std::string_view header, std::string_view body, std::size_t chunk) {
  std::string out(header);
  auto put16 = [&](std::uint32_t v) {
    out += static_cast<char>(v & 0xff);
    out += static_cast<char>((v >> 8) & 0xff);
  };
  auto total = static_cast<std::uint32_t>(body.size() + 16);
  put16(total & 0xffff);
  put16(total >> 16);
  std::string_view prev;
  for (std::size_t at = 0; at < body.size(); at += chunk) {
    std::string_view piece = body.substr(at, chunk);
    z_stream z{};
    if (deflateInit2(&z, 9, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK) return {};
    if (!prev.empty()) {
      deflateSetDictionary(&z, reinterpret_cast<const Bytef*>(prev.data()),
                           static_cast<uInt>(prev.size()));
    }
    std::string packed(deflateBound(&z, static_cast<uLong>(piece.size())) + 16, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(piece.data()));
    z.avail_in = static_cast<uInt>(piece.size());
    z.next_out = reinterpret_cast<Bytef*>(packed.data());
    z.avail_out = static_cast<uInt>(packed.size());
    int ret = deflate(&z, Z_FINISH);
    packed.resize(packed.size() - z.avail_out);
    deflateEnd(&z);
    if (ret != Z_STREAM_END) return {};
    put16(static_cast<std::uint32_t>(piece.size()));
    put16(static_cast<std::uint32_t>(packed.size() + 2));
    out += "CK";
    out += packed;
    prev = piece;
  }
  return out;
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
