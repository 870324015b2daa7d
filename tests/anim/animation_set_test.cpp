// SPDX-License-Identifier: MIT
// The AnimationSet interface: a user-defined set plugged into the controller, and the default
// implementations of the extension methods.
#include "anim/animation_set.h"

#include "anim/controller.h"
#include "tests/anim/anim_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace xanim::anim {
namespace {

using testing::Recorder;

// A procedural set: one animation "spinner" translating x = sin(p) over a 2π loop, with one
// callback at π. It implements only the eight base methods.
class SineSet final : public AnimationSet {
 public:
  std::string_view name() const override { return "sine"; }
  double period_s() const override { return 2.0 * std::numbers::pi; }
  double periodic_position_s(double x) const override {
    return periodic_position(Playback::loop, period_s(), x);
  }
  std::size_t animation_count() const override { return 1; }
  D3dxStatus animation_index(std::string_view n, std::size_t* index) const override {
    if (n != "spinner") return D3dxStatus::not_found;
    if (index != nullptr) *index = 0;
    return D3dxStatus::ok;
  }
  D3dxStatus animation_name(std::size_t index, std::string_view* n) const override {
    if (index != 0 || n == nullptr) return D3dxStatus::invalid_call;
    *n = "spinner";
    return D3dxStatus::ok;
  }
  D3dxStatus sample_srt(double p, std::size_t animation, Srt* out) const override {
    if (animation != 0 || out == nullptr) return D3dxStatus::invalid_call;
    *out = Srt{};
    out->translation.x = std::sin(p);
    return D3dxStatus::ok;
  }
  D3dxStatus next_callback(double x, CallbackSearch flags, double* pos,
                           void** payload) const override {
    // Key at π in every loop: positions π + 2πk.
    const double period = period_s();
    const bool backward = has_flag(flags, CallbackSearch::behind_initial_position);
    const bool excluding = has_flag(flags, CallbackSearch::excluding_initial_position);
    double k = backward ? std::floor((x - std::numbers::pi) / period) + 1
                        : std::ceil((x - std::numbers::pi) / period) - 1;
    for (int i = 0; i < 3; ++i, k += backward ? -1 : 1) {
      const double p = std::numbers::pi + k * period;
      const bool ok = backward ? (excluding ? p < x : p <= x) : (excluding ? p > x : p >= x);
      if (ok) {
        if (pos != nullptr) *pos = p;
        if (payload != nullptr) *payload = nullptr;
        return D3dxStatus::ok;
      }
    }
    return D3dxStatus::not_found;
  }
};

TEST(AnimationSetCustom, DrivesTheControllerThroughTheBaseMethods) {
  auto c = *AnimationController::create({1, 1, 1, 1});
  Vec3 t(9.0);
  ASSERT_EQ(c->register_output("spinner", {nullptr, nullptr, nullptr, &t}), D3dxStatus::ok);
  auto set = std::make_shared<SineSet>();
  ASSERT_EQ(c->register_animation_set(set), D3dxStatus::ok);
  ASSERT_EQ(c->set_track_animation_set(0, set), D3dxStatus::ok);
  ASSERT_EQ(c->set_track_enable(0, true), D3dxStatus::ok);
  Recorder r;
  ASSERT_EQ(c->advance_time(std::numbers::pi / 2, &r), D3dxStatus::ok);
  EXPECT_NEAR(t.x, 1.0, 1e-12);
  EXPECT_TRUE(r.events.empty());
  ASSERT_EQ(c->advance_time(3.0 * std::numbers::pi, &r),
            D3dxStatus::ok);  // to 3.5π: crosses π and 3π
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_NEAR(r.events[0].position_s, std::numbers::pi, 1e-12);
  EXPECT_NEAR(r.events[1].position_s, 3.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(r.events[1].global_time_s, 3.0 * std::numbers::pi, 1e-12);
  // The default ResetTime wrap is the periodic position.
  EXPECT_NEAR(set->reset_position_s(7.0), 7.0 - 2.0 * std::numbers::pi, 1e-12);
}

TEST(AnimationSetDefaultOccurrence, UsesNextCallbackWithTheRightFlags) {
  SineSet set;
  CallbackOccurrence occ;
  EXPECT_EQ(set.next_callback_occurrence(CallbackCursor::before_all_at(std::numbers::pi),
                                         Direction::forward, nullptr),
            D3dxStatus::invalid_call);
  ASSERT_EQ(set.next_callback_occurrence(CallbackCursor::before_all_at(std::numbers::pi),
                                         Direction::forward, &occ),
            D3dxStatus::ok);
  EXPECT_EQ(occ.position_s, std::numbers::pi);  // inclusive
  ASSERT_EQ(set.next_callback_occurrence(CallbackCursor::after_all_at(std::numbers::pi),
                                         Direction::forward, &occ),
            D3dxStatus::ok);
  EXPECT_NEAR(occ.position_s, 3.0 * std::numbers::pi, 1e-12);  // exclusive
  ASSERT_EQ(set.next_callback_occurrence(CallbackCursor::after_all_at(std::numbers::pi),
                                         Direction::backward, &occ),
            D3dxStatus::ok);
  EXPECT_EQ(occ.position_s, std::numbers::pi);  // inclusive backwards
  ASSERT_EQ(set.next_callback_occurrence(CallbackCursor::before_all_at(std::numbers::pi),
                                         Direction::backward, &occ),
            D3dxStatus::ok);
  EXPECT_NEAR(occ.position_s, -std::numbers::pi, 1e-12);
}

}  // namespace
}  // namespace xanim::anim
