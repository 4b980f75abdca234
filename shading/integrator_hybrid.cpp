#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/util/stats.h"
#include "shading/hybrid.h"
#include "shading/integrator.h"

namespace ct {

namespace {

int channel_index(const Film& film, const std::string& name) {
  const std::vector<std::string>& names = film.channel_names();
  return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
}

double mean_squared_difference(const Vec3& a, const float* p) {
  const double dr = a.x - p[kR], dg = a.y - p[kG], db = a.z - p[kB];
  return (dr * dr + dg * dg + db * db) / 3.0;
}

struct RefineWorker {
  RenderCounters counters;
  HybridCounters hybrid;
};

// One batch of a marked pixel's rays: how many, its mean, and its halves' squared error
// (RaySampler::sample).
struct Batch {
  PixelResult px;
  double n, halves2;
};

// A marked pixel's rays so far, batch by batch, each batch twice the one before and laid
// out anew.
struct PixelRays {
  int x, y;
  std::vector<Batch> batches;
  bool cone_kept = false;
  uint64_t rays() const {
    double n = 0;
    for (const Batch& b : batches) n += b.n;
    return static_cast<uint64_t>(n);
  }
  // The mean of every ray (each batch weighted by its rays), and its per-ray variance
  // (mean over R, G, B) pooled from each batch's halves (one degree of freedom each: a
  // batch of m rays whose halves differ by 2h gives m h^2) and from the batches' spread
  // about the mean (one more per batch but one). One degree of freedom alone falls far
  // below the truth often enough (two halves that quantize a check alike) that, measured
  // on figure 2, pixels stopped by one came out with 5 to 12 times their tolerance.
  PixelResult mean(double* variance) const {
    PixelResult m;
    double n = 0;
    for (const Batch& b : batches) {
      m.rgb += b.px.rgb * b.n;
      m.alpha += b.px.alpha * b.n;
      m.depth += b.px.depth * b.n;
      n += b.n;
    }
    m.rgb = m.rgb / n;
    m.alpha /= n;
    m.depth /= n;
    double pooled = 0;
    for (const Batch& b : batches) {
      const Vec3 d = b.px.rgb - m.rgb;
      pooled += b.n * b.halves2 + (batches.size() > 1 ? b.n * dot(d, d) / 3.0 : 0.0);
    }
    *variance = pooled / (batches.size() > 1 ? 2.0 * batches.size() - 1.0 : 1.0);
    return m;
  }
};

void add_batch(const RaySampler& sampler, PixelRays& p, int spp, RenderCounters& counters) {
  double halves2 = 0;
  const PixelResult px = sampler.sample(p.x, p.y, spp, counters, &halves2, static_cast<int>(p.batches.size()));
  p.batches.push_back({px, static_cast<double>(spp), std::isfinite(halves2) ? halves2 : 0.0});
}

// The first batch of a marked pixel. The cone stands where it agrees with rays that agree
// among themselves, within the even share of the image's error: they found nothing it
// missed, and it has no noise of its own.
void first_batch(const RaySampler& sampler, const RenderOptions& o, double tolerance2, const Film& film,
                 int unsure_channel, PixelRays& p, RenderCounters& counters) {
  add_batch(sampler, p, std::min(kHybridFirstSpp, o.hybrid_max_spp), counters);
  const Batch& b = p.batches.front();
  const float* cone = film.pixel(p.x, p.y);
  const bool texture = static_cast<uint32_t>(cone[unsure_channel]) & kUnsureTexture;
  p.cone_kept = !texture && mean_squared_difference(b.px.rgb, cone) <= tolerance2 && b.halves2 <= tolerance2;
}

// More batches until the pixel has the rays its share of the error asks for: the fewest
// rays in all that meet an image's squared-error allowance A give pixel i rays in
// proportion to its standard deviation s_i, n_i = s_i S / A with S the sum of the s_j,
// each pixel its s_i re-estimated after every batch (`rays_per_sigma` = S / A). True
// when the cap stopped it first.
bool more_batches(const RaySampler& sampler, const RenderOptions& o, double rays_per_sigma, PixelRays& p,
                  RenderCounters& counters) {
  int spp = static_cast<int>(p.batches.back().n);
  while (spp < o.hybrid_max_spp) {
    spp = std::min(2 * spp, o.hybrid_max_spp);
    add_batch(sampler, p, spp, counters);
    double variance = 0;
    p.mean(&variance);
    if (static_cast<double>(p.rays()) >= std::sqrt(variance) * rays_per_sigma) return false;
  }
  return true;
}

void store(const PixelResult& px, float* p) {
  p[kR] = static_cast<float>(px.rgb.x);
  p[kG] = static_cast<float>(px.rgb.y);
  p[kB] = static_cast<float>(px.rgb.z);
  p[kA] = static_cast<float>(px.alpha);
  p[kDepth] = static_cast<float>(px.depth);
}

// Runs `work(i, worker)` for i in [0, n) on the setup's threads, each worker with its own
// counters; where the render is cancelled, `left` counts the i that did not run.
template <class Work>
void for_each_pixel(const RenderSetup& setup, size_t n, tbb::enumerable_thread_specific<RefineWorker>& workers,
                    std::atomic<uint64_t>& left, Work&& work) {
  tbb::task_arena arena(setup.options.threads > 0 ? setup.options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 16), [&](const tbb::blocked_range<size_t>& range) {
      if (cancelled(setup.options)) {
        left += range.size();
        return;
      }
      RefineWorker& w = workers.local();
      for (size_t i = range.begin(); i != range.end(); ++i) work(i, w);
    });
  });
}

}  // namespace

