// The coverage oracle (see coverage_oracle.h): adaptive Gauss-Kronrod over the azimuth of
// exactly computed radial extents, in long double.
#include "tests/unit/core/coverage/coverage_oracle.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <queue>
#include <random>
#include <vector>

namespace ct::oracle {
namespace {

constexpr Real kPi = 3.141592653589793238462643383279502884L;

struct V3 {
  Real x, y, z;
};
V3 sub(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Real dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(const V3& a, const V3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 lift(const Vec3& v) { return {v.x, v.y, v.z}; }

// Frame coordinates, in long double, of a world point relative to the apex.
V3 local(const ConeFrame& cone, const Vec3& p) {
  const V3 d = sub(lift(p), lift(cone.apex));
  return {dot(d, lift(cone.frame.u)), dot(d, lift(cone.frame.v)), dot(d, lift(cone.frame.w))};
}
V3 local_dir(const ConeFrame& cone, const Vec3& n) {
  const V3 d = lift(n);
  return {dot(d, lift(cone.frame.u)), dot(d, lift(cone.frame.v)), dot(d, lift(cone.frame.w))};
}

// The cone as the oracle sees it: half-angle from tan_a, in long double.
struct Cap {
  Real tan_a, versin;  // versin = 2 sin^2(a/2)
  explicit Cap(const ConeFrame& c) : tan_a(c.tan_a) {
    const Real h = std::sin(0.5L * std::atan(tan_a));
    versin = 2 * h * h;
  }
};

// cos(theta_1) - cos(theta_2) for s_i = tan(theta_i), 0 <= s1 <= s2, without cancellation.
Real cos_difference(Real s1, Real s2) {
  const Real c1 = std::sqrt(1 + s1 * s1), c2 = std::sqrt(1 + s2 * s2);
  return (s2 - s1) * (s2 + s1) / (c1 * c2 * (c1 + c2));
}

// Measure of a union of disjoint s-intervals within [0, S], divided by versin.
struct Extent {
  Real S, inv_versin, total = 0;
  void add(Real s1, Real s2) {
    s1 = std::max<Real>(s1, 0), s2 = std::min(s2, S);
    if (s2 > s1) total += cos_difference(s1, s2) * inv_versin;
  }
};

// Given the sorted breakpoints in (0, S), adds the sub-intervals whose midpoint is inside.
template <class Inside>
void add_by_midpoints(Extent& e, std::vector<Real>& cuts, Inside&& inside) {
  cuts.push_back(0);
  cuts.push_back(e.S);
  std::sort(cuts.begin(), cuts.end());
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const Real a = cuts[i], b = cuts[i + 1];
    if (b > a && inside(0.5L * (a + b))) e.add(a, b);
  }
}

// ---- Gauss-Kronrod 7/15 (QUADPACK's qk15 nodes and weights) ----
constexpr Real kXgk[8] = {0.991455371120812639206854697526329L, 0.949107912342758524526189684047851L,
                          0.864864423359769072789712788640926L, 0.741531185599394439863864773280788L,
                          0.586087235467691130294144845693013L, 0.405845151377397166906606412076961L,
                          0.207784955007898467600689403773245L, 0.0L};
constexpr Real kWgk[8] = {0.022935322010529224963732008058970L, 0.063092092629978553290700663189204L,
                          0.104790010322250183839876322541518L, 0.140653259715525918745189590510238L,
                          0.169004726639267902826583426598550L, 0.190350578064785409913256402421014L,
                          0.204432940075298892414161999234649L, 0.209482141084727828012999174891714L};
// Gauss weights for the nodes kXgk[1], kXgk[3], kXgk[5], kXgk[7].
constexpr Real kWg[4] = {0.129484966168869693270611432679082L, 0.279705391489276667901467771423780L,
                         0.381830050505118944950369775488975L, 0.417959183673469387755102040816327L};

struct Piece {
  Real a, b, value, error;
  bool operator<(const Piece& o) const { return error < o.error; }
};

template <class F>
Piece gk15(F& f, Real a, Real b) {
  const Real c = 0.5L * (a + b), h = 0.5L * (b - a);
  const Real fc = f(c);
  Real k = fc * kWgk[7], g = fc * kWg[3];
  for (int j = 0; j < 7; ++j) {
    const Real s = f(c - h * kXgk[j]) + f(c + h * kXgk[j]);
    k += kWgk[j] * s;
    if (j % 2 == 1) g += kWg[j / 2] * s;
  }
  return {a, b, k * h, std::fabs((k - g) * h)};
}

// Adaptive: always split the piece with the largest error estimate.
template <class F>
Result integrate(F f, std::vector<Real> breaks, Real tolerance) {
  std::sort(breaks.begin(), breaks.end());
  std::priority_queue<Piece> heap;
  Real value = 0, error = 0;
  for (size_t i = 0; i + 1 < breaks.size(); ++i) {
    if (!(breaks[i + 1] > breaks[i])) continue;
    const Piece p = gk15(f, breaks[i], breaks[i + 1]);
    value += p.value, error += p.error;
    heap.push(p);
  }
  constexpr int kMaxPieces = 40000;
  tolerance *= 2 * kPi;  // on the fraction; the integral is 2 pi times it
  while (error > tolerance && !heap.empty() && static_cast<int>(heap.size()) < kMaxPieces) {
    const Piece p = heap.top();
    heap.pop();
    const Real m = 0.5L * (p.a + p.b);
    if (!(m > p.a && m < p.b)) {  // cannot split further
      heap.push(p);
      break;
    }
    const Piece l = gk15(f, p.a, m), r = gk15(f, m, p.b);
    value += l.value + r.value - p.value;
    error += l.error + r.error - p.error;
    heap.push(l), heap.push(r);
  }
  Result res;
  res.intervals = static_cast<int>(heap.size());
  // Recompute the sums from the pieces (no drift from the running updates).
  value = 0, error = 0;
  while (!heap.empty()) value += heap.top().value, error += heap.top().error, heap.pop();
  res.fraction = value / (2 * kPi);
  res.error = error / (2 * kPi);
  return res;
}

std::vector<Real> uniform_breaks(Real start, int n) {
  std::vector<Real> b;
  for (int i = 0; i <= n; ++i) b.push_back(start + 2 * kPi * i / n);
  return b;
}

// Adds the azimuth `phi` (mapped into [start, start + 2 pi)) to the breakpoints.
void add_break(std::vector<Real>& b, Real start, Real phi) {
  Real t = std::fmod(phi - start, 2 * kPi);
  if (t < 0) t += 2 * kPi;
  b.push_back(start + t);
}

Real clampr(Real x, Real lo, Real hi) { return std::min(hi, std::max(lo, x)); }

}  // namespace

Result sphere(const ConeFrame& cone, const Vec3& center, double radius, Real tolerance) {
  const V3 c = local(cone, center);
  const Real R = radius;
  const Real rho2 = c.x * c.x + c.y * c.y, rho = std::sqrt(rho2);
  const Real d = std::sqrt(rho2 + c.z * c.z);
  if (d <= R) return {1, 0, 0};
  const Cap cap(cone);
  if (cap.tan_a == 0) return {0, 0, 0};
  const Real L2 = rho >= R ? (rho - R) * (rho + R) + c.z * c.z : (d - R) * (d + R);
  const Real C = (R - rho) * (R + rho);
  auto extent = [&](Real phi) {
    // Direction D = (s cos phi, s sin phi, 1): D.c = s u + z; inside iff D.c >= 0 and
    // (D.c)^2 >= |D|^2 L^2, i.e. q(s) = (u^2 - L^2) s^2 + 2 u z s + (R^2 - rho^2) >= 0.
    const Real u = c.x * std::cos(phi) + c.y * std::sin(phi);
    const Real A = u * u - L2, B = u * c.z;
    Extent e{cap.tan_a, 1 / cap.versin};
    std::vector<Real> cuts;
    auto keep = [&](Real s) {
      if (s > 0 && s < e.S) cuts.push_back(s);
    };
    if (A != 0) {
      const Real disc = B * B - A * C;
      if (disc >= 0) {
        const Real q = -(B + std::copysign(std::sqrt(disc), B));
        if (q != 0) keep(q / A), keep(C / q);
      }
    } else if (B != 0) {
      keep(-C / (2 * B));
    }
    if (u != 0) keep(-c.z / u);
    add_by_midpoints(e, cuts, [&](Real s) { return s * u + c.z >= 0 && (A * s + 2 * B) * s + C >= 0; });
    return e.total;
  };
  const Real phic = std::atan2(c.y, c.x);
  std::vector<Real> breaks = uniform_breaks(phic, 16);
  // Kinks where the silhouette crosses the cap's rim: q(S) = 0 as a quadratic in
  // u = rho cos(phi - phic): S^2 u^2 + 2 z S u + (C - L^2 S^2) = 0. A kink between
  // quadrature nodes would be invisible to the error estimate.
  if (rho > 0) {
    const Real S = cap.tan_a, k0 = C - L2 * S * S;
    const Real disc = c.z * c.z - k0;
    if (disc >= 0) {
      const Real u1 = -(c.z + std::copysign(std::sqrt(disc), c.z)) / S;
      const Real u2 = u1 != 0 ? k0 / (S * S * u1) : 0;
      for (Real uu : {u1, u2}) {
        if (std::fabs(uu) > rho) continue;
        const Real w = std::acos(clampr(uu / rho, -1, 1));
        add_break(breaks, phic, phic + w);
        add_break(breaks, phic, phic - w);
      }
    }
  }
  const Real sin_beta = R / d, sin_gamma = rho / d;
  if (sin_gamma > sin_beta) {  // tangent azimuths of the silhouette (sqrt singularities)
    const Real half = std::asin(clampr(sin_beta / sin_gamma, -1, 1));
    // For centres in front of the apex plane the silhouette's extreme azimuths are phic +-
    // half; behind it, where the silhouette wraps around, they are still the tangent planes.
    add_break(breaks, phic, phic + half);
    add_break(breaks, phic, phic - half);
  }
  return integrate(extent, breaks, tolerance);
}

Result plane(const ConeFrame& cone, const Vec3& point, const Vec3& normal, Real tolerance) {
  const V3 p = local(cone, point);
  V3 m = local_dir(cone, normal);
  const Real s0 = dot(p, m);
  if (s0 == 0) return {0, 0, 0};
  if (s0 < 0) m = {-m.x, -m.y, -m.z};
  const Cap cap(cone);
  if (cap.tan_a == 0) return {m.z > 0 ? 1.0L : 0.0L, 0, 0};
  auto extent = [&](Real phi) {
    const Real k = m.x * std::cos(phi) + m.y * std::sin(phi);
    Extent e{cap.tan_a, 1 / cap.versin};
    std::vector<Real> cuts;
    if (k != 0) {
      const Real s = -m.z / k;
      if (s > 0 && s < e.S) cuts.push_back(s);
    }
    add_by_midpoints(e, cuts, [&](Real s) { return s * k + m.z > 0; });
    return e.total;
  };
  const Real phim = std::atan2(m.y, m.x);
  std::vector<Real> breaks = uniform_breaks(phim, 16);
  // Azimuths where the horizon crosses the cap's rim (kinks): k tan a + m.z = 0.
  const Real mxy = std::sqrt(m.x * m.x + m.y * m.y);
  if (mxy > 0) {
    const Real c = -m.z / (mxy * cap.tan_a);
    if (c > -1 && c < 1) {
      add_break(breaks, phim, phim + std::acos(c));
      add_break(breaks, phim, phim - std::acos(c));
    }
  }
  return integrate(extent, breaks, tolerance);
}

Result polygon(const ConeFrame& cone, const Vec3* vertices, int n, Real tolerance) {
  if (n < 3) return {};
  std::vector<V3> v(n);
  for (int i = 0; i < n; ++i) v[i] = local(cone, vertices[i]);
  V3 normal{0, 0, 0};  // Newell
  for (int i = 0, j = n - 1; i < n; j = i++) {
    normal.x += (v[j].y - v[i].y) * (v[j].z + v[i].z);
    normal.y += (v[j].z - v[i].z) * (v[j].x + v[i].x);
    normal.z += (v[j].x - v[i].x) * (v[j].y + v[i].y);
  }
  const Cap cap(cone);
  if (cap.tan_a == 0) return {};
  const Real z_clip = cone.z_near > 0 ? Real(cone.z_near) : 0;
  auto extent = [&](Real phi) {
    const Real cp = std::cos(phi), sp = std::sin(phi);
    const V3 nphi{-sp, cp, 0};
    const V3 line = cross(nphi, normal);  // direction of polygon plane ∩ axial plane
    struct Hit {
      Real key;
      V3 p;
    };
    std::vector<Hit> hits;
    for (int i = 0, j = n - 1; i < n; j = i++) {
      const Real ej = dot(nphi, v[j]), ei = dot(nphi, v[i]);
      if ((ej > 0) == (ei > 0)) continue;
      const Real t = ej / (ej - ei);
      const V3 p{v[j].x + t * (v[i].x - v[j].x), v[j].y + t * (v[i].y - v[j].y), v[j].z + t * (v[i].z - v[j].z)};
      hits.push_back({dot(p, line), p});
    }
    std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.key < b.key; });
    Extent e{cap.tan_a, 1 / cap.versin};
    for (size_t k = 0; k + 1 < hits.size(); k += 2) {
      // Inside segment [P, Q] of the line, in axial coordinates (r along (cp, sp), z).
      Real r1 = hits[k].p.x * cp + hits[k].p.y * sp, z1 = hits[k].p.z;
      Real r2 = hits[k + 1].p.x * cp + hits[k + 1].p.y * sp, z2 = hits[k + 1].p.z;
      // Clip to the half-plane r >= 0 and to z >= z_clip.
      auto clip = [&](Real f1, Real f2) {  // keep f >= 0
        if (f1 < 0 && f2 < 0) return false;
        if (f1 < 0 || f2 < 0) {
          const Real t = f1 / (f1 - f2);
          const Real rn = r1 + t * (r2 - r1), zn = z1 + t * (z2 - z1);
          if (f1 < 0) r1 = rn, z1 = zn;
          else
            r2 = rn, z2 = zn;
        }
        return true;
      };
      if (!clip(r1, r2)) continue;
      if (!clip(z1 - z_clip, z2 - z_clip)) continue;
      // tan(theta) = r / z is monotone along a line that misses the apex.
      auto tan_theta = [](Real r, Real z) { return z > 0 ? r / z : (r > 0 ? Real(INFINITY) : Real(0)); };
      const Real s1 = tan_theta(std::max<Real>(r1, 0), z1), s2 = tan_theta(std::max<Real>(r2, 0), z2);
      e.add(std::min(s1, s2), std::max(s1, s2));
    }
    return e.total;
  };
  const Real start = 0;
  std::vector<Real> breaks = uniform_breaks(start, 16);
  const Real S2 = cap.tan_a * cap.tan_a;
  auto add_point = [&](Real x, Real y) {
    if (x != 0 || y != 0) add_break(breaks, start, std::atan2(y, x));
  };
  for (int i = 0, j = n - 1; i < n; j = i++) {
    add_point(v[i].x, v[i].y);
    // Kinks where the edge crosses the cone's surface X^2 + Y^2 = S^2 Z^2 (a quadratic in
    // the edge parameter), in front of the apex.
    const V3 e = sub(v[i], v[j]);
    const Real qa = e.x * e.x + e.y * e.y - S2 * e.z * e.z;
    const Real qb = v[j].x * e.x + v[j].y * e.y - S2 * v[j].z * e.z;
    const Real qc = v[j].x * v[j].x + v[j].y * v[j].y - S2 * v[j].z * v[j].z;
    const Real qd = qb * qb - qa * qc;
    if (qa != 0 && qd >= 0) {
      const Real q = -(qb + std::copysign(std::sqrt(qd), qb));
      for (Real t : {q / qa, q != 0 ? qc / q : Real(-1)}) {
        if (t < 0 || t > 1) continue;
        const V3 p{v[j].x + t * e.x, v[j].y + t * e.y, v[j].z + t * e.z};
        if (p.z > 0) add_point(p.x, p.y);
      }
    }
    // Where the edge crosses the depth limit.
    const Real fj = v[j].z - z_clip, fi = v[i].z - z_clip;
    if ((fj > 0) != (fi > 0)) {
      const Real t = fj / (fj - fi);
      const Real x = v[j].x + t * (v[i].x - v[j].x), y = v[j].y + t * (v[i].y - v[j].y);
      add_point(x, y);
    }
  }
  // The depth limit's line in the polygon's plane crosses the cone's rim (kinks too):
  // N.x X + N.y Y = N.V0 - N.z z_clip on the circle of radius S z_clip.
  if (z_clip > 0) {
    const Real k = dot(normal, v[0]) - normal.z * z_clip;
    const Real nn = normal.x * normal.x + normal.y * normal.y, r = cap.tan_a * z_clip;
    if (nn > 0 && k * k <= nn * r * r) {
      const Real foot = k / nn, h = std::sqrt(r * r - k * k / nn) / std::sqrt(nn);
      add_point(normal.x * foot - normal.y * h, normal.y * foot + normal.x * h);
      add_point(normal.x * foot + normal.y * h, normal.y * foot - normal.x * h);
    }
  }
  return integrate(extent, breaks, tolerance);
}

