// Embree's rays in float (--ray-precision float: convex polygons as Embree's float
// triangles) beside the double test (exact), where both exist: rays at two triangles that
// share an edge, aimed at a distance delta (relative to the triangles' size) to either side
// of it, the scene's magnitude from 1e-4 to 1e7, at normal and grazing incidence down to
// 1e-7 rad. Exact must equal brute force bit for bit and never let a ray through the shared
// edge; float may pick the wrong side, or let the ray through the crack between its two
// float triangles (the ray scene is built without RTC_SCENE_FLAG_ROBUST, which Embree's
// manual names for rays shooting through edges of neighbouring primitives), only within a
// few float roundings of the edge, over the sine of the grazing angle. The rates
// are printed as "extremes-rayprec GRAZING MAGNITUDE DELTA FLOAT_WRONG FLOAT_MISS
// EXACT_WRONG" lines for tools/bench/extremes.py.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "accel/accel.h"
#include "core/geometry/ray_intersect.h"
#include "shading/integrator.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

const double kMagnitudes[] = {1e-4, 1e-2, 1, 1e2, 1e4, 1e7};
const double kDeltas[] = {0, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1};

// Two triangles sharing the edge a-b in a tilted plane, size 0.1 m, centred m from the
// origin (so that the coordinates carry the magnitude).
struct Pair {
  explicit Pair(double m) : m(m) {
    centre = Vec3{1, 0.5, 0.25} * m;
    const Vec3 n = normalize(Vec3{0.2, -0.3, 1});
    u = normalize(cross(n, Vec3{0.6, 0.8, 0}));  // along the edge
    v = cross(n, u);                             // across it, toward the second triangle
    normal = n;
    const double l = 0.1 * m;
    const Vec3 a = centre - u * l, b = centre + u * l;
    scene = test::empty_scene(4);
    test::add_polygon(scene, {a, b, centre - v * l});  // the side delta < 0
    test::add_polygon(scene, {b, a, centre + v * l});  // delta > 0
    scene.finalize();
    brute = make_brute_force_accel(scene);
    CullingHints hints{scene.camera.from, 0.01, false};
    exact = make_embree_accel(AccelKind::embree_box, scene, hints);
    hints.float_triangles = true;
    floats = make_embree_accel(AccelKind::embree_box, scene, hints);
  }
  // A ray toward the point `delta` 0.1 m across the edge, `along` along it, arriving at
  // grazing angle `grazing` to the plane, from 0.5 m away.
  Ray ray_at(double delta, double along, double grazing) const {
    const double l = 0.1 * m;
    const Vec3 target = centre + u * (along * l) + v * (delta * l);
    const Vec3 dir = normalize(normal * -std::sin(grazing) + u * (0.6 * std::cos(grazing)) +
                               v * (0.8 * std::cos(grazing)));
    Ray r;
    r.origin = target - dir * (0.5 * m);
    r.dir = dir;
    return r;
  }
  double m;
  Vec3 centre, u, v, normal;
  Scene scene;
  std::unique_ptr<Accel> brute, exact, floats;
};

struct Counts {
  int rays = 0, exact_wrong = 0, float_wrong = 0, exact_miss = 0, float_miss = 0, exact_not_brute = 0;
};

Counts shoot(const Pair& p, double delta, double grazing, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> along(-0.8, 0.8);
  Counts c;
  for (int i = 0; i < n; ++i) {
    for (double sign : {-1.0, 1.0}) {
      if (delta == 0 && sign > 0) continue;
      const Ray r = p.ray_at(sign * delta, along(rng), grazing);
      RayHit hb, he, hf;
      const bool b = p.brute->ray_closest(r, &hb, nullptr);
      const bool e = p.exact->ray_closest(r, &he, nullptr);
      const bool f = p.floats->ray_closest(r, &hf, nullptr);
      ++c.rays;
      c.exact_miss += !e;
      c.float_miss += !f;
      c.exact_not_brute += b != e || hb.prim != he.prim || hb.t != he.t;
      if (delta > 0) {
        const uint32_t want = sign < 0 ? 0u : 1u;
        c.exact_wrong += e && he.prim != want;
        c.float_wrong += f && hf.prim != want;
      }
    }
  }
  return c;
}

std::string short_number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

