// SPDX-License-Identifier: MIT
// Owner of the Embree device and the bridge from Embree's error callback to Expected<void>.
//
// One Device may serve many scenes; scenes keep it alive through a shared_ptr. Embree reports
// errors through a callback that can run on any thread (TBB workers during builds). The
// callback only records the first message; library code collects it with take_error() after
// each group of Embree calls, so no exception ever travels through Embree or a render loop.
// The record is per device: if two threads drive scenes of one device at the same time, an
// error may be reported by the other thread's operation. Give each such thread its own Device
// when exact attribution matters.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include <embree3/rtcore.h>

#include "base/expected.h"

namespace xanim::render {

struct DeviceOptions {
  // Pins Embree's kernels to one instruction set ("sse4.2", "avx", "avx2", "avx512"); empty
  // picks the best one the CPU supports. Pinning makes images reproducible across machines
  // (SSE-only kernels differ from AVX2/AVX-512 at a few grazing pixels).
  std::string isa;
  // Extra text appended to Embree's configuration string (e.g. "verbose=1"); empty for none.
  std::string extra_config;
};

class Device {
 public:
  // Creates the Embree device and installs the error callback. Fails with Embree's message
  // for an unknown ISA or an unsupported CPU.
  static Expected<std::shared_ptr<Device>> create(const DeviceOptions& options = {});

  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  RTCDevice handle() const { return device_; }

  // Returns the first Embree error recorded since the previous call, prefixed by `context`,
  // and clears it; ok when there was none. Thread-safe. Allocates only to report an error, so
  // per-frame code can call it freely.
  Expected<void> take_error(std::string_view context);

  // Widest ray packet (16, 8, 4 or 1) the selected kernels trace natively.
  int native_packet_width() const { return native_packet_width_; }

 private:
  Device() = default;
  static void on_error(void* user, RTCError code, const char* message);

  RTCDevice device_ = nullptr;
  int native_packet_width_ = 1;
  std::mutex mutex_;
  std::string first_error_;
};

}  // namespace xanim::render
