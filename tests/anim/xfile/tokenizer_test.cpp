// SPDX-License-Identifier: MIT
// The tokenizer: text tokens, separators and comments (xfile-format.md §3) and binary tokens
// (xfile-format.md §4); every invalid input first.
#include "anim/xfile/tokenizer.h"

#include "test_util.h"

#include <gtest/gtest.h>

#include <vector>

namespace xanim::anim::xfile {
namespace {

using test::BinaryWriter;

Source text_source(std::string body) {
  return std::move(*open_source("xof 0303txt 0032\n" + body, "t.x"));
}

std::vector<Token> all(Tokenizer& t) {
  std::vector<Token> out;
  for (;;) {
    Token k = t.next();
    out.push_back(k);
    if (k.kind == TokenKind::end || k.kind == TokenKind::error) return out;
  }
}

TEST(TokenizerTest, UnterminatedStringIsAnError) {
  Source s = text_source("TextureFilename { \"abc ; }");
  Tokenizer t(s);
  auto toks = all(t);
  EXPECT_EQ(toks.back().kind, TokenKind::error);
  ASSERT_TRUE(t.error());
  EXPECT_NE(to_string(*t.error()).find("t.x:2:19: unterminated string"), std::string::npos)
      << to_string(*t.error());
}

TEST(TokenizerTest, MalformedGuidIsAnError) {
  Source s = text_source("template X { <1234-5678> }");
  Tokenizer t(s);
  auto toks = all(t);
  EXPECT_EQ(toks.back().kind, TokenKind::error);
  EXPECT_NE(to_string(*t.error()).find("expected a GUID"), std::string::npos);
}

TEST(TokenizerTest, NonNumberWhereANumberIsExpectedIsAnError) {
  Source s = text_source("12; abc;");
  Tokenizer t(s);
  double v = 0;
  std::size_t off = 0;
  ASSERT_TRUE(t.read_number(NumberKind::unsigned_int, v, off));
  EXPECT_EQ(v, 12);
  EXPECT_FALSE(t.read_number(NumberKind::real, v, off));
  EXPECT_NE(to_string(*t.error()).find("t.x:2:5: expected a number, found 'abc'"),
            std::string::npos)
      << to_string(*t.error());
}

TEST(TokenizerTest, NegativeValueForAnUnsignedMemberIsAnError) {
  Source s = text_source("-1;");
  Tokenizer t(s);
  double v = 0;
  std::size_t off = 0;
  EXPECT_FALSE(t.read_number(NumberKind::unsigned_int, v, off));
  EXPECT_NE(to_string(*t.error()).find("out of range"), std::string::npos);
}

// xfile-format.md §4: token ids outside the table are an error.
TEST(TokenizerTest, UnknownBinaryTokenIsAnError) {
  BinaryWriter b;
  b.token(99);
  Source s = std::move(*open_source(b.file(), "b.x"));
  Tokenizer t(s);
  EXPECT_EQ(t.next().kind, TokenKind::error);
  EXPECT_NE(to_string(*t.error()).find("b.x:byte 16: unknown binary token id 99"),
            std::string::npos)
      << to_string(*t.error());
}

TEST(TokenizerTest, TruncatedBinaryTokensAreErrors) {
  for (std::string tail : {std::string("\x01\x00\x05\x00\x00\x00"
                                       "ab",
                                       8),  // name of 5, 2 given
                           std::string("\x06\x00\x03\x00\x00\x00\x01\x00", 8),  // int list
                           std::string("\x05\x00\x01\x02", 4),                  // GUID
                           std::string("\x07", 1)}) {                           // half an id
    Source s = std::move(*open_source("xof 0303bin 0032" + tail, "b.x"));
    Tokenizer t(s);
    EXPECT_EQ(t.next().kind, TokenKind::error);
    ASSERT_TRUE(t.error());
    EXPECT_NE(to_string(*t.error()).find("truncated"), std::string::npos) << to_string(*t.error());
  }
}

TEST(TokenizerTest, HugeBinaryListCountIsAnErrorNotAnAllocation) {
  BinaryWriter b;
  b.token(7);
  b.u32(0xffffffffu);
  Source s = std::move(*open_source(b.file(), "b.x"));
  Tokenizer t(s);
  EXPECT_EQ(t.next().kind, TokenKind::error);
  EXPECT_NE(to_string(*t.error()).find("truncated float list"), std::string::npos);
}

// xfile-format.md §3: `//` and `#` comments, `;` and `,` as interchangeable separators.
TEST(TokenizerTest, TextCommentsSeparatorsAndWords) {
  Source s = text_source(
      "// comment\n# another\nFrame Root{ 1.5;-2,\"a\\\\b\"; "
      "<3D82AB46-62DA-11cf-AB39-0020AF71E433> "
      "} // end\nmesh-guard x.y");
  Tokenizer t(s);
  auto toks = all(t);
  ASSERT_EQ(toks.size(), 14u);
  EXPECT_EQ(toks[0].kind, TokenKind::word);
  EXPECT_EQ(toks[0].text, "Frame");
  EXPECT_EQ(toks[1].text, "Root");
  EXPECT_EQ(toks[2].kind, TokenKind::lbrace);
  EXPECT_EQ(toks[3].text, "1.5");
  EXPECT_EQ(toks[4].kind, TokenKind::semicolon);
  EXPECT_EQ(toks[5].text, "-2");
  EXPECT_EQ(toks[6].kind, TokenKind::comma);
  EXPECT_EQ(toks[7].kind, TokenKind::string);
  EXPECT_EQ(toks[8].kind, TokenKind::semicolon);
  EXPECT_EQ(toks[9].kind, TokenKind::guid);
  EXPECT_EQ(to_string(toks[9].guid), "3D82AB46-62DA-11CF-AB39-0020AF71E433");
  EXPECT_EQ(toks[10].kind, TokenKind::rbrace);
  EXPECT_EQ(toks[11].text, "mesh-guard");
  EXPECT_EQ(toks[12].text, "x.y");
  EXPECT_EQ(toks[13].kind, TokenKind::end);
}

TEST(TokenizerTest, TextNumbersIgnoreSeparatorsAndAcceptVisualCNonFinites) {
  Source s = text_source("1;;,2.0; 3e2 ,,-1.#QNAN0; -1.#IND00 1.#INF00 +4");
  Tokenizer t(s);
  double v = 0;
  std::size_t off = 0;
  std::vector<double> got;
  ASSERT_TRUE(t.read_number(NumberKind::unsigned_int, v, off));
  got.push_back(v);
  ASSERT_TRUE(t.read_number(NumberKind::unsigned_int, v, off));  // "2.0" for an integer
  got.push_back(v);
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(t.read_number(NumberKind::real, v, off));
    got.push_back(v);
  }
  EXPECT_EQ(got, (std::vector<double>{1, 2, 300, 0, 0, 0, 4}));
  EXPECT_EQ(t.sanitized_values(), 3u);
}

TEST(TokenizerTest, ThirtyTwoBitTextRoundsToFloatSixtyFourKeepsDouble) {
  Source s32 = text_source("0.1;");
  Tokenizer t32(s32);
  double v = 0;
  std::size_t off = 0;
  ASSERT_TRUE(t32.read_number(NumberKind::real, v, off));
  EXPECT_EQ(v, static_cast<double>(0.1f));
  Source s64 = std::move(*open_source("xof 0303txt 0064\n0.1;", "t.x"));
  Tokenizer t64(s64);
  ASSERT_TRUE(t64.read_number(NumberKind::real, v, off));
  EXPECT_EQ(v, 0.1);
}

TEST(TokenizerTest, StringsCollapseDoubledBackslashes) {
  Source s = text_source("\"tiny\\\\Tiny_skin.dds\";");
  Tokenizer t(s);
  std::string out;
  std::size_t off = 0;
  ASSERT_TRUE(t.read_string(out, off));
  EXPECT_EQ(out, "tiny\\Tiny_skin.dds");
}

// xfile-format.md §4: numbers come in lists cut wherever the member type changes, not per
// member.
TEST(TokenizerTest, BinaryListsAreWalkedAcrossMembers) {
  BinaryWriter b;
  b.ints({3, 7}).floats({1.5, 2.5}).token(20).ints({9});
  Source s = std::move(*open_source(b.file(), "b.x"));
  Tokenizer t(s);
  double v = 0;
  std::size_t off = 0;
  std::vector<double> got;
  ASSERT_TRUE(t.read_number(NumberKind::unsigned_int, v, off));
  got.push_back(v);
  ASSERT_TRUE(t.read_number(NumberKind::unsigned_int, v, off));
  got.push_back(v);
  ASSERT_TRUE(t.read_number(NumberKind::real, v, off));
  got.push_back(v);
  ASSERT_TRUE(t.read_number(NumberKind::real, v, off));
  got.push_back(v);
  ASSERT_TRUE(t.read_number(NumberKind::unsigned_int, v, off));
  got.push_back(v);
  EXPECT_EQ(got, (std::vector<double>{3, 7, 1.5, 2.5, 9}));
  EXPECT_EQ(t.next().kind, TokenKind::end);
}

TEST(TokenizerTest, BinaryFloatWhereAnIntegerIsNeededIsAnError) {
  BinaryWriter b;
  b.floats({1.5});
  Source s = std::move(*open_source(b.file(), "b.x"));
  Tokenizer t(s);
  double v = 0;
  std::size_t off = 0;
  EXPECT_FALSE(t.read_number(NumberKind::unsigned_int, v, off));
  EXPECT_NE(to_string(*t.error()).find("expected an integer value"), std::string::npos);
}

// xfile-format.md §1 and xfile-format.md §4: the header's float size sets the width of binary float
// lists.
TEST(TokenizerTest, BinarySixtyFourBitFloatsAreDoubles) {
  BinaryWriter b(true);
  b.floats({0.1, -2.25});
  Source s = std::move(*open_source(b.file(), "b.x"));
  Tokenizer t(s);
  double v = 0;
  std::size_t off = 0;
  ASSERT_TRUE(t.read_number(NumberKind::real, v, off));
  EXPECT_EQ(v, 0.1);
  ASSERT_TRUE(t.read_number(NumberKind::real, v, off));
  EXPECT_EQ(v, -2.25);
}

// xfile-format.md §4: a STRING ends in a 2-byte terminator token; GUIDs are DWORD, WORD, WORD,
// 8 bytes.
TEST(TokenizerTest, BinaryNamesStringsAndGuids) {
  BinaryWriter b;
  b.name("")
      .name("Frame")
      .string("a.dds", 19)
      .string("b", 20)
      .guid(0x3D82AB46, 0x62DA, 0x11cf, 0xAB390020AF71E433ull);
  Source s = std::move(*open_source(b.file(), "b.x"));
  Tokenizer t(s);
  auto toks = all(t);
  ASSERT_EQ(toks.size(), 6u);
  EXPECT_EQ(toks[0].kind, TokenKind::name);
  EXPECT_EQ(toks[0].text, "");
  EXPECT_EQ(toks[1].text, "Frame");
  EXPECT_EQ(toks[2].kind, TokenKind::string);
  EXPECT_EQ(toks[2].text, "a.dds");
  EXPECT_EQ(toks[3].text, "b");  // the 2-byte terminators belong to the strings
  EXPECT_EQ(to_string(toks[4].guid), "3D82AB46-62DA-11CF-AB39-0020AF71E433");
  EXPECT_EQ(toks[5].kind, TokenKind::end);
}

}  // namespace
}  // namespace xanim::anim::xfile
