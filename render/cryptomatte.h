// SPDX-License-Identifier: MIT
// Cryptomatte id mattes, as Psyop's "Cryptomatte Specification" 1.2.0 (cited below as
// "Cryptomatte 1.2.0 <section>") defines them, so that Nuke, Blender, Fusion, Houdini and every
// other Cryptomatte decoder can pull an antialiased matte of any object out of our EXRs by name.
//
// Three parts, used in this order:
//   1. Names → ids. A CryptomatteLayer (the `CryptoObject` layer by default) collects the names
//      that appear in a frame, gives each its 32-bit float id (MurmurHash3_x86_32 of the UTF-8
//      name, seed 0, exponent adjusted so the float is finite and normal) and writes the header
//      metadata: `cryptomatte/<key>/name|hash|conversion|manifest`.
//   2. Per pixel ranking ("Ranking Pixel Filter"). A CryptomatteAccumulator, one per thread,
//      sized for one tile, sums every camera sample's weight per id, then ranks the ids of a
//      pixel by coverage and keeps the first kCryptomatteRanks (6) of them.
//   3. EXR layout. Ranks 2k and 2k+1 go to layer `<type>0k` as R = id, G = coverage (rank 2k),
//      B = id, A = coverage (rank 2k+1), 32-bit FLOAT: the ids are bit patterns that half
//      floats (and lossy compressors) would destroy.
//
// A pixel's ranks depend only on the samples added for it and their order, never on threads,
// tiles or packets, so images stay bit-identical for any thread count (README: deterministic).
//
// Nothing here knows the animation system: names arrive as byte strings and hierarchies as
// parent-index arrays (frame_paths).
#pragma once

#include <array>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "base/expected.h"

namespace xanim::render {

// --- Names to ids (Cryptomatte 1.2.0 "ID Generation") ----------------------------------------

// MurmurHash3_x86_32 (Austin Appleby's SMHasher) of `bytes`. Cryptomatte uses seed 0; other
// seeds exist for the algorithm's own verification test. Reads the bytes little-endian on any
// host, as the specification requires ("Only little-endian values are supported").
uint32_t murmur_hash3_x86_32(std::string_view bytes, uint32_t seed = 0);

// `bytes` with every ill-formed UTF-8 sequence replaced by U+FFFD (EF BF BD), one per maximal
// subpart (Unicode 15.0 §3.9, Table 3-8, the practice W3C/WHATWG decoders follow). Well-formed
// input is returned unchanged. Why: the specification hashes "the bytes of the UTF-8
// encoding" of a name, and decoders re-hash the names they read from the manifest, which is
// JSON and so must be valid UTF-8. A name that is not UTF-8 therefore has to become a UTF-8
// name first, and the manifest must show exactly the string that was hashed: we replace, and
// hash the replaced string. (Two names that differ only in invalid bytes then share an id, as
// equal names do.)
std::string to_valid_utf8(std::string_view bytes);

// The "uint32_to_float32" conversion: the hash's bits with the exponent field moved off 0 and
// 255 (toggling its lowest bit, which is the specification's clamp to [1, 254]), so the id
// is never zero, denormal, infinite or NaN. Why denormals matter here too: the renderer runs
// tiles with flush-to-zero/denormals-are-zero, under which a denormal id would compare equal
// to 0, the "no object" value.
uint32_t cryptomatte_id_bits(uint32_t hash);

// The float a pixel stores for id bits (a bit copy), and back.
float cryptomatte_id_from_bits(uint32_t id_bits);
uint32_t cryptomatte_bits_from_id(float id);

// to_valid_utf8 → murmur_hash3_x86_32 → cryptomatte_id_bits. The empty name is a name like any
// other: hash 0, id bits 0x00800000 (FLT_MIN), distinct from the background's 0.
uint32_t cryptomatte_name_id_bits(std::string_view name);

// Eight lowercase hex digits, most significant first ("%08x"): the manifest's spelling of id
// bits (Cryptomatte 1.2.0 "Manifest").
std::string cryptomatte_hex(uint32_t bits);

// --- Names from a frame hierarchy -----------------------------------------------------------

// The parent of a root in frame_paths (equal to anim::kNoFrame, but render/ never includes
// anim/).
inline constexpr std::size_t kNoParent = std::numeric_limits<std::size_t>::max();

// The full path of every frame: the names from the root down joined by '/', e.g.
// "Root/Arm/Hand" (issue 8: a mesh's Cryptomatte name is the full path of the frame that owns
// it). `parents[i]` is frame i's parent index or kNoParent; any storage order. Names are taken
// as bytes (to_valid_utf8 happens when a path is added to a layer). An unnamed frame gives an
// empty component ("Root//Hand", or "" for an unnamed root); '/' inside a name is not escaped.
// So paths, like names, can coincide (duplicate sibling names, unnamed siblings); the
// specification combines the mattes of equal strings, "an expected and desired behavior".
// Errors: sizes differ, a parent index out of range, a frame that is its own ancestor.
Expected<std::vector<std::string>> frame_paths(std::span<const std::size_t> parents,
                                               std::span<const std::string_view> names);

// --- The layer: names, ids, metadata ---------------------------------------------------------

inline constexpr char kCryptoObjectLayer[] = "CryptoObject";
// Ranks per pixel ("levels"): the specification's suggested default, 3 RGBA layers 00..02.
inline constexpr int kCryptomatteRanks = 6;
inline constexpr int kCryptomatteExrLayers = kCryptomatteRanks / 2;
inline constexpr int kCryptomatteChannels = kCryptomatteRanks * 2;

// Two distinct names with the same id bits (a MurmurHash3 collision). Their mattes merge;
// callers should warn.
struct CryptomatteCollision {
  std::string first;   // added first
  std::string second;  // added later, same id
  uint32_t id_bits = 0;
};

// One Cryptomatte type ("typename" in the specification) and its manifest.
class CryptomatteLayer {
 public:
  // `type_name` must be non-empty valid UTF-8 without '.', control characters or a trailing
  // digit: it is the channel prefix (`<type>00.R`), and decoders find the layer by stripping
  // the two rank digits and splitting at '.'.
  static Expected<CryptomatteLayer> create(std::string_view type_name = kCryptoObjectLayer);

