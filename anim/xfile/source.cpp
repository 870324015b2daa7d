// SPDX-License-Identifier: MIT
#include "anim/xfile/source.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>

namespace xanim::anim::xfile {

namespace {

constexpr std::size_t kHeaderBytes = 16;
constexpr std::size_t kMaxChunkOutput = 32768;  // MSZIP: a chunk never expands past 32 KiB

std::uint32_t read_u16(std::string_view s, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 8);
}

std::uint32_t read_u32(std::string_view s, std::size_t at) {
  return read_u16(s, at) | (read_u16(s, at + 2) << 16);
}

bool is_digits(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string printable(std::string_view s) {
  std::string out;
  for (char c : s) {
    auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    }
  }
  return out;
}

// RAII for a raw-inflate stream so that every error path releases zlib's state.
class Inflater {
 public:
  Inflater() { ok_ = inflateInit2(&z_, -MAX_WBITS) == Z_OK; }
  ~Inflater() {
    if (ok_) inflateEnd(&z_);
  }
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;
  bool ok() const { return ok_; }
  z_stream& z() { return z_; }

 private:
  z_stream z_{};
  bool ok_ = false;
};

}  // namespace

std::string_view format_name(const FormatInfo& format) {
  if (format.compression == Compression::mszip) {
    return format.encoding == Encoding::text ? "tzip" : "bzip";
  }
  return format.encoding == Encoding::text ? "txt" : "bin";
}

std::string Source::describe(std::size_t offset) const {
  offset = std::min(offset, data_.size());
  if (format_.encoding == Encoding::binary) {
    std::string s = std::string("byte ") + std::to_string(offset);
    if (format_.compression == Compression::mszip) s += " of the decompressed data";
    return s;
  }
  // Text places are line:column, counted on demand: only an error or a warning asks, so the loader
  // never keeps a line table for a file that loads cleanly. A lone CR ends a line too, as the
  // tokenizer's comments do.
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i) {
    char c = data_[i];
    if (c == '\n' || (c == '\r' && (i + 1 >= data_.size() || data_[i + 1] != '\n'))) {
      ++line;
      line_start = i + 1;
    }
  }
  std::string s = std::to_string(line) + std::string(":") + std::to_string(offset - line_start + 1);
  if (format_.compression == Compression::mszip) s += " of the decompressed text";
  return s;
}

Error Source::error_at(std::size_t offset, std::string_view message) const {
  if (format_.encoding == Encoding::text && format_.compression == Compression::none) {
    // describe() counted the line and column; they are the error's place, as in a scene file.
    const std::string at = describe(offset);
    const std::size_t colon = at.find(':');
    return Error(std::string(message), FileLocation{display_name_, std::stol(at.substr(0, colon)),
                                                    std::stol(at.substr(colon + 1))});
  }
  // A byte offset, or a line of the decompressed text, is no line and column of the file: it
  // stays in the message ("b.x:byte 16: ...").
  return Error{display_name_ + std::string(":") + describe(offset) + std::string(": ") +
               std::string(message)};
}

Error Source::error(std::string_view message) const {
  return Error(std::string(message), FileLocation{display_name_});
}

