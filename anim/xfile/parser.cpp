// SPDX-License-Identifier: MIT
#include "anim/xfile/parser.h"

#include "anim/xfile/tokenizer.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <map>
#include <vector>

namespace xanim::anim::xfile {

std::string_view to_string(WarningKind kind) {
  switch (kind) {
    case WarningKind::unknown_template:
      return "unknown_template";
    case WarningKind::template_mismatch:
      return "template_mismatch";
    case WarningKind::restriction:
      return "restriction";
    case WarningKind::syntax:
      return "syntax";
    case WarningKind::missing_animation_target:
      return "missing_animation_target";
    case WarningKind::duplicate_animation:
      return "duplicate_animation";
    case WarningKind::missing_channel:
      return "missing_channel";
    case WarningKind::animation_key:
      return "animation_key";
    case WarningKind::ticks_per_second:
      return "ticks_per_second";
    case WarningKind::missing_skin_bone:
      return "missing_skin_bone";
    case WarningKind::mesh:
      return "mesh";
    case WarningKind::material:
      return "material";
    case WarningKind::ignored_object:
      return "ignored_object";
    case WarningKind::texture:
      return "texture";
    case WarningKind::normals:
      return "normals";
    case WarningKind::transparent:
      return "transparent";
    case WarningKind::period:
      return "period";
    case WarningKind::key_order:
      return "key_order";
    case WarningKind::unbound_animation_file:
      return "unbound_animation_file";
    case WarningKind::not_written:
      return "not_written";
  }
  return "unknown";
}

bool is_important(WarningKind kind) {
  switch (kind) {
    case WarningKind::texture:
    case WarningKind::ticks_per_second:
    case WarningKind::period:
    case WarningKind::unbound_animation_file:
    case WarningKind::not_written:
    case WarningKind::transparent:
      return true;
    default:
      return false;
  }
}

namespace {

// Member types nest at most this deep; a file declaring a longer chain is rejected, so reading an
// instance never recurses without bound.
constexpr std::size_t kMaxTemplateNesting = 32;

struct UnknownType {
  std::size_t count = 0;
  std::size_t first_offset = 0;
  bool declared = false;
};

bool is_name(const Token& t) {
  return t.kind == TokenKind::word || t.kind == TokenKind::name;
}

bool is_keyword(const Token& t, Keyword k, std::string_view text) {
  if (t.kind == TokenKind::keyword) return t.keyword == k;
  return t.kind == TokenKind::word && iequals(t.text, text);
}

bool looks_numeric(std::string_view w) {
  if (w.empty()) return false;
  std::size_t i = (w[0] == '-' || w[0] == '+') ? 1 : 0;
  if (i < w.size() && w[i] == '.') ++i;
  return i < w.size() && std::isdigit(static_cast<unsigned char>(w[i]));
}

std::optional<Primitive> primitive_from_keyword(Keyword k) {
  switch (k) {
    case Keyword::word:
      return Primitive::word;
    case Keyword::dword:
      return Primitive::dword;
    case Keyword::float_:
      return Primitive::float_;
    case Keyword::double_:
      return Primitive::double_;
    case Keyword::char_:
      return Primitive::char_;
    case Keyword::uchar:
      return Primitive::uchar;
    case Keyword::sword:
      return Primitive::sword;
    case Keyword::sdword:
      return Primitive::sdword;
    case Keyword::lpstr:
      return Primitive::string;
    case Keyword::unicode:
      return Primitive::unicode;
    case Keyword::cstring:
      return Primitive::cstring;
    default:
      return std::nullopt;
  }
}

std::optional<Primitive> primitive_from_name(std::string_view n) {
  struct Entry {
    std::string_view name;
    Primitive p;
  };
  static constexpr Entry kNames[] = {
      {"WORD", Primitive::word},      {"DWORD", Primitive::dword},  {"FLOAT", Primitive::float_},
      {"DOUBLE", Primitive::double_}, {"CHAR", Primitive::char_},   {"UCHAR", Primitive::uchar},
      {"BYTE", Primitive::uchar},     {"SWORD", Primitive::sword},  {"SDWORD", Primitive::sdword},
      {"STRING", Primitive::string},  {"LPSTR", Primitive::string}, {"CSTRING", Primitive::cstring},
      {"UNICODE", Primitive::unicode}};
  for (const Entry& e : kNames) {
    if (iequals(e.name, n)) return e.p;
  }
  return std::nullopt;
}

bool is_integer_primitive(Primitive p) {
  switch (p) {
    case Primitive::word:
    case Primitive::dword:
    case Primitive::char_:
    case Primitive::uchar:
    case Primitive::sword:
    case Primitive::sdword:
      return true;
    default:
      return false;
  }
}

class Parser {
 public:
  Parser(const Source& source, TemplateRegistry templates, const ParseOptions& options)
      : src_(source), tok_(source), options_(options) {
    out_.templates = std::move(templates);
  }

