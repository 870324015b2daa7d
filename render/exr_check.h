// SPDX-License-Identifier: MIT
//
// Is a frame's EXR on disk whole, and is it this job's? The one answer for every place that
// trusts frames already on disk instead of rendering them: a resumed render (`--skip-existing`,
// scenes/pipeline), an assembly and a farm's status (scenes/farm). A library of its own (base
// and OpenEXR only, no Embree), so that the farm can use it without linking the renderer.
//
// The renderer writes every EXR under a hidden temporary name and renames it into place
// (image_io.h), so a file under a final name is whole unless something damaged it afterwards (a
// copy cut short, a full disk, a bad node) — or it is another job's frame under the same name
// (a render with other settings into the same folder). Both must be rendered again, never kept.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace xanim::render {

// A metadata value: string, 64-bit float or 32-bit int (EXR attribute types string, double,
// int). The frames' attributes (ExrOptions::metadata, image_io.h) use the same types.
using MetadataValue = std::variant<std::string, double, int>;
using Metadata = std::vector<std::pair<std::string, MetadataValue>>;

enum class ExrCheckDepth {
  // Header, offset table and the (compressed, not decoded) blocks of the first and the last
  // scan line: finds a file cut short (the usual damage) in a fraction of a millisecond for a
  // frame of any size. What a resume uses.
  structure,
  // Every scan line of every channel (finds corrupt compressed data in the middle too), read in
  // bands of 32 lines so that a 4K frame with many channels needs a few MB. What `farm status`
  // and `xanim assemble` use.
  full,
};

// One attribute a frame of a job must carry. `value` unset: the attribute must be absent (a
// job without a scene file reads no frame that names one). With `is_path`, a string value that
// differs still matches when both name the same existing file (the same model given as
// "m.x" and "./m.x").
struct ExpectedAttribute {
  std::string name;
  std::optional<MetadataValue> value;
  bool is_path = false;
  friend bool operator==(const ExpectedAttribute&, const ExpectedAttribute&) = default;
};

// What a job's frames carry: the size of the data window and attributes compared exactly
// (doubles bit for bit: every frame of a job computes them the same way).
struct ExrIdentity {
  int width = 0;
  int height = 0;
  std::vector<ExpectedAttribute> attributes;
  friend bool operator==(const ExrIdentity&, const ExrIdentity&) = default;
};

enum class ExrFileState {
  complete,   // whole, and (with an identity) this job's
  missing,    // no file under the name
  damaged,    // not a whole EXR: truncated, corrupt, not an EXR, a folder
  other_job,  // a whole EXR that differs from the identity in size or an attribute
};

struct ExrFileCheck {
  ExrFileState state = ExrFileState::missing;
  // For damaged: why ("not a regular file", OpenEXR's message). For other_job: the first
  // difference, "xanim:spp is 4 there, 16 in this job", "it is 64x48, this job's frames are
  // 32x24", "it has no xanim:set, this job's is \"Walk\"". Empty otherwise.
  std::string problem;
};

// Checks the file at `path`. `identity` null: complete means whole. Never throws.
ExrFileCheck check_exr_file(const std::string& path, ExrCheckDepth depth,
                            const ExrIdentity* identity = nullptr);

// "complete", "missing", "damaged", "another job's".
const char* to_string(ExrFileState state);

}  // namespace xanim::render
