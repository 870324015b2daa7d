// SPDX-License-Identifier: MIT
// The parser: data objects, child objects and references (xfile-format.md §2), template
// declarations and the standard templates (xfile-format.md §7), names (xfile-format.md §3).
#include "anim/xfile/parser.h"

#include "test_util.h"

#include <gtest/gtest.h>

namespace xanim::anim::xfile {
namespace {

using test::BinaryWriter;

Expected<ParsedFile> parse_text(std::string body, ParseOptions options = {}) {
  static std::vector<std::unique_ptr<Source>> keep;  // parsed objects outlive the call
  auto s = open_source("xof 0303txt 0032\n" + body, "p.x");
  if (!s) return unexpected(s.error());
  keep.push_back(std::make_unique<Source>(std::move(*s)));
  return parse(*keep.back(), options);
}

std::string parse_error(std::string body, ParseOptions options = {}) {
  auto p = parse_text(std::move(body), options);
  return p ? std::string("(parsed)") : to_string(p.error());
}

bool has_warning(const ParsedFile& p, WarningKind kind, std::string_view text) {
  for (const Warning& w : p.warnings) {
    if (w.kind == kind && w.message.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(ParserTest, GarbageIsAnError) {
  std::string e = parse_error("}}}} ;; {{");
  EXPECT_NE(e.find("p.x:2:1: expected a template declaration or a data object, found '}'"),
            std::string::npos)
      << e;
}

TEST(ParserTest, MissingBraceAfterNameIsAnError) {
  EXPECT_NE(parse_error("Frame Root ;").find("expected '{' to open 'Frame Root'"),
            std::string::npos);
}

TEST(ParserTest, UnclosedObjectIsAnError) {
  std::string e = parse_error("Frame Root {\n Frame Child {\n");
  EXPECT_NE(e.find("is not closed"), std::string::npos) << e;
}

TEST(ParserTest, TruncatedMembersAreAnError) {
  std::string e = parse_error("Mesh { 3; 0;0;0;, 1;0;");
  EXPECT_NE(e.find("expected a number, found end of file"), std::string::npos) << e;
}

TEST(ParserTest, UnclosedUnknownObjectIsAnError) {
  EXPECT_NE(parse_error("Mystery { { } ").find("'Mystery' object is not closed"),
            std::string::npos);
}

TEST(ParserTest, CountOfFourBillionIsAnErrorBeforeAllocation) {
  std::string e = parse_error("Mesh { 4294967295; 0;0;0;; 0;; }");
  EXPECT_NE(e.find("declares 4294967295 elements, more than the remaining"), std::string::npos)
      << e;
  BinaryWriter b;
  b.name("Mesh").open().ints({4000000000u}).floats({0, 0, 0}).close();
  auto s = open_source(b.file(), "b.x");
  auto p = parse(*s);
  ASSERT_FALSE(p);
  EXPECT_NE(to_string(p.error()).find("b.x:byte"), std::string::npos) << to_string(p.error());
  EXPECT_NE(to_string(p.error()).find("4000000000 elements"), std::string::npos);
}

// An array sized by a signed member (declarations allow only integer ones): a negative value is
// an error before it sizes anything. The fuzzer found -2 reaching the conversion to a count.
TEST(ParserTest, ANegativeDimensionIsAnError) {
  const std::string signed_count =
      "template Signed {\n <aaaaaaaa-bbbb-cccc-dddd-eeeeeeeeeeee>\n SWORD n;\n"
      " array FLOAT v[n];\n}\n";
  std::string e = parse_error(signed_count + "Signed { -2; ; }");
  EXPECT_NE(e.find("p.x:"), std::string::npos) << e;
  EXPECT_NE(e.find("array 'v' of"), std::string::npos) << e;
  EXPECT_NE(e.find("is sized by 'n' = -2, a negative count"), std::string::npos) << e;
  // Zero and positive values of a signed member still size their arrays.
  EXPECT_TRUE(parse_text(signed_count + "Signed { 2; 1.0, 2.0; }").has_value());
  EXPECT_TRUE(parse_text(signed_count + "Signed { 0; ; }").has_value());
}

TEST(ParserTest, DeepNestingIsAClearError) {
  std::string deep;
  for (int i = 0; i < 10000; ++i) deep += "Frame {\n";
  for (int i = 0; i < 10000; ++i) deep += "}\n";
  std::string e = parse_error(deep);
  EXPECT_NE(e.find("objects nest deeper than the limit of 256 levels"), std::string::npos) << e;
  EXPECT_NE(e.find("p.x:258:1"), std::string::npos) << e;
  // Inside an unknown object (skipped by brace matching) the same limit holds.
  std::string unknown = "Mystery {\n";
  for (int i = 0; i < 10000; ++i) unknown += "{ ";
  EXPECT_NE(parse_error(unknown).find("nest deeper"), std::string::npos);
  ParseOptions shallow;
  shallow.max_depth = 2;
  EXPECT_NE(parse_error("Frame { Frame { Frame { } } }", shallow).find("limit of 2"),
            std::string::npos);
  EXPECT_EQ(parse_error("Frame { Frame { } }", shallow), "(parsed)");
}

TEST(ParserTest, TemplateErrors) {
  EXPECT_NE(parse_error("template { }").find("expected a template name"), std::string::npos);
  EXPECT_NE(parse_error("template T { <11111111-2222-3333-4444-555555555555> array DWORD a[n]; }")
                .find("is not an earlier integer member"),
            std::string::npos);
  EXPECT_NE(parse_error("template T { DWORD a }").find("expected ';' after member 'a'"),
            std::string::npos);
  EXPECT_NE(parse_error("template T { [ ] }").find("empty restriction"), std::string::npos);
  EXPECT_NE(parse_error("template T { DWORD a; ").find("is not closed"), std::string::npos);
}

TEST(ParserTest, TemplateNestingIsBounded) {
  std::string decls = "template T0 { DWORD a; }\n";
  for (int i = 1; i < 40; ++i) {
    decls += "template T" + std::to_string(i) + " { T" + std::to_string(i - 1) + " m; }\n";
  }
  EXPECT_NE(parse_error(decls).find("nests member types"), std::string::npos);
}

TEST(ParserTest, DeclaredTemplatesDriveParsingAndRestrictionsAreChecked) {
  auto p = parse_text(R"(
template Pair {
 <11111111-2222-3333-4444-555555555555>
 STRING key;
 array float values[2];
}
template Holder {
 <11111111-2222-3333-4444-666666666666>
 DWORD n;
 array Pair pairs[n];
 [Pair <11111111-2222-3333-4444-555555555555>, Frame]
}
template Sealed {
 <11111111-2222-3333-4444-777777777777>
 DWORD x;
}
Holder h {
 2; "a"; 1.0, 2.0;, "b"; 3.0, 4.0;;
 Pair inner { "c"; 5; 6; }
 Frame f { }
 Mesh m { 0;; 0;; }
}
Sealed s { 7; Frame g { } }
)");
  ASSERT_TRUE(p) << to_string(p.error());
  ASSERT_EQ(p->objects.size(), 2u);
  const DataObject& h = p->objects[0];
  EXPECT_EQ(h.type, "Holder");
  EXPECT_EQ(h.name, "h");
  EXPECT_EQ(h.numbers, (std::vector<double>{2, 1, 2, 3, 4}));
  EXPECT_EQ(h.strings, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(h.children.size(), 3u);
  EXPECT_EQ(h.children[0].numbers, (std::vector<double>{5, 6}));
  EXPECT_EQ(p->template_declarations, 3u);
  EXPECT_TRUE(has_warning(*p, WarningKind::restriction,
                          "'Mesh m' is not allowed by the restriction of template 'Holder'"));
  EXPECT_FALSE(has_warning(*p, WarningKind::restriction, "'Frame f'"));
  EXPECT_TRUE(has_warning(*p, WarningKind::restriction, "whose template 'Sealed' is closed"));
  EXPECT_TRUE(has_warning(*p, WarningKind::unknown_template, "non-standard template 'Holder'"));
}

// xfile-format.md §2: objects of unknown templates are skipped by brace matching.
TEST(ParserTest, UnknownObjectsAreSkippedByBraceMatchingWithOneWarningPerType) {
  auto p = parse_text(R"(
FrameMeshName { 1; "x"; { nested { } } }
FrameMeshName named { }
Frame Root { BumpMapFilename { "b.png"; } }
)");
  ASSERT_TRUE(p) << to_string(p.error());
  ASSERT_EQ(p->objects.size(), 1u);
  EXPECT_TRUE(p->objects[0].children.empty());
  EXPECT_TRUE(has_warning(*p, WarningKind::unknown_template,
                          "2 objects of undeclared template 'FrameMeshName'"));
  EXPECT_TRUE(has_warning(*p, WarningKind::unknown_template, "'BumpMapFilename'"));
}

// xfile-format.md §2: names match case-insensitively; references take a name, a GUID or both.
TEST(ParserTest, NamesAreCaseInsensitiveAndReferencesTakeNamesAndGuids) {
  auto p = parse_text(R"(
frame Root { <AAAAAAAA-BBBB-CCCC-DDDD-EEEEEEEEEEEE>
  textureFileName { "t.png"; }
  { Other }
  { <AAAAAAAA-BBBB-CCCC-DDDD-EEEEEEEEEEEE> }
  { Named <AAAAAAAA-BBBB-CCCC-DDDD-EEEEEEEEEEEE> }
}
)");
  ASSERT_TRUE(p) << to_string(p.error());
  const DataObject& f = p->objects[0];
  ASSERT_TRUE(f.guid);
  EXPECT_EQ(to_string(*f.guid), "AAAAAAAA-BBBB-CCCC-DDDD-EEEEEEEEEEEE");
  ASSERT_EQ(f.children.size(), 4u);
  EXPECT_EQ(f.children[0].strings, (std::vector<std::string>{"t.png"}));
  EXPECT_TRUE(f.children[1].is_reference);
  EXPECT_EQ(f.children[1].name, "Other");
  EXPECT_FALSE(f.children[2].guid == std::nullopt);
  EXPECT_EQ(f.children[3].name, "Named");
  EXPECT_TRUE(f.children[3].guid.has_value());
  EXPECT_NE(parse_error("Frame { { } }").find("empty data reference"), std::string::npos);
}

// xfile-format.md §3 ("Separators"): parsing is driven by counts, separators are optional.
TEST(ParserTest, SeparatorsAreOptionalAndExtraValuesAreReported) {
  // Real-exporter deviations: single ';' after a list, extra ';' before children, a missing
  // separator pair, an extra value at the end of members.
  auto p = parse_text(R"(
Mesh { 3; 0;0;0;, 1;0;0;, 0;1;0;; 1; 3;0,1,2;
  MeshMaterialList { 1; 1; 0; ; ; Material { 1;1;1;1;; 0; 0;0;0;; 0;0;0;; } }
}
AnimTicksPerSecond { 24; 25; }
)");
  ASSERT_TRUE(p) << to_string(p.error());
  ASSERT_EQ(p->objects.size(), 2u);
  EXPECT_EQ(p->objects[0].numbers.size(), 1u + 9 + 1 + 4);
  EXPECT_TRUE(has_warning(*p, WarningKind::syntax, "extra value '25'"));
}

TEST(ParserTest, BinaryObjectsWithTemplatesAndEmptyNames) {
  BinaryWriter b;
  // template Thing { <guid> DWORD n; array FLOAT v[n]; [...] }
  b.token(31).name("Thing").open().guid(0x12345678, 1, 2, 3).token(41).name("n").token(20);
  b.token(52).token(42).name("v").token(14).name("n").token(15).token(20);
  b.token(14).token(18).token(18).token(18).token(15).close();
  // Thing <empty name> { 2 1.5 2.5 Frame F { } { F } }
  b.name("Thing").name("").open().ints({2}).floats({1.5, 2.5});
  b.name("Frame").name("F").open().close();
  b.open().name("F").close();
  b.close();
  auto s = open_source(b.file(), "b.x");
  ASSERT_TRUE(s);
  auto p = parse(*s);
  ASSERT_TRUE(p) << to_string(p.error());
  ASSERT_EQ(p->objects.size(), 1u);
  const DataObject& o = p->objects[0];
  EXPECT_EQ(o.name, "");
  EXPECT_EQ(o.numbers, (std::vector<double>{2, 1.5, 2.5}));
  ASSERT_EQ(o.children.size(), 2u);
  EXPECT_EQ(o.children[0].name, "F");
  EXPECT_TRUE(o.children[1].is_reference);
  const Template* t = p->templates.find("thing");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->openness, Openness::open);
}

// xfile-format.md §7: the standard templates need no declaration in the file.
TEST(ParserTest, StandardTemplatesAreBuiltIn) {
  const TemplateRegistry& r = standard_templates();
  for (const char* name : {"Frame", "Mesh", "MeshNormals", "AnimationKey", "SkinWeights",
                           "DeclData", "FVFData", "EffectInstance", "XSkinMeshHeader"}) {
    const Template* t = r.find(name);
    ASSERT_NE(t, nullptr) << name;
    EXPECT_TRUE(t->builtin);
  }
  EXPECT_EQ(r.find("AnimationSet")->openness, Openness::restricted);
  EXPECT_EQ(r.find("Frame")->openness, Openness::open);
  EXPECT_EQ(r.find("Vector")->openness, Openness::closed);
}

TEST(ParserTest, RedeclaringAStandardTemplateDifferentlyIsReportedAndIgnored) {
  auto p = parse_text(R"(
template Vector { <3D82AB5E-62DA-11cf-AB39-0020AF71E433> FLOAT x; FLOAT y; }
template Header { <3D82AB43-62DA-11cf-AB39-0020AF71E433> WORD major; WORD minor; DWORD flags; }
Header { 1; 0; 1; }
Mesh { 1; 1;2;3;; 0;; }
)");
  ASSERT_TRUE(p) << to_string(p.error());
  EXPECT_TRUE(has_warning(*p, WarningKind::template_mismatch, "template 'Vector'"));
  EXPECT_FALSE(has_warning(*p, WarningKind::unknown_template, "Header"));
  EXPECT_EQ(p->objects[1].numbers, (std::vector<double>{1, 1, 2, 3, 0}));
}

}  // namespace
}  // namespace xanim::anim::xfile
