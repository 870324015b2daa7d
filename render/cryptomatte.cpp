// SPDX-License-Identifier: MIT
#include "render/cryptomatte.h"

#include "base/json_text.h"
#include "base/output_file.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <exception>
#include <filesystem>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

namespace xanim::render {
namespace fs = std::filesystem;
namespace {

uint32_t rotate_left(uint32_t x, int r) {
  return (x << r) | (x >> (32 - r));
}

// MurmurHash3's per-block scramble of a 32-bit key chunk.
uint32_t scramble(uint32_t k) {
  k *= 0xcc9e2d51u;
  k = rotate_left(k, 15);
  return k * 0x1b873593u;
}

// The finaliser: forces every input bit to affect every output bit.
uint32_t final_mix(uint32_t h) {
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

uint32_t byte_at(std::string_view s, std::size_t i) {
  return static_cast<uint32_t>(static_cast<unsigned char>(s[i]));
}

// Length of the well-formed UTF-8 prefix of s[i..] that starts a sequence, per Unicode 15.0
// Table 3-7; 0 when s[i] cannot start one. `complete` tells whether the whole sequence is
// there (else the returned length is the maximal subpart, replaced by one U+FFFD).
std::size_t utf8_sequence(std::string_view s, std::size_t i, bool& complete) {
  const uint32_t b0 = byte_at(s, i);
  complete = true;
  if (b0 < 0x80) return 1;
  std::size_t length = 0;
  uint32_t lo = 0x80, hi = 0xbf;  // the allowed range of the second byte
  if (b0 >= 0xc2 && b0 <= 0xdf) {
    length = 2;
  } else if (b0 >= 0xe0 && b0 <= 0xef) {
    length = 3;
    if (b0 == 0xe0) lo = 0xa0;  // no overlong 3-byte forms
    if (b0 == 0xed) hi = 0x9f;  // no surrogates
  } else if (b0 >= 0xf0 && b0 <= 0xf4) {
    length = 4;
    if (b0 == 0xf0) lo = 0x90;  // no overlong 4-byte forms
    if (b0 == 0xf4) hi = 0x8f;  // nothing above U+10FFFF
  } else {
    complete = false;  // 80..C1 (continuation or overlong lead) and F5..FF never start one
    return 0;
  }
  std::size_t n = 1;
  for (; n < length && i + n < s.size(); ++n) {
    const uint32_t b = byte_at(s, i + n);
    const uint32_t first = n == 1 ? lo : 0x80u, last = n == 1 ? hi : 0xbfu;
    if (b < first || b > last) break;
  }
  complete = n == length;
  return n;
}

void append_json_string(std::string& out, std::string_view s) {
  out += xanim::json_string(s);
}

// Rank order: more weight first, then lower id bits, so equal coverages never depend on the
// order the ids were met in.
template <class E>
bool ranks_before(const E& a, const E& b) {
  if (a.weight != b.weight) return a.weight > b.weight;
  return a.id_bits < b.id_bits;
}

}  // namespace

uint32_t murmur_hash3_x86_32(std::string_view bytes, uint32_t seed) {
  const std::size_t n = bytes.size();
  const std::size_t blocks = n / 4;
  uint32_t h = seed;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t i = 4 * b;
    // Assembled byte by byte: the specification's hashes are those of a little-endian read.
    const uint32_t k = byte_at(bytes, i) | byte_at(bytes, i + 1) << 8 |
                       byte_at(bytes, i + 2) << 16 | byte_at(bytes, i + 3) << 24;
    h ^= scramble(k);
    h = rotate_left(h, 13);
    h = h * 5u + 0xe6546b64u;
  }
  uint32_t tail = 0;
  const std::size_t t = 4 * blocks;
  switch (n & 3) {
    case 3:
      tail ^= byte_at(bytes, t + 2) << 16;
      [[fallthrough]];
    case 2:
      tail ^= byte_at(bytes, t + 1) << 8;
      [[fallthrough]];
    case 1:
      tail ^= byte_at(bytes, t);
      h ^= scramble(tail);
  }
  // The algorithm mixes in the length modulo 2^32 (its reference takes an int length).
  h ^= static_cast<uint32_t>(n);
  return final_mix(h);
}

std::string to_valid_utf8(std::string_view bytes) {
  std::string out;
  out.reserve(bytes.size());
  std::size_t i = 0;
  while (i < bytes.size()) {
    bool complete = false;
    const std::size_t n = utf8_sequence(bytes, i, complete);
    if (complete) {
      out.append(bytes.substr(i, n));
    } else {
      out += "\xef\xbf\xbd";
    }
    i += std::max<std::size_t>(n, 1);
  }
  return out;
}

uint32_t cryptomatte_id_bits(uint32_t hash) {
  const uint32_t exponent = (hash >> 23) & 0xffu;
  if (exponent == 0 || exponent == 0xff) hash ^= 1u << 23;
  return hash;
}

float cryptomatte_id_from_bits(uint32_t id_bits) {
  float f;
  std::memcpy(&f, &id_bits, sizeof f);
  return f;
}

uint32_t cryptomatte_bits_from_id(float id) {
  uint32_t bits;
  std::memcpy(&bits, &id, sizeof bits);
  return bits;
}

uint32_t cryptomatte_name_id_bits(std::string_view name) {
  return cryptomatte_id_bits(murmur_hash3_x86_32(to_valid_utf8(name)));
}

std::string cryptomatte_hex(uint32_t bits) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out(8, '0');
  for (int d = 7; d >= 0; --d, bits >>= 4) out[static_cast<std::size_t>(d)] = kHex[bits & 15u];
  return out;
}