RenderResult render_hybrid(const RenderSetup& setup, Progress* progress) {
  RenderResult r = render_cone_pass(setup, progress);
  const int width = r.film.width(), height = r.film.height();
  const uint64_t pixels = static_cast<uint64_t>(width) * height;
  if (r.pixels_done < pixels) return r;  // cancelled during the cone pass: its pixels stand
  const Stopwatch clock;
  Film& film = r.film;
  const int unsure_channel = channel_index(film, "hybrid.unsure");
  const int rays_channel = channel_index(film, "hybrid.rays");
  HybridCounters& h = r.hybrid;
  std::vector<PixelRays> marked;
  double sum = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float* p = film.pixel(x, y);
      sum += (static_cast<double>(p[kR]) + p[kG] + p[kB]) / 3.0;
      const uint32_t bits = static_cast<uint32_t>(p[unsure_channel]);
      if (!bits) continue;
      marked.push_back({x, y, {}});
      for (int k = 0; k < kUnsureKinds; ++k) h.marked_by[k] += (bits & kUnsureNames[k].bit) != 0;
    }
  h.marked = marked.size();
  h.image_mean = pixels ? sum / static_cast<double>(pixels) : 0;
  // The image's allowance of squared error, E^2 m^2 P (an image of mean 0 allows none:
  // every marked pixel goes to the cap), shared evenly for the first batch's test.
  const double allowance = std::pow(setup.options.target_error * h.image_mean, 2) * static_cast<double>(pixels);
  const double even2 = marked.empty() ? 0 : allowance / static_cast<double>(marked.size());
  h.pixel_tolerance = std::sqrt(even2);
  const std::unique_ptr<RaySampler> sampler = make_ray_sampler(setup);
  tbb::enumerable_thread_specific<RefineWorker> workers;
  std::atomic<uint64_t> left{0};
  for_each_pixel(setup, marked.size(), workers, left, [&](size_t i, RefineWorker& w) {
    first_batch(*sampler, setup.options, even2, film, unsure_channel, marked[i], w.counters);
  });
  // The pixels the rays take, and the sum of their standard deviations by the first batch.
  std::vector<size_t> refined;
  double sigma_sum = 0;
  for (size_t i = 0; i < marked.size(); ++i) {
    if (marked[i].batches.empty() || marked[i].cone_kept) continue;
    refined.push_back(i);
    double variance = 0;
    marked[i].mean(&variance);
    sigma_sum += std::sqrt(variance);
  }
  h.rays_per_sigma = allowance > 0 ? sigma_sum / allowance : INFINITY;
  for_each_pixel(setup, refined.size(), workers, left, [&](size_t i, RefineWorker& w) {
    PixelRays& p = marked[refined[i]];
    w.hybrid.at_max_spp += more_batches(*sampler, setup.options, h.rays_per_sigma, p, w.counters);
  });
  for (PixelRays& p : marked) {
    if (p.batches.empty()) continue;  // cancelled before its first batch
    float* px = film.pixel(p.x, p.y);
    const uint64_t rays = p.rays();
    px[rays_channel] = static_cast<float>(rays);
    h.rays += rays;
    if (p.cone_kept) {
      ++h.cone_kept;
      continue;
    }
    ++h.refined;
    double variance = 0;
    store(p.mean(&variance), px);
  }
  for (const RefineWorker& w : workers) {
    r.counters += w.counters;
    h.at_max_spp += w.hybrid.at_max_spp;
  }
  // Cancelled while refining: the pixels left unrefined are not finished.
  r.pixels_done -= left.load();
  h.refine_s = clock.seconds();
  r.render_s += h.refine_s;
  return r;
}

}  // namespace ct
