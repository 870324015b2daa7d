// SPDX-License-Identifier: MIT
// Helpers for the xfile tests: corpus and fixture paths, a binary .X encoder, an MSZIP encoder.
#pragma once

#include "anim/xfile/loader.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

namespace xanim::anim::xfile::test {

inline std::filesystem::path corpus_dir() {
  return XANIM_XFILE_CORPUS_DIR;
}
inline std::filesystem::path fixture(std::string_view name) {
  return std::filesystem::path(XANIM_XFILE_FIXTURE_DIR) / name;
}
inline bool have_corpus() {
  return std::filesystem::is_directory(corpus_dir());
}

#define XANIM_REQUIRE_CORPUS()                                                            \
  do {                                                                                    \
    if (!::xanim::anim::xfile::test::have_corpus())                                       \
      GTEST_SKIP() << "corpus not found at " << ::xanim::anim::xfile::test::corpus_dir(); \
  } while (0)

inline std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Loads text given inline (the header is added unless `text` starts with "xof ").
inline Expected<Model> load_text(std::string text, const LoadOptions& options = {}) {
  if (!text.starts_with("xof ")) text = "xof 0303txt 0032\n" + text;
  return load_memory(std::move(text), "test.x", options);
}

// Encodes binary .X tokens.
class BinaryWriter {
 public:
  explicit BinaryWriter(bool float64 = false) : float64_(float64) {}
  BinaryWriter& token(std::uint16_t id) {
    u16(id);
    return *this;
  }
  BinaryWriter& name(std::string_view n) {
    u16(1);
    u32(static_cast<std::uint32_t>(n.size()));
    out_ += n;
    return *this;
  }
  BinaryWriter& string(std::string_view s, std::uint16_t terminator = 20) {
    u16(2);
    u32(static_cast<std::uint32_t>(s.size()));
    out_ += s;
    u16(terminator);
    return *this;
  }
  BinaryWriter& guid(std::uint32_t d1, std::uint16_t d2, std::uint16_t d3,
                     std::uint64_t d4_big_endian) {
    u16(5);
    u32(d1);
    u16(d2);
    u16(d3);
    for (int i = 7; i >= 0; --i) out_ += static_cast<char>((d4_big_endian >> (8 * i)) & 0xff);
    return *this;
  }
  BinaryWriter& ints(std::initializer_list<std::uint32_t> v) {
    u16(6);
    u32(static_cast<std::uint32_t>(v.size()));
    for (std::uint32_t x : v) u32(x);
    return *this;
  }
  BinaryWriter& floats(std::initializer_list<double> v) {
    u16(7);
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
  BinaryWriter& open() { return token(10); }
  BinaryWriter& close() { return token(11); }
  BinaryWriter& raw(std::string_view bytes) {
    out_ += bytes;
    return *this;
  }
  void u16(std::uint32_t v) {
    out_ += static_cast<char>(v & 0xff);
    out_ += static_cast<char>((v >> 8) & 0xff);
  }
  void u32(std::uint32_t v) {
    u16(v & 0xffff);
    u16(v >> 16);
  }
  const std::string& body() const { return out_; }
  std::string file() const {
    return std::string(float64_ ? "xof 0303bin 0064" : "xof 0303bin 0032") + out_;
  }

 private:
  bool float64_;
  std::string out_;
};

// MSZIP: chunks of at most `chunk` bytes, each a raw deflate stream with the previous chunk's
// data as preset dictionary. `header` is the 16-byte header to use (tzip or bzip).
inline std::string mszip(std::string_view header, std::string_view body,
                         std::size_t chunk = 32768) {
  std::string out(header);
  auto put16 = [&](std::uint32_t v) {
    out += static_cast<char>(v & 0xff);
    out += static_cast<char>((v >> 8) & 0xff);
  };
  std::uint32_t total = static_cast<std::uint32_t>(body.size() + 16);
  put16(total & 0xffff);
  put16(total >> 16);
  std::string_view prev;
  for (std::size_t at = 0; at < body.size(); at += chunk) {
    std::string_view piece = body.substr(at, chunk);
    z_stream z{};
    deflateInit2(&z, 9, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
    if (!prev.empty()) {
      deflateSetDictionary(&z, reinterpret_cast<const Bytef*>(prev.data()),
                           static_cast<uInt>(prev.size()));
    }
    std::string packed(deflateBound(&z, static_cast<uLong>(piece.size())) + 16, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(piece.data()));
    z.avail_in = static_cast<uInt>(piece.size());
    z.next_out = reinterpret_cast<Bytef*>(packed.data());
    z.avail_out = static_cast<uInt>(packed.size());
    deflate(&z, Z_FINISH);
    packed.resize(packed.size() - z.avail_out);
    deflateEnd(&z);
    put16(static_cast<std::uint32_t>(piece.size()));
    put16(static_cast<std::uint32_t>(packed.size() + 2));
    out += "CK";
    out += packed;
    prev = piece;
  }
  return out;
}

}  // namespace xanim::anim::xfile::test