Expected<std::vector<std::string>> frame_paths(std::span<const std::size_t> parents,
                                               std::span<const std::string_view> names) {
  const std::size_t n = parents.size();
  if (names.size() != n) {
    return unexpected("frame paths: " + std::to_string(n) + " parent indices but " +
                      std::to_string(names.size()) + " names");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (parents[i] != kNoParent && parents[i] >= n) {
      return unexpected("frame paths: frame " + std::to_string(i) + " has parent " +
                        std::to_string(parents[i]) + ", outside the " + std::to_string(n) +
                        " frames");
    }
  }
  // Any storage order: walk up from each frame to the nearest ancestor whose path is known,
  // then fill the chain top-down. A walk that meets its own chain is a cycle.
  enum State : uint8_t { unseen, on_chain, done };
  std::vector<State> state(n, unseen);
  std::vector<std::string> paths(n);
  std::vector<std::size_t> chain;
  for (std::size_t start = 0; start < n; ++start) {
    chain.clear();
    std::size_t f = start;
    while (f != kNoParent && state[f] == unseen) {
      state[f] = on_chain;
      chain.push_back(f);
      f = parents[f];
    }
    if (f != kNoParent && state[f] == on_chain) {
      return unexpected("frame paths: frame " + std::to_string(f) +
                        " is its own ancestor (the parent indices form a cycle)");
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const std::size_t parent = parents[*it];
      std::string& path = paths[*it];
      if (parent != kNoParent) {
        path = paths[parent];
        path += '/';
      }
      path.append(names[*it]);
      state[*it] = done;
    }
  }
  return paths;
}

Expected<CryptomatteLayer> CryptomatteLayer::create(std::string_view type_name) {
  const std::string shown(to_valid_utf8(type_name));
  if (type_name.empty()) return unexpected("cryptomatte: the layer name is empty");
  // OpenEXR channel names hold at most 255 bytes, and "<type>00.R" adds 4.
  if (type_name.size() > 251) {
    return unexpected("cryptomatte: layer name \"" + shown.substr(0, 32) +
                      "...\" is longer than 251 bytes");
  }
  if (shown != type_name) {
    return unexpected("cryptomatte: layer name \"" + shown + "\" is not valid UTF-8");
  }
  for (const char c : type_name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      return unexpected("cryptomatte: layer name \"" + shown + "\" contains a control character");
    }
    if (c == '.') {
      return unexpected("cryptomatte: layer name \"" + shown +
                        "\" contains '.', which EXR readers take for a layer separator");
    }
  }
  if (type_name.back() >= '0' && type_name.back() <= '9') {
    return unexpected("cryptomatte: layer name \"" + shown +
                      "\" ends in a digit, which decoders would take for a rank number");
  }
  return CryptomatteLayer(std::string(type_name));
}

uint32_t CryptomatteLayer::add(std::string_view name) {
  std::string valid = to_valid_utf8(name);
  const auto found = names_.find(valid);
  if (found != names_.end()) return found->second;
  const uint32_t bits = cryptomatte_id_bits(murmur_hash3_x86_32(valid));
  const auto [owner, inserted] = name_of_id_.emplace(bits, valid);
  if (!inserted) collisions_.push_back({owner->second, valid, bits});
  names_.emplace(std::move(valid), bits);
  return bits;
}

