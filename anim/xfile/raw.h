// SPDX-License-Identifier: MIT
//
// The raw layer: data objects exactly as the file spells them, before any validation of what
// they mean. The parser produces these; the loader turns them into a Model.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace xanim::anim::xfile {

struct Template;

// A GUID in the in-memory layout of the binary encoding: Data1 (u32), Data2, Data3 (u16), Data4.
struct Guid {
  std::uint32_t data1 = 0;
  std::uint16_t data2 = 0;
  std::uint16_t data3 = 0;
  std::array<std::uint8_t, 8> data4{};
  friend bool operator==(const Guid&, const Guid&) = default;
};

// "3D82AB46-62DA-11CF-AB39-0020AF71E433" (upper case, no brackets).
std::string to_string(const Guid& guid);
// Parses the 36-character form (brackets not included); nullopt if malformed.
std::optional<Guid> parse_guid(std::string_view text);

// One data object (`Type [name] { [<guid>] values… children… }`) or a data reference
// (`{ name }`, `{ <guid> }`, `{ name <guid> }`).
struct DataObject {
  bool is_reference = false;
  std::string type;                         // as spelled in the file; empty for a reference
  const Template* type_template = nullptr;  // null for references
  std::string name;                         // may be empty
  std::optional<Guid> guid;                 // instance GUID (object) or referenced GUID (reference)
  std::size_t offset = 0;                   // into Source::data(), for messages

  // Member values in template order, flattened depth-first: every integer and float member as a
  // double (exact for 32-bit integers and for floats), every string member in `strings`.
  std::vector<double> numbers;
  std::vector<std::string> strings;
  std::vector<std::size_t> number_offsets;  // where each of `numbers` starts (for messages)

  std::vector<DataObject> children;  // child objects and references in file order
};

}  // namespace xanim::anim::xfile

namespace xanim::anim::xfile {

// Something the loader tolerated. `kind` groups them for reports; `message` names the file and
// the place where one applies.
enum class WarningKind {
  unknown_template,          // object of an undeclared or non-standard template, not used
  template_mismatch,         // a declaration of a standard template that differs from it
  restriction,               // a child a closed or restricted template does not allow
  syntax,                    // extra values, stray tokens, non-finite numbers read as 0, version
  missing_animation_target,  // an Animation whose frame does not exist (or has no reference)
  duplicate_animation,       // a second Animation for the same frame in one set (dropped)
  missing_channel,           // an animation without S, R or T keys where the frame's matrix has one
  animation_key,             // an AnimationKey or key dropped (bad type or value count)
  ticks_per_second,          // several differing AnimTicksPerSecond values, or an invalid one
  missing_skin_bone,         // SkinWeights naming a frame that does not exist
  mesh,                      // mesh data tolerated (padded material list, ignored DeclData, …)
  material,                  // an unresolved material reference
  ignored_object,            // a standard object in a place where it means nothing
  texture,                   // a material's texture found in none of the folders looked in
  normals,                   // normals in use that are zero or not finite (no direction)
  transparent,               // every material the model's faces use has diffuse alpha 0
  period,                    // one animation sets a set's period well past every other's end
  key_order,                 // keys out of time order in the file (sorted)
  unbound_animation_file,    // an animation file none of whose animations names a model frame
  not_written,               // what a file written from the model lacks (writer.h)
};

std::string_view to_string(WarningKind kind);

// The warnings a user about to render must not miss, shown before all others and never cut from
// a shortened list: a texture not found, a rate defaulted or in doubt, a set whose period one
// animation stretches, an animation file that binds nothing, what a written file lacks, a model
// whose every material is fully transparent.
bool is_important(WarningKind kind);

struct Warning {
  WarningKind kind = WarningKind::syntax;
  std::string message;
};

}  // namespace xanim::anim::xfile
