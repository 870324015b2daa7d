// SPDX-License-Identifier: MIT
#include "render/device.h"

namespace xanim::render {
namespace {

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "none";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unrecognised error code";
}

}  // namespace

Expected<std::shared_ptr<Device>> Device::create(const DeviceOptions& options) {
  std::string config;
  if (!options.isa.empty()) config = "isa=" + options.isa;
  if (!options.extra_config.empty()) {
    if (!config.empty()) config += ",";
    config += options.extra_config;
  }
  RTCDevice device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (device == nullptr) {
    // A failed rtcNewDevice has no device to attach a callback to; its code is kept in the
    // thread-local slot read by rtcGetDeviceError(NULL).
    const RTCError code = rtcGetDeviceError(nullptr);
    return unexpected(std::string("embree: cannot create device with config \"") + config +
                      "\": " + error_name(code));
  }
  std::shared_ptr<Device> result(new Device());
  result->device_ = device;
  rtcSetDeviceErrorFunction(device, &Device::on_error, result.get());
  if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) {
    result->native_packet_width_ = 16;
  } else if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)) {
    result->native_packet_width_ = 8;
  } else if (rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED)) {
    result->native_packet_width_ = 4;
  }
  Expected<void> s = result->take_error("embree: device setup");
  if (!s.has_value()) return unexpected(s.error());
  return result;
}

Device::~Device() {
  if (device_ != nullptr) rtcReleaseDevice(device_);
}

void Device::on_error(void* user, RTCError code, const char* message) {
  // Runs inside Embree, possibly on a TBB worker: record and return, never throw.
  auto* self = static_cast<Device*>(user);
  try {
    std::lock_guard<std::mutex> lock(self->mutex_);
    if (self->first_error_.empty()) {
      self->first_error_ =
          std::string(error_name(code)) + (message ? ": " : "") + (message ? message : "");
    }
  } catch (...) {
    // Out of memory while formatting: the error code alone still fails the operation.
    std::lock_guard<std::mutex> lock(self->mutex_);
    if (self->first_error_.empty()) self->first_error_.assign(error_name(code));
  }
}

Expected<void> Device::take_error(std::string_view context) {
  std::string error;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    error.swap(first_error_);
  }
  if (error.empty()) return ok();
  std::string message(context);
  message += ": embree ";
  message += error;
  return unexpected(std::move(message));
}

}  // namespace xanim::render