  Expected<ParsedFile> run() {
    if (!parse_file()) return unexpected(error());
    // One warning per template, not per object: a file can hold thousands of objects of a
    // template the loader does not know, and a line each would bury the warnings that matter.
    for (const auto& [name, u] : unknown_) {
      std::string msg =
          src_.display_name() + std::string(":") + src_.describe(u.first_offset) + ": " +
          std::to_string(u.count) + (u.count == 1 ? " object" : " objects") + std::string(" of ") +
          (u.declared ? "non-standard" : "undeclared") + " template '" + name + "' " +
          (u.declared ? "parsed by its declaration and not interpreted (files written from the "
                        "model carry it over where it sits in a Material, Mesh or "
                        "Frame or at the top level)"
                      : "skipped by brace matching (its layout is unknown)");
      out_.warnings.push_back({WarningKind::unknown_template, std::move(msg)});
    }
    // Blender's exporter writes MSVC's 1.#QNAN0 and 1.#IND00 for broken values; assimp reads them
    // as 0 too (xfile-format.md §3), so a model with a few bad numbers still loads, and says how
    // many.
    if (tok_.sanitized_values() > 0) {
      out_.warnings.push_back(
          {WarningKind::syntax, src_.display_name() + ": " +
                                    std::to_string(tok_.sanitized_values()) +
                                    " non-finite number(s) (such as 1.#QNAN0) read as 0"});
    }
    return std::move(out_);
  }

  // Declarations only (the standard template text).
  bool parse_declarations_only() { return parse_file(); }
  TemplateRegistry take_templates() { return std::move(out_.templates); }
  Error error() const {
    if (tok_.error()) return *tok_.error();
    return src_.error("parse failed");
  }

 private:
  bool fail(std::size_t offset, const std::string& message) {
    tok_.set_error(offset, message);
    return false;
  }

  void warn(WarningKind kind, std::size_t offset, const std::string& message) {
    if (out_.warnings.size() >= 1000) return;  // a hostile file must not grow this without bound
    out_.warnings.push_back({kind, src_.display_name() + std::string(":") + src_.describe(offset) +
                                       std::string(": ") + message});
  }

  bool parse_file() {
    for (;;) {
      Token t = tok_.next();
      switch (t.kind) {
        case TokenKind::end:
          return true;
        case TokenKind::error:
          return false;
        case TokenKind::comma:
        // Separators never carry structure (xfile-format.md §3: only braces and names do): a stray
        // one between objects is skipped, as Wine and Irrlicht forgive it.
        case TokenKind::semicolon:
          continue;
        default:
          break;
      }
      if (is_keyword(t, Keyword::template_, "template")) {
        if (!parse_template(t)) return false;
        continue;
      }
      if (is_name(t)) {
        DataObject obj;
        if (!parse_object(t, obj, 1)) return false;
        if (obj.type_template) out_.objects.push_back(std::move(obj));
        continue;
      }
      if (t.kind == TokenKind::lbrace) {
        DataObject ref;
        if (!parse_reference(t, ref)) return false;
        warn(WarningKind::ignored_object, t.offset, "a data reference at the top level is ignored");
        continue;
      }
      return fail(
          t.offset,
          std::string("expected a template declaration or a data object, found ") + describe(t));
    }
  }

  // --- Template declarations -------------------------------------------------------------------

