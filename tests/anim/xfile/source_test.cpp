// SPDX-License-Identifier: MIT
// The 16-byte header (xfile-format.md §1) and the MSZIP layer (xfile-format.md §5): every invalid
// input first, then what must work.
#include "anim/xfile/source.h"

#include "test_util.h"

#include <gtest/gtest.h>

namespace xanim::anim::xfile {
namespace {

using test::mszip;

std::string open_error(std::string bytes) {
  auto s = open_source(std::move(bytes), "f.x");
  return s ? std::string("(opened)") : to_string(s.error());
}

TEST(SourceTest, EmptyFileIsAnErrorNamingTheFile) {
  std::string e = open_error("");
  EXPECT_NE(e.find("f.x"), std::string::npos) << e;
  EXPECT_NE(e.find("empty file"), std::string::npos) << e;
}

TEST(SourceTest, ShortHeaderIsAnError) {
  EXPECT_NE(open_error("xof 0303").find("truncated header"), std::string::npos);
}

TEST(SourceTest, WrongMagicIsAnError) {
  std::string e = open_error("xox 0303txt 0032\n");
  EXPECT_NE(e.find("byte 0"), std::string::npos) << e;
  EXPECT_NE(e.find("'xof '"), std::string::npos) << e;
}

TEST(SourceTest, NonDigitVersionIsAnError) {
  EXPECT_NE(open_error("xof 03a3txt 0032\n").find("byte 4"), std::string::npos);
}

TEST(SourceTest, UnknownFormatIsAnError) {
  std::string e = open_error("xof 0303cmp 0032\n");
  EXPECT_NE(e.find("byte 8"), std::string::npos) << e;
  EXPECT_NE(e.find("'cmp '"), std::string::npos) << e;
}

TEST(SourceTest, UnknownFloatSizeIsAnError) {
  EXPECT_NE(open_error("xof 0303txt 0016\n").find("byte 12"), std::string::npos);
}

TEST(SourceTest, MszipWithoutSizeIsAnError) {
  EXPECT_NE(open_error("xof 0303tzip0032").find("truncated MSZIP header"), std::string::npos);
}

TEST(SourceTest, MszipDeclaredSizeSmallerThanHeaderIsAnError) {
  std::string f = "xof 0303tzip0032";
  f += std::string("\x05\x00\x00\x00", 4);
  EXPECT_NE(open_error(f).find("smaller than the 16-byte header"), std::string::npos);
}

TEST(SourceTest, MszipDeclaredSizeBeyondWhatTheFileCanHoldIsAnError) {
  // A 1 MiB claim in a 30-byte file is rejected before anything is reserved.
  std::string f = mszip("xof 0303tzip0032", "Frame {}\n");
  f[16] = f[17] = f[19] = '\0';
  f[18] = '\x10';
  EXPECT_NE(open_error(f).find("more than the"), std::string::npos) << open_error(f);
}

TEST(SourceTest, MszipDeclaredSizeAboveTheLimitIsAnError) {
  std::string f = mszip("xof 0303tzip0032", std::string(40000, ' '));
  SourceLimits limits;
  limits.max_decompressed_bytes = 1000;
  auto s = open_source(f, "f.x", limits);
  ASSERT_FALSE(s);
  EXPECT_NE(to_string(s.error()).find("exceeds the limit"), std::string::npos);
}

TEST(SourceTest, MszipMissingSignatureIsAnError) {
  std::string f = mszip("xof 0303tzip0032", "Frame {}\n");
  f[24] = 'X';
  std::string e = open_error(f);
  EXPECT_NE(e.find("byte 20: MSZIP chunk 1"), std::string::npos) << e;
  EXPECT_NE(e.find("'CK'"), std::string::npos) << e;
}

TEST(SourceTest, MszipTruncatedChunkIsAnError) {
  std::string f = mszip("xof 0303tzip0032", std::string(1000, 'a') + "Frame {}\n");
  f.resize(f.size() - 3);
  std::string e = open_error(f);
  EXPECT_NE(e.find("runs past the end"), std::string::npos) << e;
}

TEST(SourceTest, MszipTruncatedChunkHeaderIsAnError) {
  std::string f = mszip("xof 0303tzip0032", "Frame {}\n");
  f += "\x01\x00";
  EXPECT_NE(open_error(f).find("truncated chunk header"), std::string::npos);
}

TEST(SourceTest, MszipCorruptDeflateDataIsAnError) {
  std::string body;
  for (int i = 0; i < 2000; ++i) body += "Frame f" + std::to_string(i) + " {}\n";
  std::string f = mszip("xof 0303tzip0032", body);
  for (std::size_t i = 40; i < 60; ++i) f[i] = static_cast<char>(f[i] ^ 0x5a);
  std::string e = open_error(f);
  EXPECT_NE(e.find("MSZIP chunk 1"), std::string::npos) << e;
}

TEST(SourceTest, MszipChunkShorterThanItsHeaderSaysIsAnError) {
  std::string f = mszip("xof 0303tzip0032", "Frame {}\n");
  f[20] = static_cast<char>(f[20] + 1);  // uncompressed size one more than the data
  f[16] = static_cast<char>(f[16] + 1);  // and the total to match
  std::string e = open_error(f);
  EXPECT_NE(e.find("inflates to 9 bytes, its header says 10"), std::string::npos) << e;
}

TEST(SourceTest, MszipTotalNotMatchingChunksIsAnError) {
  std::string f = mszip("xof 0303tzip0032", "Frame {}\n");
  f[16] = static_cast<char>(f[16] + 1);
  EXPECT_NE(open_error(f).find("the file declares"), std::string::npos);
}

TEST(SourceTest, TextHeaderLineRemainderIsSkipped) {
  auto s = open_source("xof 0303txt 0032 trailing words\nFrame {}", "f.x");
  ASSERT_TRUE(s) << to_string(s.error());
  EXPECT_EQ(s->data().substr(s->body_begin()), "\nFrame {}");
  EXPECT_EQ(s->format().encoding, Encoding::text);
  EXPECT_EQ(s->format().float_bits, 32);
  EXPECT_EQ(format_name(s->format()), "txt");
}

TEST(SourceTest, HeaderFieldsAreRead) {
  auto s = open_source("xof 0302bin 0064", "f.x");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->format().major_version, 3);
  EXPECT_EQ(s->format().minor_version, 2);
  EXPECT_EQ(s->format().encoding, Encoding::binary);
  EXPECT_EQ(s->format().float_bits, 64);
  EXPECT_EQ(format_name(s->format()), "bin");
}

TEST(SourceTest, MultiChunkMszipChainsTheDictionary) {
  // Repetitive data makes later chunks refer back into the previous chunk's output, so decoding
  // them without the dictionary would fail.
  std::string body;
  for (int i = 0; i < 6000; ++i) body += "Frame frame_" + std::to_string(i % 50) + " {}\n";
  ASSERT_GT(body.size(), 3u * 32768u);
  std::string f = mszip("xof 0303tzip0032", body);
  auto s = open_source(f, "f.x");
  ASSERT_TRUE(s) << to_string(s.error());
  EXPECT_EQ(s->data(), body);
  EXPECT_EQ(s->format().mszip_chunks, (body.size() + 32767) / 32768);
  EXPECT_EQ(s->format().compression, Compression::mszip);
  EXPECT_EQ(format_name(s->format()), "tzip");
}

TEST(SourceTest, TextLocationsAreLineAndColumn) {
  auto s = open_source("xof 0303txt 0032\nab\r\ncd\n", "f.x");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->describe(17), "2:1");
  EXPECT_EQ(s->describe(22), "3:2");
  EXPECT_EQ(s->error_at(22, "oops"), Error("oops", FileLocation{"f.x", 3, 2}));  // the place apart
  EXPECT_EQ(to_string(s->error_at(22, "oops")), "f.x:3:2: oops");
}

TEST(SourceTest, BinaryLocationsAreByteOffsets) {
  auto s = open_source("xof 0303bin 0032abcd", "f.x");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->describe(18), "byte 18");
  // A byte offset is no line and column: it stays in the message, the place empty.
  EXPECT_EQ(s->error_at(18, "oops"), Error("f.x:byte 18: oops"));
  auto z = open_source(mszip("xof 0303bzip0032", "abcd"), "z.x");
  ASSERT_TRUE(z);
  EXPECT_EQ(z->describe(2), "byte 2 of the decompressed data");
}

}  // namespace
}  // namespace xanim::anim::xfile
