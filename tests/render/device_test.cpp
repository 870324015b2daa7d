// SPDX-License-Identifier: MIT
#include "render/device.h"

#include <gtest/gtest.h>

namespace xanim::render {
namespace {

TEST(Device, CreatesAndReportsAPacketWidth) {
  Expected<std::shared_ptr<Device>> d = Device::create();
  ASSERT_TRUE(d.has_value()) << d.error().message;
  const int w = (*d)->native_packet_width();
  EXPECT_TRUE(w == 1 || w == 4 || w == 8 || w == 16) << w;
  EXPECT_TRUE((*d)->take_error("nothing").has_value());
}

TEST(Device, PinnedIsaLimitsThePacketWidth) {
  Expected<std::shared_ptr<Device>> d = Device::create({"sse4.2", ""});
  ASSERT_TRUE(d.has_value()) << d.error().message;
  EXPECT_LE((*d)->native_packet_width(), 4);
}

TEST(Device, BadConfigurationIsAnError) {
  Expected<std::shared_ptr<Device>> d = Device::create({"", "threads=banana"});
  ASSERT_FALSE(d.has_value());
  EXPECT_NE(d.error().message.find("embree"), std::string::npos) << d.error().message;
}

TEST(Device, EmbreeErrorsBecomeStatusesOnce) {
  Expected<std::shared_ptr<Device>> d = Device::create();
  ASSERT_TRUE(d.has_value());
  RTCScene scene = rtcNewScene((*d)->handle());
  // REFIT is a geometry-only quality; Embree rejects it for scenes.
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_REFIT);
  const Expected<void> s = (*d)->take_error("setting quality");
  ASSERT_FALSE(s.has_value());
  // Embree 3.13 files this under RTC_ERROR_UNKNOWN with a specific message.
  EXPECT_NE(s.error().message.find("setting quality: embree"), std::string::npos)
      << s.error().message;
  EXPECT_NE(s.error().message.find("invalid build quality"), std::string::npos)
      << s.error().message;
  EXPECT_TRUE((*d)->take_error("again").has_value());
  rtcReleaseScene(scene);
}

}  // namespace
}  // namespace xanim::render