  bool parse_template(const Token& kw) {
    Token name = tok_.next();
    if (!is_name(name) || name.text.empty()) {
      return fail(name.offset, std::string("expected a template name after 'template', found ") +
                                   describe(name));
    }
    Template t;
    t.name = std::string(name.text);
    Token open = tok_.next();
    if (open.kind != TokenKind::lbrace) {
      return fail(open.offset, std::string("expected '{' after 'template ") + t.name +
                                   std::string("', found ") + describe(open));
    }
    if (tok_.peek().kind == TokenKind::guid) t.guid = tok_.next().guid;
    bool usable = true;
    std::string unusable_why;
    for (;;) {
      Token m = tok_.next();
      if (m.kind == TokenKind::error) return false;
      if (m.kind == TokenKind::rbrace) break;
      if (m.kind == TokenKind::semicolon || m.kind == TokenKind::comma) continue;
      if (m.kind == TokenKind::end) {
        return fail(kw.offset, std::string("template '") + t.name +
                                   "' is not closed: expected '}' before the end of file");
      }
      if (m.kind == TokenKind::lbracket) {
        if (!parse_restriction(t)) return false;
        continue;
      }
      if (t.openness != Openness::closed) {
        return fail(m.offset, std::string("expected '}' after the restriction of template '") +
                                  t.name + std::string("', found ") + describe(m));
      }
      Member member;
      bool is_array = false;
      if (is_keyword(m, Keyword::array, "array")) {
        is_array = true;
        m = tok_.next();
      }
      if (std::optional<Primitive> p = m.kind == TokenKind::keyword
                                           ? primitive_from_keyword(m.keyword)
                                       : m.kind == TokenKind::word ? primitive_from_name(m.text)
                                                                   : std::nullopt) {
        member.type = *p;
        member.type_name = m.kind == TokenKind::word ? std::string(m.text) : "";
      } else if (is_name(m) && !m.text.empty()) {
        member.type = Primitive::template_;
        member.type_name = std::string(m.text);
        member.type_template = out_.templates.find(m.text);
        if (!member.type_template && usable) {
          usable = false;
          unusable_why =
              std::string("member type '") + member.type_name + "' is not a known template";
        }
      } else {
        return fail(m.offset, std::string("expected a member type in template '") + t.name +
                                  "', found " + describe(m));
      }
      Token n = tok_.next();
      if (is_name(n)) {
        member.name = std::string(n.text);
        n = tok_.next();
      }
      while (n.kind == TokenKind::lbracket) {
        if (!is_array) {
          return fail(n.offset, std::string("'[' on member '") + member.name +
                                    std::string("' of template '") + t.name + "' without 'array'");
        }
        Token d = tok_.next();
        Dimension dim;
        if (d.kind == TokenKind::integer) {
          dim.value = d.integer;
        } else if (d.kind == TokenKind::int_list) {
          // Binary writers may encode the literal as a one-element list (id, count, value).
          if (d.integer != 1) {
            return fail(d.offset,
                        std::string("expected one array dimension, found ") + describe(d));
          }
          std::string_view data = src_.data();
          std::size_t at = d.offset + 6;
          dim.value = static_cast<std::uint32_t>(static_cast<unsigned char>(data[at])) |
                      static_cast<std::uint32_t>(static_cast<unsigned char>(data[at + 1])) << 8 |
                      static_cast<std::uint32_t>(static_cast<unsigned char>(data[at + 2])) << 16 |
                      static_cast<std::uint32_t>(static_cast<unsigned char>(data[at + 3])) << 24;
        } else if (d.kind == TokenKind::word && looks_numeric(d.text)) {
          std::uint64_t v = 0;
          for (char c : d.text) {
            if (c < '0' || c > '9' || v > 0xffffffffu) {
              return fail(d.offset,
                          std::string("expected an array dimension, found ") + describe(d));
            }
            v = v * 10 + static_cast<unsigned>(c - '0');
          }
          if (v > 0xffffffffu) return fail(d.offset, "array dimension out of range");
          dim.value = static_cast<std::uint32_t>(v);
        } else if (is_name(d) && !d.text.empty()) {
          for (std::size_t i = 0; i < t.members.size(); ++i) {
            if (t.members[i].name == d.text && t.members[i].dims.empty() &&
                is_integer_primitive(t.members[i].type)) {
              dim.member = i;
            }
          }
          if (dim.member == kNoMember) {
            return fail(d.offset, std::string("array dimension '") + std::string(d.text) +
                                      std::string("' of template '") + t.name +
                                      "' is not an earlier integer member");
          }
        } else {
          return fail(d.offset, std::string("expected an array dimension, found ") + describe(d));
        }
        member.dims.push_back(dim);
        Token close = tok_.next();
        if (close.kind != TokenKind::rbracket) {
          return fail(close.offset,
                      "expected ']' after an array dimension, found " + describe(close));
        }
        n = tok_.next();
      }
      if (is_array && member.dims.empty()) {
        return fail(n.offset, std::string("array member '") + member.name +
                                  std::string("' of template '") + t.name + "' has no dimension");
      }
      if (n.kind != TokenKind::semicolon) {
        return fail(n.offset, std::string("expected ';' after member '") + member.name +
                                  "' of template '" + t.name + std::string("', found ") +
                                  describe(n));
      }
      t.members.push_back(std::move(member));
    }
    finish_template(t);
    if (t.nesting > kMaxTemplateNesting) {
      return fail(kw.offset, std::string("template '") + t.name + "' nests member types " +
                                 std::to_string(t.nesting) + " deep, more than the limit of " +
                                 std::to_string(kMaxTemplateNesting));
    }
    ++out_.template_declarations;
    const Template* existing = out_.templates.find(t.name);
    if (existing && existing->builtin && is_fixed_standard_template(t.name)) {
      if (signature(*existing) != signature(t) || (t.guid && existing->guid != t.guid)) {
        warn(WarningKind::template_mismatch, kw.offset,
             std::string("the declaration of template '") + t.name +
                 "' differs from the standard one; the standard definition is used");
      }
      return true;
    }
    if (!usable) {
      warn(WarningKind::template_mismatch, kw.offset,
           std::string("template '") + t.name + std::string("' cannot be used (") + unusable_why +
               "); its objects are skipped");
      unusable_.push_back(t.name);
      return true;
    }
    // A redeclared replaceable standard template (Header, Boolean, …) stays standard.
    t.builtin = building_standard || (existing && existing->builtin);
    out_.templates.add(std::move(t));
    return true;
  }

