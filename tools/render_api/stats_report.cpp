#include "tools/render_api/stats_report.h"

#include <cstdio>
#include <filesystem>
#include <iomanip>

#include <nlohmann/json.hpp>
#include <tbb/info.h>

#include "core/util/atomic_file.h"
#include "shading/ambient.h"

namespace ct::api {

namespace {

// Each counter of `table` in `c`, by name.
template <class Counters, class Table>
nlohmann::json counters_json(const Counters& c, const Table& table) {
  nlohmann::json j = nlohmann::json::object();
  for (const Counter<Counters>& f : table) j[f.name] = c.*f.member;
  return j;
}

double per(uint64_t a, uint64_t b) { return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0; }

int threads_used(const RenderOptions& o) { return o.threads > 0 ? o.threads : tbb::info::default_concurrency(); }

nlohmann::json scene_json(const std::string& path, const Scene& scene) {
  return {{"path", path},
          {"spheres", scene.spheres.size()},
          {"polygons", scene.polygons.size()},
          {"planes", scene.planes.size()},
          {"lights", scene.lights.size()},
          {"tessellated_cylinders", scene.tessellated_cylinders()}};
}

nlohmann::json settings_json(const RunReport& r) {
  const RenderOptions& o = r.options;
  nlohmann::json j = {{"mode", name_of(o.mode)},
                      {"coverage", name_of(o.coverage)},
                      {"composite", name_of(o.composite)},
                      {"footprint", name_of(o.footprint)},
                      {"hitlist", o.hitlist},
                      {"shadow_hitlist", o.shadow_hitlist},
                      {"spp", o.spp},
                      {"threads", threads_used(o)},
                      {"accel", r.accel ? name_of(r.accel->kind()) : "?"},
                      {"accel_requested", name_of(r.accel_requested)},
                      {"shadows", o.shadows},
                      {"shadow", name_of(o.shadow_method)},
                      {"shadow_rays", o.shadow_rays},
                      {"bounces", o.bounces},
                      {"bounce_rays", o.bounce_rays},
                      {"min_contribution", o.min_contribution},
                      {"ambient", name_of(o.ambient)},
                      {"ambient_cones", o.ambient_cones},
                      {"ambient_rays", o.ambient_rays},
                      {"phong_clamp", o.phong_clamp},
                      {"occlusion_cull", o.occlusion_cull},
                      {"depth_first", o.depth_first},
                      {"surface_merge", o.surface_merge},
                      {"packets", o.packets},
                      {"ray_precision", name_of(r.ray_precision)},
                      {"driver_requested", name_of(o.driver)}};
  if (o.mode == RenderMode::hybrid) {
    j["target_error"] = o.target_error;
    j["hybrid_max_spp"] = o.hybrid_max_spp;
  }
  if (o.driver != Driver::pixels)
    j["warnock_options"] = {{"min_block", o.warnock_options.min_block},
                            {"stop_unchanged", o.warnock_options.stop_unchanged},
                            {"opaque_cover", o.warnock_options.opaque_cover}};
  return j;
}

// Every cone kind's counters summed, then by kind (the kinds traced), the rays', the hit
// lists' and the primary cones' work per cone.
nlohmann::json all_counters_json(const RenderCounters& rc) {
  nlohmann::json c = counters_json(rc.total(), kConeCounters);
  nlohmann::json by_kind = nlohmann::json::object();
  for (int k = 0; k < static_cast<int>(ConeKind::count); ++k)
    if (rc.cones[k].cones > 0)
      by_kind[cone_kind_name(static_cast<ConeKind>(k))] = counters_json(rc.cones[k], kConeCounters);
  c["by_kind"] = by_kind;
  c["rays"] = counters_json(rc, kRayCounters);
  c.update(counters_json(rc, kHitListCounters));
  c["shadows"] = counters_json(rc, kShadowCounters);
  c["ambient"] = counters_json(rc, kAmbientCounters);
  c["reflections"] = counters_json(rc, kReflectionCounters);
  c["refractions"] = counters_json(rc, kRefractionCounters);
  const ConeCounters& p = rc.of(ConeKind::primary);
  nlohmann::json per_cone = nlohmann::json::object();
  for (const Counter<ConeCounters>& f : kConeWorkCounters) per_cone[f.name] = per(p.*f.member, p.cones);
  c["per_primary_cone"] = per_cone;
  return c;
}

// What hybrid mode marked and refined (shading/hybrid.h).
nlohmann::json hybrid_json(const RenderResult& result) {
  const HybridCounters& h = result.hybrid;
  nlohmann::json by = nlohmann::json::object();
  for (int k = 0; k < kUnsureKinds; ++k) by[kUnsureNames[k].name] = h.marked_by[k];
  const uint64_t pixels = static_cast<uint64_t>(result.film.width()) * result.film.height();
  return {{"marked", h.marked},
          {"marked_fraction", per(h.marked, pixels)},
          {"marked_by", by},
          {"cone_kept", h.cone_kept},
          {"refined", h.refined},
          {"at_max_spp", h.at_max_spp},
          {"rays", h.rays},
          {"rays_per_pixel", per(h.rays, pixels)},
          {"image_mean", h.image_mean},
          {"pixel_tolerance", h.pixel_tolerance},
          {"rays_per_sigma", h.rays_per_sigma},
          {"refine_s", h.refine_s}};
}

// Which driver rendered the pixels, and, when --driver auto chose it, the estimates it
// compared (shading/driver_choice.h).
nlohmann::json driver_json(const DriverChoice& d) {
  nlohmann::json j = {{"chosen", name_of(d.driver)}, {"why", d.why}};
  if (d.sampled_pixels > 0) {
    j["warnock_candidates_per_pixel"] = d.warnock_candidates_per_pixel;
    j["pixel_candidates_per_pixel"] = d.pixel_candidates_per_pixel;
    j["sampled_pixels"] = d.sampled_pixels;
    j["max_list_ratio"] = kWarnockMaxListRatio;
    j["choice_s"] = d.seconds;
  }
  return j;
}

// The block level's work beside the pixel level's, and what it saved against brute force.
nlohmann::json warnock_json(const Scene& scene, const RenderResult& result) {
  const WarnockCounters& w = result.warnock;
  const ConeCounters& p = result.counters.of(ConeKind::primary);
  const uint64_t pixels = static_cast<uint64_t>(result.film.width()) * result.film.height();
  const uint64_t pixel_tests = p.inout_tests + p.coverage_evals;
  const uint64_t block_tests = w.block_inout_tests + w.block_coverage_evals;
  // Brute force per pixel runs one in/out test per primitive per pixel, whatever else.
  const uint64_t brute_inout = pixels * scene.prim_count();
  nlohmann::json j = {{"pixel_inout_tests", p.inout_tests},
                      {"pixel_coverage_evals", p.coverage_evals},
                      {"tests_total", block_tests + pixel_tests},
                      {"tests_per_pixel", per(block_tests + pixel_tests, pixels)},
                      {"brute_force_inout_tests", brute_inout},
                      {"inout_tests_removed_vs_brute_force",
                       brute_inout ? 1.0 - double(w.block_inout_tests + p.inout_tests) / double(brute_inout) : 0.0}};
  for (const Counter<WarnockCounters>& c : kWarnockCounters) j[c.name] = w.*c.member;
  return j;
}

}  // namespace

std::string stats_json_text(const RunReport& r, const Scene& scene, const RenderResult& result) {
  const RenderCounters& rc = result.counters;
  nlohmann::json j;
  j["conetrace_version"] = CONETRACE_VERSION;
  j["scene"] = scene_json(r.scene_path, scene);
  j["settings"] = settings_json(r);
  // Resolved against the scene (0 asks for the default): the distance the render used.
  j["settings"]["ambient_distance"] = ambient_distance(scene, r.options);
  j["settings"]["ambient_traced"] = ambient_enabled(scene, r.options);
  j["image"] = {{"width", result.film.width()}, {"height", result.film.height()}, {"outputs", r.outputs}};
  if (!r.ocio.empty()) j["image"]["ocio"] = r.ocio;
  j["counters"] = all_counters_json(rc);
  // The driver that rendered (settings.warnock: whether it was Warnock's, as before --driver).
  const bool warnock = result.driver.driver == Driver::warnock;
  j["settings"]["driver"] = name_of(result.driver.driver);
  j["settings"]["warnock"] = warnock;
  j["driver"] = driver_json(result.driver);
  if (warnock) j["warnock"] = warnock_json(scene, result);
  if (r.options.mode == RenderMode::hybrid) j["hybrid"] = hybrid_json(result);
  j["time"] = {{"load_s", r.load_s},
               {"build_s", r.build_s},
               {"render_s", r.render_s},
               {"write_s", r.write_s},
               {"total_s", r.load_s + r.build_s + r.render_s + r.write_s}};
  if (r.accel) {
    const BuildInfo& b = r.accel->build_info();
    j["accel"] = {{"kind", name_of(r.accel->kind())},
                  {"description", b.description},
                  {"build_s", b.build_s},
                  {"memory_bytes", b.memory_bytes}};
  }
  j["memory"] = {{"peak_rss_mib", r.peak_rss_mib}};
  if (!result.deep.empty())
    j["deep"] = {{"samples", result.deep.sample_count()}, {"memory_bytes", result.deep.memory_bytes()}};
  const double cones = static_cast<double>(rc.total().cones);
  j["throughput"] = {{"cones_per_s", r.render_s > 0 ? cones / r.render_s : 0.0},
                     {"rays_per_s",
                      r.render_s > 0 ? (rc.primary_rays + rc.shadow_rays + rc.ambient_rays) / r.render_s : 0.0}};
  return j.dump(2) + "\n";
}

void write_stats_json(const std::string& path, const RunReport& r, const Scene& scene, const RenderResult& result) {
  write_file_atomically(path, stats_json_text(r, scene, result));
}

void print_summary(std::ostream& out, const RunReport& r, const Scene& scene, const RenderResult& result) {
  const RenderOptions& o = r.options;
  const RenderCounters& rc = result.counters;
  const ConeCounters& p = rc.of(ConeKind::primary);
  const auto old_flags = out.flags();
  out << std::fixed << std::setprecision(3);
  out << "scene    " << r.scene_path << ": " << scene.spheres.size() << " spheres, " << scene.polygons.size()
      << " polygons, " << scene.planes.size() << " planes, " << scene.lights.size() << " lights\n";
  out << "image    " << result.film.width() << "x" << result.film.height() << ", "
      << (o.mode == RenderMode::cone     ? "cone mode"
          : o.mode == RenderMode::hybrid ? "hybrid mode, target error " + std::to_string(o.target_error)
                                         : "ray mode, " + std::to_string(o.spp) + " spp")
      << ", " << name_of(o.coverage) << " coverage, K=" << o.hitlist << ", " << threads_used(o) << " threads, accel "
      << (r.accel ? name_of(r.accel->kind()) : "?") << "\n";
  out << "time     load " << r.load_s << " s, build " << r.build_s << " s, render " << r.render_s << " s, write "
      << r.write_s << " s\n";
  if (o.mode != RenderMode::ray) {
    out << std::setprecision(2);
    out << "cones    " << p.cones << " primary (" << (r.render_s > 0 ? p.cones / r.render_s / 1e6 : 0)
        << " M/s); per cone: ";
    for (size_t i = 0; i < kConeWorkCounters.size(); ++i)
      out << (i ? ", " : "") << per(p.*kConeWorkCounters[i].member, p.cones) << " " << kConeWorkCounters[i].label;
    out << "\n";
    const DriverChoice& d = result.driver;
    out << "driver   " << name_of(d.driver) << " (" << (o.driver == Driver::automatic ? "auto: " : "") << d.why
        << ")\n";
    if (d.driver == Driver::warnock) {
      const WarnockCounters& w = result.warnock;
      const double pixels = double(result.film.width()) * result.film.height();
      out << "warnock  " << w.blocks << " blocks (" << w.background_blocks << " background, " << w.opaque_blocks
          << " opaque-covered); tests per pixel: " << (w.block_inout_tests + w.block_coverage_evals) / pixels
          << " block level + " << (p.inout_tests + p.coverage_evals) / pixels << " pixel level\n";
    }
    if (o.mode == RenderMode::hybrid) {
      const HybridCounters& h = result.hybrid;
      const double pixels = double(result.film.width()) * result.film.height();
      out << "hybrid   " << h.marked << " pixels marked unsure (" << 100.0 * h.marked / pixels
          << "%): " << h.cone_kept << " kept the cone, " << h.refined << " refined (" << h.at_max_spp
          << " at --hybrid-max-spp); " << h.rays << " rays (" << h.rays / pixels << " per pixel), " << h.refine_s
          << " s\n";
    }
    if (rc.hitlist_overflows)
      out << "hitlist  " << rc.hitlist_overflows << " cones had more than K=" << o.hitlist
          << " hits (the farthest were dropped; raise --hitlist); " << rc.behind_list_end
          << " candidates behind a full list were skipped\n";
  } else {
    out << std::setprecision(2);
    out << "rays     " << rc.primary_rays << " primary (" << (r.render_s > 0 ? rc.primary_rays / r.render_s / 1e6 : 0)
        << " M/s), " << rc.ray_hits << " hit\n";
  }
  const ConeCounters& sc = rc.of(ConeKind::shadow);
  out << "shadows  " << sc.cones << " shadow cones (" << rc.shadow_cones_clear << " clear, "
      << (sc.cones ? static_cast<double>(sc.candidates) / sc.cones : 0.0) << " candidates each), " << rc.shadow_rays
      << " shadow rays\n";
  if (ambient_enabled(scene, o) && o.ambient == AmbientMethod::cones) {
    const ConeCounters& ac = rc.of(ConeKind::ambient);
    out << "ambient  " << ac.cones << " ambient cones (" << rc.ambient_cones_clear << " clear, "
        << (ac.cones ? static_cast<double>(ac.candidates) / ac.cones : 0.0) << " candidates each), "
        << rc.ambient_rays << " ambient rays\n";
  }
  out << std::setprecision(1) << "memory   peak " << r.peak_rss_mib << " MiB\n";
  if (!result.deep.empty())
    out << "deep     " << result.deep.sample_count() << " samples, " << result.deep.memory_bytes() / 1048576.0
        << " MiB\n";
  for (const std::string& f : r.outputs) out << "wrote    " << f << "\n";
  out.flags(old_flags);
}

}  // namespace ct::api
