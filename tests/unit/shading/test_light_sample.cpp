// Lights against closed forms and an independent quadrature: the sphere's horizon-clipped
// form factor, the irradiance each light type gives, and Phong shading under them (the
// Phong clamp's own test is in test_texture.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "shading/light_sample.h"
#include "shading/phong.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

// (1/pi) times the integral of max(0, n . w) over the cap of half angle a around the
// direction at angle beta from n: midpoint quadrature in the cap's own polar angles.
double form_factor_quadrature(double beta, double a) {
  const Vec3 n{0, 0, 1};
  const Vec3 axis{std::sin(beta), 0, std::cos(beta)};
  const Frame f = Frame::from_w(axis);
  const int nt = 400, np = 800;
  double sum = 0;
  for (int i = 0; i < nt; ++i) {
    const double t = (i + 0.5) * a / nt;
    for (int j = 0; j < np; ++j) {
      const double p = (j + 0.5) * 2 * M_PI / np;
      const Vec3 w = f.to_world({std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)});
      sum += std::max(0.0, dot(n, w)) * std::sin(t);
    }
  }
  return sum * (a / nt) * (2 * M_PI / np) / M_PI;
}

TEST(LightSample, SphereFormFactorMatchesQuadratureAcrossTheHorizon) {
  for (double a : {0.05, 0.3, 0.8, 1.3}) {
    for (double beta = 0; beta <= M_PI; beta += M_PI / 24) {
      const double exact = sphere_form_factor(std::cos(beta), std::sin(a));
      const double numeric = form_factor_quadrature(beta, a);
      EXPECT_NEAR(exact, numeric, 2e-5 + 1e-4 * numeric) << "a " << a << " beta " << beta;
    }
  }
}

TEST(LightSample, SphereFormFactorAtItsLimits) {
  // Wholly above the horizon: cos(beta) sin^2(a); wholly below: 0; continuous between.
  EXPECT_DOUBLE_EQ(sphere_form_factor(1.0, 0.1), 0.01);
  EXPECT_EQ(sphere_form_factor(-0.5, 0.1), 0.0);
  EXPECT_NEAR(sphere_form_factor(0.1 + 1e-12, 0.1), sphere_form_factor(0.1 - 1e-12, 0.1), 1e-9);
  EXPECT_NEAR(sphere_form_factor(-0.1 + 1e-12, 0.1), 0.0, 1e-9);
  for (double c : {-1.0, -0.3, 0.0, 0.4, 1.0})
    for (double s : {0.0, 1e-9, 0.5, 0.999999, 1.0}) {
      const double f = sphere_form_factor(c, s);
      EXPECT_TRUE(f >= 0 && f <= 1) << c << " " << s;
    }
}

Light point_light(Vec3 p, Vec3 color) {
  Light l;
  l.position = p;
  l.color = color;
  return l;
}

TEST(LightSample, IrradianceOfEachLightType) {
  const Vec3 at{1, 2, 3};
  const Vec3 up{0, 0, 1};
  // NFF's point light: unattenuated.
  const Light nff = point_light(at + Vec3{0, 4, 3}, {0.5, 0.5, 0.5});
  LightSample s = sample_light(nff, at);
  EXPECT_DOUBLE_EQ(s.peak.x, 0.5);
  EXPECT_NEAR(cosine_factor(s, up), 0.6, 1e-15);
  // A point light given by its power: P / (4 pi d^2).
  Light power = nff;
  power.color = Vec3{100, 100, 100} / (4 * M_PI);
  power.falloff = true;
  s = sample_light(power, at);
  EXPECT_NEAR(s.peak.x, 100 / (4 * M_PI * 25), 1e-12);
  // Directional: its colour is the irradiance facing it.
  Light sun;
  sun.type = LightType::directional;
  sun.direction = normalize(Vec3{0, -1, -1});
  sun.color = {2, 2, 2};
  s = sample_light(sun, at);
  EXPECT_FALSE(std::isfinite(s.distance));
  EXPECT_NEAR(cosine_factor(s, up) * s.peak.x, 2 * std::sqrt(0.5), 1e-12);
  // A sphere of radiance L straight above at distance d: L pi (R/d)^2.
  Light ball;
  ball.type = LightType::sphere;
  ball.position = at + Vec3{0, 0, 300};
  ball.radius = 20;
  ball.color = {3, 3, 3};
  s = sample_light(ball, at);
  EXPECT_NEAR(s.peak.x * cosine_factor(s, up), 3 * M_PI * (20.0 / 300) * (20.0 / 300), 1e-12);
  // Inside it: radiance times pi, from every side.
  s = sample_light(ball, ball.position + Vec3{1, 0, 0});
  EXPECT_TRUE(s.inside);
  EXPECT_NEAR(s.peak.x * cosine_factor(s, -up), 3 * M_PI, 1e-12);
}

class Unshadowed final : public LightVisibility {
 public:
  double visibility(const Light&, const LightSample&) const override { return 1.0; }
};

TEST(LightSample, LambertianShadingUnderEachLightType) {
  Scene scene = test::empty_scene(8);
  scene.lights.clear();
  Material m;
  m.color = {0.5, 0.25, 1.0};
  m.kd = 0.8;
  const Vec3 p{0, 0, 0}, n{0, 0, 1}, view{0, 0, 1};
  Light ball;
  ball.type = LightType::sphere;
  ball.position = {0, 300 * std::sin(0.5), 300 * std::cos(0.5)};  // 0.5 rad off the normal
  ball.radius = 20;
  ball.color = {4, 4, 4};
  scene.lights.push_back(ball);
  const Vec3 c = shade_phong(scene, m, m.color, p, n, view, 1, Unshadowed());
  const double sin_a = 20.0 / 300;
  EXPECT_NEAR(c.x, 0.5 * 0.8 * 4 * M_PI * sin_a * sin_a * std::cos(0.5), 1e-12);
  EXPECT_NEAR(c.y, c.x / 2, 1e-15);
  // The Phong lobe under a point light: ks (R.V)^n with R the mirrored light direction.
  scene.lights = {point_light({0, 3, 4}, {1, 1, 1})};
  Material shiny = m;
  shiny.kd = 0;
  shiny.ks = 0.5;
  const Vec3 v = normalize(Vec3{0, -1, 1});
  const Vec3 r{0, -0.6, 0.8};
  const Vec3 spec = shade_phong(scene, shiny, shiny.color, p, n, v, 20, Unshadowed());
  EXPECT_NEAR(spec.x, 0.5 * std::pow(dot(r, v), 20), 1e-12);
}

}  // namespace
}  // namespace ct
