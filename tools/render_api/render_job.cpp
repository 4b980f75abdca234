#include "tools/render_api/render_job.h"

#include <cmath>

#include "core/film.h"
#include "core/image_io/deep_exr.h"
#include "core/limits.h"
#include "core/util/resource_limits.h"
#include "core/util/stats.h"
#include "shading/render_setup.h"

namespace ct::api {

namespace {

// What the render needs at its peak, estimated before the accelerator and the film are
// built: the scene (already loaded), the accelerator, the film with its AOVs and the
// `extra_channels` a render adds (twice: the EXR writer's copy, larger than the old and
// the new film side by side while Film::add_channel grows it), the PNG's display
// encoding, the deep samples at their most (`deep_samples` a pixel; twice: the deep
// writer's encoding), and what the libraries map at start-up.
void check_render_memory(const Scene& scene, AccelKind kind, const Camera& camera, bool film_needed,
                         int extra_channels, bool png, int deep_samples, uint64_t limit) {
  constexpr uint64_t kLibraries = uint64_t{160} << 20;
  const uint64_t pixels = film_needed ? static_cast<uint64_t>(camera.width()) * static_cast<uint64_t>(camera.height())
                                      : 0;
  const uint64_t channels = uint64_t{kBaseChannels} + static_cast<uint64_t>(extra_channels);
  const uint64_t film = pixels * (2 * channels * sizeof(float) + (png ? 3 * sizeof(float) + 3 : 0)) +
                        (deep_samples > 0 ? 2 * deep_image_bytes_bound(pixels, deep_samples) : 0);
  const uint64_t accel = accel_memory_estimate(kind, scene);
  const uint64_t scene_bytes = scene.memory_bytes();
  const uint64_t needed = kLibraries + scene_bytes + accel + film;
  if (needed <= limit) return;
  std::string what = "the scene (" + format_bytes(scene_bytes) + "), the " + name_of(kind) + " accelerator (" +
                     format_bytes(accel) + "), the " + std::to_string(camera.width()) + "x" +
                     std::to_string(camera.height()) + " film (" + format_bytes(film) + ") and the libraries (" +
                     format_bytes(kLibraries) + ")";
  std::string hint;
  if (kind == AccelKind::embree_fatray) hint = "; --accel embree-box needs less";
  throw UsageError("the render " + over_memory_limit(needed, what, limit) + hint);
}

// The camera, refused when the scene's own resolution is too large (--res is checked when
// parsed).
Camera checked_camera(const Scene& scene, const RenderOptions& o) {
  Camera camera = make_camera(scene, o);
  if (static_cast<long long>(camera.width()) * camera.height() > kMaxImagePixels) {
    const std::string message = "the scene's resolution " + std::to_string(camera.width()) + "x" +
                                std::to_string(camera.height()) + " exceeds " + std::to_string(kMaxImagePixels) +
                                " pixels (" + std::to_string(kMaxSquareImageSide) + "x" +
                                std::to_string(kMaxSquareImageSide) + "); render it smaller with --res";
    if (scene.camera.resolution_loc.file) throw SceneError({{scene.camera.resolution_loc, message, {}}});
    throw UsageError(message);
  }
  return camera;
}

// Ray mode's rays: each primary ray's hit traces --shadow-rays rays toward each spherical
// light that casts shadows (one toward the others, not counted: they cannot multiply) and,
// with --ambient cones under a sky that is not black, --ambient-rays ambient rays; where
// a material reflects and --bounces allows, every hit may be a mirror's: the first
// reflection traces --bounce-rays rays (one where no material widens its reflection) and
// each of them one ray per further bounce (glass: a reflected and a refracted ray at every
// level), each hitting as primary rays do.
void check_ray_budget(const RenderOptions& o, const Scene& scene, const Camera& camera, long long max_rays) {
  if (o.mode != RenderMode::ray) return;
  int spheres = 0;
  for (const Light& l : scene.lights) spheres += l.type == LightType::sphere && l.casts_shadows && o.shadows;
  const bool sky = o.ambient == AmbientMethod::cones &&
                   (scene.ambient.x > 0 || scene.ambient.y > 0 || scene.ambient.z > 0);
  const double per_hit = static_cast<double>(spheres) * o.shadow_rays + (sky ? o.ambient_rays : 0);
  const double primary = static_cast<double>(camera.width()) * camera.height() * o.spp;
  bool reflects = false, transmits = false, widens = false;
  for (const Material& m : scene.materials) {
    reflects = reflects || m.reflect > 0 || m.transmittance > 0;
    transmits = transmits || m.transmittance > 0;
    widens = widens || (m.reflect > 0 && m.reflect_spread > 0) || (m.transmittance > 0 && m.transmit_spread > 0);
  }
  double paths = 1;  // rays along reflections and refractions per primary ray, at most (itself included)
  if (reflects) {
    const double split = transmits ? 2.0 : 1.0;
    double level = 1;
    for (int d = 0; d < o.bounces; ++d) paths += level *= split * (d == 0 && widens ? o.bounce_rays : 1);
  }
  const double rays = primary * paths * (1.0 + per_hit);
  if (rays > static_cast<double>(max_rays)) {
    std::string what = std::to_string(static_cast<long long>(primary)) + " primary rays";
    std::string each;
    if (spheres > 0)
      each = std::to_string(o.shadow_rays) + " shadow rays toward each of " + std::to_string(spheres) +
             " spherical lights";
    if (sky) each += (each.empty() ? "" : " and ") + std::to_string(o.ambient_rays) + " ambient rays";
    if (paths > 1)
      each += (each.empty() ? "" : " and ") + std::string("up to ") +
              std::to_string(static_cast<long long>(paths - 1)) + " reflected and refracted rays";
    if (!each.empty())
      what = std::to_string(static_cast<long long>(rays)) + " rays (" + what + ", each with " + each + ")";
    throw UsageError("--spp " + std::to_string(o.spp) + " at " + std::to_string(camera.width()) + "x" +
                     std::to_string(camera.height()) + " asks for " + what + ", over the limit of " +
                     std::to_string(max_rays) + " (--max-rays raises it)");
  }
}

}  // namespace

void parse_resolution(const std::string& s, int* w, int* h) {
  const size_t x = s.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size_t a = 0, b = 0;
    const long long ww = std::stoll(s.substr(0, x), &a);
    const long long hh = std::stoll(s.substr(x + 1), &b);
    if (a != x || b != s.size() - x - 1) throw std::invalid_argument("junk");
    if (ww < 1 || hh < 1 || ww > kMaxImageSide || hh > kMaxImageSide)
      throw UsageError("--res " + s + ": each dimension must be 1.." + std::to_string(kMaxImageSide));
    if (ww * hh > kMaxImagePixels)
      throw UsageError("--res " + s + ": at most " + std::to_string(kMaxImagePixels) + " pixels");
    *w = static_cast<int>(ww);
    *h = static_cast<int>(hh);
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception&) {
    throw UsageError("--res " + s + ": expected WIDTHxHEIGHT, e.g. 1024x768");
  }
}