  bool parse_restriction(Template& t) {
    // After '[': `...` (open) or `Name [<guid>], …` (restricted).
    std::size_t dots = 0;
    for (;;) {
      Token r = tok_.next();
      if (r.kind == TokenKind::error) return false;
      if (r.kind == TokenKind::rbracket) break;
      if (r.kind == TokenKind::dot) {
        ++dots;
        continue;
      }
      // The text tokenizer may hand `...` over as one word or as dots, so the dots are counted, not
      // matched as one token.
      if (r.kind == TokenKind::word && r.text.find_first_not_of('.') == std::string_view::npos) {
        dots += r.text.size();
        continue;
      }
      if (r.kind == TokenKind::comma || r.kind == TokenKind::semicolon) continue;
      if (r.kind == TokenKind::guid) {
        if (!t.restrictions.empty() && !t.restrictions.back().guid) {
          t.restrictions.back().guid = r.guid;
        } else {
          t.restrictions.push_back({"", r.guid});
        }
        continue;
      }
      if (is_name(r) && !r.text.empty()) {
        t.restrictions.push_back({std::string(r.text), std::nullopt});
        continue;
      }
      return fail(r.offset, "expected '...' or template names in the restriction of template '" +
                                t.name + std::string("', found ") + describe(r));
    }
    if (dots > 0 && !t.restrictions.empty()) {
      return fail(tok_.position(),
                  std::string("template '") + t.name + "' mixes '...' with a restriction list");
    }
    if (dots > 0) {
      if (dots != 3) {
        return fail(tok_.position(),
                    std::string("expected '...' in the open template '") + t.name + "'");
      }
      t.openness = Openness::open;
    } else if (!t.restrictions.empty()) {
      t.openness = Openness::restricted;
    } else {
      return fail(tok_.position(),
                  std::string("empty restriction '[]' in template '") + t.name + "'");
    }
    return true;
  }

  // --- Data objects ----------------------------------------------------------------------------

  bool check_depth(std::size_t depth, std::size_t offset) {
    if (depth > options_.max_depth) {
      return fail(offset, "objects nest deeper than the limit of " +
                              std::to_string(options_.max_depth) + " levels");
    }
    return true;
  }

