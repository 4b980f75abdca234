// Ray mode: N rays spread over each primary cone's cap (N = 1: the centre ray), each
// shaded at its exact hit point and averaged. The baseline for speed and, at high N, the
// reference for what cones compute: sample directions are uniform in solid angle over the
// same cap the coverage kernels measure. A hit on a mirror follows the mirror ray, or
// --bounce-rays rays per hit (its share of the pixel's stratified set; one ray each at
// further bounces) spread over the half angle a dull reflection adds: cone mode's reflected
// cone sampled; a hit on glass its
// reflected and refracted rays likewise, split by the same rule (shading/secondary_paths.h).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/geometry/cone_optics.h"
#include "shading/ambient.h"
#include "shading/hybrid.h"
#include "shading/phong.h"
#include "shading/pixel_renderer.h"
#include "shading/secondary_paths.h"
#include "shading/shadow_rays.h"
#include "shading/strata_pairing.h"
#include "shading/texture.h"

namespace ct {

namespace {

// A hash of the pixel (deterministic): the seed of its spiral's rotation and of its rays'
// pairing with the light's and the hemisphere's strata (shading/strata_pairing.h).
uint64_t pixel_hash(int x, int y) {
  uint64_t h = static_cast<uint64_t>(x) * 0x9E3779B97F4A7C15ull ^ (static_cast<uint64_t>(y) + 0x632BE59BD9B4E019ull);
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  return h;
}

// A per-pixel rotation of the sample spiral, so that neighbouring pixels do not share one
// sampling pattern's structured error.
double pixel_rotation(uint64_t hash) { return (hash >> 11) * (1.0 / 9007199254740992.0) * 2.0 * M_PI; }

// Which samples a strata shuffle is for (strata_seed's `which`): the light's and the
// hemisphere's strata are each paired with the rays by a permutation of their own.
constexpr uint64_t kShadowStrata = 1, kAmbientStrata = 2, kBounceStrata = 3;

// Which of a pixel's bounce samples one hit takes over the cap a dull reflection (or
// translucency) adds: the same share as ShadowSamples over a light's cap.
using BounceSamples = ShadowSamples;

class RayRenderer final : public PixelRenderer, public RaySampler {
 public:
  explicit RayRenderer(const RenderSetup& setup)
      : scene_(setup.scene), accel_(setup.accel), camera_(setup.camera), o_(setup.options),
        ambient_enabled_(ambient_enabled(setup.scene, setup.options)),
        ambient_distance_(ambient_distance(setup.scene, setup.options)),
        ambient_by_rays_(ambient_enabled_ && setup.options.ambient == AmbientMethod::cones),
        see_through_(setup.scene.any_transmissive() ? &setup.scene : nullptr) {}

  // Every ray is culled on its own: nothing passes from pixel to pixel, and Warnock lists
  // (cone mode only) do not apply.
  void render_run(const PixelRun& run, RenderScratch&, RenderCounters& counters, PixelResult* out,
                  PixelTrace* traces) const override {
    for (int x = run.x0; x < run.x1; ++x)
      out[x - run.x0] = render_pixel(x, run.y, o_.spp, counters, traces ? &traces[x - run.x0] : nullptr, nullptr, 0);
  }

  PixelResult sample(int x, int y, int spp, RenderCounters& counters, double* error2, int batch) const override {
    return render_pixel(x, y, spp, counters, nullptr, error2, batch);
  }

