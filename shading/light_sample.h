// What one light gives a shading point before shadows: the direction and distance to it,
// the angle it subtends, and the irradiance on a surface of a given normal (closed forms:
// a point's cosine law, and a sphere's exact form factor, clipped by the surface's
// horizon). Shadows (shadow rays or cones) then scale it by the visible fraction of the
// light.
#pragma once

#include "core/scene.h"
#include "core/vec3.h"

namespace ct {

struct LightSample {
  Vec3 dir;             // unit, toward the light's centre
  double distance;      // to the centre; INFINITY for a directional light
  double sin_a = 0;     // sine of the angle the light's radius subtends; 0 for points
  Vec3 peak;            // irradiance on a surface facing the light (normal along dir)
  bool inside = false;  // the point lies inside a spherical light: lit from every side
};

LightSample sample_light(const Light& light, const Vec3& point);

// Irradiance at `normal` over the peak's: cos(theta) for a point, the form factor of the
// part of the sphere above the horizon over pi sin^2(a) for a sphere. In [0, 1].
double cosine_factor(const LightSample& s, const Vec3& normal);

// The form factor (the cosine-weighted solid angle over pi) of a sphere that subtends
// angle a (sin_a = sin a) with its centre at angle beta from the normal (cos_beta),
// counting only what lies above the horizon: cos(beta) sin^2(a) where all of it does.
double sphere_form_factor(double cos_beta, double sin_a);

}  // namespace ct
