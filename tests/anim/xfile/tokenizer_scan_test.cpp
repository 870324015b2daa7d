// SPDX-License-Identifier: MIT
//
// Tokenizer::read_number scans text numbers in place (a fast path that builds no Token) and falls
// back to the token path for anything else. These pin the fast path to the token rules of
// tokenizer.h: separators, comments, `//` ending a word, NUL as whitespace, offsets, errors, and
// the peeked-token fallback. It also converts plain decimals itself (an exact fast path): these
// values must be bit for bit what std::from_chars gives.
#include "anim/xfile/tokenizer.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace xanim::anim::xfile {
namespace {

constexpr std::size_t kHeader = 17;  // "xof 0303txt 0032\n"

Source text_source(const std::string& body) {
  return std::move(*open_source("xof 0303txt 0032\n" + body, "t.x"));
}

std::vector<double> reals(const std::string& body, std::size_t count) {
  Source s = text_source(body);
  Tokenizer t(s);
  std::vector<double> got;
  for (std::size_t i = 0; i < count; ++i) {
    double v = -1;
    std::size_t off = 0;
    EXPECT_TRUE(t.read_number(NumberKind::real, v, off)) << body << " value " << i;
    got.push_back(v);
  }
  return got;
}

TEST(TokenizerScanTest, CommentsAndSeparatorsBetweenNumbers) {
  EXPECT_EQ(reals("1, # c\n 2 // d\n;;3,,\t4", 4), (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(reals("# c\r5 # d\r\n6", 2), (std::vector<double>{5, 6}));
  EXPECT_EQ(reals(std::string("7\0 8", 4), 2), (std::vector<double>{7, 8}));  // NUL separates
}

TEST(TokenizerScanTest, DoubleSlashEndsAWordButALoneSlashBelongsToIt) {
  EXPECT_EQ(reals("4//x\n5", 2), (std::vector<double>{4, 5}));
  Source s = text_source("6/7;");
  Tokenizer t(s);
  double v = 0;
  std::size_t off = 0;
  EXPECT_FALSE(t.read_number(NumberKind::real, v, off));
  ASSERT_TRUE(t.error().has_value());
  EXPECT_NE(t.error()->message.find("'6/7'"), std::string::npos) << t.error()->message;
}

TEST(TokenizerScanTest, OffsetIsWhereTheNumberStartsAndPunctuationFollows) {
  Source s = text_source("  ; 12}");
  Tokenizer t(s);
  double v = 0;
  std::size_t off = 0;
  ASSERT_TRUE(t.read_number(NumberKind::unsigned_int, v, off));
  EXPECT_EQ(v, 12);
  EXPECT_EQ(off, kHeader + 4);
  EXPECT_EQ(t.next().kind, TokenKind::rbrace);
  EXPECT_EQ(t.next().kind, TokenKind::end);
}

TEST(TokenizerScanTest, APeekedWordIsStillReadAsTheNumber) {
  Source s = text_source("3.5 4");
  Tokenizer t(s);
  ASSERT_EQ(t.peek().kind, TokenKind::word);
  double v = 0;
  std::size_t off = 0;
  ASSERT_TRUE(t.read_number(NumberKind::real, v, off));
  EXPECT_EQ(v, 3.5);
  EXPECT_EQ(off, kHeader);
  ASSERT_TRUE(t.read_number(NumberKind::real, v, off));
  EXPECT_EQ(v, 4);
}

TEST(TokenizerScanTest, NonWordsAndEndOfFileAreErrorsNamingWhatWasFound) {
  struct Case {
    std::string body;
    std::string found;
  };
  for (const Case& c : {Case{"; {", "'{'"}, Case{",\"s\"", "string \"s\""},
                        Case{"# only a comment", "end of file"}, Case{"", "end of file"}}) {
    Source s = text_source(c.body);
    Tokenizer t(s);
    double v = 0;
    std::size_t off = 0;
    EXPECT_FALSE(t.read_number(NumberKind::real, v, off)) << c.body;
    ASSERT_TRUE(t.error().has_value()) << c.body;
    EXPECT_NE(t.error()->message.find(c.found), std::string::npos) << t.error()->message;
  }
}

// Integers take the one-pass path only when plainly in range; the limits and the odd spellings
// the general path accepts (a sign, "-0", an integral float) read as before.
TEST(TokenizerScanTest, IntegerLimitsAndSpellings) {
  struct Case {
    std::string word;
    NumberKind kind;
    bool ok;
    double value;
  };
  const Case cases[] = {
      {"4294967295", NumberKind::unsigned_int, true, 4294967295.0},
      {"4294967296", NumberKind::unsigned_int, false, 0},
      {"+7", NumberKind::unsigned_int, true, 7},
      {"-0", NumberKind::unsigned_int, true, 0},
      {"-1", NumberKind::unsigned_int, false, 0},
      {"2.0", NumberKind::unsigned_int, true, 2},
      {"007", NumberKind::unsigned_int, true, 7},
      {"2147483647", NumberKind::signed_int, true, 2147483647.0},
      {"2147483648", NumberKind::signed_int, false, 0},
      {"-2147483648", NumberKind::signed_int, true, -2147483648.0},
      {"-2147483649", NumberKind::signed_int, false, 0},
      {"12x", NumberKind::unsigned_int, false, 0},
      {"-", NumberKind::signed_int, false, 0},
  };
  for (const Case& c : cases) {
    Source s = text_source(c.word + ";");
    Tokenizer t(s);
    double v = -1;
    std::size_t off = 0;
    EXPECT_EQ(t.read_number(c.kind, v, off), c.ok) << c.word;
    if (c.ok) {
      EXPECT_EQ(v, c.value) << c.word;
      EXPECT_EQ(off, kHeader) << c.word;
    }
  }
}

// Decimals of every shape near the fast path's limits (up to 9 digits before, 12 after the point,
// with and without sign and leading zeros), read from 32- and 64-bit text, against from_chars of
// float and double. A mismatch in the last bit would fail here.
TEST(TokenizerScanTest, PlainDecimalsReadExactlyAsFromChars) {
  std::mt19937 rng(20240611);
  std::vector<std::string> words = {
      "0",        "-0",        "0.000000",     "-0.0",          "1.",          ".5",
      "-.25",     "16777215",  "16777216",     "16777217",      "0.1",         "0.3",
      "9999999.", "1234567.8", "0.0000000001", "0.00000000001", "3.4028234e38"};
  for (int i = 0; i < 4000; ++i) {
    std::string w;
    if (rng() % 3 == 0) w += '-';
    int before = static_cast<int>(rng() % 10), after = static_cast<int>(rng() % 13);
    for (int k = 0; k < before; ++k) w += static_cast<char>('0' + rng() % 10);
    if (after > 0 || before == 0) {
      w += '.';
      for (int k = 0; k < std::max(after, 1); ++k) w += static_cast<char>('0' + rng() % 10);
    }
    words.push_back(w);
  }
  for (const char* bits : {"0032", "0064"}) {
    std::string body;
    for (const std::string& w : words) body += w + ";\n";
    Source s = std::move(*open_source(std::string("xof 0303txt ") + bits + "\n" + body, "t.x"));
    Tokenizer t(s);
    for (const std::string& w : words) {
      double v = 0;
      std::size_t off = 0;
      ASSERT_TRUE(t.read_number(NumberKind::real, v, off)) << w;
      double want = 0;
      if (std::strcmp(bits, "0032") == 0) {
        float f = 0;
        auto r = std::from_chars(w.data(), w.data() + w.size(), f);
        ASSERT_EQ(r.ptr, w.data() + w.size()) << w;
        want = f;
      } else {
        auto r = std::from_chars(w.data(), w.data() + w.size(), want);
        ASSERT_EQ(r.ptr, w.data() + w.size()) << w;
      }
      EXPECT_EQ(std::memcmp(&v, &want, sizeof v), 0)
          << bits << " '" << w << "': " << v << " vs " << want;
    }
  }
}

}  // namespace
}  // namespace xanim::anim::xfile