bool sphere_hit(const ConeFrame& cone, const Vec3& center, double radius, Real px, Real py) {
  const V3 c = local(cone, center);
  const Real R = radius;
  const Real d2 = dot(c, c);
  if (d2 <= R * R) return true;
  const Real rho2 = c.x * c.x + c.y * c.y;
  const Real L2 = rho2 >= R * R ? (std::sqrt(rho2) - R) * (std::sqrt(rho2) + R) + c.z * c.z : d2 - R * R;
  const V3 D{cone.tan_a * px, cone.tan_a * py, 1};
  // angle(D, c) <= beta: |D x c|^2 (d^2 - R^2) <= R^2 (D.c)^2 with D.c > 0 (the cross
  // product keeps thin cones accurate).
  const Real dc = dot(D, c);
  if (!(dc > 0)) return false;
  const V3 x = cross(D, c);
  return dot(x, x) * L2 <= R * R * dc * dc;
}

bool plane_hit(const ConeFrame& cone, const Vec3& point, const Vec3& normal, Real px, Real py) {
  const V3 p = local(cone, point);
  const V3 m = local_dir(cone, normal);
  const Real s0 = dot(p, m);
  if (s0 == 0) return false;
  const V3 D{cone.tan_a * px, cone.tan_a * py, 1};
  return (s0 > 0) == (dot(D, m) > 0) && dot(D, m) != 0;
}

