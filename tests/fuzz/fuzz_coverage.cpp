// Fuzzes the coverage kernels (core/coverage/*.cpp) with cones and shapes decoded from the
// bytes. The first byte picks the kernel, the method, whether masks are wanted, and the
// decoding:
// - in range: spreads 1e-9..1.4 rad, coordinates and radii of 1e-6..1e8 (the kernels'
//   documented domain): the fraction must be finite and in [0, 1], the centroid finite, and
//   a quick in/out test that says "miss" must be right (coverage 0);
// - raw: any bit pattern, NaN, infinities and 1e308 included: no crash and no undefined
//   behaviour (the sanitizers watch), and never a finite fraction outside [0, 1] (NaN is
//   the rejection that the loaders' range checks keep from ever reaching a kernel).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/coverage/coverage.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using ct::Vec3;

class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  uint16_t u16() { return static_cast<uint16_t>(byte() | byte() << 8); }
  double unit() { return u16() / 65535.0; }  // [0, 1]
  double raw() {
    uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= uint64_t{byte()} << (8 * i);
    return std::bit_cast<double>(bits);
  }

 private:
  const uint8_t* data_;
  size_t size_, pos_ = 0;
};

struct Decoder {
  Bytes& in;
  bool raw;
  // A magnitude of 1e-6..1e8 (or anything, raw).
  double magnitude() { return raw ? in.raw() : std::pow(10.0, -6 + 14 * in.unit()); }
  double coordinate() {
    if (raw) return in.raw();
    const bool negative = in.byte() & 1;
    return negative ? -magnitude() : magnitude();
  }
  Vec3 point() { return {coordinate(), coordinate(), coordinate()}; }
  // A unit vector, or false when the raw bits give none.
  bool direction(Vec3& out) {
    const Vec3 d = raw ? Vec3{in.raw(), in.raw(), in.raw()}
                       : Vec3{2 * in.unit() - 1, 2 * in.unit() - 1, 2 * in.unit() - 1};
    const double len = ct::length(d);
    if (!std::isfinite(len) || !(len > (raw ? 0 : 1e-3))) return false;
    out = d / len;
    return true;
  }
};

void check(const ct::Coverage& c, bool raw, const char* kernel) {
  if (raw) {
    CT_FUZZ_CHECK(std::isnan(c.fraction) || (c.fraction >= 0 && c.fraction <= 1),
                  std::string(kernel) + ": fraction " + std::to_string(c.fraction));
    return;
  }
  CT_FUZZ_CHECK(std::isfinite(c.fraction) && c.fraction >= 0 && c.fraction <= 1,
                std::string(kernel) + ": fraction " + std::to_string(c.fraction));
  CT_FUZZ_CHECK(std::isfinite(c.cx) && std::isfinite(c.cy), std::string(kernel) + ": centroid");
}

void check_inout(bool inside, const ct::Coverage& c, bool raw, const char* kernel) {
  if (!raw && !inside)
    CT_FUZZ_CHECK(c.fraction == 0,
                  std::string(kernel) + ": in/out test missed coverage " + std::to_string(c.fraction));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const uint8_t mode = in.byte();
  const int kernel = mode & 3;  // 0, 3: polygon (the kernel with the most code)
  const ct::CoverageMethod method = mode & 4 ? ct::CoverageMethod::approx : ct::CoverageMethod::exact;
  const bool want_mask = mode & 8;
  Decoder d{in, (mode & 16) != 0};

  ct::Cone cone;
  cone.origin = d.point();
  if (!d.direction(cone.dir)) return 0;
  // The half angle, log-uniform over 1e-9..1.4 rad (raw: any tangent).
  cone.tan_spread = d.raw ? in.raw() : std::tan(1e-9 * std::pow(1.4e9, in.unit()));
  if (d.raw && !(cone.tan_spread >= 0)) return 0;  // the cone type's own precondition
  cone.virtual_offset = d.raw ? in.raw() : (in.byte() & 1 ? d.magnitude() : 0);
  cone.t_min = d.raw ? in.raw() : (in.byte() & 1 ? d.magnitude() : 0);
  const ct::ConeFrame frame = ct::ConeFrame::from(cone);

  if (kernel == 1) {
    const Vec3 center = d.point();
    const double radius = d.magnitude();
    const ct::Coverage c = ct::coverage_sphere(frame, center, radius, method, want_mask);
    check(c, d.raw, "sphere");
    check_inout(ct::inout_sphere(frame, center, radius), c, d.raw, "sphere");
  } else if (kernel == 2) {
    const Vec3 point = d.point();
    Vec3 normal;
    if (!d.direction(normal)) return 0;
    const ct::Coverage c = ct::coverage_plane(frame, point, normal, method, want_mask);
    check(c, d.raw, "plane");
    check_inout(ct::inout_plane(frame, point, normal), c, d.raw, "plane");
  } else {
    // A planar polygon that is simple: 3..10 vertices around a centre in a plane, sorted by
    // angle (star-shaped), at radii decoded from the bytes.
    const Vec3 center = d.point();
    Vec3 normal;
    if (!d.direction(normal)) return 0;
    const ct::Frame plane = ct::Frame::from_w(normal);
    const int n = 3 + in.byte() % 8;
    std::vector<std::pair<double, double>> polar(n);
    for (auto& [angle, radius] : polar) {
      angle = 2 * M_PI * in.unit();
      radius = d.magnitude();
    }
    std::sort(polar.begin(), polar.end());
    std::vector<Vec3> v;
    for (const auto& [angle, radius] : polar)
      v.push_back(center + plane.u * (radius * std::cos(angle)) + plane.v * (radius * std::sin(angle)));
    const ct::Coverage c = ct::coverage_polygon(frame, v.data(), n, method, want_mask);
    check(c, d.raw, "polygon");
    double bound = 0;
    for (const Vec3& p : v) bound = std::fmax(bound, ct::length(p - center));
    check_inout(ct::inout_polygon(frame, center, bound, center, normal), c, d.raw, "polygon");
  }
  return 0;
}
