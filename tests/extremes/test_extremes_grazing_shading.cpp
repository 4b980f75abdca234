// Primary cones meeting a plane and a sphere at grazing incidence, 0.1 down to 1e-7 rad,
// lit by a point light and by a spherical light on the surface's horizon: every pixel
// finite, colours not negative, alpha in [0, 1], in cone mode (exact and approx coverage,
// per pixel and through Warnock) and ray mode. As the angle goes to 0 the geometry tends
// to a limit (a plane seen edge-on, a sphere tangent to the centre ray), so the centre
// pixel's alpha must tend to that limit's, not jump.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "shading/integrator.h"
#include "tests/unit/render_scene.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

constexpr int kRes = 9;  // odd: the centre pixel's ray is the camera's axis

const double kAngles[] = {0.1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7};

// A camera at (0, 0, 10) looking down -z, a point light and a spherical light on the
// horizon of the grazing surface (its tangent direction `along`, 1e3 away, 1e-7 rad up).
Scene grazing_scene(const Vec3& along, const Vec3& up) {
  Scene s = test::empty_scene(kRes, 10, 30);
  Light l;
  l.type = LightType::sphere;
  l.position = (along * std::cos(1e-7) + up * std::sin(1e-7)) * 1e3;
  l.radius = 1;
  l.visible = false;
  s.lights.push_back(l);
  return s;
}

// Seen edge-on as e -> 0: a plane through the origin whose normal is e from the image's
// y axis, so that the centre ray meets it at grazing angle e.
Scene plane_at(double e) {
  const Vec3 n{0, std::cos(e), std::sin(e)};
  Scene s = grazing_scene({0, -std::sin(e), std::cos(e)}, n);
  test::add_plane(s, {0, 0, 0}, n);
  s.finalize();
  return s;
}

// A sphere of radius 3 centred at x = 3 cos(g): the centre ray (x = 0) meets it at z =
// 3 sin(g) with grazing angle g.
Scene sphere_at(double g) {
  const double r = 3;
  Scene s = grazing_scene({0, 0, 1}, {-1, 0, 0});
  test::add_sphere(s, {r * std::cos(g), 0, 0}, r);
  s.finalize();
  return s;
}

struct Variant {
  const char* name;
  RenderOptions o;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  RenderOptions cone;
  cone.width = cone.height = kRes;
  v.push_back({"cone exact", cone});
  RenderOptions approx = cone;
  approx.coverage = CoverageMethod::approx;
  v.push_back({"cone approx", approx});
  RenderOptions warnock = cone;
  warnock.driver = Driver::warnock;
  v.push_back({"cone warnock", warnock});
  RenderOptions ray = cone;
  ray.mode = RenderMode::ray;
  ray.spp = 16;
  v.push_back({"ray 16 spp", ray});
  return v;
}

RenderResult render(const Scene& scene, const RenderOptions& o) {
  if (o.driver != Driver::warnock) return test::render_scene(scene, o, AccelKind::brute);
  const Camera camera = make_camera(scene, o);
  const std::unique_ptr<Accel> accel = make_accel(AccelKind::brute, scene,
                                                  {camera.eye(), camera.tan_spread(), false});
  return render_warnock({scene, *accel, o}, nullptr);
}

// Every pixel: RGB finite and not negative, alpha in [0, 1], depth finite and not negative.
void expect_valid(const Film& film, const std::string& what) {
  int bad = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const float* p = film.pixel(x, y);
      for (int c : {kR, kG, kB}) bad += !(std::isfinite(p[c]) && p[c] >= 0);
      bad += !(p[kA] >= 0 && p[kA] <= 1);
      bad += !(std::isfinite(p[kDepth]) && p[kDepth] >= 0);
    }
  EXPECT_EQ(bad, 0) << what;
}

float centre_alpha(const Film& film) { return film.pixel(kRes / 2, kRes / 2)[kA]; }

TEST(GrazingShading, PlaneEdgeOnIsFiniteAndTendsToHalfThePixel) {
  for (const Variant& v : variants()) {
    std::vector<double> alphas;
    for (double e : kAngles) {
      const RenderResult r = render(plane_at(e), v.o);
      expect_valid(r.film, std::string("plane ") + v.name + " e " + std::to_string(e));
      alphas.push_back(centre_alpha(r.film));
    }
    std::printf("plane, %s: centre alpha at e = 0.1 .. 1e-7:", v.name);
    for (double a : alphas) std::printf(" %.6f", a);
    std::printf("\n");
    // The edge-on plane covers the image below its horizon, tan e above the axis: the
    // centre pixel's half plus a strip that grows linearly with e (slope k, measured 10.7
    // from e = 1e-3: the footprint's chord over its area). Below that the cones must follow
    // the line to float's resolution of alpha, down to 1e-7; the 16 rays see one half.
    if (v.o.mode == RenderMode::ray) {
      for (size_t i = 2; i < alphas.size(); ++i) EXPECT_EQ(alphas[i], 0.5) << v.name << " e " << kAngles[i];
      continue;
    }
    const double k = (alphas[2] - 0.5) / kAngles[2];
    EXPECT_NEAR(k, 10.7, 0.5) << v.name;
    for (size_t i = 3; i < alphas.size(); ++i)
      EXPECT_NEAR(alphas[i] - 0.5, k * kAngles[i], 1e-6) << v.name << " e " << kAngles[i];
  }
}

TEST(GrazingShading, SphereAtGrazingIncidenceIsFiniteAndContinuous) {
  for (const Variant& v : variants()) {
    std::vector<double> alphas, reds;
    for (double g : kAngles) {
      const RenderResult r = render(sphere_at(g), v.o);
      expect_valid(r.film, std::string("sphere ") + v.name + " g " + std::to_string(g));
      alphas.push_back(centre_alpha(r.film));
      reds.push_back(r.film.pixel(kRes / 2, kRes / 2)[kR]);
    }
    std::printf("sphere, %s: centre alpha, red at g = 0.1 .. 1e-7:", v.name);
    for (size_t i = 0; i < alphas.size(); ++i) std::printf(" %.6f, %.6f;", alphas[i], reds[i]);
    std::printf("\n");
    // The silhouette lies 3 (1 - cos g) ~ 1.5 g^2 from the axis: below 1e-4 rad the
    // pixel's coverage, and what it sees, change by less than 1e-6 per step (cones; rays
    // step at most once).
    const double tol = v.o.mode == RenderMode::ray ? 1.0 / 16 + 1e-6 : 1e-6;
    for (size_t i = 4; i < alphas.size(); ++i) {
      EXPECT_NEAR(alphas[i], alphas[i - 1], tol) << v.name << " g " << kAngles[i];
      EXPECT_NEAR(reds[i], reds[i - 1], tol) << v.name << " g " << kAngles[i];
    }
  }
}

}  // namespace
}  // namespace ct
