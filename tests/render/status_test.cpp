// SPDX-License-Identifier: MIT
#include "render/status.h"

#include <memory>

#include <gtest/gtest.h>

namespace xanim::render {
namespace {

TEST(Status, OkAndErrorCarryTheirMessage) {
  const Status ok = Status::Ok();
  EXPECT_TRUE(ok.ok());
  EXPECT_TRUE(static_cast<bool>(ok));
  EXPECT_TRUE(ok.message().empty());
  const Status err = Status::Error("disk full");
  EXPECT_FALSE(err.ok());
  EXPECT_EQ(err.message(), "disk full");
  EXPECT_EQ(err.WithContext("writing a.exr").message(), "writing a.exr: disk full");
  EXPECT_TRUE(ok.WithContext("ignored").ok());
}

TEST(Result, HoldsAValueOrAnError) {
  Result<int> value = 3;
  ASSERT_TRUE(value.ok());
  EXPECT_EQ(*value, 3);
  EXPECT_TRUE(value.status().ok());
  Result<int> error = Status::Error("bad");
  EXPECT_FALSE(error.ok());
  EXPECT_EQ(error.message(), "bad");
  // Move-only values work.
  Result<std::unique_ptr<int>> owned = std::make_unique<int>(5);
  std::unique_ptr<int> taken = std::move(owned).value();
  EXPECT_EQ(*taken, 5);
}

}  // namespace
}  // namespace xanim::render
