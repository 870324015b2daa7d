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
#include <vector>

namespace xanim::anim::xfile {

struct ParseOptions {
  // Deepest nesting of data objects (a top-level object is depth 1) and of braces inside skipped
  // objects. Deeper input fails with an error naming the place.
  std::size_t max_depth = 256;
};

struct ParsedFile {
  std::vector<DataObject> objects;  // top-level objects (and references) in file order
  TemplateRegistry templates;       // standard templates plus the file's declarations
  std::size_t template_declarations = 0;
  std::vector<Warning> warnings;
};

// The built-in registry of standard templates.
const TemplateRegistry& standard_templates();

Expected<ParsedFile> parse(const Source& source, const ParseOptions& options = {});

}  // namespace xanim::anim::xfile
