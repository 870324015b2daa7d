// SPDX-License-Identifier: MIT
#include "tests/support/xfile_bytes.h"

#include <zlib.h>

#include <cstring>

namespace xanim::test_support {

BinaryWriter& BinaryWriter::token(std::uint16_t id) {
  u16(id);
  return *this;
}

BinaryWriter& BinaryWriter::name(std::string_view n) {
  u16(1);
  u32(static_cast<std::uint32_t>(n.size()));
  out_ += n;
  return *this;
}

BinaryWriter& BinaryWriter::string(std::string_view s, std::uint16_t terminator) {
  u16(2);
  u32(static_cast<std::uint32_t>(s.size()));
  out_ += s;
  u16(terminator);
  return *this;
}

BinaryWriter& BinaryWriter::guid(std::uint32_t d1, std::uint16_t d2, std::uint16_t d3,
                                 std::uint64_t d4_big_endian) {
  u16(5);
  u32(d1);
  u16(d2);
  u16(d3);
  for (int i = 7; i >= 0; --i) out_ += static_cast<char>((d4_big_endian >> (8 * i)) & 0xff);
  return *this;
}

BinaryWriter& BinaryWriter::ints(std::initializer_list<std::uint32_t> v) {
  u16(6);
  u32(static_cast<std::uint32_t>(v.size()));
  for (std::uint32_t x : v) u32(x);
  return *this;
}

BinaryWriter& BinaryWriter::floats(std::initializer_list<double> v) {
  u16(7);
  u32(static_cast<std::uint32_t>(v.size()));
  for (double x : v) {
    if (float64_) {
      std::uint64_t bits;
      std::memcpy(&bits, &x, 8);
      u32(static_cast<std::uint32_t>(bits));
      u32(static_cast<std::uint32_t>(bits >> 32));
    } else {
      const auto f = static_cast<float>(x);
      std::uint32_t bits;
      std::memcpy(&bits, &f, 4);
      u32(bits);
    }
  }
  return *this;
}

BinaryWriter& BinaryWriter::raw(std::string_view bytes) {
  out_ += bytes;
  return *this;
}

void BinaryWriter::u16(std::uint32_t v) {
  out_ += static_cast<char>(v & 0xff);
  out_ += static_cast<char>((v >> 8) & 0xff);
}

void BinaryWriter::u32(std::uint32_t v) {
  u16(v & 0xffff);
  u16(v >> 16);
}

std::string BinaryWriter::file() const {
  return std::string(float64_ ? "xof 0303bin 0064" : "xof 0303bin 0032") + out_;
}

std::string mszip(std::string_view header, std::string_view body, std::size_t chunk_bytes) {
  std::string out(header);
  auto put16 = [&](std::uint32_t v) {
    out += static_cast<char>(v & 0xff);
    out += static_cast<char>((v >> 8) & 0xff);
  };
  const auto total = static_cast<std::uint32_t>(body.size() + 16);
  put16(total & 0xffff);
  put16(total >> 16);
  std::string_view prev;
  for (std::size_t at = 0; at < body.size(); at += chunk_bytes) {
    const std::string_view piece = body.substr(at, chunk_bytes);
    z_stream z{};
    // Raw deflate (negative window bits): MSZIP chunks carry no zlib header or checksum.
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
    const int ret = deflate(&z, Z_FINISH);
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

}  // namespace xanim::test_support