Expected<Source> open_source(std::string bytes, std::string display_name,
                             const SourceLimits& limits) {
  Source src;
  src.display_name_ = std::move(display_name);
  src.format_.file_bytes = bytes.size();
  auto fail = [&](std::string msg) {
    return unexpected(Error(std::move(msg), FileLocation{src.display_name_}));
  };

  if (bytes.empty()) return fail("empty file: expected the 16-byte header 'xof 0303txt 0032'");
  if (bytes.size() < kHeaderBytes) {
    return fail("truncated header: " + std::to_string(bytes.size()) +
                " bytes, expected 16 ('xof 0303txt 0032')");
  }
  std::string_view header(bytes.data(), kHeaderBytes);
  if (header.substr(0, 4) != "xof ") {
    return fail("byte 0: expected the magic 'xof ', found '" + printable(header.substr(0, 4)) +
                "': not a DirectX .X file");
  }
  // Any two-digit pair is accepted here and judged by the loader (a warning for one other than 3.2
  // or 3.3), since assimp and Irrlicht read such files (xfile-format.md §1).
  std::string_view version = header.substr(4, 4);
  if (!is_digits(version)) {
    return fail("byte 4: expected a 4-digit version such as 0303, found '" + printable(version) +
                "'");
  }
  src.format_.major_version = (version[0] - '0') * 10 + (version[1] - '0');
  src.format_.minor_version = (version[2] - '0') * 10 + (version[3] - '0');
  std::string_view kind = header.substr(8, 4);
  if (kind == "txt ") {
    src.format_.encoding = Encoding::text;
  } else if (kind == "bin ") {
    src.format_.encoding = Encoding::binary;
  } else if (kind == "tzip") {
    src.format_.encoding = Encoding::text;
    src.format_.compression = Compression::mszip;
  } else if (kind == "bzip") {
    src.format_.encoding = Encoding::binary;
    src.format_.compression = Compression::mszip;
  } else {
    return fail("byte 8: expected the format 'txt ', 'bin ', 'tzip' or 'bzip', found '" +
                printable(kind) + "'");
  }
  std::string_view bits = header.substr(12, 4);
  // The float size matters only to binary float lists (4 or 8 bytes a value); text files labelled
  // 0064 (tiger.x, heli.x) parse like 0032 ones (xfile-format.md §1).
  if (bits == "0032") {
    src.format_.float_bits = 32;
  } else if (bits == "0064") {
    src.format_.float_bits = 64;
  } else {
    return fail("byte 12: expected the float size '0032' or '0064', found '" + printable(bits) +
                "'");
  }

  if (src.format_.compression == Compression::none) {
    src.data_ = std::move(bytes);
    std::size_t begin = kHeaderBytes;
    if (src.format_.encoding == Encoding::text) {
      // Loaders skip whatever follows the 16 header bytes on the header line; so do we.
      while (begin < src.data_.size() && src.data_[begin] != '\n' && src.data_[begin] != '\r') {
        ++begin;
      }
    }
    src.body_begin_ = begin;
    src.format_.body_bytes = src.data_.size() - kHeaderBytes;
    return src;
  }

  // MSZIP: u32 total size (header included), then chunks of u16 uncompressed size, u16 compressed
  // size (counting the 'CK' signature), 'CK', a raw deflate stream whose preset dictionary is the
  // previous chunk's output.
  std::string_view in(bytes);
  std::size_t pos = kHeaderBytes;
  if (in.size() < pos + 4) return fail("byte 16: truncated MSZIP header: expected the 4-byte size");
  std::uint64_t declared_total = read_u32(in, pos);
  if (declared_total < kHeaderBytes) {
    return fail("byte 16: MSZIP declared size " + std::to_string(declared_total) +
                " is smaller than the 16-byte header");
  }
  std::uint64_t declared_body = declared_total - kHeaderBytes;
  if (declared_total > limits.max_decompressed_bytes) {
    return fail("byte 16: MSZIP declared size " + std::to_string(declared_total) +
                std::string(" exceeds the limit of ") +
                std::to_string(limits.max_decompressed_bytes) + " bytes");
  }
  pos += 4;
  // Each chunk needs at least 6 bytes of input and yields at most 32 KiB, which bounds what the
  // declared size may honestly claim: check before reserving.
  std::uint64_t max_chunks = (in.size() - pos) / 6;
  if (declared_body > max_chunks * kMaxChunkOutput) {
    return fail("byte 16: MSZIP declared size " + std::to_string(declared_total) +
                std::string(" is more than the ") + std::to_string(in.size()) +
                "-byte file can hold");
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(declared_body));

  Inflater inflater;
  if (!inflater.ok()) return fail("zlib could not be initialised");
  std::size_t chunk = 0;
  std::size_t prev_begin = 0;
  while (pos < in.size()) {
    ++chunk;
    std::string at = std::string("byte ") + std::to_string(pos) + std::string(": MSZIP chunk ") +
                     std::to_string(chunk);
    if (in.size() - pos < 4) return fail(at + ": truncated chunk header");
    std::uint32_t raw_size = read_u16(in, pos);
    std::uint32_t packed_size = read_u16(in, pos + 2);
    pos += 4;
    if (raw_size == 0 || raw_size > kMaxChunkOutput) {
      return fail(at + std::string(": uncompressed size ") + std::to_string(raw_size) +
                  ", expected 1 to 32768");
    }
    if (packed_size < 3) {
      return fail(at + std::string(": compressed size ") + std::to_string(packed_size) +
                  " is too small for the 'CK' signature and data");
    }
    if (packed_size > in.size() - pos) {
      return fail(at + std::string(": compressed size ") + std::to_string(packed_size) +
                  " runs past the end (" + std::to_string(in.size() - pos) + " bytes left)");
    }
    if (in[pos] != 'C' || in[pos + 1] != 'K') {
      return fail(at + std::string(": expected the signature 'CK', found '") +
                  printable(in.substr(pos, 2)) + "'");
    }
    if (out.size() + raw_size > declared_body) {
      return fail(at + std::string(": output exceeds the declared size ") +
                  std::to_string(declared_total));
    }
    z_stream& z = inflater.z();
    if (inflateReset(&z) != Z_OK) return fail(at + ": zlib reset failed");
    // MSZIP dictionary chaining: every chunk is its own deflate stream, but its back-references may
    // reach into the previous chunk's output (as the writer's compressor saw it), so that output is
    // the new stream's preset dictionary — only the previous chunk, not the whole history, hence a
    // reset stream each time. Without it, any chunk after the first whose matches reach back fails
    // to inflate (dxsdk/Dwarf.x has 24 chained chunks).
    std::size_t prev_size = out.size() - prev_begin;
    if (prev_size > 0 &&
        inflateSetDictionary(&z, reinterpret_cast<const Bytef*>(out.data() + prev_begin),
                             static_cast<uInt>(prev_size)) != Z_OK) {
      return fail(at + ": zlib rejected the previous chunk as dictionary");
    }
    std::size_t out_begin = out.size();
    out.resize(out_begin + raw_size);
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data() + pos + 2));
    z.avail_in = packed_size - 2;
    z.next_out = reinterpret_cast<Bytef*>(out.data() + out_begin);
    z.avail_out = raw_size;
    int ret = inflate(&z, Z_FINISH);
    std::size_t produced = raw_size - z.avail_out;
    if (ret != Z_STREAM_END) {
      std::string why =
          ret == Z_DATA_ERROR
              ? std::string("corrupt deflate data") + (z.msg ? std::string(" (") + z.msg + ")" : "")
          : ret == Z_BUF_ERROR ? "deflate stream is truncated or longer than declared"
                               : std::string("inflate failed (") + std::to_string(ret) + ")";
      return fail(at + std::string(": ") + why + std::string(" after ") + std::to_string(produced) +
                  " of " + std::to_string(raw_size) + " bytes");
    }
    // Every chunk's output is checked against its header, and their sum against the declared total
    // below: assimp checks neither and fuzzers found overflows there (assimp#6624, #4303), one
    // corrupted byte in OV_GetNextToken inflating chunk 1 to 2797 bytes instead of 2800
    // (xfile-format.md §5).
    if (produced != raw_size) {
      return fail(at + std::string(": inflates to ") + std::to_string(produced) +
                  " bytes, its header says " + std::to_string(raw_size));
    }
    prev_begin = out_begin;
    pos += packed_size;
  }
  if (chunk == 0) return fail("byte 20: MSZIP data has no chunks");
  if (out.size() != declared_body) {
    return fail("MSZIP chunks decompress to " + std::to_string(out.size() + kHeaderBytes) +
                std::string(" bytes (header included), the file declares ") +
                std::to_string(declared_total));
  }
  src.format_.mszip_chunks = chunk;
  src.format_.body_bytes = out.size();
  src.data_ = std::move(out);
  src.body_begin_ = 0;
  return src;
}

}  // namespace xanim::anim::xfile