std::string CryptomatteLayer::key() const {
  // The raw hash, not the float-converted bits: Arnold and Blender key on it. The two differ
  // only for exponent fields 0 and 255, which "CryptoObject" does not have.
  return cryptomatte_hex(murmur_hash3_x86_32(type_name_)).substr(0, 7);
}

std::string CryptomatteLayer::manifest_json() const {
  std::string out = "{";
  for (const auto& [name, bits] : names_) {
    if (out.size() > 1) out += ',';
    append_json_string(out, name);
    out += ":\"";
    out += cryptomatte_hex(bits);
    out += '"';
  }
  out += '}';
  return out;
}

std::vector<std::pair<std::string, std::string>> CryptomatteLayer::metadata() const {
  const std::string prefix = "cryptomatte/" + key() + "/";
  return {{prefix + "name", type_name_},
          {prefix + "hash", "MurmurHash3_32"},
          {prefix + "conversion", "uint32_to_float32"},
          {prefix + "manifest", manifest_json()}};
}

std::vector<std::string> CryptomatteLayer::channel_names() const {
  static constexpr char kComponents[] = "RGBA";
  std::vector<std::string> out;
  out.reserve(kCryptomatteChannels);
  for (int layer = 0; layer < kCryptomatteExrLayers; ++layer) {
    for (int c = 0; c < 4; ++c) {
      std::string name = type_name_;
      name += static_cast<char>('0' + layer / 10);
      name += static_cast<char>('0' + layer % 10);
      name += '.';
      name += kComponents[c];
      out.push_back(std::move(name));
    }
  }
  return out;
}

void CryptomatteImage::resize(int new_width, int new_height) {
  assert(new_width >= 0 && new_height >= 0);
  width = new_width;
  height = new_height;
  pixels.assign(static_cast<std::size_t>(new_width) * static_cast<std::size_t>(new_height),
                CryptomattePixel{});
}

int cryptomatte_ids_per_pixel(int spp) {
  assert(spp >= 1);
  return std::min(spp, kMaxCryptomatteIdsPerPixel);
}

CryptomatteAccumulator::CryptomatteAccumulator(int max_pixels, int ids_per_pixel)
    : max_pixels_(max_pixels), ids_per_pixel_(ids_per_pixel) {
  assert(max_pixels >= 1 && max_pixels <= (1 << 20));
  assert(ids_per_pixel >= 1 && ids_per_pixel <= kMaxCryptomatteIdsPerPixel);
  entries_.resize(static_cast<std::size_t>(max_pixels) * static_cast<std::size_t>(ids_per_pixel));
  counts_.assign(static_cast<std::size_t>(max_pixels), 0);
  dropped_.assign(static_cast<std::size_t>(max_pixels), 0.0f);
}

void CryptomatteAccumulator::clear(int pixels) {
  assert(pixels >= 0 && pixels <= max_pixels_);
  // Only the counts and the dropped weights: entries past a pixel's count are never read.
  std::fill_n(counts_.begin(), pixels, uint8_t{0});
  std::fill_n(dropped_.begin(), pixels, 0.0f);
}

void CryptomatteAccumulator::add_new(int pixel, Entry* entries, uint32_t id_bits, float weight) {
  uint8_t& count = counts_[pixel];
  if (count < ids_per_pixel_) {
    entries[count] = {id_bits, weight};
    ++count;
    return;
  }
  // Full: whichever of the newcomer and the entry that ranks last ranks lower leaves. A
  // deterministic rule (a function of this pixel's add() sequence) rather than an exact one:
  // exactness would need unbounded storage per pixel.
  int last = 0;
  for (int k = 1; k < count; ++k) {
    if (ranks_before(entries[last], entries[k])) last = k;
  }
  const Entry newcomer{id_bits, weight};
  if (ranks_before(newcomer, entries[last])) {
    dropped_[pixel] += entries[last].weight;
    entries[last] = newcomer;
  } else {
    dropped_[pixel] += weight;
  }
}

