#include "accel/embree/embree_device.h"

#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

namespace ct {

namespace {
std::mutex error_mutex;

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "none";
    case RTC_ERROR_UNKNOWN: return "unknown";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "?";
}
}  // namespace

EmbreeDevice& EmbreeDevice::instance() {
  static EmbreeDevice device;
  return device;
}

EmbreeDevice::EmbreeDevice() {
  // verbose=0: Embree prints nothing itself; its errors come through on_error.
  device_ = rtcNewDevice("verbose=0");
  if (!device_) throw std::runtime_error("Embree: cannot create a device (rtcNewDevice failed)");
  rtcSetDeviceErrorFunction(device_, &EmbreeDevice::on_error, this);
  rtcSetDeviceMemoryMonitorFunction(device_, &EmbreeDevice::on_memory, this);
}

EmbreeDevice::~EmbreeDevice() {
  if (device_) rtcReleaseDevice(device_);
}

std::string EmbreeDevice::version() const {
  const ssize_t v = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_VERSION);
  return std::to_string(v / 10000) + "." + std::to_string((v / 100) % 100) + "." + std::to_string(v % 100);
}

void EmbreeDevice::on_error(void* self, RTCError code, const char* message) {
  auto* d = static_cast<EmbreeDevice*>(self);
  {
    std::lock_guard<std::mutex> lock(error_mutex);
    d->last_error_ = std::string(error_name(code)) + ": " + (message ? message : "");
  }
  d->errors_.fetch_add(1);
  std::fprintf(stderr, "conetrace: embree error: %s: %s\n", error_name(code), message ? message : "");
}

bool EmbreeDevice::on_memory(void* self, ssize_t bytes, bool post) {
  auto* d = static_cast<EmbreeDevice*>(self);
  const int64_t now = d->bytes_.fetch_add(bytes) + bytes;
  int64_t peak = d->peak_.load();
  while (now > peak && !d->peak_.compare_exchange_weak(peak, now)) {
  }
  return true;  // never refuse an allocation: our own limits are checked before building
}

void EmbreeDevice::throw_on_error(const char* what) {
  const uint64_t e = errors_.load();
  if (e == reported_.load()) return;
  reported_.store(e);
  std::lock_guard<std::mutex> lock(error_mutex);
  throw std::runtime_error(std::string("Embree failed while ") + what + ": " + last_error_);
}

}  // namespace ct