  // Adds `name` (any bytes; see to_valid_utf8) and returns its id bits. Adding a name again
  // returns the same bits and changes nothing.
  uint32_t add(std::string_view name);

  const std::string& type_name() const { return type_name_; }
  std::size_t size() const { return names_.size(); }
  // The metadata key: the first 7 hex digits of MurmurHash3_x86_32(type name), the method
  // Cryptomatte 1.2.0 "Metadata" suggests and Arnold and Blender use ("CryptoObject" →
  // "3ae39a5").
  std::string key() const;
  // {"name":"hex",...}: every added name (after to_valid_utf8) with its id bits' hex, sorted
  // by name bytes, no spaces; '"', '\' and control characters escaped, '/' and non-ASCII
  // written as they are. Valid JSON and valid UTF-8.
  std::string manifest_json() const;
  // The four attributes, in this order: cryptomatte/<key>/name = type name,
  // .../hash = "MurmurHash3_32", .../conversion = "uint32_to_float32", .../manifest.
  // Every key is 30 characters or fewer (Cryptomatte 1.1.0 picked 7-digit keys so that
  // "cryptomatte/<key>/manif_file" fits the old 31-character EXR attribute name limit).
  std::vector<std::pair<std::string, std::string>> metadata() const;
  // `<type>00.R`, `<type>00.G`, `<type>00.B`, `<type>00.A`, `<type>01.R`, ... `<type>02.A`:
  // channel k holds CryptomattePixel::values()[k].
  std::vector<std::string> channel_names() const;
  const std::vector<CryptomatteCollision>& collisions() const { return collisions_; }

 private:
  explicit CryptomatteLayer(std::string type_name) : type_name_(std::move(type_name)) {}

  std::string type_name_;
  std::map<std::string, uint32_t> names_;  // sorted: the manifest's order
  std::unordered_map<uint32_t, std::string> name_of_id_;
  std::vector<CryptomatteCollision> collisions_;
};

// --- Per pixel ranks (Cryptomatte 1.2.0 "Ranking Pixel Filter") ------------------------------

// One rank: a float id and the fraction of the pixel it covers, in [0, 1] (up to rounding). {0, 0}
// is "no object" (Cryptomatte 1.2.0 "Hash": no object records zero).
struct CryptomatteRank {
  float id = 0.0f;
  float coverage = 0.0f;
};

// A pixel's ranks, highest coverage first (ties: lower id bits first); unused ranks {0, 0}.
// Laid out as the EXR channels are: values()[2r] = id of rank r, values()[2r + 1] = its
// coverage.
struct CryptomattePixel {
  std::array<CryptomatteRank, kCryptomatteRanks> ranks{};

  const float* values() const { return &ranks[0].id; }
};
static_assert(sizeof(CryptomatteRank) == 2 * sizeof(float));
static_assert(sizeof(CryptomattePixel) == kCryptomatteChannels * sizeof(float));

// The ranks of a whole frame, row-major from the top-left (index y * width + x), like
// Framebuffer.
struct CryptomatteImage {
  int width = 0;
  int height = 0;
  std::vector<CryptomattePixel> pixels;

