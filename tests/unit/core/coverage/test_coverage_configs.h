// Configurations for the coverage tests: cones, and spheres, planes and polygons placed
// relative to them (partial overlaps mostly, plus the cases around them), from a seeded
// generator so every failure is reproducible.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/cone.h"
#include "core/vec3.h"

namespace ct::testcfg {

class Rng {
 public:
  explicit Rng(uint64_t seed) : gen_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen_); }
  double log_uniform(double a, double b);
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }
  bool chance(double p) { return uniform(0, 1) < p; }
  Vec3 unit_vector();

 private:
  std::mt19937_64 gen_;
};

// A cone with half-angle a (tan_spread = tan a), apex and unit axis given, z_near = 0.
ConeFrame make_cone(double a, const Vec3& apex, const Vec3& dir);
// Random apex in [-100, 100]^3, random axis, half-angle log-uniform in [a_min, a_max].
ConeFrame random_cone(Rng& rng, double a_min, double a_max);
// World direction at polar angle theta, azimuth phi about the cone's axis.
Vec3 frame_direction(const ConeFrame& cone, double theta, double phi);
// World point on the ray through normalized tangent point (x, y) at axial depth z.
Vec3 tangent_point_at_depth(const ConeFrame& cone, double x, double y, double z);

struct SphereCase {
  ConeFrame cone;
  Vec3 center;
  double radius;
  std::string kind;
};
SphereCase random_sphere(Rng& rng, double a_min = 1e-6, double a_max = 1.4);

struct PlaneCase {
  ConeFrame cone;
  Vec3 point, normal;
  std::string kind;
};
PlaneCase random_plane(Rng& rng, double a_min = 1e-6, double a_max = 1.4);

struct PolygonCase {
  ConeFrame cone;
  std::vector<Vec3> v;
  bool convex;
  std::string kind;
};
PolygonCase random_polygon(Rng& rng, double a_min = 1e-6, double a_max = 1.4);

// 2D outlines in normalized tangent coordinates (centre c, size s).
std::vector<double> convex_outline(Rng& rng, double cx, double cy, double s, int n);  // x0 y0 x1 y1 ...
std::vector<double> star_outline(Rng& rng, double cx, double cy, double s, int n);

// Max |kernel - oracle| by spread band, for the random-configuration tests to print.
class ErrorTable {
 public:
  static constexpr int kBands = 4;  // a < 1e-3, < 0.1, < 0.5, <= 1.5
  void add(double a, double err_exact, double err_approx);
  double max_exact() const;
  double max_approx(int band) const { return approx_[band]; }
  double max_approx_all() const;
  static int band(double a) { return a < 1e-3 ? 0 : a < 0.1 ? 1 : a < 0.5 ? 2 : 3; }
  void print(const char* title) const;

 private:
  double exact_[kBands] = {}, approx_[kBands] = {};
  int count_[kBands] = {};
};

}  // namespace ct::testcfg