  bool parse_reference(const Token& open, DataObject& out) {
    out.is_reference = true;
    out.offset = open.offset;
    for (;;) {
      Token t = tok_.next();
      if (t.kind == TokenKind::error) return false;
      if (t.kind == TokenKind::rbrace) break;
      if (t.kind == TokenKind::comma || t.kind == TokenKind::semicolon) continue;
      // All three reference forms: `{ Name }`, `{ <GUID> }` and `{ Name <GUID> }` (xfile-format.md
      // §3); assimp reads only the first.
      if (is_name(t) && out.name.empty() && !out.guid) {
        out.name = std::string(t.text);
        continue;
      }
      if (t.kind == TokenKind::guid && !out.guid) {
        out.guid = t.guid;
        continue;
      }
      return fail(t.offset,
                  "expected a name, a GUID or '}' in a data reference, found " + describe(t));
    }
    if (out.name.empty() && !out.guid) {
      return fail(open.offset, "empty data reference '{ }': expected a name or a GUID");
    }
    return true;
  }

  // After an unknown object's '{': skip to its matching '}'.
  bool skip_braces(std::size_t depth, std::size_t open_offset, const std::string& what) {
    std::size_t level = 1;
    while (level > 0) {
      Token t = tok_.next();
      switch (t.kind) {
        case TokenKind::error:
          return false;
        case TokenKind::end:
          return fail(open_offset, what + " is not closed: expected '}' before the end of file");
        case TokenKind::lbrace:
          ++level;
          // Skipped objects obey the depth limit too, so an unknown template cannot be the way
          // around it.
          if (!check_depth(depth + level - 1, t.offset)) return false;
          break;
        case TokenKind::rbrace:
          --level;
          break;
        default:
          break;
      }
    }
    return true;
  }

  bool parse_object(const Token& type_tok, DataObject& out, std::size_t depth) {
    if (!check_depth(depth, type_tok.offset)) return false;
    out.type = std::string(type_tok.text);
    out.offset = type_tok.offset;
    Token t = tok_.next();
    if (is_name(t)) {
      out.name = std::string(t.text);
      t = tok_.next();
    }
    if (t.kind != TokenKind::lbrace) {
      if (t.kind == TokenKind::error) return false;
      return fail(t.offset, std::string("expected '{' to open ") + object_label(out) +
                                std::string(", found ") + describe(t));
    }
    if (tok_.peek().kind == TokenKind::guid) out.guid = tok_.next().guid;
    const Template* tmpl = nullptr;
    bool unusable = false;
    for (const std::string& u : unusable_) unusable = unusable || iequals(u, out.type);
    if (!unusable) tmpl = out_.templates.find(out.type);
    if (!tmpl) {
      UnknownType& u = unknown_[out.type];
      if (u.count++ == 0) u.first_offset = out.offset;
      SkippedObject skipped{out.type, out.name, out.offset, {}, false};
      if (!open_.empty()) skipped.parent = object_label(*open_.back());
      // Remembered because what is lost inside an AnimationSet matters to an animation file too
      // (Model::NotKept), not only to the model's own.
      for (const DataObject* o : open_) {
        skipped.in_animation_set = skipped.in_animation_set || iequals(o->type, "AnimationSet");
      }
      out_.skipped.push_back(std::move(skipped));
      return skip_braces(depth, out.offset, object_label(out));
    }
    if (!tmpl->builtin) {
      UnknownType& u = unknown_[tmpl->name];
      if (u.count++ == 0) u.first_offset = out.offset;
      u.declared = true;
    }
    out.type_template = tmpl;
    if (!read_instance(*tmpl, out, 0)) return false;
    // The objects being read, outermost first, for SkippedObject::parent.
    struct Open {
      std::vector<const DataObject*>& stack;
      ~Open() { stack.pop_back(); }
    } opened{open_};
    open_.push_back(&out);

    // Extra values after an object's members are read past with one warning: exporters write stray
    // values and doubled separators (xfile-format.md §3: kW X-port's vertex colours,
    // ModelConverterX's matrices), and the counts of the data, not the separators, decide what the
    // members were.
    bool warned_extra = false;
    for (;;) {
      if (tok_.pending_values() > 0) {
        if (!warned_extra) {
          warn(WarningKind::syntax, tok_.position(),
               std::to_string(tok_.pending_values()) + " extra value(s) after the members of " +
                   object_label(out) + " ignored");
          warned_extra = true;
        }
      }
      const Token& p = tok_.peek();
      switch (p.kind) {
        case TokenKind::error:
          return false;
        case TokenKind::rbrace:
          tok_.next();
          return true;
        case TokenKind::comma:
        case TokenKind::semicolon:
          tok_.next();
          continue;
        case TokenKind::end:
          return fail(out.offset,
                      object_label(out) + " is not closed: expected '}' before the end of file");
        case TokenKind::lbrace: {
          Token open = tok_.next();
          DataObject ref;
          if (!parse_reference(open, ref)) return false;
          // Kept despite the closed template: the reference's target is known, and refusing it
          // would lose a material or a frame a real file relies on.
          if (tmpl->openness == Openness::closed) {
            warn(WarningKind::restriction, open.offset,
                 std::string("a data reference inside ") + object_label(out) +
                     ", whose template is closed");
          }
          out.children.push_back(std::move(ref));
          continue;
        }
        case TokenKind::int_list:
        case TokenKind::float_list:
        case TokenKind::integer:
        case TokenKind::string:
        case TokenKind::guid: {
          Token extra = tok_.next();
          if (!warned_extra) {
            warn(WarningKind::syntax, extra.offset,
                 describe(extra) + std::string(" after the members of ") + object_label(out) +
                     " ignored");
            warned_extra = true;
          }
          continue;
        }
        default:
          break;
      }
      if (p.kind == TokenKind::word && looks_numeric(p.text)) {
        Token extra = tok_.next();
        if (!warned_extra) {
          warn(WarningKind::syntax, extra.offset,
               std::string("extra value ") + describe(extra) +
                   std::string(" after the members of ") + object_label(out) + " ignored");
          warned_extra = true;
        }
        continue;
      }
      if (!is_name(p)) {
        return fail(p.offset, "expected a child object, a data reference or '}' in " +
                                  object_label(out) + std::string(", found ") + describe(p));
      }
      Token child_type = tok_.next();
      DataObject child;
      if (!parse_object(child_type, child, depth + 1)) return false;
      if (!child.type_template) continue;
      check_restriction(*tmpl, out, child);
      out.children.push_back(std::move(child));
    }
  }