  // width, height >= 0; every pixel becomes {0, 0} x 6.
  void resize(int new_width, int new_height);
};

// Most distinct ids one pixel tracks exactly (CryptomatteAccumulator's `ids_per_pixel`).
inline constexpr int kMaxCryptomatteIdsPerPixel = 64;

// The `ids_per_pixel` that keeps a render of `spp` (>= 1) samples per pixel exact when each
// sample hits at most one object (the renderer's stochastic transparency ends every camera
// ray on one surface): min(spp, kMaxCryptomatteIdsPerPixel).
int cryptomatte_ids_per_pixel(int spp);

// Per-tile scratch for the ranking filter: a fixed-capacity (id, weight) list per pixel, so
// the hot path never allocates. Make one per worker thread, sized for the largest tile, and
// reuse it for every tile:
//
//   accumulator.clear(tile_pixels);                 // before the tile's first sample
//   for each sample s, for each pixel i of the tile:
//     accumulator.add(i, id_bits_of_hit, weight);   // only for samples that hit an object
//   image.pixels[o] = accumulator.resolve(i, 1.0f / total_weight);   // after the last
//
// `weight` is the sample's filter weight times how much the hit object shows in it: 1 for
// an opaque box-filtered hit (total_weight = spp, as the colour sum is scaled by 1/spp), the
// layer's alpha contribution when a sample sees several surfaces through transparency.
// Background and non-objects (the ground) add nothing, so their share of the pixel is simply
// missing from the coverages, which then sum to the objects' alpha.
//
// Exact while a pixel sees at most `ids_per_pixel` distinct ids. Beyond that, the entry that
// would rank last (least weight, then highest id bits) gives way to a new id of more weight,
// and the weight that leaves is counted in dropped_weight(). Deterministic: the result is a
// function of the sequence of add() calls for that pixel; add a pixel's samples in sample
// order (float sums depend on order).
class CryptomatteAccumulator {
 public:
  // max_pixels in [1, 1 << 20] (a 32 x 32 tile needs 1024); ids_per_pixel in
  // [1, kMaxCryptomatteIdsPerPixel]. Allocates max_pixels * ids_per_pixel * 8 bytes once.
  CryptomatteAccumulator(int max_pixels, int ids_per_pixel);

  // Empties pixels [0, pixels), pixels <= max_pixels().
  void clear(int pixels);
  // Adds `weight` (finite, >= 0; 0 is ignored) to `id_bits` (cryptomatte_id_bits output,
  // never 0) in `pixel`.
  void add(int pixel, uint32_t id_bits, float weight) {
    assert(pixel >= 0 && pixel < max_pixels_ && "pixel outside the accumulator");
    assert(id_bits != 0 && "id 0 is the background");
    assert(weight >= 0.0f && weight <= std::numeric_limits<float>::max() && "bad weight");
    if (weight == 0.0f) return;
    Entry* entries = &entries_[static_cast<std::size_t>(pixel) * ids_per_pixel_];
    const int count = counts_[pixel];
    // The common case, an edge pixel with one or two ids, ends in this loop.
    for (int k = 0; k < count; ++k) {
      if (entries[k].id_bits == id_bits) {
        entries[k].weight += weight;
        return;
      }
    }
    add_new(pixel, entries, id_bits, weight);
  }
  // The pixel's ranks with coverage = weight * inv_total_weight (inv_total_weight > 0).
  CryptomattePixel resolve(int pixel, float inv_total_weight) const;
  // Weight evicted from `pixel` because it had more than ids_per_pixel distinct ids.
  float dropped_weight(int pixel) const { return dropped_[pixel]; }
  // Distinct ids currently held for `pixel`.
  int id_count(int pixel) const { return counts_[pixel]; }

  int max_pixels() const { return max_pixels_; }
  int ids_per_pixel() const { return ids_per_pixel_; }

 private:
  struct Entry {
    uint32_t id_bits;
    float weight;
  };
  void add_new(int pixel, Entry* entries, uint32_t id_bits, float weight);

  int max_pixels_;
  int ids_per_pixel_;
  std::vector<Entry> entries_;  // max_pixels_ x ids_per_pixel_
  std::vector<uint8_t> counts_;
  std::vector<float> dropped_;
};

// --- EXR output -------------------------------------------------------------------------------

// One 32-bit FLOAT EXR channel of a CryptomatteImage, in the form OpenEXR's Slice takes:
// the value of pixel (x, y) is at (const char*)base + x * x_stride + y * y_stride.
struct CryptomatteExrChannel {
  std::string name;  // e.g. "CryptoObject01.B"
  const float* base = nullptr;
  std::size_t x_stride = 0;  // bytes
  std::size_t y_stride = 0;  // bytes
};

// The 12 channels of `image` named as layer.channel_names(). `image` must outlive their use.
// This and layer.metadata() are what an EXR writer adds to its header and frame buffer; the
// writer must use lossless compression: DWAA/DWAB quantise FLOAT channels whose names end in
// R, G or B (OpenEXR's default DWA channel rules) and would corrupt the ids.
std::vector<CryptomatteExrChannel> cryptomatte_exr_channels(const CryptomatteLayer& layer,
                                                            const CryptomatteImage& image);

// Writes an OpenEXR file of R, G, B, A (half, premultiplied, row-major `rgba` of width x
// height) plus the layer's 12 FLOAT channels of `image` and its metadata, ZIP compressed
// (lossless). The file appears under `path` only once complete (written to a temporary next
// to it, then renamed). Errors: sizes that disagree or are zero, a missing directory, a
// write failure; each names the path.
Expected<void> write_cryptomatte_exr(const std::string& path, int width, int height,
                                     std::span<const glm::vec4> rgba, const CryptomatteLayer& layer,
                                     const CryptomatteImage& image);

}  // namespace xanim::render
