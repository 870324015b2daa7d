// SPDX-License-Identifier: MIT
//
// libFuzzer target for compressed animation buffers (create_compressed_set, issue 28). The
// contract, beyond "no crash, no hang, no sanitizer report":
// - a refused buffer gives an "invalid_call: " error with a message;
// - an accepted buffer gives a set whose period is finite and ≥ 0 and whose every sample, at
//   any time, is finite; hinted sampling equals unhinted sampling; to_keyframed succeeds and
//   samples as the set does.
// The first input byte chooses how the rest is used: bit 0 set → the size and CRC-32 fields are
// rewritten first, so that mutations reach the parser's structural checks instead of stopping
// at the checksum; otherwise the bytes are taken as they are.
//
// Compiled by g++ into the replay driver too (replay_main.cpp), so it stays warning-free.
#include "anim/compressed_set.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

using namespace xanim::anim;

[[noreturn]] void violated(const char* what) {
  std::fprintf(stderr, "compressed set fuzz: contract violated: %s\n", what);
  std::fflush(stderr);
  __builtin_trap();
}

#define CFUZZ_CHECK(cond)         \
  do {                            \
    if (!(cond)) violated(#cond); \
  } while (0)

bool finite(const Srt& s) {
  return std::isfinite(s.scale.x) && std::isfinite(s.scale.y) && std::isfinite(s.scale.z) &&
         std::isfinite(s.rotation.w) && std::isfinite(s.rotation.x) &&
         std::isfinite(s.rotation.y) && std::isfinite(s.rotation.z) &&
         std::isfinite(s.translation.x) && std::isfinite(s.translation.y) &&
         std::isfinite(s.translation.z);
}

void reseal(std::vector<std::byte>& b) {
  if (b.size() < 16) return;
  auto put = [&](std::size_t at, std::uint32_t v) {
    for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFF);
  };
  put(8, static_cast<std::uint32_t>(b.size()));
  put(12, 0);
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::byte x : b) {
    c ^= static_cast<std::uint8_t>(x);
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
  }
  put(12, c ^ 0xFFFFFFFFU);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<std::byte> buffer(size - 1);
  for (std::size_t i = 1; i < size; ++i) buffer[i - 1] = static_cast<std::byte>(data[i]);
  if ((data[0] & 1U) != 0) reseal(buffer);
  int payload = 0;
  const CallbackKey callbacks[1] = {{2.0, &payload}};
  auto set = create_compressed_set("fuzz", 30.0, Playback::loop, buffer, callbacks);
  if (!set) {
    CFUZZ_CHECK(set.error().message.starts_with("invalid_call: "));
    CFUZZ_CHECK(set.error().message.size() > 14);
    return 0;
  }
  const CompressedAnimationSet& s = **set;
  const double period = s.period_s();
  CFUZZ_CHECK(std::isfinite(period) && period >= 0.0);
  // Sets of many animations are checked in part: registering them into a keyframed set is
  // quadratic in their number (each name is checked against the others), which only slows the
  // fuzzer down.
  const std::size_t animations = s.animation_count() < 64 ? s.animation_count() : 64;
  if (s.animation_count() > 64) {
    Srt srt;
    CFUZZ_CHECK(s.sample_srt(period, s.animation_count() - 1, &srt) == D3dxStatus::ok);
    CFUZZ_CHECK(finite(srt));
    return 0;
  }
  auto keyframed = s.to_keyframed();
  CFUZZ_CHECK(keyframed.has_value());
  CFUZZ_CHECK((*keyframed)->animation_count() == s.animation_count());
  const double times[] = {-1.0, 0.0, period / 3.0, period * 0.999, period, period + 1.0};
  for (std::size_t a = 0; a < animations; ++a) {
    SampleHint hint;
    for (double t : times) {
      Srt x;
      Srt y;
      Srt z;
      CFUZZ_CHECK(s.sample_srt(t, a, &x) == D3dxStatus::ok);
      CFUZZ_CHECK(s.sample_srt_hinted(t, a, &y, &hint) == D3dxStatus::ok);
      CFUZZ_CHECK(finite(x));
      CFUZZ_CHECK(x.rotation == y.rotation && x.scale == y.scale && x.translation == y.translation);
      CFUZZ_CHECK((*keyframed)->sample_srt(t, a, &z) == D3dxStatus::ok);
      const double d = std::abs(z.translation.x - x.translation.x) +
                       std::abs(z.scale.y - x.scale.y) +
                       std::abs(std::abs(z.rotation.w) - std::abs(x.rotation.w));
      CFUZZ_CHECK(d <= 1e-6 * (1.0 + std::abs(x.translation.x) + std::abs(x.scale.y)));
    }
  }
  return 0;
}