  // A restriction broken is a warning, not an error: the child's layout is known from its own
  // template, so it can be read whatever its parent allows, and exporters do break restrictions.
  void check_restriction(const Template& parent_t, const DataObject& parent, const DataObject& c) {
    if (parent_t.openness == Openness::open) return;
    if (parent_t.openness == Openness::closed) {
      warn(WarningKind::restriction, c.offset,
           object_label(c) + std::string(" inside ") + object_label(parent) + ", whose template '" +
               parent_t.name + "' is closed");
      return;
    }
    for (const Restriction& r : parent_t.restrictions) {
      if (!r.name.empty() && iequals(r.name, c.type_template->name)) return;
      if (r.guid && c.type_template->guid && *r.guid == *c.type_template->guid) return;
    }
    warn(WarningKind::restriction, c.offset,
         object_label(c) + std::string(" is not allowed by the restriction of template '") +
             parent_t.name + "'");
  }

  static std::string object_label(const DataObject& o) {
    return o.name.empty() ? std::string("'") + o.type + "' object"
                          : std::string("'") + o.type + std::string(" ") + o.name + "'";
  }

  bool read_scalar(Primitive p, DataObject& out, double* value) {
    std::size_t offset = 0;
    switch (p) {
      case Primitive::string:
      case Primitive::cstring:
      case Primitive::unicode: {
        std::string s;
        if (!tok_.read_string(s, offset)) return false;
        out.strings.push_back(std::move(s));
        return true;
      }
      default:
        break;
    }
    NumberKind kind = p == Primitive::float_ || p == Primitive::double_ ? NumberKind::real
                      : p == Primitive::sword || p == Primitive::sdword ? NumberKind::signed_int
                                                                        : NumberKind::unsigned_int;
    double v = 0;
    if (!tok_.read_number(kind, v, offset)) return false;
    out.numbers.push_back(v);
    out.number_offsets.push_back(offset);
    if (value) *value = v;
    return true;
  }

