// SPDX-License-Identifier: MIT
#include "render/device.h"

#include <gtest/gtest.h>

namespace xanim::render {
namespace {

TEST(Device, CreatesAndReportsAPacketWidth) {
  Result<std::shared_ptr<Device>> d = Device::Create();
  ASSERT_TRUE(d.ok()) << d.message();
  const int w = (*d)->native_packet_width();
  EXPECT_TRUE(w == 1 || w == 4 || w == 8 || w == 16) << w;
  EXPECT_TRUE((*d)->TakeError("nothing").ok());
}

TEST(Device, PinnedIsaLimitsThePacketWidth) {
  Result<std::shared_ptr<Device>> d = Device::Create({"sse4.2", ""});
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_LE((*d)->native_packet_width(), 4);
}

TEST(Device, BadConfigurationIsAnError) {
  Result<std::shared_ptr<Device>> d = Device::Create({"", "threads=banana"});
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("embree"), std::string::npos) << d.message();
}

TEST(Device, EmbreeErrorsBecomeStatusesOnce) {
  Result<std::shared_ptr<Device>> d = Device::Create();
  ASSERT_TRUE(d.ok());
  RTCScene scene = rtcNewScene((*d)->handle());
  // REFIT is a geometry-only quality; Embree rejects it for scenes.
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_REFIT);
  const Status s = (*d)->TakeError("setting quality");
  ASSERT_FALSE(s.ok());
  // Embree 3.13 files this under RTC_ERROR_UNKNOWN with a specific message.
  EXPECT_NE(s.message().find("setting quality: embree"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("invalid build quality"), std::string::npos) << s.message();
  EXPECT_TRUE((*d)->TakeError("again").ok());
  rtcReleaseScene(scene);
}

}  // namespace
}  // namespace xanim::render
