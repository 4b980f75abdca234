// What every fuzz target shares: the input written to a file (the loaders read paths), a
// check that aborts so that libFuzzer (and the replay driver) records a finding, the rule
// that bad input may only end in a SceneError, and the invariants of a loaded scene.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/scene.h"
#include "core/source_loc.h"

namespace ct::fuzz {

// Aborts with a message: an assert that NDEBUG cannot remove.
#define CT_FUZZ_CHECK(cond, what) \
  do { \
    if (!(cond)) { \
      std::fprintf(stderr, "fuzz check failed at %s:%d: %s (%s)\n", __FILE__, __LINE__, #cond, \
                   std::string(what).c_str()); \
      std::abort(); \
    } \
  } while (0)

// The input as a file named input.EXT in a directory of this process's own (removed at
// exit), rewritten on every call; returns its path.
inline std::string write_input(const uint8_t* data, size_t size, const std::string& extension) {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      std::string tmpl = (std::filesystem::temp_directory_path() / "ct-fuzz-XXXXXX").string();
      if (!mkdtemp(tmpl.data())) {
        std::perror("mkdtemp");
        std::abort();
      }
      path = tmpl;
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  const std::string path = (dir.path / ("input." + extension)).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  CT_FUZZ_CHECK(out.good(), "could not write " + path);
  return path;
}

// Bad input must end in a SceneError (the CLI's exit 2); any other exception would be an
// internal failure (exit 1) and is a finding. Returns whether `f` completed.
template <class F>
bool only_scene_errors(F&& f) {
  try {
    f();
    return true;
  } catch (const SceneError&) {
    return false;
  } catch (const std::exception& e) {
    CT_FUZZ_CHECK(false, std::string("an exception other than SceneError escaped: ") + e.what());
  }
  return false;
}

inline bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// What every stage after loading relies on.
inline void check_loaded_scene(const Scene& s) {
  const CameraSpec& c = s.camera;
  CT_FUZZ_CHECK(finite(c.from) && finite(c.at) && finite(c.up), "camera");
  CT_FUZZ_CHECK(std::isfinite(c.fov_deg) && c.fov_deg > 0 && c.fov_deg < 180, "fov");
  CT_FUZZ_CHECK(c.width > 0 && c.height > 0, "resolution");
  CT_FUZZ_CHECK(finite(s.background), "background");
  for (const Light& l : s.lights) CT_FUZZ_CHECK(finite(l.position) && finite(l.color), "light");
  for (const Material& m : s.materials)
    CT_FUZZ_CHECK(finite(m.color) && finite(m.emission) && std::isfinite(m.kd) && std::isfinite(m.ks) &&
                      std::isfinite(m.shine),
                  "material " + m.name);
  const auto material_ok = [&](uint32_t m) { return m < s.materials.size(); };  // shading indexes it
  for (const Sphere& sp : s.spheres)
    CT_FUZZ_CHECK(finite(sp.center) && std::isfinite(sp.radius) && sp.radius > 0 && material_ok(sp.material),
                  "sphere");
  for (const Vec3& v : s.vertices) CT_FUZZ_CHECK(finite(v), "vertex");
  for (const Polygon& p : s.polygons) {
    CT_FUZZ_CHECK(p.count >= 3 && p.first + uint64_t{p.count} <= s.vertices.size(), "polygon range");
    CT_FUZZ_CHECK(!p.has_vertex_normals || p.first + uint64_t{p.count} <= s.normals.size(), "vertex normals");
    CT_FUZZ_CHECK(material_ok(p.material), "polygon material");
    CT_FUZZ_CHECK(finite(p.normal) && finite(p.bound_center) && std::isfinite(p.bound_radius), "polygon bounds");
    CT_FUZZ_CHECK(p.surface == kNoSurface || p.surface < s.surfaces.size(), "polygon surface");
  }
  for (const Plane& pl : s.planes)
    CT_FUZZ_CHECK(finite(pl.point) && finite(pl.normal) && material_ok(pl.material), "plane");
}

}  // namespace ct::fuzz
