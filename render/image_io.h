// SPDX-License-Identifier: MIT
// Writing frames: OpenEXR (linear half RGBA + AOVs + metadata), sRGB PNG, animated GIF.
//
// Every writer is atomic with respect to the final file name: data goes to a hidden temporary
// file in the same directory (".<stem>.tmp-<pid>-<n><ext>"), which is renamed over the final
// name only after it was completely written and closed. On any failure the temporary file is
// removed, and an existing file under the final name is left untouched. So a reader never sees
// a partial file under the final name.
//
// Errors name the path and the cause (missing directory, permission, encoder message).
// All functions are thread-safe for distinct paths.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <glm/glm.hpp>

#include "base/expected.h"
#include "render/camera.h"
#include "render/cryptomatte.h"
#include "render/exr_check.h"
#include "render/framebuffer.h"

namespace xanim::render {

// A caller metadata value (MetadataValue, Metadata) is a string, 64-bit float or 32-bit int:
// EXR attribute types string, double, int; defined in exr_check.h, which reads them back to
// decide whether a frame on disk is whole and a given job's (check_exr_file).

// OpenEXR's compressions (OpenEXR 3.1, checked bit for bit by tests/render/image_io_test.cpp):
// none, rle, zips, zip and piz are lossless for every channel; pxr24 rounds FLOAT channels
// (Z, the Cryptomatte layers) to 24 bits and is lossless on half; b44/b44a are lossy on HALF
// channels (colour, normals) only and store FLOAT and UINT channels verbatim; dwaa/dwab
// quantise the HALF and FLOAT channels whose names end in R, G, B or Y (colour and the
// Cryptomatte ids and coverages) and keep the others (A, Z, N.X, ...) lossless.
enum class ExrCompression { none, rle, zips, zip, piz, pxr24, b44, b44a, dwaa, dwab };

// True when `c` stores every 32-bit FLOAT channel bit for bit, whatever its name: what the
// Cryptomatte layers need (an id is a bit pattern, and a rounded id names no object). False for
// pxr24, dwaa and dwab.
bool keeps_float_bits(ExrCompression c);

// "piz" → ExrCompression::piz; nullopt for a name that is not one of the enumerators.
std::optional<ExrCompression> exr_compression_named(std::string_view name);
// The enumerator's name ("piz").
std::string_view exr_compression_name(ExrCompression c);
// The enumerators' names, comma-separated ("none, rle, ..."), for messages.
std::string exr_compression_names();

// The compression front ends use when none is asked for (`--compression auto`): zip for frames
// of up to 640x360 pixels, piz above. Measured on rendered frames (xanim render of tiny.x,
// bench/README.md): PIZ sets up a Huffman table per chunk, which at 160x90 costs about half of
// the frame's own render time; ZIP is cheaper to write up to 640x360 and its files are about
// half PIZ's size there; above, PIZ's write time per pixel is the lower one.
ExrCompression default_exr_compression(int width, int height);

struct ExrOptions {
  // Lossless; front ends pass default_exr_compression(width, height) unless told otherwise.
  ExrCompression compression = ExrCompression::piz;
  // Written as the OpenEXR standard worldToCamera / worldToNDC attributes when set (see
  // camera.h for the spaces; the column-vector matrices are stored in OpenEXR's row-vector
  // convention, i.e. transposed, which is the same 16 floats in memory).
  std::optional<glm::mat4> camera_from_world;
  std::optional<glm::mat4> ndc_from_world;
  // The standard framesPerSecond attribute (a rational, as compositors read it) when set:
  // numerator and denominator, both >= 1.
  std::optional<std::pair<int, int>> frames_per_second;
  // The "software" string attribute; empty to omit.
  std::string software = "xanim";
  // The Cryptomatte layer whose names and ids a frame's `cryptomatte` ranks use: required
  // when the frame has them (its channels and manifest are written), ignored otherwise.
  // Shared, not copied, since every frame of a job has the same one.
  std::shared_ptr<const CryptomatteLayer> cryptomatte;
  // Extra attributes, in order. Keys must be non-empty, unique, and not one of OpenEXR's
  // structural attribute names (channels, compression, dataWindow, displayWindow, lineOrder,
  // pixelAspectRatio, screenWindowCenter, screenWindowWidth, tiles, type, name, version,
  // chunkCount) nor worldToCamera, worldToNDC, software, chromaticities, framesPerSecond,
  // kZMeaningAttribute or anything starting with "cryptomatte/".
  Metadata metadata;
};

// Fills camera_from_world and ndc_from_world for `camera` and an image of width x height.
void set_camera_matrices(ExrOptions& options, const Camera& camera, int width, int height);

// The string attribute that says what Z holds (written with every Z channel).
inline constexpr char kZMeaningAttribute[] = "xanim:Z";
inline constexpr char kZMeaning[] =
    "view-axis depth: distance from the camera along its forward (viewing) axis, i.e. "
    "camera-space z, not the distance along the ray; world units of the scene; +inf where no "
    "object is hit";

// Writes R, G, B, A as half (premultiplied linear; alpha = coverage), plus every AOV the
// framebuffer holds: Z (float, view-axis depth, +inf where empty; described by the
// kZMeaningAttribute string), N.X/N.Y/N.Z (half, world normal), id (uint), spp (float, the
// samples each pixel took: RenderSettings::aov_spp) and the Cryptomatte
// layer (options.cryptomatte: <type>00.R ... <type>02.A as FLOAT and its four
// cryptomatte/<key>/ attributes, name, hash, conversion and manifest). The standard
// chromaticities attribute says the colour is linear Rec.709/sRGB primaries with a D65 white
// (what the renderer's RGB is). No capture date is stamped, so identical frames give identical
// files. Errors: sizes that disagree, bad metadata, Cryptomatte ranks without a layer or with a
// compression that would change their bits (keeps_float_bits), a write failure.
Expected<void> write_exr(const std::string& path, const Framebuffer& frame,
                         const ExrOptions& options = {});

// Reads an EXR's R, G, B and A channels (any pixel type) back into `rgba`, e.g. the frames a
// resumed render skipped. Missing colour channels read as 0, a missing A as 1 (opaque); other
// channels (AOVs) are ignored, so the result has no AOVs. Errors name the file and the cause.
Expected<Framebuffer> read_exr(const std::string& path);

// Writes 8-bit sRGB RGBA with straight (unassociated) alpha, as PNG expects: colour is divided
// by alpha, clamped to [0,1], encoded with the sRGB curve and rounded. The lines of `burn_in`
// (none: the frame as it is) are then drawn into it as an opaque label (render/burn_in.h).
Expected<void> write_png(const std::string& path, const Framebuffer& frame,
                         std::span<const std::string> burn_in = {});

// Converts a frame to 8-bit straight-alpha sRGB RGBA, row-major (what WritePng writes).
std::vector<unsigned char> to_srgb8(const Framebuffer& frame);

// Rounds `frame.rgba` to the half precision write_exr stores (round to nearest even; values
// beyond half's range become +-inf as they do in the file), leaving the AOVs alone. After it,
// the colour equals what read_exr returns for the written file, bit for bit: the preview
// movies are fed rounded frames so that a resumed or farm-assembled preview, built from EXRs
// on disk, is byte-identical to one made while rendering.
void round_to_exr_precision(Framebuffer& frame);

// Runs `write(temporary_path)` and renames the result to `path` if it returned ok, following
// the rules at the top of this file. Exposed for callers that write other formats.
Expected<void> write_atomically(
    const std::string& path,
    const std::function<Expected<void>(const std::string& temporary_path)>& write);

}  // namespace xanim::render