 private:
  // With `error2`, also the squared error of the colour estimated from the difference of
  // the means of its even and odd samples (each half a spiral of its own): half that
  // difference per channel, squared, averaged over R, G, B; infinite for one sample.
  // Batch b > 0 turns the pixel's spiral (and its shadow and ambient samples) by b golden
  // angles, so that successive batches do not repeat each other's layout.
  PixelResult render_pixel(int x, int y, int spp, RenderCounters& counters, PixelTrace* trace, double* error2,
                           int batch) const {
    const Cone cone = camera_.primary_cone(x, y);
    const ConeFrame frame = ConeFrame::from(cone);
    const int n = std::max(1, spp);
    Vec3 halves[2];
    const uint64_t hash = pixel_hash(x, y);
    const StrataShuffle light_strata(n, strata_seed(hash, batch, kShadowStrata));
    const StrataShuffle hemisphere_strata(n, strata_seed(hash, batch, kAmbientStrata));
    const StrataShuffle bounce_strata(n, strata_seed(hash, batch, kBounceStrata));
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    const double rot = std::fmod(pixel_rotation(hash) + batch * golden, 2.0 * M_PI);
    PixelResult px;
    int hits = 0;
    double depth_sum = 0;
    for (int k = 0; k < n; ++k) {
      Vec3 dir = cone.dir;
      if (n > 1) {
        // Sunflower spiral, equal solid angle per sample: 1 - cos(theta) = u (1 - cos a).
        const double u = (k + 0.5) / n;
        const double vers = u * frame.versin_a;  // 1 - cos(theta)
        const double sin_t = std::sqrt(vers * (2.0 - vers));
        const double phi = rot + k * golden;
        dir = normalize(frame.frame.to_world({sin_t * std::cos(phi), sin_t * std::sin(phi), 1.0 - vers}));
      }
      Ray ray{cone.origin, dir, cone.t_min * dot(cone.dir, camera_.forward()) / dot(dir, camera_.forward()),
              INFINITY};
      RayHit hit;
      ++counters.primary_rays;
      if (!accel_.ray_closest(ray, &hit, &counters.ray_tests)) {
        halves[k & 1] += scene_.background;
        continue;
      }
      ++counters.ray_hits;
      ++hits;
      depth_sum += hit.t;
      const int per_hit = std::max(1, o_.shadow_rays);
      const int light = light_strata(k);
      // Only ambient rays use the hemisphere's strata: no hash for them otherwise.
      const int hemisphere = ambient_by_rays_ ? hemisphere_strata(k) : 0;
      // Nor bounce rays, without --bounces.
      const int per_bounce = std::max(1, o_.bounce_rays);
      const int bounce = o_.bounces > 0 ? bounce_strata(k) : 0;
      const Vec3 c = shade(hit, dir, {light * per_hit, per_hit, n * per_hit, rot},
                           {hemisphere * o_.ambient_rays, o_.ambient_rays, n * o_.ambient_rays, rot},
                           {bounce * per_bounce, per_bounce, n * per_bounce, rot}, PathState{}, counters);
      px.rgb += c;
      halves[k & 1] += c;
    }
    px.alpha = static_cast<double>(hits) / n;
    px.rgb = px.rgb / n + scene_.background * (1.0 - px.alpha);
    if (error2) {
      if (n < 2) {
        *error2 = INFINITY;
      } else {
        const Vec3 d = (halves[0] / ((n + 1) / 2) - halves[1] / (n / 2)) * 0.5;
        *error2 = dot(d, d) / 3.0;
      }
    }
    px.depth = hits ? depth_sum / hits : 0;
    if (trace) trace->cone = cone;
    return px;
  }

  // The colour a ray along `dir` brings back from its hit, at `path` along its path;
  // `shadow`, `ambient` and `bounce` the hit's share of the pixel's samples.
  Vec3 shade(const RayHit& hit, const Vec3& dir, const ShadowSamples& shadow, const AmbientSamples& ambient_samples,
             const BounceSamples& bounce, const PathState& path, RenderCounters& counters) const {
    const Material& m = scene_.materials[scene_.material_of(hit.prim)];
    const ShadowRays shadows(accel_, hit.point, hit.prim, o_.shadows, shadow, counters, see_through_);
    const Vec3 base = albedo(scene_, m, hit.prim, hit.point);
    return m.emission + ambient(m, base, hit, ambient_samples, counters) +
           secondary(hit, m, dir, bounce, path, counters) +
           shade_phong(scene_, m, base, hit.point, hit.normal, -dir, m.shine, shadows);
  }