bool polygon_hit(const ConeFrame& cone, const Vec3* vertices, int n, Real px, Real py) {
  std::vector<V3> v(n);
  for (int i = 0; i < n; ++i) v[i] = local(cone, vertices[i]);
  V3 N{0, 0, 0};
  for (int i = 0, j = n - 1; i < n; j = i++) {
    N.x += (v[j].y - v[i].y) * (v[j].z + v[i].z);
    N.y += (v[j].z - v[i].z) * (v[j].x + v[i].x);
    N.z += (v[j].x - v[i].x) * (v[j].y + v[i].y);
  }
  const V3 D{cone.tan_a * px, cone.tan_a * py, 1};
  const Real nd = dot(N, D);
  if (nd == 0) return false;
  const Real t = dot(N, v[0]) / nd;
  if (!(t > 0)) return false;
  const V3 H{D.x * t, D.y * t, D.z * t};
  if (cone.z_near > 0 ? H.z < cone.z_near : !(H.z > 0)) return false;
  // Even-odd in the coordinate plane most nearly parallel to the polygon.
  const Real ax = std::fabs(N.x), ay = std::fabs(N.y), az = std::fabs(N.z);
  const int drop = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
  auto uv = [&](const V3& p, Real& a, Real& b) {
    if (drop == 0) a = p.y, b = p.z;
    else if (drop == 1)
      a = p.z, b = p.x;
    else
      a = p.x, b = p.y;
  };
  Real hu, hv;
  uv(H, hu, hv);
  bool inside = false;
  for (int i = 0, j = n - 1; i < n; j = i++) {
    Real au, av, bu, bv;
    uv(v[j], au, av);
    uv(v[i], bu, bv);
    if ((av > hv) != (bv > hv)) {
      const Real x = au + (hv - av) * (bu - au) / (bv - av);
      if (hu < x) inside = !inside;
    }
  }
  return inside;
}

