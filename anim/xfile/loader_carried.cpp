// SPDX-License-Identifier: MIT
//
// Objects the loader does not interpret, kept as .X text for the writer (model.h, CarriedObject),
// and what it keeps nowhere (Model::not_kept). The text is made from the object's template and
// its flattened values the way the parser read them (parser.cpp, read_instance), so binary and
// compressed files are carried as well as text ones.
#define XANIM_XFILE_INTERNAL  // anim/xfile/internal/ is private to anim/xfile/
#include <algorithm>

#include "anim/xfile/internal/loader_builder.h"
#include "anim/xfile/internal/text_form.h"

namespace xanim::anim::xfile::internal {

namespace {

std::string_view primitive_name(Primitive p) {
  switch (p) {
    case Primitive::word:
      return "WORD";
    case Primitive::dword:
      return "DWORD";
    case Primitive::float_:
      return "FLOAT";
    case Primitive::double_:
      return "DOUBLE";
    case Primitive::char_:
      return "CHAR";
    case Primitive::uchar:
      return "UCHAR";
    case Primitive::sword:
      return "SWORD";
    case Primitive::sdword:
      return "SDWORD";
    case Primitive::string:
      return "STRING";
    case Primitive::cstring:
      return "CSTRING";
    case Primitive::unicode:
      return "UNICODE";
    case Primitive::template_:
      break;
  }
  return "";
}

bool is_string(Primitive p) {
  return p == Primitive::string || p == Primitive::cstring || p == Primitive::unicode;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// A file's own declaration, written back as the file could have spelled it.
std::string declaration_text(const Template& t) {
  std::string out = "template " + t.name + " {\n";
  if (t.guid) out += " <" + to_string(*t.guid) + ">\n";
  for (const Member& m : t.members) {
    const std::string type = m.type == Primitive::template_ && m.type_template
                                 ? m.type_template->name
                                 : std::string(primitive_name(m.type));
    out += m.dims.empty() ? " " : " array ";
    out += type;
    if (!m.name.empty()) out += " " + m.name;
    for (const Dimension& d : m.dims) {
      out += "[";
      out += d.member != kNoMember ? t.members[d.member].name : std::to_string(d.value);
      out += "]";
    }
    out += ";\n";
  }
  if (t.openness == Openness::open) {
    out += " [...]\n";
  } else if (t.openness == Openness::restricted) {
    out += " [";
    for (std::size_t i = 0; i < t.restrictions.size(); ++i) {
      const Restriction& r = t.restrictions[i];
      out += i ? ", " : "";
      out += r.name;
      if (r.guid) out += (r.name.empty() ? "<" : " <") + to_string(*r.guid) + ">";
    }
    out += "]\n";
  }
  out += "}\n";
  return out;
}

}  // namespace

void Builder::not_kept(std::size_t offset, const std::string& what, bool in_animation_set) {
  if (model_.not_kept.size() >= 2000) return;
  model_.not_kept.push_back(
      {src_.display_name() + ":" + src_.describe(offset) + ": " + what, in_animation_set});
}

void Builder::need_template(const Template& t) {
  const std::string key = lower(t.name);
  if (declared_.contains(key)) return;
  declared_.insert(key);
  // Member types first: a reader that checks declarations needs them before their use.
  for (const Member& m : t.members) {
    if (m.type == Primitive::template_ && m.type_template) need_template(*m.type_template);
  }
  std::string text = t.builtin ? std::string(standard_declaration(t.name)) : declaration_text(t);
  if (text.empty()) text = declaration_text(t);
  model_.carried_templates.push_back({t.name, std::move(text)});
}

bool Builder::instance_text(const Template& t, const DataObject& o, ValueCursor& at,
                            std::string& out, std::string& why) {
  std::vector<double> scalars(t.members.size(), 0.0);
  auto value = [&](Primitive p, double* scalar) {
    if (is_string(p)) {
      if (at.string >= o.strings.size()) {
        why = "fewer strings than its template holds";
        return false;
      }
      if (!append_quoted(out, o.strings[at.string++])) {
        why = "a string holds '\"', which .X text cannot";
        return false;
      }
      return true;
    }
    if (at.number >= o.numbers.size()) {
      why = "fewer values than its template holds";
      return false;
    }
    const double v = o.numbers[at.number++];
    if (scalar) *scalar = v;
    if (p == Primitive::float_ || p == Primitive::double_) {
      const bool exact = float_exact(v);
      if (!exact) carried_float64_ = true;
      out += format_float(v, p == Primitive::float_ && exact);
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.0f", v);
      out += buf;
    }
    return true;
  };
  for (std::size_t i = 0; i < t.members.size(); ++i) {
    const Member& m = t.members[i];
    const bool nested = m.type == Primitive::template_;
    if (nested && !m.type_template) {
      why = "a member of an unresolved type";
      return false;
    }
    if (m.dims.empty()) {
      if (nested ? !instance_text(*m.type_template, o, at, out, why) : !value(m.type, &scalars[i]))
        return false;
      out += ';';
      continue;
    }
    std::uint64_t count = 1;
    for (const Dimension& d : m.dims) {
      const double dim = d.member != kNoMember ? scalars[d.member] : d.value;
      count *= static_cast<std::uint64_t>(std::max(0.0, dim));
    }
    // The parser read exactly this many (a count the values cannot hold was an error there).
    if (count > o.numbers.size() + o.strings.size() + 1) {
      why = "an array longer than its values";
      return false;
    }
    for (std::uint64_t k = 0; k < count; ++k) {
      if (k) out += ',';
      if (nested ? !instance_text(*m.type_template, o, at, out, why) : !value(m.type, nullptr))
        return false;
    }
    out += ';';
  }
  return true;
}

bool Builder::object_text(const DataObject& o, const std::string& pad, std::string& out,
                          std::string& why) {
  if (!o.type_template) {
    why = "an object of an unknown template";
    return false;
  }
  if (!o.name.empty() && !writable_name(o.name)) {
    why = "its name '" + o.name + "' cannot be written in a text .X file";
    return false;
  }
  need_template(*o.type_template);
  out += pad + o.type_template->name + (o.name.empty() ? "" : " " + o.name) + " {\n";
  if (o.guid) out += pad + " <" + to_string(*o.guid) + ">\n";
  ValueCursor at;
  std::string members;
  if (!instance_text(*o.type_template, o, at, members, why)) return false;
  if (!members.empty()) out += pad + " " + members + "\n";
  for (const DataObject& c : o.children) {
    if (c.is_reference) {
      if (!c.name.empty() && !writable_name(c.name)) {
        why = "a reference to '" + c.name + "', a name .X text cannot hold";
        return false;
      }
      out += pad + " {";
      if (!c.name.empty()) out += " " + c.name;
      if (c.guid) out += " <" + to_string(*c.guid) + ">";
      out += " }\n";
      continue;
    }
    if (!object_text(c, pad + " ", out, why)) return false;
  }
  out += pad + "}";
  if (!pad.empty()) out += "\n";
  return true;
}

bool Builder::loaded_anywhere(const DataObject& o) const {
  if (o.is_reference) return false;
  const Template* t = o.type_template;
  if (t == std_.material || t == std_.animation_set || t == std_.animation || t == std_.ticks) {
    return true;
  }
  return std::any_of(o.children.begin(), o.children.end(),
                     [this](const DataObject& c) { return loaded_anywhere(c); });
}

void Builder::carry(const DataObject& o, std::vector<CarriedObject>& into,
                    const std::string& where) {
  if (options_.animation_target) return;  // a clip: only its sets are used
  if (loaded_anywhere(o)) {
    // The object itself is the loader's (a set nested in a frame is still a set); a wrapper
    // around one cannot be carried without loading its contents twice.
    const Template* t = o.type_template;
    if (t != std_.material && t != std_.animation_set && t != std_.animation && t != std_.ticks) {
      not_kept(o.offset, label(o) + " in " + where +
                             " (it holds a Material, AnimationSet, Animation or "
                             "AnimTicksPerSecond, which the loader takes on its own)");
    }
    return;
  }
  // A failed object leaves no declaration behind that it alone needed: the list is cut back.
  const std::size_t templates = model_.carried_templates.size();
  const std::set<std::string> declared = declared_;
  std::string text, why;
  carried_float64_ = false;
  if (!object_text(o, "", text, why)) {
    model_.carried_templates.resize(templates);
    declared_ = declared;
    not_kept(o.offset, label(o) + " in " + where + " (" + why + ")");
    return;
  }
  CarriedObject carried{o.type_template->name, std::move(text), {}, o.name, carried_float64_};
  const Template& t = *o.type_template;
  if (t.members.size() == 1 && t.members[0].type == Primitive::string &&
      t.members[0].dims.empty() && lower(t.name).ends_with("filename") && o.children.empty() &&
      !o.guid && o.strings.size() == 1) {
    carried.texture = o.strings[0];
  }
  into.push_back(std::move(carried));
}

}  // namespace xanim::anim::xfile::internal
