// SPDX-License-Identifier: MIT
#include "base/expected.h"

#include <memory>
#include <string>
#include <utility>

#include <gtest/gtest.h>

namespace xanim {
namespace {

// --- FileLocation and Error -------------------------------------------------------------------

TEST(FileLocation, EmptyMeansNoFileAndNoLine) {
  EXPECT_TRUE(FileLocation{}.empty());
  EXPECT_FALSE((FileLocation{"a.json", 0, 0}).empty());
  EXPECT_FALSE((FileLocation{"", 3, 0}).empty());
  // A column alone is no place.
  EXPECT_TRUE((FileLocation{"", 0, 7}).empty());
  EXPECT_EQ((FileLocation{"a", 1, 2}), (FileLocation{"a", 1, 2}));
  EXPECT_NE((FileLocation{"a", 1, 2}), (FileLocation{"a", 1, 3}));
}

TEST(Error, ConstructorsFillMessageLocationAndKind) {
  const Error none;
  EXPECT_EQ(none.message, "");
  EXPECT_TRUE(none.where.empty());
  EXPECT_EQ(none.kind, ErrorKind::input);  // the default cause

  const Error text = std::string("bad");
  EXPECT_EQ(text.message, "bad");
  EXPECT_TRUE(text.where.empty());
  EXPECT_EQ(text.kind, ErrorKind::input);

  const Error placed("bad", FileLocation{"s.json", 3, 14});
  EXPECT_EQ(placed.where, (FileLocation{"s.json", 3, 14}));
  EXPECT_EQ(placed.kind, ErrorKind::input);

  const Error classified("disk full", ErrorKind::output);
  EXPECT_TRUE(classified.where.empty());
  EXPECT_EQ(classified.kind, ErrorKind::output);

  const Error all("no", FileLocation{"f", 1, 0}, ErrorKind::usage);
  EXPECT_EQ(all.message, "no");
  EXPECT_EQ(all.where.file, "f");
  EXPECT_EQ(all.kind, ErrorKind::usage);
}

TEST(Error, EqualityComparesEveryField) {
  const Error a("m", FileLocation{"f", 1, 2}, ErrorKind::runtime);
  EXPECT_EQ(a, Error("m", FileLocation{"f", 1, 2}, ErrorKind::runtime));
  EXPECT_NE(a, Error("n", FileLocation{"f", 1, 2}, ErrorKind::runtime));
  EXPECT_NE(a, Error("m", FileLocation{"g", 1, 2}, ErrorKind::runtime));
  EXPECT_NE(a, Error("m", FileLocation{"f", 1, 2}, ErrorKind::input));
}

TEST(Error, WithContextPrefixesTheMessageAndKeepsPlaceAndKind) {
  const Error e("timeline.fps must be > 0", FileLocation{"s.json", 3, 14}, ErrorKind::usage);
  const Error copy = e.with_context("frame 12");  // const&: e is unchanged
  EXPECT_EQ(copy.message, "frame 12: timeline.fps must be > 0");
  EXPECT_EQ(copy.where, e.where);
  EXPECT_EQ(copy.kind, ErrorKind::usage);
  EXPECT_EQ(e.message, "timeline.fps must be > 0");

  Error moved = Error("x", FileLocation{"a", 2, 0}, ErrorKind::cancelled).with_context("b");
  EXPECT_EQ(moved.message, "b: x");
  EXPECT_EQ(moved.where, (FileLocation{"a", 2, 0}));
  EXPECT_EQ(moved.kind, ErrorKind::cancelled);
  // Nested contexts read outermost first.
  EXPECT_EQ(std::move(moved).with_context("c").message, "c: b: x");
}

TEST(Error, ToStringPutsThePlaceFirstAsCompilersDo) {
  EXPECT_EQ(to_string(Error("m", FileLocation{"s.json", 3, 14})), "s.json:3:14: m");
  EXPECT_EQ(to_string(Error("m", FileLocation{"s.json", 3, 0})), "s.json:3: m");
  EXPECT_EQ(to_string(Error("m", FileLocation{"s.json", 0, 0})), "s.json: m");
  EXPECT_EQ(to_string(Error("m", FileLocation{"", 3, 14})), "3:14: m");  // a buffer's line
  EXPECT_EQ(to_string(Error("m", FileLocation{"", 0, 14})), "m");        // a column alone: none
  EXPECT_EQ(to_string(Error("m")), "m");
  EXPECT_EQ(to_string(Error()), "");
  // The kind is not part of the text.
  EXPECT_EQ(to_string(Error("m", ErrorKind::output)), "m");
}

TEST(ErrorKind, ToStringNamesEveryKind) {
  EXPECT_STREQ(to_string(ErrorKind::input), "input");
  EXPECT_STREQ(to_string(ErrorKind::usage), "usage");
  EXPECT_STREQ(to_string(ErrorKind::output), "output");
  EXPECT_STREQ(to_string(ErrorKind::runtime), "runtime");
  EXPECT_STREQ(to_string(ErrorKind::cancelled), "cancelled");
  EXPECT_STREQ(to_string(ErrorKind::external), "external");
  EXPECT_STREQ(to_string(static_cast<ErrorKind>(99)), "?");
  static_assert(to_string(ErrorKind::usage)[0] == 'u');  // usable in constant expressions
}

// --- unexpected() -----------------------------------------------------------------------------

TEST(Unexpected, EveryOverloadBuildsTheError) {
  EXPECT_EQ(unexpected(Error("a", ErrorKind::output)).error(), Error("a", ErrorKind::output));
  EXPECT_EQ(unexpected(std::string("b")).error(), Error("b"));
  EXPECT_EQ(unexpected("c").error(), Error("c"));
  EXPECT_EQ(unexpected("d", FileLocation{"f", 1, 2}).error(), Error("d", FileLocation{"f", 1, 2}));
  EXPECT_EQ(unexpected("e", ErrorKind::runtime).error(), Error("e", ErrorKind::runtime));
  Unexpected u = unexpected("moved");
  const Error taken = std::move(u).error();
  EXPECT_EQ(taken.message, "moved");
}

// --- Expected<T> ------------------------------------------------------------------------------

TEST(Expected, HoldsAValue) {
  Expected<int> v = 3;
  ASSERT_TRUE(v.has_value());
  EXPECT_TRUE(static_cast<bool>(v));
  EXPECT_EQ(v.value(), 3);
  EXPECT_EQ(*v, 3);
  v.value() = 4;  // value() &
  EXPECT_EQ(*v, 4);
  *v = 5;  // operator* &
  EXPECT_EQ(v.value(), 5);
  const Expected<int>& c = v;
  EXPECT_EQ(c.value(), 5);  // value() const&
  EXPECT_EQ(*c, 5);         // operator* const&
  EXPECT_EQ(c.value_or(9), 5);
}

TEST(Expected, DefaultConstructsAValue) {
  const Expected<int> zero;
  ASSERT_TRUE(zero.has_value());
  EXPECT_EQ(*zero, 0);
  const Expected<std::string> empty;
  ASSERT_TRUE(empty.has_value());
  EXPECT_EQ(*empty, "");
}

TEST(Expected, HoldsAnError) {
  Expected<int> e = unexpected("bad", FileLocation{"f", 2, 0});
  EXPECT_FALSE(e.has_value());
  EXPECT_FALSE(static_cast<bool>(e));
  EXPECT_EQ(e.error().message, "bad");  // error() const&
  EXPECT_EQ(e.error().where.line, 2);
  EXPECT_EQ(e.value_or(7), 7);
  EXPECT_EQ(e.value_or(7.9), 7);             // converted to T
  const Error taken = std::move(e).error();  // error() &&
  EXPECT_EQ(taken.message, "bad");
}

TEST(Expected, ConvertsFromWhatTheValueTypeCanBeBuiltFrom) {
  const Expected<std::string> from_literal = "text";  // U&& → T
  EXPECT_EQ(*from_literal, "text");
  const std::string s = "copied";
  const Expected<std::string> from_const = s;  // const T&
  EXPECT_EQ(*from_const, "copied");
  const Expected<std::unique_ptr<int>> from_derived = std::make_unique<int>(8);  // T&&
  EXPECT_EQ(**from_derived, 8);
}

TEST(Expected, MovesItsValueOut) {
  Expected<std::unique_ptr<int>> p = std::make_unique<int>(5);
  std::unique_ptr<int> owned = std::move(p).value();  // value() &&
  ASSERT_NE(owned, nullptr);
  EXPECT_EQ(*owned, 5);
  Expected<std::unique_ptr<int>> q = std::make_unique<int>(6);
  std::unique_ptr<int> star = *std::move(q);  // operator* &&
  EXPECT_EQ(*star, 6);
}

TEST(Expected, ArrowReachesTheValue) {
  Expected<std::string> s = std::string("abc");
  EXPECT_EQ(s->size(), 3u);
  s->push_back('d');
  const Expected<std::string>& c = s;
  EXPECT_EQ(c->size(), 4u);
}

// --- Expected<void> ---------------------------------------------------------------------------

TEST(ExpectedVoid, DefaultAndOkAreSuccess) {
  const Expected<void> d;
  EXPECT_TRUE(d.has_value());
  EXPECT_TRUE(static_cast<bool>(d));
  d.value();  // a no-op on success
  const Expected<void> o = ok();
  EXPECT_TRUE(o.has_value());
}

TEST(ExpectedVoid, HoldsAnError) {
  Expected<void> e = unexpected("nope", ErrorKind::cancelled);
  EXPECT_FALSE(e.has_value());
  EXPECT_FALSE(static_cast<bool>(e));
  EXPECT_EQ(e.error().message, "nope");
  EXPECT_EQ(e.error().kind, ErrorKind::cancelled);
  const Error taken = std::move(e).error();
  EXPECT_EQ(taken, Error("nope", ErrorKind::cancelled));
}

// An error passes from one Expected to another of a different type unchanged.
Expected<int> parse_positive(int v) {
  if (v <= 0) return unexpected("not positive", FileLocation{"in", 1, 1});
  return v;
}
Expected<void> check(int v) {
  auto parsed = parse_positive(v);
  if (!parsed) return unexpected(std::move(parsed).error().with_context("check"));
  return ok();
}

TEST(ExpectedVoid, CarriesAnErrorFromAnotherExpected) {
  EXPECT_TRUE(check(1));
  const Expected<void> failed = check(0);
  ASSERT_FALSE(failed);
  EXPECT_EQ(to_string(failed.error()), "in:1:1: check: not positive");
}

}  // namespace
}  // namespace xanim
