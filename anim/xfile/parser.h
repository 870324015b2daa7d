// SPDX-License-Identifier: MIT
//
// The generic .X parser: template declarations and data objects → the raw layer (raw.h).
//
// Data objects are read member by member as their template says, so counts in the data drive the
// reading and separators never carry structure. Objects of standard templates, and of templates
// the file declares, are kept; objects of templates nobody declared are skipped by brace matching
// (a warning per type name). Nothing is interpreted here: see loader.h.
#pragma once

#include "anim/xfile/raw.h"
#include "anim/xfile/source.h"
#include "anim/xfile/templates.h"
#include "base/expected.h"

#include <cstddef>
#include <string>
#include <vector>

namespace xanim::anim::xfile {

struct ParseOptions {
  // Deepest nesting of data objects (a top-level object is depth 1) and of braces inside skipped
  // objects. Deeper input fails with an error naming the place.
  std::size_t max_depth = 256;
};

// An object of a template nobody declared, skipped by brace matching: its layout is unknown, so
// nothing of it is kept (the loader lists it in Model::not_kept).
struct SkippedObject {
  std::string type;
  std::string name;
  std::size_t offset = 0;  // into Source::data()
  std::string parent;      // the object it was inside ("Material 'Wood'"); "" at the top level
  bool in_animation_set = false;  // inside an AnimationSet (at any depth)
};

struct ParsedFile {
  std::vector<DataObject> objects;  // top-level objects (and references) in file order
  TemplateRegistry templates;       // standard templates plus the file's declarations
  std::size_t template_declarations = 0;
  std::vector<Warning> warnings;
  std::vector<SkippedObject> skipped;  // in file order
};

// The built-in registry of standard templates.
const TemplateRegistry& standard_templates();

Expected<ParsedFile> parse(const Source& source, const ParseOptions& options = {});

}  // namespace xanim::anim::xfile
