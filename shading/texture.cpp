#include "shading/texture.h"

#include <cmath>

namespace ct {

PlaneAxes checker_axes(const Vec3& n) {
  int k = 0;
  for (int a = 1; a < 3; ++a)
    if (std::fabs(n[a]) > std::fabs(n[k])) k = a;
  const int i = k == 0 ? 1 : 0;
  const int j = k == 2 ? 1 : 2;
  static constexpr Vec3 kAxes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  // Axis i is never along n (its component is at most n's largest), and axis j is not in
  // the span of n and u, so both projections are far from zero.
  const Vec3 u = normalize(kAxes[i] - n * n[i]);
  const Vec3 v = normalize(kAxes[j] - n * n[j] - u * u[j]);
  return {u, v};
}

Vec3 checker_color(const CheckerTexture& t, const Vec3& normal, const Vec3& point) {
  const PlaneAxes axes = checker_axes(normal);
  const double a = std::floor(dot(point, axes.u) / t.size);
  const double b = std::floor(dot(point, axes.v) / t.size);
  // Parity through fmod, not an integer cast: the square indices may exceed any integer
  // type (a tiny size far from the origin), and fmod of a whole double is exact.
  const bool odd = std::fabs(std::fmod(a, 2.0)) + std::fabs(std::fmod(b, 2.0)) == 1.0;
  return t.colors[odd ? 1 : 0];
}

Vec3 albedo(const Scene& scene, const Material& m, uint32_t prim, const Vec3& point) {
  if (!m.checker) return m.color;
  switch (scene.kind(prim)) {
    case PrimKind::plane: return checker_color(*m.checker, scene.planes[scene.local_index(prim)].normal, point);
    case PrimKind::polygon: return checker_color(*m.checker, scene.polygons[scene.local_index(prim)].normal, point);
    case PrimKind::sphere: break;
  }
  return m.color;
}

}  // namespace ct
