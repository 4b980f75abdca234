// The range check over a loaded scene: see scene_ranges.h.
#include "core/scene_io/scene_ranges.h"

#include <cmath>
#include <cstdio>
#include <set>

namespace ct {

bool within_coordinate_range(double x) { return std::fabs(x) <= kMaxCoordinate; }
bool within_coordinate_range(const Vec3& p) {
  return within_coordinate_range(p.x) && within_coordinate_range(p.y) && within_coordinate_range(p.z);
}

namespace {

std::string number_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

class RangeChecker {
 public:
  RangeChecker(const LineText& line_text) : line_text_(line_text) {}

  // "the sphere's center" x, y or z.
  void coordinate(const SourceLoc& loc, const std::string& what, const Vec3& p) {
    const char* axis[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i)
      if (!within_coordinate_range(p[i])) {
        report(loc, what + " " + axis[i] + " = " + number_text(p[i]) + " is out of range: " + kCoordinateRangeReason);
        return;  // one axis is enough to say what is wrong
      }
  }
  void size(const SourceLoc& loc, const std::string& what, double x) {
    if (!within_coordinate_range(x))
      report(loc, what + " " + number_text(x) + " is out of range: " + kCoordinateRangeReason);
  }
  void color(const SourceLoc& loc, const std::string& what, const Vec3& c) {
    const char* channel[3] = {"red", "green", "blue"};
    for (int i = 0; i < 3; ++i)
      if (!(c[i] >= 0 && c[i] <= kMaxColorValue)) {
        report(loc, what + " (" + channel[i] + ") " + number_text(c[i]) + " is out of range: " + kColorRangeReason);
        return;
      }
  }
  void coefficient(const SourceLoc& loc, const std::string& what, double x) {
    if (!(x >= 0 && x <= kMaxColorValue))
      report(loc, what + " " + number_text(x) + " is out of range: " + kColorRangeReason);
  }
  void within(const SourceLoc& loc, const std::string& what, double x, double lo, double hi, const char* range) {
    if (!(x >= lo && x <= hi)) report(loc, what + " " + number_text(x) + " is out of range: it must be in " + range);
  }
  void throw_if_any() const { sink_.throw_if_any(); }

 private:
  void report(const SourceLoc& loc, std::string message) {
    sink_.error(loc, std::move(message), loc.line > 0 ? line_text_(loc) : SourceLine());
  }

  const LineText& line_text_;
  DiagnosticSink sink_;
};

}  // namespace

void check_scene_ranges(const Scene& scene, const LineText& line_text) {
  RangeChecker check(line_text);
  // Geometry first: a mesh's default view is derived from it, and the geometry is what
  // the user wrote.
  for (size_t i = 0; i < scene.spheres.size(); ++i) {
    const Sphere& s = scene.spheres[i];
    const SourceLoc& loc = scene.loc_of(static_cast<uint32_t>(i));
    check.coordinate(loc, "the sphere's center", s.center);
    check.size(loc, "the sphere's radius", s.radius);
  }
  std::set<uint32_t> surfaces_reported;  // a cylinder's facets share one message
  for (size_t i = 0; i < scene.polygons.size(); ++i) {
    const Polygon& p = scene.polygons[i];
    const Vec3* v = scene.polygon_vertices(p);
    for (uint32_t k = 0; k < p.count; ++k) {
      if (within_coordinate_range(v[k])) continue;
      const SourceLoc& loc = scene.loc_of(scene.first_polygon() + static_cast<uint32_t>(i));
      if (p.surface != kNoSurface) {
        if (surfaces_reported.insert(p.surface).second)
          check.coordinate(loc, "a facet of the cylinder or cone has a vertex whose", v[k]);
      } else {
        check.coordinate(loc,
                         "the polygon's vertex " + std::to_string(k + 1) + " of " + std::to_string(p.count) + ":",
                         v[k]);
      }
      break;
    }
  }
  for (size_t i = 0; i < scene.planes.size(); ++i) {
    const SourceLoc& loc = scene.loc_of(scene.first_plane() + static_cast<uint32_t>(i));
    check.coordinate(loc, "the plane's point", scene.planes[i].point);
  }

  // A mesh given directly has its camera and light made from its geometry: when that is
  // out of range, they are too, and saying so would only repeat it.
  check.throw_if_any();
  const CameraSpec& c = scene.camera;
  check.coordinate(c.loc, "the camera's from", c.from);
  check.coordinate(c.loc, "the camera's at", c.at);
  check.coordinate(c.loc, "the camera's up", c.up);
  check.size(c.loc, "the camera's hither", c.hither);
  for (const Light& l : scene.lights) {
    if (l.type != LightType::directional) check.coordinate(l.loc, "the light's position", l.position);
    if (l.type == LightType::sphere) check.size(l.loc, "the light's radius", l.radius);
    check.color(l.loc, "the light's colour times its intensity", l.color);
  }
  check.color(scene.background_loc, "the background", scene.background);
  for (const Material& m : scene.materials) {
    const std::string what = "material '" + m.name + "':";
    check.color(m.loc, what + " the colour", m.color);
    check.color(m.loc, what + " the emission", m.emission);
    if (m.checker) {
      check.color(m.loc, what + " the checker's first colour", m.checker->colors[0]);
      check.color(m.loc, what + " the checker's second colour", m.checker->colors[1]);
      check.size(m.loc, what + " the checker's size", m.checker->size);
    }
    check.coefficient(m.loc, what + " kd", m.kd);
    check.coefficient(m.loc, what + " ks", m.ks);
    check.within(m.loc, what + " the transmittance", m.transmittance, 0, 1, "[0, 1]");
    if (m.transmittance > 0)
      check.within(m.loc, what + " the index of refraction", m.ior, 1e-3, kMaxIor, "[0.001, 100]");
  }
  check.throw_if_any();
}

}  // namespace ct
