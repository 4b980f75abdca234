// Configuration generators for the coverage tests (see test_coverage_configs.h).
#include "tests/unit/core/coverage/test_coverage_configs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ct::testcfg {

double Rng::log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }

Vec3 Rng::unit_vector() {
  const double z = uniform(-1, 1), phi = uniform(0, 2 * M_PI);
  const double r = std::sqrt(std::fmax(0.0, 1 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

ConeFrame make_cone(double a, const Vec3& apex, const Vec3& dir) {
  Cone c;
  c.origin = apex;
  c.dir = dir;
  c.tan_spread = std::tan(a);
  c.virtual_offset = 0;
  return ConeFrame::from(c);
}

ConeFrame random_cone(Rng& rng, double a_min, double a_max) {
  const Vec3 apex{rng.uniform(-100, 100), rng.uniform(-100, 100), rng.uniform(-100, 100)};
  return make_cone(rng.log_uniform(a_min, a_max), apex, rng.unit_vector());
}

Vec3 frame_direction(const ConeFrame& cone, double theta, double phi) {
  return cone.frame.to_world({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
}

Vec3 tangent_point_at_depth(const ConeFrame& cone, double x, double y, double z) {
  return cone.apex + cone.frame.to_world({cone.tan_a * x * z, cone.tan_a * y * z, z});
}

SphereCase random_sphere(Rng& rng, double a_min, double a_max) {
  SphereCase sc;
  sc.cone = random_cone(rng, a_min, a_max);
  const double a = sc.cone.half_angle;
  const double d = rng.log_uniform(1e-3, 1e5);
  const double phi = rng.uniform(0, 2 * M_PI);
  const double u = rng.uniform(0, 1);
  double beta, gamma;
  auto partial_gamma = [&](double b) { return rng.uniform(std::fabs(a - b), std::fmin(a + b, M_PI)); };
  if (u < 0.45) {
    sc.kind = "partial";
    beta = std::fmin(1.45, a * std::pow(10.0, rng.uniform(-1.5, 1.5)));
    gamma = partial_gamma(beta);
  } else if (u < 0.55) {
    sc.kind = "near-outside";
    beta = std::fmin(1.45, a * std::pow(10.0, rng.uniform(-1.5, 1.5)));
    gamma = std::fmin(M_PI, a + beta + rng.uniform(0, 0.3) * a);
  } else if (u < 0.65) {
    sc.kind = "nested";
    beta = std::fmin(1.45, a * std::pow(10.0, rng.uniform(-1.5, 1.5)));
    gamma = rng.uniform(0, std::fabs(a - beta));
  } else if (u < 0.8) {
    sc.kind = "big-close";  // the apex near the surface; with wide cones, centres behind it
    beta = rng.uniform(0.8, 1.55);
    gamma = partial_gamma(beta);
  } else if (u < 0.9) {
    sc.kind = "tiny-at-rim";
    beta = a * std::pow(10.0, rng.uniform(-4, -1.5));
    gamma = partial_gamma(beta);
  } else if (u < 0.95) {
    sc.kind = "apex-inside";
    beta = 0, gamma = rng.uniform(0, M_PI);
  } else {
    sc.kind = "anywhere";
    beta = rng.uniform(1e-3, 1.5);
    gamma = rng.uniform(0, M_PI);
  }
  sc.center = sc.cone.apex + frame_direction(sc.cone, gamma, phi) * d;
  sc.radius = sc.kind == "apex-inside" ? d * rng.uniform(1.001, 3.0) : d * std::sin(beta);
  return sc;
}

PlaneCase random_plane(Rng& rng, double a_min, double a_max) {
  PlaneCase pc;
  pc.cone = random_cone(rng, a_min, a_max);
  const double a = pc.cone.half_angle;
  const double u = rng.uniform(0, 1);
  double h;
  if (u < 0.6) {
    pc.kind = "partial", h = rng.uniform(-a, a);
  } else if (u < 0.8) {
    pc.kind = "near", h = rng.uniform(-1.3 * a, 1.3 * a);
  } else {
    pc.kind = "anywhere", h = rng.uniform(-M_PI / 2, M_PI / 2);
  }
  const double phi = rng.uniform(0, 2 * M_PI);
  // m: unit normal from the apex towards the plane, horizon at angular distance h.
  const Vec3 m = pc.cone.frame.to_world({std::cos(h) * std::cos(phi), std::cos(h) * std::sin(phi), std::sin(h)});
  const double dist = rng.log_uniform(1e-3, 1e5);
  const Vec3 t = normalize(cross(m, rng.unit_vector()));
  pc.point = pc.cone.apex + m * dist + t * (dist * rng.uniform(-10, 10));
  pc.normal = rng.chance(0.5) ? m : -m;
  return pc;
}

std::vector<double> convex_outline(Rng& rng, double cx, double cy, double s, int n) {
  std::vector<double> ang(n);
  for (double& x : ang) x = rng.uniform(0, 2 * M_PI);
  std::sort(ang.begin(), ang.end());
  const double ex = rng.uniform(0.3, 1.0);  // ellipse, still convex
  std::vector<double> out;
  for (double t : ang) out.push_back(cx + s * std::cos(t)), out.push_back(cy + s * ex * std::sin(t));
  return out;
}

std::vector<double> star_outline(Rng& rng, double cx, double cy, double s, int n) {
  std::vector<double> out;
  const double t0 = rng.uniform(0, 2 * M_PI);
  for (int i = 0; i < n; ++i) {
    const double t = t0 + 2 * M_PI * (i + rng.uniform(-0.3, 0.3)) / n;
    const double r = s * (i % 2 == 0 ? rng.uniform(0.7, 1.0) : rng.uniform(0.15, 0.5));
    out.push_back(cx + r * std::cos(t)), out.push_back(cy + r * std::sin(t));
  }
  return out;
}

namespace {

// Lifts a tangent-plane outline onto the plane N.X = N.P0 (frame coordinates): each vertex
// where its ray meets the plane. Empty if some ray misses it.
std::vector<Vec3> lift(const ConeFrame& cone, const std::vector<double>& xy, const Vec3& n_local,
                       const Vec3& p0_local) {
  std::vector<Vec3> v;
  const double np = dot(n_local, p0_local);
  for (size_t i = 0; i + 1 < xy.size(); i += 2) {
    const Vec3 dir{cone.tan_a * xy[i], cone.tan_a * xy[i + 1], 1};
    const double nd = dot(n_local, dir);
    if (!(nd * np > 0)) return {};
    v.push_back(cone.apex + cone.frame.to_world(dir * (np / nd)));
  }
  return v;
}

Vec3 tilted_normal(Rng& rng, double tilt_lo, double tilt_hi) {
  const double tilt = rng.uniform(tilt_lo, tilt_hi), az = rng.uniform(0, 2 * M_PI);
  return {std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), std::cos(tilt)};
}

}  // namespace

PolygonCase random_polygon(Rng& rng, double a_min, double a_max) {
  for (;;) {
    PolygonCase pc;
    pc.cone = random_cone(rng, a_min, a_max);
    const double u = rng.uniform(0, 1);
    const double cr = 1.6 * std::sqrt(rng.uniform(0, 1)), ca = rng.uniform(0, 2 * M_PI);
    const double cx = cr * std::cos(ca), cy = cr * std::sin(ca);
    const double size = rng.log_uniform(0.1, 4.0);
    std::vector<double> xy;
    if (u < 0.3) {
      pc.kind = "triangle", pc.convex = true;
      for (int i = 0; i < 3; ++i)
        xy.push_back(cx + size * rng.uniform(-1, 1)), xy.push_back(cy + size * rng.uniform(-1, 1));
    } else if (u < 0.55) {
      pc.kind = "convex", pc.convex = true;
      xy = convex_outline(rng, cx, cy, size, rng.integer(4, 8));
    } else if (u < 0.8) {
      pc.kind = "star", pc.convex = false;
      xy = star_outline(rng, cx, cy, size, 2 * rng.integer(3, 6));
    }
    if (!xy.empty()) {
      const Vec3 n = tilted_normal(rng, 0, 1.3);
      const Vec3 p0{0, 0, rng.log_uniform(1e-2, 1e3)};
      pc.v = lift(pc.cone, xy, n, p0);
    } else if (u < 0.9) {
      // A plane nearly containing the axis and passing close to the apex: the polygon
      // extends behind the apex.
      pc.kind = "behind-apex";
      pc.convex = rng.chance(0.5);
      const Vec3 n = tilted_normal(rng, 1.2, M_PI / 2);
      const double scale = rng.log_uniform(1e-2, 1e3);
      const Vec3 foot = n * (scale * rng.log_uniform(1e-3, 1.0));
      const Vec3 e1 = normalize(cross(n, Vec3{0, 0, 1})), e2 = cross(n, e1);
      const std::vector<double> o = pc.convex ? convex_outline(rng, 0, 0, 1, rng.integer(3, 7))
                                              : star_outline(rng, 0, 0, 1, 2 * rng.integer(3, 5));
      const double ox = rng.uniform(-1, 1) * scale, oy = rng.uniform(-1, 1) * scale;
      const double s = scale * rng.uniform(1, 10);
      for (size_t i = 0; i + 1 < o.size(); i += 2)
        pc.v.push_back(pc.cone.apex + pc.cone.frame.to_world(foot + e1 * (ox + s * o[i]) + e2 * (oy + s * o[i + 1])));
    } else {
      // A steep plane clipped by z_near in the middle of its depth range.
      pc.kind = "z-near";
      pc.convex = rng.chance(0.5);
      xy = pc.convex ? convex_outline(rng, cx, cy, size, rng.integer(3, 7))
                     : star_outline(rng, cx, cy, size, 2 * rng.integer(3, 5));
      const Vec3 n = tilted_normal(rng, 1.1, 1.45);
      const Vec3 p0{0, 0, rng.log_uniform(1e-2, 1e3)};
      pc.v = lift(pc.cone, xy, n, p0);
      if (!pc.v.empty()) {
        std::vector<double> z;
        for (const Vec3& p : pc.v) z.push_back(dot(p - pc.cone.apex, pc.cone.frame.w));
        std::sort(z.begin(), z.end());
        pc.cone.z_near = z[z.size() / 2] * rng.uniform(0.7, 1.0);
      }
    }
    if (pc.v.size() < 3) continue;
    if (rng.chance(0.5)) std::reverse(pc.v.begin(), pc.v.end());
    return pc;
  }
}

void ErrorTable::add(double a, double err_exact, double err_approx) {
  const int b = band(a);
  exact_[b] = std::fmax(exact_[b], err_exact);
  approx_[b] = std::fmax(approx_[b], err_approx);
  ++count_[b];
}

double ErrorTable::max_exact() const { return *std::max_element(exact_, exact_ + kBands); }
double ErrorTable::max_approx_all() const { return *std::max_element(approx_, approx_ + kBands); }

void ErrorTable::print(const char* title) const {
  static const char* names[kBands] = {"a < 1e-3", "1e-3 <= a < 0.1", "0.1 <= a < 0.5", "0.5 <= a <= 1.4"};
  std::printf("%s: max |kernel - oracle|\n", title);
  for (int b = 0; b < kBands; ++b)
    std::printf("  %-17s n=%5d  exact %.2e  approx %.2e\n", names[b], count_[b], exact_[b], approx_[b]);
}

}  // namespace ct::testcfg