CryptomattePixel CryptomatteAccumulator::resolve(int pixel, float inv_total_weight) const {
  assert(pixel >= 0 && pixel < max_pixels_);
  assert(inv_total_weight > 0.0f);
  const Entry* entries = &entries_[static_cast<std::size_t>(pixel) * ids_per_pixel_];
  const int count = counts_[pixel];
  // Selection of the top ranks into a fixed array: no allocation, and count is small.
  std::array<Entry, kCryptomatteRanks> top{};
  int kept = 0;
  for (int k = 0; k < count; ++k) {
    const Entry& e = entries[k];
    if (kept == kCryptomatteRanks && !ranks_before(e, top[kept - 1])) continue;
    int at = kept < kCryptomatteRanks ? kept++ : kCryptomatteRanks - 1;
    while (at > 0 && ranks_before(e, top[at - 1])) {
      top[at] = top[at - 1];
      --at;
    }
    top[at] = e;
  }
  CryptomattePixel out;
  for (int r = 0; r < kept; ++r) {
    out.ranks[r].id = cryptomatte_id_from_bits(top[r].id_bits);
    out.ranks[r].coverage = top[r].weight * inv_total_weight;
  }
  return out;
}

std::vector<CryptomatteExrChannel> cryptomatte_exr_channels(const CryptomatteLayer& layer,
                                                            const CryptomatteImage& image) {
  std::vector<std::string> names = layer.channel_names();
  std::vector<CryptomatteExrChannel> out;
  out.reserve(names.size());
  const float* base = image.pixels.empty() ? nullptr : image.pixels.front().values();
  for (std::size_t k = 0; k < names.size(); ++k) {
    out.push_back({std::move(names[k]), base == nullptr ? nullptr : base + k,
                   sizeof(CryptomattePixel),
                   sizeof(CryptomattePixel) * static_cast<std::size_t>(image.width)});
  }
  return out;
}

Expected<void> write_cryptomatte_exr(const std::string& path, int width, int height,
                                     std::span<const glm::vec4> rgba, const CryptomatteLayer& layer,
                                     const CryptomatteImage& image) {
  const std::string where = "cannot write \"" + path + "\": ";
  if (path.empty()) return unexpected("cryptomatte EXR: the output path is empty");
  if (width < 1 || height < 1) {
    return unexpected(where + "image size " + std::to_string(width) + "x" + std::to_string(height) +
                      " has no pixels");
  }
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (rgba.size() != pixels) {
    return unexpected(where + std::to_string(rgba.size()) + " RGBA pixels for a " +
                      std::to_string(width) + "x" + std::to_string(height) + " image");
  }
  if (image.width != width || image.height != height || image.pixels.size() != pixels) {
    return unexpected(where + "the cryptomatte image is " + std::to_string(image.width) + "x" +
                      std::to_string(image.height) + ", the RGBA image " + std::to_string(width) +
                      "x" + std::to_string(height));
  }
  // A hidden temporary beside the target, renamed over it once complete (base/output_file.h).
  Expected<std::string> temporary = temporary_path_for(path);
  if (!temporary) return unexpected(std::move(temporary).error());
  const std::string temp = *temporary;

  std::vector<half> rgba_half(pixels * 4);
  for (std::size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 4; ++c) rgba_half[4 * i + c] = half(rgba[i][c]);
  }
  const std::vector<CryptomatteExrChannel> channels = cryptomatte_exr_channels(layer, image);
  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer frame_buffer;
    static constexpr const char* kRgba[] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c) {
      header.channels().insert(kRgba[c], Imf::Channel(Imf::HALF));
      frame_buffer.insert(kRgba[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(&rgba_half[c]),
                                               4 * sizeof(half), 4 * sizeof(half) * width));
    }
    for (const CryptomatteExrChannel& channel : channels) {
      header.channels().insert(channel.name, Imf::Channel(Imf::FLOAT));
      // OpenEXR's Slice takes a non-const base for reading and writing alike; it only reads
      // here.
      frame_buffer.insert(
          channel.name,
          Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(channel.base)),
                     channel.x_stride, channel.y_stride));
    }
    for (const auto& [key, value] : layer.metadata()) {
      header.insert(key, Imf::StringAttribute(value));
    }
    Imf::OutputFile file(temp.c_str(), header);
    file.setFrameBuffer(frame_buffer);
    file.writePixels(height);
  } catch (const std::exception& e) {
    remove_quietly(temp);
    return unexpected(where + e.what());
  }
  return rename_into_place(temp, path);
}

}  // namespace xanim::render