double monte_carlo(const ConeFrame& cone, const std::function<bool(Real, Real)>& hit, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const Cap cap(cone);
  long hits = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      // Equal solid angle: versin(theta) uniform in [0, versin(a)], phi uniform.
      const Real vs = (i + uni(rng)) / n * cap.versin;
      const Real phi = (j + uni(rng)) / n * 2 * kPi;
      const Real s = std::sqrt(vs * (2 - vs)) / (1 - vs);
      const Real r = s / cap.tan_a;
      hits += hit(r * std::cos(phi), r * std::sin(phi));
    }
  }
  return static_cast<double>(hits) / (static_cast<double>(n) * n);
}

Real planar_lens_fraction(Real r1, Real r2, Real d, Real gap) {
  // Segment areas r^2 (alpha - sin alpha cos alpha) = r^2 (2 alpha - sin 2 alpha) / 2 from
  // half-angles found with atan2 (no acos near +-1), and the series for small angles.
  if (gap >= r1) return 0;
  if (d + r1 <= r2) return 1;
  if (d + r2 <= r1) return (r2 / r1) * (r2 / r1);
  const Real q = std::sqrt((r1 - gap) * (r1 + gap) * (d + r2 - r1) * (d + r1 + r2));
  const Real alpha1 = std::atan2(q, gap * (d + r2) + r1 * r1);
  const Real alpha2 = std::atan2(q, d * d + r2 * r2 - r1 * r1);
  auto seg = [](Real alpha) {  // (2 alpha - sin 2 alpha) / 2
    const Real u = 2 * alpha;
    if (u > 0.5L) return (u - std::sin(u)) / 2;
    Real term = u * u * u / 6, sum = 0;
    for (int k = 1; k < 30; ++k) {
      sum += term;
      term *= -u * u / ((2 * k + 2) * (2 * k + 3));
    }
    return sum / 2;
  };
  return (r1 * r1 * seg(alpha1) + r2 * r2 * seg(alpha2)) / (kPi * r1 * r1);
}

void gauss_kronrod_monomial(int k, Real& kronrod, Real& gauss) {
  auto f = [k](Real x) { return std::pow(x, k); };
  kronrod = gk15(f, -1, 1).value;
  Real g = f(0) * kWg[3];
  for (int j = 1; j < 7; j += 2) g += kWg[j / 2] * (f(-kXgk[j]) + f(kXgk[j]));
  gauss = g;
}

}  // namespace ct::oracle
