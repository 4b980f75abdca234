// The Embree gateway's device: one RTCDevice for the process, its error callback routed to
// our log (stderr, counted) and its memory-monitor callback to our stats. Only accel/
// files include this header (and with it Embree).
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>

#include <embree3/rtcore.h>

#include "core/vec3.h"

namespace ct {

class EmbreeDevice {
 public:
  static EmbreeDevice& instance();
  RTCDevice get() const { return device_; }
  int64_t bytes_in_use() const { return bytes_.load(); }
  int64_t peak_bytes() const { return peak_.load(); }
  uint64_t errors() const { return errors_.load(); }
  std::string version() const;
  // Throws std::runtime_error with Embree's last message if an error was reported since
  // the previous call.
  void throw_on_error(const char* what);

 private:
  EmbreeDevice();
  ~EmbreeDevice();
  static void on_error(void* self, RTCError code, const char* message);
  static bool on_memory(void* self, ssize_t bytes, bool post);

  RTCDevice device_ = nullptr;
  std::atomic<int64_t> bytes_{0}, peak_{0};
  std::atomic<uint64_t> errors_{0};
  std::atomic<uint64_t> reported_{0};
  std::string last_error_;
};

// Bounds rounded outward to float, so that float boxes still contain the double geometry.
inline float round_down(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -INFINITY);
  return f;
}
inline float round_up(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, INFINITY);
  return f;
}

// The largest coordinate magnitude of a box's corners: what the float rounding of the box,
// and of rays that start in it, is relative to.
inline double max_abs(const Box3& b) {
  const double x = std::fmax(std::fabs(b.lo.x), std::fabs(b.hi.x));
  const double y = std::fmax(std::fabs(b.lo.y), std::fabs(b.hi.y));
  const double z = std::fmax(std::fabs(b.lo.z), std::fabs(b.hi.z));
  return std::fmax(std::fmax(x, y), z);
}

}  // namespace ct