TEST(RayPrecision, FloatAgreesWithExactAwayFromTheEdgeAndExactNeverLeaks) {
  for (double grazing : {M_PI / 3, 1e-3, 1e-7}) {
    for (double m : kMagnitudes) {
      const Pair p(m);
      for (double delta : kDeltas) {
        SCOPED_TRACE("grazing " + short_number(grazing) + " magnitude " + short_number(m) + " delta " +
                     short_number(delta));
        const Counts c = shoot(p, delta, grazing, 200, 7);
        std::printf("extremes-rayprec %.3g %.3g %.3g %.6f %.6f %.6f\n", grazing, m, delta,
                    double(c.float_wrong) / c.rays, double(c.float_miss) / c.rays, double(c.exact_wrong) / c.rays);
        EXPECT_EQ(c.exact_not_brute, 0);
        EXPECT_EQ(c.exact_miss, 0) << "a ray through the shared edge (exact)";
        // Double resolves the edge to ~1e-15 of the magnitude (more at grazing
        // incidence: the target's error along the ray projects by 1 / sin).
        if (delta >= 1e-8 / std::sin(grazing) * 1e-6) {
          EXPECT_EQ(c.exact_wrong, 0);
        }
        // Float to ~6e-8 of the coordinates (ten times the triangles' size), over the
        // sine of the grazing angle: 1e-6 / sin of the triangle is a few roundings away.
        if (delta >= 1e-6 / std::sin(grazing)) {
          EXPECT_EQ(c.float_wrong, 0);
          EXPECT_EQ(c.float_miss, 0) << "a ray through the triangles (float)";
        }
      }
    }
  }
}

// A 16 x 16 grid of abutting triangle pairs, 0.5 m across, gently curved, m from the origin,
// seen from 2 m away at `elevation` over its plane (pi/2: straight down), with a point light.
Scene grid_scene(double m, double elevation, int res) {
  Scene s = test::empty_scene(res);
  const Vec3 centre = Vec3{1, 0.5, 0.25} * m;
  test::add_triangle_grid(s, 16, 0.25 * m, [&](double x, double y) { return 0.02 * (x * x + y * y) / m; });
  for (Vec3& v : s.vertices) v = v + centre;
  s.camera.at = centre;
  s.camera.from = centre + Vec3{0, -std::cos(elevation), std::sin(elevation)} * (2 * m);
  s.camera.up = {0, 0, 1};
  s.camera.fov_deg = 15;
  s.lights[0].position = centre + Vec3{0.3, -0.4, 1.2} * m;
  s.finalize();
  return s;
}

RenderResult render_rays(const Scene& scene, AccelKind kind, bool float_triangles, int res) {
  RenderOptions o;
  o.width = o.height = res;
  o.mode = RenderMode::ray;
  o.spp = 4;
  const Camera camera = make_camera(scene, o);
  const std::unique_ptr<Accel> accel = make_accel(kind, scene, {camera.eye(), camera.tan_spread(), float_triangles});
  return render_pixels({scene, *accel, o}, nullptr);
}

TEST(RayPrecision, RenderedMeshesAtEveryMagnitude) {
  // Ray mode (primary and shadow rays through Embree) on a triangle mesh at magnitudes
  // 1e-4 .. 1e7, seen from above and at 0.3 rad: exact renders brute force's image bit for
  // bit; float's pixels are all finite and in range and differ in at most 1% of the pixels
  // (float picks the triangle, the double test then recomputes the hit: only rays within
  // float roundings of an edge can differ; measured: none). Grazing rays are the test above's: a
  // mesh seen at 1e-3 rad covers two pixels of a square image.
  const int res = 32;
  for (double elevation : {M_PI / 2, 0.3})
    for (double m : kMagnitudes) {
      const Scene s = grid_scene(m, elevation, res);
      const RenderResult brute = render_rays(s, AccelKind::brute, false, res);
      const RenderResult exact = render_rays(s, AccelKind::embree_box, false, res);
      const RenderResult floats = render_rays(s, AccelKind::embree_box, true, res);
      SCOPED_TRACE("elevation " + short_number(elevation) + " magnitude " + short_number(m));
      int differ = 0, bad = 0, covered = 0;
      for (int y = 0; y < res; ++y)
        for (int x = 0; x < res; ++x) {
          const float* b = brute.film.pixel(x, y);
          const float* e = exact.film.pixel(x, y);
          const float* f = floats.film.pixel(x, y);
          for (int c = kR; c < kCandidates; ++c) EXPECT_EQ(e[c], b[c]) << "exact differs from brute force";
          for (int c : {kR, kG, kB}) bad += !(std::isfinite(f[c]) && f[c] >= 0);
          bad += !(f[kA] >= 0 && f[kA] <= 1) + !(std::isfinite(f[kDepth]) && f[kDepth] >= 0);
          bool same = true;
          for (int c = kR; c < kCandidates; ++c) same &= f[c] == e[c];
          differ += !same;
          covered += e[kA] > 0;
        }
      std::printf("float triangles, elevation %g, magnitude %g: %d of %d pixels differ from exact (%d covered)\n",
                  elevation, m, differ, res * res, covered);
      EXPECT_EQ(bad, 0);
      EXPECT_GT(covered, res * res / 4);
      EXPECT_LE(differ, res * res / 100);
    }
}

}  // namespace
}  // namespace ct