  // What the hit's mirror reflection and refraction add, as cone mode's secondary()
  // decides which to follow: the mirror (refracted) ray, or the hit's `bounce` share of
  // rays uniform over the cap of reflect_spread (transmit_spread) around it. Each of their
  // hits takes the shadow, ambient and bounce rays of a whole hit.
  Vec3 secondary(const RayHit& hit, const Material& m, const Vec3& dir, const BounceSamples& bounce,
                 const PathState& path, RenderCounters& counters) const {
    const SecondaryPaths p = secondary_paths(m, scene_.material_of(hit.prim), std::fabs(dot(hit.normal, dir)), path,
                                             o_, counters);
    if (p.count() == 0) return {};
    const Vec3 n = dot(hit.normal, dir) < 0 ? hit.normal : -hit.normal;
    Vec3 out;
    if (p.reflected > 0)
      out += follow(hit, normalize(reflect_dir(dir, n)), m.reflect_spread, bounce,
                    {path.depth + 1, p.reflected, path.medium}, counters) *
             p.split.reflect;
    if (p.refracted > 0) {
      if (const std::optional<Beam> b = refract_beam({hit.point, dir, 0, 0}, n, 0, p.split.n_in, p.split.n_out))
        out += follow(hit, b->dir, m.transmit_spread, bounce, {path.depth + 1, p.refracted, p.split.beyond},
                      counters) *
               p.split.transmit;
    }
    return out;
  }

  // The mean of what rays from the hit along `axis` bring back: the axis alone, or with a
  // `spread`, the hit's `share` of the samples over the cap of that half angle around it
  // (one ray per hit is one sample of the cap too, so that a pixel's rays together cover it).
  // Only the first bounce splits into --bounce-rays: each of its rays goes on as one ray per
  // further bounce, on a stratum of the same set that a shuffle drawn from the hit picks
  // (the same stratum would tie the second deflection to the first, a bias). A split at
  // every bounce cost bounce_rays to the power of the depth (16 rays at 4 bounces: 65,536
  // per pixel sample) for a variance the first split already bounds.
  Vec3 follow(const RayHit& hit, const Vec3& axis, double spread, const BounceSamples& share, const PathState& next,
              RenderCounters& counters) const {
    const int count = spread > 0 ? share.count : 1;
    const double sin_a = std::sin(std::min(spread, std::atan(kMaxBeamRate)));
    const int per_hit = std::max(1, o_.shadow_rays);
    const int total = std::max(1, share.total);
    const StrataShuffle onward(total,
                               strata_seed(std::bit_cast<uint64_t>(share.rotation), next.depth, kBounceStrata));
    Vec3 sum;
    for (int i = 0; i < count; ++i) {
      const Vec3 d = spread > 0 ? cap_sample(axis, sin_a, share.first + i, share.total, share.rotation) : axis;
      const Ray ray{hit.point, d, shadow_ray_offset(hit.point), INFINITY};
      ++counters.bounce_rays;
      RayHit seen;
      if (!accel_.ray_closest(ray, &seen, &counters.ray_tests)) {
        sum += scene_.background;
        continue;
      }
      const double at = point_rotation(seen.point);
      sum += shade(seen, d, {0, per_hit, per_hit, at}, {0, o_.ambient_rays, o_.ambient_rays, at},
                   {onward(share.first + i), 1, total, at}, next, counters);
    }
    return sum / count;
  }

  // What the hit reflects of the ambient light (shading/ambient.h): the k-th primary ray of
  // N takes ambient rays [s n, (s + 1) n) of N n, s its stratum (a permutation of its own,
  // shading/strata_pairing.h), so the pixel's rays cover the hemisphere stratified.
  Vec3 ambient(const Material& m, const Vec3& base, const RayHit& hit, const AmbientSamples& samples,
               RenderCounters& counters) const {
    if (!ambient_enabled_ || !(m.kd > 0)) return {};
    if (o_.ambient == AmbientMethod::constant) return ambient_reflected(m, base, scene_.ambient);
    return ambient_reflected(
        m, base, ambient_by_rays(scene_, accel_, hit.point, hit.normal, ambient_distance_, samples, counters));
  }

  const Scene& scene_;
  const Accel& accel_;
  const Camera& camera_;
  const RenderOptions& o_;
  bool ambient_enabled_;      // ambient_enabled()
  double ambient_distance_;   // ambient_distance()
  bool ambient_by_rays_;      // ambient_enabled() with rays over the hemisphere (AmbientMethod::cones)
  const Scene* see_through_;  // the scene when shadow rays must attenuate (ShadowRays)
};

}  // namespace

std::unique_ptr<PixelRenderer> make_ray_renderer(const RenderSetup& setup) {
  return std::make_unique<RayRenderer>(setup);
}

std::unique_ptr<RaySampler> make_ray_sampler(const RenderSetup& setup) {
  return std::make_unique<RayRenderer>(setup);
}

}  // namespace ct