uint64_t max_memory_bytes(const std::string& value) {
  if (value.empty()) return default_memory_limit();
  try {
    return parse_byte_size(value);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--max-memory: ") + e.what());
  }
}

SceneLoadOptions load_options(const RenderSettings& s, uint64_t max_memory) {
  SceneLoadOptions lo;
  lo.cylinder_segments = s.cylinder_segments;
  lo.max_memory = max_memory;
  for (const std::string& d : s.defines) {
    const size_t eq = d.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("-D " + d + ": expected name=value");
    lo.defines[d.substr(0, eq)] = d.substr(eq + 1);
  }
  return lo;
}

PreparedRender prepare_render(const Scene& scene, const RenderSettings& s, uint64_t max_memory, bool film_needed,
                              bool png) {
  const RenderOptions& o = s.options;
  Camera camera = checked_camera(scene, o);
  check_ray_budget(o, scene, camera, s.max_rays);
  CullingHints hints{camera.eye(), camera.tan_spread(), s.ray_precision == RayPrecision::float_triangles};
  const AccelKind kind = s.accel == AccelKind::automatic ? choose_accel(scene, hints).kind : s.accel;
  // warnock.depth where Warnock is asked for by name; hybrid.unsure and hybrid.rays.
  const int extra_channels = (o.driver == Driver::warnock ? 1 : 0) + (o.mode == RenderMode::hybrid ? 2 : 0);
  check_render_memory(scene, kind, camera, film_needed, extra_channels, png, o.deep ? o.hitlist : 0, max_memory);
  Stopwatch build_clock;
  std::unique_ptr<Accel> accel = make_accel(s.accel, scene, hints);
  const double build_s = build_clock.seconds();
  return {std::move(camera), std::move(accel), build_s};
}

}  // namespace ct::api
