// SPDX-License-Identifier: MIT
//
// Template declarations: the standard templates built in, and those a file declares.
#pragma once

#include "anim/xfile/raw.h"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace xanim::anim::xfile {

enum class Primitive : std::uint8_t {
  word,
  dword,
  float_,
  double_,
  char_,
  uchar,
  sword,
  sdword,
  string,  // STRING / LPSTR
  cstring,
  unicode,
  template_,  // a member whose type is another template
};

inline constexpr std::size_t kNoMember = static_cast<std::size_t>(-1);

// One `[dim]` of an array member: a literal, or the value of an earlier integer member.
struct Dimension {
  std::uint32_t value = 0;
  std::size_t member = kNoMember;
};

struct Template;

struct Member {
  Primitive type = Primitive::dword;
  const Template* type_template = nullptr;  // for Primitive::template_
  std::string type_name;                    // as declared
  std::string name;                         // may be empty
  std::vector<Dimension> dims;              // empty: a scalar member
};

enum class Openness { closed, open, restricted };

struct Restriction {
  std::string name;
  std::optional<Guid> guid;
};

struct Template {
  std::string name;
  std::optional<Guid> guid;
  std::vector<Member> members;
  Openness openness = Openness::closed;
  std::vector<Restriction> restrictions;
  bool builtin = false;
  // Member types nest at most this deep (bounded so that reading never recurses without limit).
  std::size_t nesting = 1;
  // A lower bound on the values one instance holds (each value takes input bytes): bounds
  // element counts against the remaining input before anything is allocated.
  std::uint64_t min_values = 0;
};

// Structural signature used to compare a file's declaration with a standard one.
std::string signature(const Template& t);

// Templates by name (case-insensitive, as Wine/D3DX match them). Pointers stay valid for the
// registry's life (storage is a deque).
class TemplateRegistry {
 public:
  TemplateRegistry() = default;
  // A copy starts with the same templates, shared: the original's must outlive it (the standard
  // registry is static).
  TemplateRegistry(const TemplateRegistry& other) : by_name_(other.by_name_) {}
  TemplateRegistry& operator=(const TemplateRegistry&) = delete;
  TemplateRegistry(TemplateRegistry&&) = default;
  TemplateRegistry& operator=(TemplateRegistry&&) = default;

  const Template* find(std::string_view name) const;
  const Template* find(const Guid& guid) const;
  // Adds or replaces a template and returns the stored copy.
  const Template* add(Template t);
  std::size_t size() const { return by_name_.size(); }

 private:
  std::deque<Template> storage_;
  std::vector<const Template*> by_name_;
};

// Computes `nesting` and `min_values` of a template whose member types are resolved.
void finish_template(Template& t);

// The standard templates as X text (Microsoft's definitions), parsed into the built-in registry.
std::string_view standard_template_text();

// Standard templates whose layout the loader relies on: a file's declaration of one never
// replaces the built-in (a differing one is reported). Others (Header, Boolean, …) may be
// redeclared by a file.
bool is_fixed_standard_template(std::string_view name);

bool iequals(std::string_view a, std::string_view b);

}  // namespace xanim::anim::xfile