  bool read_instance(const Template& t, DataObject& out, std::size_t nesting) {
    // Template nesting is bounded at declaration, so this recursion is too.
    // Scalar member values, for the dimensions of later arrays. Templates have few members: keep
    // them on the stack (a heap vector per instance, i.e. per vertex or face, was ~10% of a binary
    // load by perf).
    // Only the entries in use are zeroed (zeroing the whole array cost more than the values).
    constexpr std::size_t kInlineMembers = 16;
    std::array<double, kInlineMembers> inline_values;
    std::vector<double> heap_values;
    double* scalar_values = inline_values.data();
    if (t.members.size() > kInlineMembers) {
      heap_values.resize(t.members.size());
      scalar_values = heap_values.data();
    }
    std::fill_n(scalar_values, t.members.size(), 0.0);
    for (std::size_t i = 0; i < t.members.size(); ++i) {
      const Member& m = t.members[i];
      if (m.dims.empty()) {
        if (m.type == Primitive::template_) {
          if (!read_instance(*m.type_template, out, nesting + 1)) return false;
        } else if (!read_scalar(m.type, out, &scalar_values[i])) {
          return false;
        }
        continue;
      }
      std::uint64_t count = 1;
      for (const Dimension& d : m.dims) {
        std::uint64_t dim = d.value;
        if (d.member != kNoMember) {
          // Declarations only let integer members size arrays, but a signed one (SWORD,
          // SDWORD) can hold a negative value, which must not reach the conversion to a count
          // (undefined behaviour, found by the fuzzer).
          const double v = scalar_values[d.member];
          if (v < 0.0) {
            char text[32];
            std::snprintf(text, sizeof text, "%.0f", v);
            return fail(tok_.position(), std::string("array '") + m.name + "' of " +
                                             object_label(out) + " is sized by '" +
                                             t.members[d.member].name + "' = " + text +
                                             ", a negative count");
          }
          dim = static_cast<std::uint64_t>(v);
        }
        // Counts are at most 2^32 each; saturate the product far above anything input can hold.
        count = (dim != 0 && count > (std::uint64_t{1} << 52) / dim) ? (std::uint64_t{1} << 52)
                                                                     : count * dim;
      }
      std::uint64_t per = m.type == Primitive::template_ ? m.type_template->min_values : 1;
      if (per == 0) per = 1;
      std::uint64_t need_values =
          count > (std::uint64_t{1} << 52) / per ? (std::uint64_t{1} << 52) : count * per;
      // Why counts are checked against the remaining bytes: an array's length is a DWORD of the
      // file (up to 2^32 per dimension) and storage is reserved for it below, so a 20-byte file
      // declaring four billion vertices would allocate gigabytes before failing. Every value takes
      // at least min_value_bytes of input (4 in binary, 1 in text), so a count the rest of the file
      // cannot hold is an error here, and what is reserved is bounded by the input's size.
      std::uint64_t can_hold =
          tok_.remaining_bytes() / tok_.min_value_bytes() + tok_.pending_values();
      if (need_values > can_hold) {
        return fail(tok_.position(), std::string("array '") + m.name + std::string("' of ") +
                                         object_label(out) + " declares " + std::to_string(count) +
                                         " elements, more than the remaining " +
                                         std::to_string(tok_.remaining_bytes()) +
                                         " bytes can hold");
      }
      if (m.type != Primitive::string && m.type != Primitive::cstring &&
          m.type != Primitive::unicode) {
        out.numbers.reserve(out.numbers.size() + static_cast<std::size_t>(need_values));
        out.number_offsets.reserve(out.number_offsets.size() +
                                   static_cast<std::size_t>(need_values));
      }
      for (std::uint64_t k = 0; k < count; ++k) {
        if (m.type == Primitive::template_) {
          if (!read_instance(*m.type_template, out, nesting + 1)) return false;
        } else if (!read_scalar(m.type, out, nullptr)) {
          return false;
        }
      }
    }
    return true;
  }

  const Source& src_;
  Tokenizer tok_;
  ParseOptions options_;
  ParsedFile out_;
  std::map<std::string, UnknownType> unknown_;
  std::vector<std::string> unusable_;
  std::vector<const DataObject*> open_;

 public:
  bool building_standard = false;
};

}  // namespace

const TemplateRegistry& standard_templates() {
  static const TemplateRegistry kRegistry = [] {
    auto src = open_source("xof 0303txt 0032\n" + std::string(standard_template_text()),
                           "<standard templates>");
    if (!src) return TemplateRegistry{};
    Parser p(*src, TemplateRegistry{}, ParseOptions{});
    p.building_standard = true;
    if (!p.parse_declarations_only()) return TemplateRegistry{};
    return p.take_templates();
  }();
  return kRegistry;
}

Expected<ParsedFile> parse(const Source& source, const ParseOptions& options) {
  Parser p(source, standard_templates(), options);
  return p.run();
}

}  // namespace xanim::anim::xfile
